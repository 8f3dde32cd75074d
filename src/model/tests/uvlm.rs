//! Verification of the vortex lattice (issue 30): steady lift slopes of rectangular flat
//! plates, a heaving plate of large aspect ratio against Theodorsen and Garrick, the far
//! wake's approximations against the exact sum, and the pair's convergence in panels, steps
//! and wake length. Numbers print with `--nocapture`.

use std::f64::consts::PI;

use piezowing_model::aero::uvlm::{
    rigid_pair, steady_pair, Kinematics, PairCase, UvlmResult, UvlmSettings,
};

fn plate(aspect_ratio: f64, alpha_rad: f64) -> PairCase {
    // The pair of wings, root to root, is one rectangular plate of span 2l.
    PairCase {
        chord_m: 1.0,
        length_m: 0.5 * aspect_ratio,
        root_gap_m: 0.0,
        speed_m_s: 1.0,
        theta_a_rad: alpha_rad,
        density_kg_m3: 1.0,
    }
}

fn lift_slope(aspect_ratio: f64, chordwise: usize, spanwise: usize) -> f64 {
    let alpha = 2f64.to_radians();
    let c = plate(aspect_ratio, alpha);
    let s = UvlmSettings {
        chordwise,
        spanwise,
        ..UvlmSettings::default()
    };
    let r = steady_pair(&c, &s).unwrap();
    let area = 2.0 * c.length_m * c.chord_m;
    r.lift_n / (0.5 * c.density_kg_m3 * c.speed_m_s.powi(2) * area) / alpha.sin()
}

/// Helmbold's (1942) lifting-surface approximation of a straight wing's lift slope, the
/// DATCOM method for it (Finck 1978, USAF Stability and Control DATCOM, §4.1.3.2, with a
/// thin plate's 2π, no sweep, incompressible): 2πA / (2 + sqrt(A² + 4)).
fn helmbold(aspect_ratio: f64) -> f64 {
    2.0 * PI * aspect_ratio / (2.0 + (aspect_ratio * aspect_ratio + 4.0).sqrt())
}

#[test]
fn steady_lift_slopes_of_rectangular_plates_converge_just_below_helmbold() {
    // Helmbold's formula is exact for elliptic loading at both ends of the aspect-ratio range
    // and is the usual lifting-surface reference for straight wings; a rectangular plate's
    // loading is less efficient, so its slope lies a few per cent below (the margin here is
    // what a converged lattice gives, the test holds it to 4-7%).
    for (ar, span) in [(4.0, 16), (8.0, 32)] {
        let coarse = lift_slope(ar, 4, span / 2);
        let fine = lift_slope(ar, 8, span);
        let finer = lift_slope(ar, 12, 3 * span / 2);
        let reference = helmbold(ar);
        println!(
            "AR {ar}: CL_alpha {coarse:.4}, {fine:.4}, {finer:.4} per rad (4, 8, 12 chordwise); \
             Helmbold {reference:.4}, finest {:+.2}%",
            (finer / reference - 1.0) * 100.0
        );
        assert!(
            (finer - fine).abs() < 0.6 * (fine - coarse).abs(),
            "converging"
        );
        let gap = 1.0 - finer / reference;
        assert!(gap > 0.03 && gap < 0.07, "AR {ar}: {gap}");
    }
    // The two-dimensional limit.
    let wide = lift_slope(200.0, 4, 200);
    assert!((wide / (2.0 * PI) - 1.0).abs() < 0.02, "{wide}");
}

/// The first harmonic (sin ωt, cos ωt) coefficients of a signal over one cycle.
fn first_harmonic(
    r: &UvlmResult,
    f: impl Fn(&piezowing_model::aero::uvlm::PairLoad) -> f64,
    w: f64,
) -> (f64, f64) {
    let n = r.history.len() as f64;
    let a = r
        .history
        .iter()
        .map(|h| f(h) * (w * h.time_s).sin())
        .sum::<f64>()
        * 2.0
        / n;
    let b = r
        .history
        .iter()
        .map(|h| f(h) * (w * h.time_s).cos())
        .sum::<f64>()
        * 2.0
        / n;
    (a, b)
}

