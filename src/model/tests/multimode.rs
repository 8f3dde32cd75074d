//! Verification of the N-mode Galerkin model (`structure::multimode`): N = 1 is the
//! single-mode model, the small-amplitude response is the modal closed form, the tip
//! amplitude converges in N by the convergence rule (and, for the configuration with the
//! inertia nonlinearity, to the exact wing), the single-mode truncation check, and the
//! frequency responses of N = 1 and N = 4. (The basis itself: `modal_basis.rs`.) (The bit-for-bit
//! equality of the N = 1 coefficients is the unit test
//! `one_mode_gives_the_single_mode_coefficients_bit_for_bit`.)

use std::f64::consts::PI;
use std::time::Instant;

use piezowing_model::numerics::dopri5::ModalState;
use piezowing_model::numerics::periodic_orbit::first_harmonic;
use piezowing_model::structure::exact::{ExactSettings, ExactWing};
use piezowing_model::structure::fixtures::{consistent_model, paper_model};
use piezowing_model::structure::model::StructuralModel;
use piezowing_model::structure::multimode::{
    converged_tip, modal_convergence, modal_convergence_check, single_mode_truncation, ModalBasis,
    ModalConvergence, MultiModeModel, SingleModeTruncation,
};
use piezowing_model::ErrorKind;

