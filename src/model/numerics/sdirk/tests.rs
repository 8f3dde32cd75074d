use super::*;

/// m ẍ + c ẋ + k x = F cos Ωt.
struct Oscillator {
    m: f64,
    c: f64,
    k: f64,
    f: f64,
    w: f64,
}
impl MechanicalSystem for Oscillator {
    fn dof(&self) -> usize {
        1
    }
    fn mass_times(&self, _q: &[f64], a: &[f64], out: &mut [f64]) {
        out[0] = self.m * a[0];
    }
    fn force(&self, t: f64, q: &[f64], v: &[f64], out: &mut [f64]) {
        out[0] = self.f * (self.w * t).cos() - self.c * v[0] - self.k * q[0];
    }
    fn iteration_matrix(&self, _q: &[f64], _v: &[f64], c: f64, out: &mut [f64]) {
        out[0] = self.m + c * self.c + c * c * self.k;
    }
}

/// The free undamped oscillator from x = 1: x = cos t.
fn error_after(steps: usize) -> f64 {
    let sys = Oscillator {
        m: 1.0,
        c: 0.0,
        k: 1.0,
        f: 0.0,
        w: 1.0,
    };
    let mut y = PhaseVector(vec![1.0, 0.0]);
    let t_end = 2.0;
    let mut s = Sdirk4::new(1, SdirkSettings::default());
    s.advance(&sys, 0.0, &mut y, t_end / steps as f64, steps)
        .unwrap();
    (y.0[0] - t_end.cos()).abs() + (y.0[1] + t_end.sin()).abs()
}

#[test]
fn sdirk4_is_fourth_order() {
    let ratio = error_after(40) / error_after(80);
    assert!(
        (ratio.log2() - 4.0).abs() < 0.3,
        "observed order {}",
        ratio.log2()
    );
}

/// The pendulum q̈ = −sin q: a nonlinear force, where a stage solved by a single Newton
/// iteration would lose the order (only the linear order conditions would hold).
struct Pendulum;
impl MechanicalSystem for Pendulum {
    fn dof(&self) -> usize {
        1
    }
    fn mass_times(&self, _q: &[f64], a: &[f64], out: &mut [f64]) {
        out[0] = a[0];
    }
    fn force(&self, _t: f64, q: &[f64], _v: &[f64], out: &mut [f64]) {
        out[0] = -q[0].sin();
    }
    fn iteration_matrix(&self, _q: &[f64], _v: &[f64], c: f64, out: &mut [f64]) {
        out[0] = 1.0 + c * c;
    }
}

#[test]
fn sdirk4_is_fourth_order_on_a_nonlinear_pendulum() {
    let run = |n: usize| {
        let mut y = PhaseVector(vec![1.0, 0.0]);
        let mut s = Sdirk4::new(1, SdirkSettings::default());
        s.advance(&Pendulum, 0.0, &mut y, 2.0 / n as f64, n)
            .unwrap();
        y.0[0]
    };
    let reference = run(2560);
    let ratio = (run(40) - reference).abs() / (run(80) - reference).abs();
    assert!(
        (ratio.log2() - 4.0).abs() < 0.3,
        "observed order {}",
        ratio.log2()
    );
}

#[test]
fn sdirk4_is_l_stable_on_a_very_stiff_damped_mode() {
    // ζ = 1e4 at ω = 1e4: eigenvalues ≈ −2e8 and −0.5; a step of 0.01 s is 2e6 times
    // the fast time constant, yet the slow decay x ≈ e^{−t/2} is followed.
    let sys = Oscillator {
        m: 1.0,
        c: 2e8,
        k: 1e8,
        f: 0.0,
        w: 1.0,
    };
    let mut y = PhaseVector(vec![1.0, 0.0]);
    let mut s = Sdirk4::new(1, SdirkSettings::default());
    s.advance(&sys, 0.0, &mut y, 0.01, 200).unwrap();
    assert!(
        (y.0[0] - (-2.0f64 / 2.0).exp()).abs() < 1e-6,
        "x(2) = {}",
        y.0[0]
    );
}

#[test]
fn forced_oscillator_reaches_the_closed_form_steady_state() {
    let (m, c, k, f, w) = (1.0, 0.2, 4.0, 1.0, 1.5);
    let sys = Oscillator { m, c, k, f, w };
    let mut y = PhaseVector::zeros(1);
    let mut s = Sdirk4::new(1, SdirkSettings::default());
    let period = 2.0 * std::f64::consts::PI / w;
    let steps = 200;
    s.advance(&sys, 0.0, &mut y, period / steps as f64, 60 * steps)
        .unwrap();
    // x = Re(X e^{iΩt}), X = F/(k − mΩ² + icΩ); t = 60 T ≡ 0.
    let (re, im) = (k - m * w * w, c * w);
    let d = re * re + im * im;
    assert!(
        (y.0[0] - f * re / d).abs() < 1e-7,
        "{} vs {}",
        y.0[0],
        f * re / d
    );
}

#[test]
fn the_stage_predictor_changes_the_iterations_not_the_solution() {
    let run = |nodes: usize| {
        let mut y = PhaseVector(vec![1.0, 0.0]);
        let mut s = Sdirk4::new(
            1,
            SdirkSettings {
                predictor_nodes: nodes,
                ..Default::default()
            },
        );
        s.advance(&Pendulum, 0.0, &mut y, 0.05, 200).unwrap();
        (y.0[0], s.stats.newton_iterations)
    };
    let (plain, plain_iterations) = run(0);
    let (predicted, predicted_iterations) = run(3);
    assert!((plain - predicted).abs() < 1e-11, "{plain} vs {predicted}");
    assert!(
        predicted_iterations < plain_iterations,
        "{predicted_iterations} vs {plain_iterations}"
    );
}
