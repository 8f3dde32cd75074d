//! The folds of the periodic-orbit continuation of Eq. (11) against the jumps of stepped
//! sweeps (issue 12): where a sweep jumps, the continuation turns, with a multiplier +1
//! between a stable and an unstable branch; and the folds a map takes from its sweeps' jumps.

use std::f64::consts::PI;

use piezowing_model::numerics::dopri5::ModalState;
use piezowing_model::numerics::newton::Termination;
use piezowing_model::numerics::periodic::{cycle_measures, tolerances};
use piezowing_model::numerics::shooting::{period_map, shoot, Derivatives, DriveFamily};
use piezowing_model::structure::continuation::{
    folds_of_frequency_response, frequency_response, scaling, ContinuationSettings,
};
use piezowing_model::structure::fixtures::{consistent_model, paper_model, VOLTAGES_V};
use piezowing_model::structure::model::StructuralModel;
use piezowing_model::structure::sweep::{frequency_sweep, SweepSettings};

/// The first-harmonic amplitude (m) of the orbit at `drive_hz` that Newton shooting finds from
/// (q0, q̇0).
fn first_harmonic_at(model: &StructuralModel, v: f64, drive_hz: f64, q0: f64, q_dot0: f64) -> f64 {
    let reduced = model.reduced(v).at_drive_rad_s(2.0 * PI * drive_hz);
    let tol = tolerances(&model.integration, model.length_m);
    let guess = ModalState {
        q: q0,
        q_dot: q_dot0,
    };
    let orbit = shoot(
        &reduced,
        guess,
        &scaling(model, v),
        &Termination::default(),
        tol,
    )
    .unwrap();
    let map = period_map(&reduced, orbit.start, Derivatives::First, 128, tol).unwrap();
    cycle_measures(&map.samples, 1.0 / drive_hz).1
}

/// The swept jumps lie at the continuation's folds to within the sweep's frequency step
/// (paper configuration, where the jump region is; 0.1 Hz steps), the up sweep at the fold
/// where the frequency turns from rising to falling, the down sweep at the other; and the
/// consistent configuration has neither folds nor jumps.
#[test]
fn swept_jumps_lie_at_the_continuation_folds() {
    let sweep_settings = SweepSettings {
        start_hz: 38.0,
        end_hz: 56.0,
        ..SweepSettings::default()
    };
    for v in VOLTAGES_V {
        let model = paper_model();
        let response = frequency_response(&model, v, &ContinuationSettings::default()).unwrap();
        let sweep = frequency_sweep(&model, v, &sweep_settings).unwrap();
        assert_eq!(response.folds.len(), 2);
        assert_eq!((sweep.up_jumps.len(), sweep.down_jumps.len()), (1, 1));
        let (upper, lower) = (response.folds[0].orbit, response.folds[1].orbit);
        let (up, down) = (sweep.up_jumps[0], sweep.down_jumps[0]);
        println!(
            "paper {v} V: folds {:.4} / {:.4} Hz; up jump {:.2}->{:.2} Hz, down jump {:.2}->{:.2} \
             Hz (step {:.3} Hz)",
            upper.drive_hz,
            lower.drive_hz,
            up.from_hz,
            up.to_hz,
            down.from_hz,
            down.to_hz,
            sweep.step_hz
        );
        assert!(up.from_hz <= upper.drive_hz && upper.drive_hz <= up.to_hz);
        assert!(down.to_hz <= lower.drive_hz && lower.drive_hz <= down.from_hz);
        assert!(up.amplitude_after_m < up.amplitude_before_m);
        assert!(down.amplitude_after_m > down.amplitude_before_m);
        // Where the up sweep is on a branch it is on the continuation's orbit: its last step
        // before the jump against the orbit shot from the upper fold (to 1e-5).
        let shot = first_harmonic_at(
            &model,
            v,
            up.from_hz,
            upper.start_q_m,
            upper.start_q_dot_m_s,
        );
        assert!(
            (up.amplitude_before_m - shot).abs() < 1e-5 * shot,
            "{} vs {shot}",
            up.amplitude_before_m
        );
    }
    let model = consistent_model();
    let response = frequency_response(&model, 120.0, &ContinuationSettings::default()).unwrap();
    assert!(response.folds.is_empty() && response.points.iter().all(|p| p.stable));
    let sweep = frequency_sweep(
        &model,
        120.0,
        &SweepSettings {
            start_hz: 60.0,
            end_hz: 72.0,
            ..SweepSettings::default()
        },
    )
    .unwrap();
    assert!(sweep.up_jumps.is_empty() && sweep.down_jumps.is_empty());
}