fn configurations() -> [(&'static str, StructuralModel); 2] {
    [("paper", paper_model()), ("consistent", consistent_model())]
}

/// With one mode, the steady state from rest (warm-up and Newton shooting on the 2-state
/// period map) is the single-mode model's (`StructuralModel::integrate_from`, the same
/// equation and tolerances): first harmonics within 1e-7 relative at 90 V, 41 Hz.
#[test]
fn one_mode_steady_state_equals_the_single_mode_integration() {
    for (name, model) in configurations() {
        let single = model.integrate_from(90.0, ModalState::default()).unwrap();
        let multi = MultiModeModel::from_structural(&model, 1)
            .unwrap()
            .steady_state(90.0, 41.0)
            .unwrap();
        let diff = multi.tip_first_harmonic_m / single.first_harmonic_m - 1.0;
        println!(
            "{name}: single mode {:.9} mm, N = 1 {:.9} mm ({diff:+.1e})",
            single.first_harmonic_m * 1e3,
            multi.tip_first_harmonic_m * 1e3
        );
        assert!(diff.abs() < 1e-7, "{name}: {diff}");
    }
}

/// At small amplitude the four-mode steady state equals the closed form
/// (K − Ω²M + iΩC) Q = P V, amplitude and phase, to 1e-6 relative (`paper` at 1 mV;
/// `consistent` at 1 V, whose tip of 2 µm keeps the integration's absolute tolerance far
/// below the shooting's finite-difference increments).
#[test]
fn small_amplitude_response_equals_the_modal_closed_form() {
    for (name, model, voltage) in [
        ("paper", paper_model(), 1e-3),
        ("consistent", consistent_model(), 1.0),
    ] {
        let mm = MultiModeModel::from_structural(&model, 4).unwrap();
        let r = mm.steady_state(voltage, 41.0).unwrap();
        let n = r.last_cycle.len() - 1;
        let tip: Vec<f64> = r.last_cycle[..n]
            .iter()
            .map(|(_, y)| mm.tip_deflection_m(y.coordinates()))
            .collect();
        let h = first_harmonic(&tip);
        let (re, im) = mm.linear_tip_response(voltage, 2.0 * PI * 41.0).unwrap();
        let diff = (h.re - re).hypot(h.im + im) / re.hypot(im);
        println!("{name}: integrated ({:+.9e}, {:+.9e}) m, closed form ({re:+.9e}, {:+.9e}) m, {diff:.1e}", h.re, h.im, -im);
        assert!(diff < 1e-6, "{name}: {diff}");
    }
}

/// The tip amplitude (first harmonic) at 41 Hz, 60/90/120 V, with the convergence rule
/// ("add functions until `modal_convergence` passes, up to the cap") in the default basis
/// (exact modes plus the static correction): it passes at every point, with at most 4
/// functions; for `consistent` (whose options keep the inertia nonlinearity, as the exact
/// wing does, in a nearly linear regime where both tend to the same linear beam) the
/// converged tip is within 0.5 % of the exact wing (M = 32, within 0.1 % of its own limit).
/// The exact modes alone converge slowly and alternate there (the piezo couples at the patch
/// end excite every mode, and the PZT stiffens the clamped root): at the same N their tip is
/// more than 5 times further from the exact wing.
#[test]
fn tip_amplitude_converges_in_the_number_of_modes() {
    for (name, model) in configurations() {
        let exact = ExactWing::from_structural(&model, ExactSettings::default()).unwrap();
        println!("{name}: V | basis | N = 1, 2, … (mm) | check | exact wing M = 32 (mm)");
        for v in [60.0, 90.0, 120.0] {
            let t = Instant::now();
            let chain = exact.steady_state(v, 41.0).unwrap().tip_first_harmonic_m;
            let rule = converged_tip(&model, v, 41.0).unwrap();
            let n = rule.mode_count();
            let modes_only: Vec<f64> = (1..=n)
                .map(|k| {
                    MultiModeModel::with_basis(&model, k, ModalBasis::SteppedModes)
                        .unwrap()
                        .steady_state(v, 41.0)
                        .unwrap()
                        .tip_first_harmonic_m
                })
                .collect();
            let row = |tips: &[f64]| {
                tips.iter()
                    .map(|a| format!("{:.5}", a * 1e3))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            let corrected: Vec<f64> = rule.tips_m.iter().map(|t| t.1).collect();
            println!(
                "  {v:5.1} | {} | {} | {} = {:.2e} (limit {}) | {:.5}  ({:.1} s)",
                ModalBasis::StaticCorrection,
                row(&corrected),
                rule.check.name,
                rule.check.value,
                rule.check.limit,
                chain * 1e3,
                t.elapsed().as_secs_f64()
            );
            println!(
                "        | {} | {}",
                ModalBasis::SteppedModes,
                row(&modes_only)
            );
            assert!(rule.check.ok && n <= 4, "{name} {v} V: {rule:?}");
            if name == "consistent" {
                let (err, err_modes) =
                    (rule.tip_m() / chain - 1.0, modes_only[n - 1] / chain - 1.0);
                assert!(
                    err.abs() < 5e-3,
                    "{name} {v} V: {} vs {chain}",
                    rule.tip_m()
                );
                assert!(
                    err_modes.abs() > 5.0 * err.abs(),
                    "{name} {v} V: {err} vs {err_modes}"
                );
            }
        }
    }
}

/// The single-mode truncation check at 41 Hz: `consistent`'s single mode lies about 11 %
/// above the converged N-mode tip (the stiff PZT root is not carried by one mode), so the
/// check fails at 60/90/120 V; `paper`'s at 90 V lies within the 5 % tolerance (about 4 %
/// below), so it passes. Each value is |a₁/a_N − 1| plus the reference's last change, and
/// the single-mode tip is the configuration's Eq. (11) integrated from rest, equal to the
/// first member of the N-mode family.
#[test]
fn single_mode_truncation_check() {
    for (name, model) in configurations() {
        for v in [60.0, 90.0, 120.0] {
            let t = single_mode_truncation(&model, v, 41.0).unwrap();
            println!(
                "{name} {v:5.1} V: single mode {:.5} mm, N = {} {:.5} mm ({:+.2}%): {} = {:.4} (limit {}) {}",
                t.single_mode_tip_m * 1e3,
                t.converged.mode_count(),
                t.converged.tip_m() * 1e3,
                100.0 * t.relative_difference,
                t.check.name,
                t.check.value,
                t.check.limit,
                if t.check.ok { "passes" } else { "fails" }
            );
            assert!((t.single_mode_tip_m / t.converged.tips_m[0].1 - 1.0).abs() < 1e-6);
            let expected = t.relative_difference.abs() + t.converged.check.value;
            assert_eq!(t.check.value.to_bits(), expected.to_bits());
            assert_eq!(t.validity.ok, t.check.ok && t.converged.check.ok);
            if name == "consistent" {
                assert!(
                    t.relative_difference > 0.08 && !t.check.ok,
                    "{name} {v} V: {t:?}"
                );
            }
            if name == "paper" && v == 90.0 {
                assert!(t.check.ok, "{name} {v} V: {t:?}");
            }
        }
    }
}

/// The rule's cap and the check's inputs are validated.
#[test]
fn convergence_inputs_are_validated() {
    let model = consistent_model();
    for cap in [2, 9] {
        let e =
            modal_convergence(&model, 90.0, 41.0, ModalBasis::StaticCorrection, cap).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::Input, "{e}");
    }
    for (a, b) in [(0.0, 1e-3), (1e-3, f64::NAN), (-1e-3, 1e-3)] {
        assert_eq!(
            modal_convergence_check(a, b).unwrap_err().kind(),
            ErrorKind::Input
        );
    }
    let c = modal_convergence_check(1e-3, 1.02e-3).unwrap();
    assert!(!c.ok && (c.value - 0.02).abs() < 1e-12);
    let basis = ModalBasis::StaticCorrection;
    for tips in [
        vec![(1, 1e-3)],
        vec![(1, 1e-3), (3, 1e-3)],
        vec![(2, 1e-3), (3, 1e-3)],
    ] {
        let e = ModalConvergence::from_tips(basis, 90.0, 41.0, tips).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::Input, "{e}");
    }
    let c =
        ModalConvergence::from_tips(basis, 90.0, 41.0, vec![(1, 2e-3), (2, 1e-3), (3, 1.005e-3)])
            .unwrap();
    assert!(c.check.ok && c.mode_count() == 3 && c.tip_m() == 1.005e-3);
    let t = SingleModeTruncation::against(1.1e-3, c.clone()).unwrap();
    assert!(!t.check.ok && (t.check.value - (1.1 / 1.005 - 1.0 + 0.005)).abs() < 1e-12);
    assert_eq!(
        SingleModeTruncation::against(f64::NAN, c)
            .unwrap_err()
            .kind(),
        ErrorKind::Input
    );
}