#[test]
fn a_heaving_plate_of_large_aspect_ratio_follows_theodorsen_and_garrick() {
    // k = ωc/(2U) = 0.5, h0 = 0.05 c, aspect ratio 40. Theodorsen's function at k = 0.5:
    // F = 0.5979, G = -0.1507 (Theodorsen 1935, NACA Report 496; as tabulated by Bisplinghoff,
    // Ashley & Halfman 1955, Table 5-1).
    let (k, h0, ar) = (0.5, 0.05, 40.0);
    let (f_c, g_c) = (0.5979, -0.1507);
    let case = plate(ar, 0.0);
    let w = 2.0 * k; // U = c = 1
    let kin = Kinematics::Heaving {
        amplitude_m: h0,
        frequency_hz: w / (2.0 * PI),
    };
    let s = UvlmSettings {
        chordwise: 6,
        spanwise: 40,
        steps_per_cycle: 48,
        cycles: 4,
        wake_cycles: 4.0,
        ..UvlmSettings::default()
    };
    let r = rigid_pair(&case, &kin, &s).unwrap();
    let span = 2.0 * case.length_m;
    let b = 0.5;
    // L = Im(Λ h0 e^{iωt}), Λ = πρb²ω² + 2πρUbωG − i 2πρUbωF per unit span (h up, L up).
    let (re, im) = (
        PI * b * b * w * w + 2.0 * PI * b * w * g_c,
        -2.0 * PI * b * w * f_c,
    );
    let (a, c) = first_harmonic(&r, |h| h.lift_n / span, w);
    let (amp, amp_t) = ((a * a + c * c).sqrt(), h0 * (re * re + im * im).sqrt());
    let (phase, phase_t) = (c.atan2(a), im.atan2(re));
    // Garrick (1936, NACA Report 567): C_T = 4π k² (h0/c)² (F² + G²).
    let ct = r.thrust_n / span / 0.5;
    let ct_t = 4.0 * PI * k * k * h0 * h0 * (f_c * f_c + g_c * g_c);
    // Garrick: the power the plate puts into the air, C_P = 4π k² (h0/c)² F (so that the
    // efficiency C_T/C_P is (F² + G²)/F); the pair's power is twice one wing's.
    let cp = 2.0 * r.wing_mean_power_w / span / 0.5;
    let cp_t = 4.0 * PI * k * k * h0 * h0 * f_c;
    println!(
        "heave k {k}: C_P {cp:.6} (Garrick {cp_t:.6}, {:+.1}%)",
        (cp / cp_t - 1.0) * 100.0
    );
    println!(
        "heave k {k}: lift amplitude {amp:.5} (Theodorsen {amp_t:.5}, {:+.1}%), phase {:.2} deg \
         ({:.2}), C_T {ct:.6} (Garrick {ct_t:.6}, {:+.1}%), peak LESP {:.3}",
        (amp / amp_t - 1.0) * 100.0,
        phase.to_degrees(),
        phase_t.to_degrees(),
        (ct / ct_t - 1.0) * 100.0,
        r.peak_lesp
    );
    // The finite span (A = 40) lowers the circulatory part by a few per cent.
    assert!((amp / amp_t - 1.0).abs() < 0.06, "{amp} {amp_t}");
    assert!((phase - phase_t).abs().to_degrees() < 4.0);
    assert!((ct / ct_t - 1.0).abs() < 0.12, "{ct} {ct_t}");
    assert!((cp / cp_t - 1.0).abs() < 0.12, "{cp} {cp_t}");
}

fn paper_pair() -> PairCase {
    PairCase {
        chord_m: 0.010,
        length_m: 0.040,
        root_gap_m: 0.0,
        speed_m_s: 6.2,
        theta_a_rad: 7f64.to_radians(),
        density_kg_m3: 1.225,
    }
}

fn flapping(deg: f64) -> Kinematics {
    Kinematics::Flapping {
        amplitude_rad: deg.to_radians(),
        frequency_hz: 41.0,
    }
}

const G: f64 = 9.80665e-3;

/// A number read off a result.
type Reading = fn(&UvlmResult) -> f64;

#[test]
fn the_far_wake_approximations_change_the_loads_by_under_a_ten_thousandth() {
    let c = paper_pair();
    let run = |near| {
        let s = UvlmSettings {
            chordwise: 4,
            spanwise: 8,
            steps_per_cycle: 60,
            near_wake_rows: near,
            ..UvlmSettings::default()
        };
        rigid_pair(&c, &flapping(31.0), &s).unwrap()
    };
    let (approx, exact) = (run(8), run(usize::MAX));
    let (dl, dt) = (
        approx.lift_n / exact.lift_n - 1.0,
        approx.thrust_n / exact.thrust_n - 1.0,
    );
    println!("far wake merged and interpolated: lift {dl:+.2e}, thrust {dt:+.2e}");
    assert!(dl.abs() < 1e-4 && dt.abs() < 1e-4);
}

