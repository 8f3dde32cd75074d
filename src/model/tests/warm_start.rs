//! Warm starts of the stepped-sine sweeps of Eq. (11): Newton shooting from a nearby state or
//! a prediction finds the orbit that time integration finds, and a guess never switches the
//! branch its start settles on.

use piezowing_model::numerics::dopri5::ModalState;
use piezowing_model::numerics::periodic::tolerances;
use piezowing_model::numerics::shooting::warm_start_orbit;
use piezowing_model::structure::fixtures::{consistent_model, paper_model};
use piezowing_model::structure::sweep::{frequency_sweep, SweepSettings};

/// A warm start near a stable orbit finds it by Newton shooting (to the steady-state
/// tolerance of the time integration from rest), and the sweep's step from there reports the
/// same first harmonic; rest is too far from the orbit for a warm start.
#[test]
fn a_warm_start_reaches_the_orbit_time_integration_finds() {
    let model = consistent_model().with_drive_hz(60.0);
    let v = 90.0;
    let from_rest = model.integrate_from(v, ModalState::default()).unwrap();
    let orbit = from_rest.last_cycle[0].1;
    let near = ModalState {
        q: 1.05 * orbit.q,
        q_dot: 0.97 * orbit.q_dot,
    };
    let reduced = model.reduced(v);
    let tol = tolerances(&model.integration, model.static_deflection_m(v));
    let tolerance = model.integration.steady_tolerance;
    let samples = model.integration.samples_per_cycle;
    let warm = warm_start_orbit(&reduced, near, near, samples, tolerance, tol)
        .unwrap()
        .unwrap();
    let relative = ((warm.start.q - orbit.q).powi(2)
        + ((warm.start.q_dot - orbit.q_dot) / model.drive_rad_s).powi(2))
    .sqrt()
        / orbit.q.hypot(orbit.q_dot / model.drive_rad_s);
    assert!(relative < 1e-6, "{relative}");
    assert!(warm.periods < 6, "{}", warm.periods);
    let settled = model.settle_from(v, near).unwrap();
    assert!(
        (settled.first_harmonic_m / from_rest.first_harmonic_m - 1.0).abs() < 1e-6,
        "{} vs {}",
        settled.first_harmonic_m,
        from_rest.first_harmonic_m
    );
    let rest = ModalState::default();
    let rest = warm_start_orbit(&reduced, rest, rest, samples, tolerance, tol).unwrap();
    assert_eq!(rest, None);
    assert_eq!(
        model.settle_from(v, ModalState::default()).unwrap(),
        from_rest
    );
}

/// A start too far from its orbit for a warm start (here: twice the orbit's state) settles, by
/// chunks of integration and the shooting retried, on the orbit that integrating from it all
/// the way finds, to the steady-state tolerance; rest is the single run's, bit for bit. (What
/// the chunks save is measured on whole maps, where most failed warm starts are near misses,
/// not on one start this far.)
#[test]
fn a_far_start_settles_where_integration_from_it_does() {
    let model = paper_model().with_drive_hz(40.0);
    let v = 40.0;
    let orbit = model.integrate_from(v, ModalState::default()).unwrap();
    let y = orbit.last_cycle[0].1;
    let far = ModalState {
        q: 2.0 * y.q,
        q_dot: 2.0 * y.q_dot,
    };
    let settled = model.settle_from(v, far).unwrap();
    let integrated = model.integrate_from(v, far).unwrap();
    let rel = (settled.first_harmonic_m / integrated.first_harmonic_m - 1.0).abs();
    assert!(
        rel < 1e-6,
        "settled {} against integrated {}",
        settled.first_harmonic_m,
        integrated.first_harmonic_m
    );
    let from_rest = model.settle_from(v, ModalState::default()).unwrap();
    assert_eq!(from_rest, orbit);
}

/// A sweep step's guess only says where to start the shooting: a guess on the other stable
/// branch of the jump region (the up sweep's orbit, the start on the down sweep's) leaves the
/// step on the orbit its start settles on, the one `settle_from` finds; a guess a little off
/// the start's own orbit finds that orbit to the steady-state tolerance.
#[test]
fn a_guess_on_the_other_branch_does_not_switch_branches() {
    let model = paper_model();
    let v = 90.0;
    let sweep = frequency_sweep(
        &model,
        v,
        &SweepSettings {
            start_hz: 38.0,
            end_hz: 56.0,
            ..SweepSettings::default()
        },
    )
    .unwrap();
    let (i, up) = sweep
        .up
        .iter()
        .enumerate()
        .find(|(i, up)| {
            let down = &sweep.down[sweep.down.len() - 1 - i];
            up.first_harmonic_m > 1.5 * down.first_harmonic_m
        })
        .expect("a frequency where the branches coexist");
    let down = &sweep.down[sweep.down.len() - 1 - i];
    assert_eq!(up.drive_hz, down.drive_hz);
    let at = model.with_drive_hz(up.drive_hz);
    let own = at.settle_from(v, down.start).unwrap();
    let guessed = at.settle_near(v, down.start, up.start).unwrap();
    assert_eq!(guessed.first_harmonic_m, own.first_harmonic_m);
    let near = ModalState {
        q: 1.01 * down.start.q,
        q_dot: 0.99 * down.start.q_dot,
    };
    let nearby = at.settle_near(v, down.start, near).unwrap();
    let rel = (nearby.first_harmonic_m / own.first_harmonic_m - 1.0).abs();
    assert!(rel < 1e-6, "{rel}");
    let upper = at.settle_near(v, up.start, down.start).unwrap();
    assert_eq!(
        upper.first_harmonic_m,
        at.settle_from(v, up.start).unwrap().first_harmonic_m
    );
}