/// Frequency responses of the `paper` configuration at 90 V by continuation of periodic
/// orbits, swept up and down, for N = 1 and N = 4: both keep the configuration's hardening
/// (k3 dropped) and so show hysteresis — the sweep up holds the resonant branch beyond the
/// sweep down's jump up — at nearly the same frequencies (within 0.5 Hz).
#[test]
fn frequency_response_one_mode_versus_four_modes() {
    let model = paper_model();
    let drives: Vec<f64> = (0..9).map(|i| 42.5 + 0.5 * i as f64).collect();
    let down_drives: Vec<f64> = drives.iter().rev().copied().collect();
    let mut jumps = Vec::new();
    for n in [1, 4] {
        let mm = MultiModeModel::from_structural(&model, n).unwrap();
        let t = Instant::now();
        let up = mm.frequency_response(90.0, &drives).unwrap();
        let down = mm.frequency_response(90.0, &down_drives).unwrap();
        println!("N = {n}: two sweeps in {:.1} s", t.elapsed().as_secs_f64());
        let (mut jump_down, mut jump_up) = (None, None);
        for (i, f) in drives.iter().enumerate() {
            let (u, d) = (&up[i], &down[drives.len() - 1 - i]);
            println!(
                "  {f:5.2} Hz: up {:7.3}{} down {:7.3}{} mm",
                u.tip_first_harmonic_m * 1e3,
                if u.jumped() { "*" } else { " " },
                d.tip_first_harmonic_m * 1e3,
                if d.jumped() { "*" } else { " " }
            );
            if u.jumped() {
                jump_down.get_or_insert(*f);
            }
        }
        for (i, d) in down.iter().enumerate() {
            if d.jumped() {
                jump_up.get_or_insert(down_drives[i]);
            }
        }
        let (fd, fu) = (
            jump_down.expect("sweep up jumps down"),
            jump_up.expect("sweep down jumps up"),
        );
        println!("  sweep up jumps down at {fd} Hz, sweep down jumps up at {fu} Hz");
        assert!(fd > fu, "hysteresis: {fd} vs {fu}");
        jumps.push((fd, fu));
    }
    assert!((jumps[0].0 - jumps[1].0).abs() <= 0.5 && (jumps[0].1 - jumps[1].1).abs() <= 0.5);
}

