use super::*;
use crate::numerics::math;

/// Harmonic oscillator q̈ = −q: the exact solution is cos t.
struct Harmonic;
impl System<ModalState> for Harmonic {
    fn rhs_into(&self, _t: f64, y: &ModalState, dy: &mut ModalState) {
        *dy = ModalState {
            q: y.q_dot,
            q_dot: -y.q,
        };
    }
}
impl System<PhaseVector> for Harmonic {
    fn rhs_into(&self, _t: f64, y: &PhaseVector, dy: &mut PhaseVector) {
        dy.0.resize(2, 0.0);
        dy.0[0] = y.0[1];
        dy.0[1] = -y.0[0];
    }
}

const TOL: Tolerances = Tolerances {
    relative: 1e-10,
    absolute: 1e-12,
    divergence_bound: 10.0,
};

#[test]
fn dopri_tracks_harmonic_oscillator() {
    let mut integ = Integrator::new(TOL, 0.1, 1.0, &ModalState::default());
    let t_end = 20.0 * std::f64::consts::PI + 1.0;
    let mut y = ModalState { q: 1.0, q_dot: 0.0 };
    integ.advance(&Harmonic, 0.0, &mut y, t_end).unwrap();
    assert!((y.q - t_end.cos()).abs() < 1e-8, "q = {}", y.q);
    assert!((y.q_dot + t_end.sin()).abs() < 1e-8);
}

/// The dense output has order 4 at least (local error O(h⁵): halving h divides it by 32 or
/// more; 64 on this linear problem), is the step's own end at θ = 1, and a sampled advance
/// takes the steps of a plain one.
#[test]
fn the_dense_output_is_of_order_four() {
    let error = |h: f64| {
        let y = ModalState { q: 1.0, q_dot: 0.0 };
        let mut st = Stages::new(&y);
        Harmonic.rhs_into(0.0, &y, &mut st.k[0]);
        st.step(&Harmonic, 0.0, &y, h);
        let mut mid = y;
        st.dense_into(&mut mid, &y, h, 0.4);
        let mut end = y;
        st.dense_into(&mut end, &y, h, 1.0);
        assert!((end.q - st.y_new.q).abs() < 1e-15 && (end.q_dot - st.y_new.q_dot).abs() < 1e-15);
        (mid.q - (0.4 * h).cos()).abs()
    };
    let ratio = error(0.2) / error(0.1);
    assert!(ratio > 25.0, "{ratio}");
    let t_end = 2.0 * std::f64::consts::PI;
    let mut plain = ModalState { q: 1.0, q_dot: 0.0 };
    let mut a = Integrator::new(TOL, 0.1, 1.0, &plain);
    a.advance(&Harmonic, 0.0, &mut plain, t_end).unwrap();
    let mut sampled = ModalState { q: 1.0, q_dot: 0.0 };
    let mut b = Integrator::new(TOL, 0.1, 1.0, &sampled);
    let samples = b
        .advance_sampled(&Harmonic, 0.0, &mut sampled, t_end, 16)
        .unwrap();
    assert_eq!((a.stats, plain), (b.stats, sampled));
    assert_eq!(samples.len(), 17);
    assert_eq!(samples[16].1, sampled);
    for &(t, y) in &samples {
        assert!((y.q - t.cos()).abs() < 1e-8, "{t}: {}", y.q);
    }
}

#[test]
fn both_states_take_the_same_steps() {
    let t_end = 7.3;
    let mut a = ModalState { q: 1.0, q_dot: 0.0 };
    let mut ia = Integrator::new(TOL, 0.1, 1.0, &a);
    ia.advance(&Harmonic, 0.0, &mut a, t_end).unwrap();
    let mut b = PhaseVector(vec![1.0, 0.0]);
    let mut ib = Integrator::new(TOL, 0.1, 1.0, &b);
    ib.advance(&Harmonic, 0.0, &mut b, t_end).unwrap();
    assert_eq!(ia.stats, ib.stats);
    assert_eq!((a.q, a.q_dot), (b.0[0], b.0[1]));
}