/// Each fold is a turning point of the frequency with a multiplier +1 (to 1e-6), between a
/// stable and an unstable branch, reached by the bordered Newton solve in a few iterations.
#[test]
fn folds_have_a_unit_multiplier_between_stable_and_unstable() {
    let model = paper_model();
    for v in VOLTAGES_V {
        let r = frequency_response(&model, v, &ContinuationSettings::default()).unwrap();
        assert_eq!(r.folds.len(), 2, "{v} V");
        assert!(r.other_stability_changes.is_empty(), "{v} V");
        for f in &r.folds {
            let unit = f
                .orbit
                .multipliers
                .iter()
                .any(|m| m.im == 0.0 && (m.re - 1.0).abs() < 1e-6);
            assert!(unit, "{v} V: {:?}", f.orbit.multipliers);
            assert_ne!(f.stable_before, f.stable_after);
            assert!(f.iterations <= 5);
            let before = r.points[f.after_point].drive_hz;
            let after = r.points[f.after_point + 1].drive_hz;
            // The fold's frequency is beyond both neighbours, in the direction of the turn.
            assert!(f.orbit.drive_hz >= before.max(after) || f.orbit.drive_hz <= before.min(after));
        }
    }
}

/// The folds alone are the full continuation's, bit for bit, where it has two.
#[test]
fn the_folds_alone_are_the_continuations() {
    let model = paper_model();
    let full = frequency_response(&model, 90.0, &ContinuationSettings::default()).unwrap();
    assert_eq!(full.folds.len(), 2);
    let alone = folds_of_frequency_response(&model, 90.0, &ContinuationSettings::default());
    assert_eq!(alone.unwrap(), full.folds);
}

/// The folds a map takes from its sweeps' jumps (a short continuation from the sweep's last
/// orbit before each jump) are the whole continuation's, at voltages from the onset of the
/// jump region (52.3 V, where a direct fold solve from the sweep's orbit converged to a point
/// 0.06 Hz away) to 150 V, on the map's default grid (30–60 Hz, 200 frequencies).
#[test]
fn folds_from_the_sweeps_are_the_continuations() {
    use piezowing_model::structure::sweep::{sweep_folds, sweep_up_down};
    let model = paper_model();
    let grid: Vec<f64> = (0..200).map(|i| 30.0 + 30.0 * i as f64 / 199.0).collect();
    let settings = ContinuationSettings {
        start_hz: 30.0,
        end_hz: 60.0,
        ..ContinuationSettings::default()
    };
    let gap = SweepSettings::default().hysteresis_gap;
    for v in [52.311_557_8, 90.0, 120.0, 150.0] {
        let (up, down) = sweep_up_down(&model, v, &grid, &mut |_| {}).unwrap();
        let from_sweeps = sweep_folds(&model, v, &up, &down, gap, &settings)
            .unwrap_or_else(|| panic!("no folds from the sweeps at {v} V"));
        let folds = folds_of_frequency_response(&model, v, &settings).unwrap();
        let (upper, lower) = piezowing_model::structure::continuation::upper_and_lower_folds(
            folds.iter().map(|f| (f.turn, f.orbit.drive_hz)),
        );
        for (name, a, b) in [
            ("upper", from_sweeps.0, upper),
            ("lower", from_sweeps.1, lower),
        ] {
            let (a, b) = (a.expect(name), b.expect(name));
            assert!(
                (a - b).abs() < 1e-6,
                "{v} V {name}: sweeps {a} Hz, continuation {b} Hz"
            );
        }
    }
}