/// Zero modes, or more than the model offers, is bad input.
#[test]
fn mode_count_is_validated() {
    let model = paper_model();
    for n in [0, 9] {
        assert_eq!(
            MultiModeModel::from_structural(&model, n)
                .unwrap_err()
                .kind(),
            ErrorKind::Input
        );
    }
}

/// The shooting that the N-mode responses use (the complement of the Newton subspace
/// modelled by the linearised modes, chord reuse of the monodromy, the secant and linear
/// predictors along the sweep) lands on the orbit that a slow sweep reaches by plain time
/// integration: the 4-mode model at 120 V, swept over the steep flank of each
/// configuration's response (where the predictors act; `paper` is bistable there), each
/// point against the trajectory from the previous point's orbit integrated period by period
/// until it stops moving (weighted change below 1e-12 of its size). Tip first harmonics
/// within 1e-8 relative.
#[test]
fn swept_shooting_equals_plain_integration() {
    use piezowing_model::numerics::periodic_orbit::{sweep, PeriodMap};
    for (name, model, drives_hz) in [
        ("paper", paper_model(), [42.5, 44.0, 45.5, 47.0]),
        ("consistent", consistent_model(), [61.0, 62.5, 64.0, 65.5]),
    ] {
        let mm = MultiModeModel::from_structural(&model, 4).unwrap();
        let drives: Vec<f64> = drives_hz.iter().map(|f| 2.0 * PI * f).collect();
        let steps = sweep(|w| mm.system(120.0, w), &drives, &[0.0; 8], &mm.steady).unwrap();
        for pair in steps.windows(2).skip(1) {
            let (previous, point) = (&pair[0], &pair[1]);
            let sys = mm.system(120.0, point.drive_rad_s);
            let w = sys.weights();
            let norm = |x: &[f64]| {
                x.iter()
                    .zip(&w)
                    .map(|(a, b)| (a * b).powi(2))
                    .sum::<f64>()
                    .sqrt()
            };
            let mut y = previous.attractor.orbit.state.clone();
            let mut periods = 0;
            loop {
                let next = sys.period_map(&y).unwrap();
                let change: Vec<f64> = next.iter().zip(&y).map(|(a, b)| a - b).collect();
                y = next;
                periods += 1;
                if norm(&change) < 1e-12 * norm(&y) {
                    break;
                }
                assert!(periods < 3000, "{name}: no steady state by integration");
            }
            let integrated = mm
                .response_of(120.0, point.drive_rad_s, attractor_at(&y))
                .unwrap()
                .tip_first_harmonic_m;
            let swept = mm
                .response_of(120.0, point.drive_rad_s, point.attractor.clone())
                .unwrap()
                .tip_first_harmonic_m;
            let diff = swept / integrated - 1.0;
            println!(
                "{name} {:.1} Hz: swept {swept:.9e} m, integrated {integrated:.9e} m \
                 ({periods} periods), {diff:+.1e}",
                point.drive_rad_s / (2.0 * PI)
            );
            assert!(
                diff.abs() < 1e-8,
                "{name} at {:?}: {diff:e}",
                point.drive_rad_s
            );
        }
    }
}

/// An attractor record of a state reached by integration (for [`MultiModeModel::response_of`],
/// which reads only its state).
fn attractor_at(state: &[f64]) -> piezowing_model::numerics::periodic_orbit::Attractor {
    use piezowing_model::numerics::periodic_orbit::{Attractor, PeriodicOrbit};
    Attractor {
        orbit: PeriodicOrbit {
            state: state.to_vec(),
            report: Default::default(),
            multipliers: Vec::new(),
        },
        cycles: 0,
        attempts: 1,
    }
}