#[test]
fn the_pair_converges_in_panels_steps_and_wake_length() {
    // Panels and steps refine together, the shed row as long as a panel (U dt = c/M, Katz &
    // Plotkin 2001, §13.12's advice): 8 × 3 / 30, 16 × 6 / 60 ... the 24 × 8 / 120
    // sits between the last two of the ladder.
    let c = paper_pair();
    let run = |s: UvlmSettings| rigid_pair(&c, &flapping(31.0), &s).unwrap();
    let ladder = |m: usize| UvlmSettings {
        chordwise: m,
        spanwise: 4 * m,
        steps_per_cycle: 15 * m,
        ..UvlmSettings::default()
    };
    let rungs: Vec<(usize, UvlmResult)> = [2usize, 4, 6]
        .iter()
        .map(|&m| (m, run(ladder(m))))
        .collect();
    for (m, r) in &rungs {
        println!(
            "{} x {m}, {} steps: lift {:.4} g, thrust {:.4} mN",
            4 * m,
            15 * m,
            r.lift_n / G,
            r.thrust_n * 1e3
        );
    }
    let change = |i: usize, f: Reading| f(&rungs[i + 1].1) / f(&rungs[i].1) - 1.0;
    let (lift, thrust): (Reading, Reading) = (|r| r.lift_n, |r| r.thrust_n);
    assert!(change(1, lift).abs() < 0.02 && change(1, thrust).abs() < 0.05);
    assert!(change(1, lift).abs() < change(0, lift).abs());
    let base = ladder(4);
    let b = &rungs[1].1;
    for (name, s) in [
        (
            "wake 1 cycle",
            UvlmSettings {
                wake_cycles: 1.0,
                ..base
            },
        ),
        (
            "3 cycles, 3-cycle wake",
            UvlmSettings {
                cycles: 3,
                wake_cycles: 3.0,
                ..base
            },
        ),
    ] {
        let r = run(s);
        let (dl, dt) = (r.lift_n / b.lift_n - 1.0, r.thrust_n / b.thrust_n - 1.0);
        println!(
            "{name}: lift {dl:+.3}%, thrust {dt:+.3}% against 2 cycles",
            dl = dl * 100.0,
            dt = dt * 100.0
        );
        assert!(dl.abs() < 0.005 && dt.abs() < 0.005, "{name}");
    }
}

#[test]
fn a_pair_at_rest_lifts_as_its_steady_lattice_and_flapping_fails_the_suction_check() {
    let c = paper_pair();
    let s = UvlmSettings {
        chordwise: 4,
        spanwise: 12,
        steps_per_cycle: 40,
        cycles: 3,
        wake_cycles: 3.0,
        ..UvlmSettings::default()
    };
    let steady = steady_pair(&c, &s).unwrap();
    let at_rest = rigid_pair(&c, &flapping(0.0), &s).unwrap();
    // The impulsively started wake approaches the steady one as 1/t (Wagner): 3 cycles of
    // 41 Hz are 45 chords of travel.
    assert!((at_rest.lift_n / steady.lift_n - 1.0).abs() < 0.01);
    assert!(steady.validity.ok, "{:?}", steady.validity);
    let flap = rigid_pair(&c, &flapping(31.0), &s).unwrap();
    assert!(
        !flap.validity.ok && flap.peak_lesp > 0.3,
        "{}",
        flap.peak_lesp
    );
    assert!(flap.thrust_n > 0.0 && steady.thrust_n < 0.0);
}

/// φ(s) = s: DeLaurier's wing in rigid rotation about the root (q = tan β).
struct RootRotation(f64);

impl piezowing_model::motion::SpanwiseShape for RootRotation {
    fn deflection(&self, s: f64) -> f64 {
        s
    }
    fn slope(&self, _: f64) -> f64 {
        1.0
    }
    fn length_m(&self) -> f64 {
        self.0
    }
}