/// A phase vector's error is measured against its largest coordinate (or rate), not each
/// component's own size: an error of 1e-9 in a coordinate a hundred times smaller than the
/// leading one, at a relative tolerance of 1e-9, is one tolerance (RMS over four components:
/// 1/2), not a hundred.
#[test]
fn a_phase_vector_is_measured_against_its_largest_coordinate() {
    let tol = Tolerances {
        relative: 1e-9,
        absolute: 0.0,
        divergence_bound: 10.0,
    };
    let y = PhaseVector(vec![1.0, 0.01, 3.0, 0.03]);
    let error = |e: [f64; 4]| PhaseVector::error_norm(&PhaseVector(e.to_vec()), &y, &y, &tol, 1.0);
    assert!((error([0.0, 1e-9, 0.0, 0.0]) - 0.5).abs() < 1e-12);
    assert!((error([0.0, 0.0, 0.0, 3e-9]) - 0.5).abs() < 1e-12);
    assert!((error([1e-9, 1e-9, 3e-9, 3e-9]) - 1.0).abs() < 1e-12);
}

/// The factor without `pow` is the formula's to 3e-6 over the whole range where it is not
/// at a bound, and at the bounds beyond it.
#[test]
fn the_step_factor_is_the_formulas() {
    let formula = |e: f64| (0.9 * math::powf(e, -0.2)).clamp(0.2, 5.0);
    let mut e = 1e-6;
    while e < 1e5 {
        let (a, b) = (step_factor(e), formula(e));
        assert!((a / b - 1.0).abs() < 3e-6, "{e}: {a} against {b}");
        e *= 1.001_234_5;
    }
    for e in [f64::MIN_POSITIVE, 0.0, 2e3, 1e300, f64::INFINITY] {
        assert_eq!(step_factor(e), formula(e), "{e}");
    }
    assert_eq!(step_factor(f64::NAN), 0.2);
}

/// Below the threshold the factor of the formula is at its upper bound, so skipping the
/// power changes no step.
#[test]
fn the_largest_factor_needs_no_power() {
    let formula = |e: f64| (0.9 * math::powf(e, -0.2)).clamp(0.2, 5.0);
    let below = LARGEST_FACTOR_ERROR * (1.0 - f64::EPSILON);
    for e in [
        f64::MIN_POSITIVE,
        1e-12,
        1e-6,
        1e-4,
        below,
        LARGEST_FACTOR_ERROR,
    ] {
        assert_eq!(formula(e), 5.0, "{e}");
    }
    assert!(formula(2.0 * LARGEST_FACTOR_ERROR) < 5.0);
}

#[test]
fn step_error_is_fifth_order() {
    // Halving h divides the one-step error by ~2^6 (local error of the 5th-order
    // solution): check a ratio > 20.
    let y0 = ModalState { q: 1.0, q_dot: 0.0 };
    let err = |h: f64| {
        let (y, _, _) = dopri_step(&Harmonic, 0.0, &y0, h);
        (y.q - h.cos()).abs()
    };
    assert!(err(0.2) / err(0.1) > 20.0);
}

#[test]
fn divergence_is_an_error() {
    struct Blowup;
    impl System<ModalState> for Blowup {
        fn rhs_into(&self, _t: f64, y: &ModalState, dy: &mut ModalState) {
            *dy = ModalState {
                q: y.q * y.q,
                q_dot: 0.0,
            };
        }
    }
    let mut y = ModalState { q: 1.0, q_dot: 0.0 };
    let mut i = Integrator::new(TOL, 0.01, 1.0, &y);
    assert!(matches!(
        i.advance(&Blowup, 0.0, &mut y, 2.0),
        Err(Error::Diverged { .. }) | Err(Error::StepSizeUnderflow { .. })
    ));
}