/// DeLaurier's (1993) strip model of one wing pair in rigid rotation about the root: mean
/// (lift, thrust) of the pair (N), attached flow, no skin friction, 40 Gauss strips.
fn delaurier_pair(case: &PairCase, beta0: f64, omega: f64) -> (f64, f64) {
    use piezowing_model::aero::delaurier::{AeroConstants, SkinFriction};
    use piezowing_model::aero::options::{
        AeroOptions, AspectRatio, DihedralModel, PlungeModel, SpanIntegral, SpanModel,
        SpanSampling, StripRule,
    };
    use piezowing_model::aero::wing::{wing_cycle_average_fixed, WingCase};
    let constants = AeroConstants {
        separated_flow: false,
        skin_friction: SkinFriction::None,
        air_density_kg_m3: case.density_kg_m3,
        ..AeroConstants::default()
    };
    let options = AeroOptions {
        span_model: SpanModel::StripIntegration,
        plunge_model: PlungeModel::Modal,
        dihedral_model: DihedralModel::LocalSlope,
        span_integral: SpanIntegral::OneWing,
        separated_flow: false,
        aspect_ratio: AspectRatio::Pair,
    };
    let sampling = SpanSampling {
        section_fraction: 0.75,
        strips: 40,
        strip_rule: StripRule::GaussLegendre,
    };
    let wing = WingCase {
        free_stream_m_s: case.speed_m_s,
        omega_rad_s: omega,
        amplitude: beta0.tan(),
        theta_a_rad: case.theta_a_rad,
        chord_m: case.chord_m,
        aspect_ratio: 2.0 * case.length_m / case.chord_m,
    };
    let shape = RootRotation(case.length_m);
    let a = wing_cycle_average_fixed(&constants, &options, &sampling, &shape, &wing, 64).unwrap();
    (2.0 * a.mean_lift_n, 2.0 * a.mean_thrust_n)
}

#[test]
fn delaurier_and_the_lattice_agree_in_their_shared_limit() {
    // Attached flow (the lattice's LESP below its critical value), no friction, large
    // aspect ratio: a pair flapping about the root at k = 0.3 with the tip plunging a tenth
    // of the chord, θa = 0. Strip theory neglects the wake's spanwise variation, an error
    // of order 1/A: DeLaurier's thrust exceeds the lattice's by a gap that halves as the
    // aspect ratio doubles.
    let (k, w) = (0.3, 0.6); // U = c = 1, ω = 2kU/c
    let s = UvlmSettings {
        chordwise: 4,
        spanwise: 32,
        steps_per_cycle: 40,
        cycles: 3,
        wake_cycles: 3.0,
        ..UvlmSettings::default()
    };
    let mut gaps = vec![];
    for ar in [16.0, 32.0, 64.0] {
        let case = plate(ar, 0.0);
        let beta0 = 0.1 / case.length_m;
        let kin = Kinematics::Flapping {
            amplitude_rad: beta0,
            frequency_hz: w / (2.0 * PI),
        };
        let lattice = rigid_pair(&case, &kin, &s).unwrap();
        let (_, thrust) = delaurier_pair(&case, beta0, w);
        let gap = thrust / lattice.thrust_n - 1.0;
        println!(
            "shared limit, A = {ar}, k = {k}: thrust {thrust:.4e} (lattice {:.4e}, {:+.1}%), \
             lattice LESP {:.3}",
            lattice.thrust_n,
            gap * 100.0,
            lattice.peak_lesp
        );
        // Attached flow; the cycle change of so small a thrust (a few per cent) is the
        // start's, and the same at every aspect ratio.
        assert!(lattice.peak_lesp < 0.11, "{}", lattice.validity.summary());
        gaps.push(gap);
    }
    assert!(
        gaps[0] > gaps[1] && gaps[1] > gaps[2] && gaps[2] > 0.0,
        "{gaps:?}"
    );
    assert!(gaps[2] < 0.08 && gaps[1] / gaps[2] > 1.6, "{gaps:?}");
    // The steady lift at θa = 4°, A = 64: DeLaurier's Jones factor A/(2 + A) against the
    // lattice (a few per cent low at four chordwise panels, as the lift-slope test shows).
    let case = plate(64.0, 4f64.to_radians());
    let lattice = steady_pair(&case, &s).unwrap();
    let (lift, _) = delaurier_pair(&case, 0.0, w);
    println!(
        "shared limit, A = 64, steady: lift {lift:.4} (lattice {:.4}, {:+.1}%)",
        lattice.lift_n,
        (lift / lattice.lift_n - 1.0) * 100.0
    );
    assert!((lift / lattice.lift_n - 1.0).abs() < 0.05);
}
