//! The response map against single runs, against the continuation's folds and the sweeps'
//! jumps in `data/beyond.csv`, and against bad requests. Files go to temporary folders only.

use std::f64::consts::PI;

use piezowing_model::aero::flight::{aero_validity, grams_force, payload_g, WingAerodynamics};
use piezowing_model::error::Error;
use piezowing_model::structure::options::AmplitudeSource;
use piezowing_model::structure::steady::steady_result;
use piezowing_model::structure::sweep::{frequency_sweep, SweepSettings};
use piezowing_model::validity::Validity;

use super::*;
use crate::inputs::case::load_case;
use crate::inputs::source::DataSource;
use crate::inputs::targets::PaperTargets;
use crate::resolve::resolve_variant;

fn case() -> Case {
    load_case(&DataSource::embedded().read("wing.toml").unwrap(), &[]).unwrap()
}

fn resolved(case: &Case, name: &str) -> ResolvedVariant {
    let targets =
        PaperTargets::load(&DataSource::embedded().read("paper_targets.toml").unwrap()).unwrap();
    resolve_variant(case, name, &targets).unwrap()
}

/// The single `aero` run at one point, as the command computes it: the cycle average at
/// the tip of the steady result, and the structural and aerodynamic checks.
/// Lift (g), thrust (N) and payload (g; none where the thrust is not positive) of one run.
fn single_aero(case: &Case, v: &ResolvedVariant, f_hz: f64, tip_m: f64) -> (f64, f64, Option<f64>) {
    let aero = case.aero().unwrap();
    let spec = aero.variant(&v.name, &case.file).unwrap();
    let model = v.model.with_drive_hz(f_hz);
    let wa = WingAerodynamics {
        constants: &aero.constants,
        options: spec.options,
        sampling: aero.sampling,
        shape: &model.mode,
        omega_rad_s: model.drive_rad_s,
        chord_m: case.beam.substrate.width_m,
        phase_points: aero.phase_points,
    };
    let a = wa
        .average(
            tip_m,
            aero.operating.flight_speed_m_s,
            aero.operating.theta_a_rad,
        )
        .unwrap();
    let lift_g = grams_force(a.mean_lift_n);
    (
        lift_g,
        a.mean_thrust_n,
        (a.mean_thrust_n > 0.0).then(|| payload_g(lift_g, case.pair_weight_g())),
    )
}

/// Every cell's tip is the stepped sweep's at its row (bit for bit: the same method), the
/// first cell of each row is the single steady run from rest (bit for bit), and at cells
/// chosen at random, where one stable state exists, the single run from rest agrees to the
/// steady-state tolerance, with the same verdict; each cell's lift, thrust and payload are
/// the single `aero` run's at its tip (bit for bit).
#[test]
fn cells_agree_with_single_runs() {
    let case = case();
    let v = resolved(&case, "consistent");
    let request = MapRequest::new((58.0, 74.0, 9), (60.0, 120.0, 3));
    let map = response_map(&case, &v, &request, &|_| {}).unwrap();
    assert_eq!((map.frequencies_hz.len(), map.rows.len()), (9, 3));
    let grid = SweepSettings {
        start_hz: 58.0,
        end_hz: 74.0,
        max_step_hz: 2.0,
        ..SweepSettings::default()
    };
    let aero = case.aero().unwrap();
    for row in &map.rows {
        let sweep = frequency_sweep(&v.model, row.voltage_v, &grid).unwrap();
        for (c, s) in row.cells.iter().zip(&sweep.up) {
            assert_eq!(c.frequency_hz, s.drive_hz);
            assert_eq!(c.up.tip_amplitude_m, s.first_harmonic_m);
        }
        let first = &row.cells[0];
        let single = steady_result(&v.model.with_drive_hz(58.0), row.voltage_v).unwrap();
        assert_eq!(first.up.tip_amplitude_m, single.tip_amplitude_m);
        assert_eq!(
            first.up.flap_angle_chord_deg,
            single.flapping_angle_chord_deg
        );
    }
    // A fixed pseudo-random choice of cells (a linear congruential generator).
    let mut seed: u64 = 17;
    for _ in 0..6 {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let (i, j) = ((seed >> 33) as usize % 9, (seed >> 17) as usize % 3);
        let c = map.cell(i, j).unwrap();
        let single = steady_result(&v.model.with_drive_hz(c.frequency_hz), c.voltage_v).unwrap();
        assert!(
            (c.up.tip_amplitude_m / single.tip_amplitude_m - 1.0).abs() < 1e-6,
            "{} Hz {} V: {} vs {}",
            c.frequency_hz,
            c.voltage_v,
            c.up.tip_amplitude_m,
            single.tip_amplitude_m
        );
        let (lift_g, thrust_n, payload) =
            single_aero(&case, &v, c.frequency_hz, c.up.tip_amplitude_m);
        let a = c.up.aero.unwrap();
        assert_eq!(
            (a.lift_g, a.thrust_n, a.payload_g),
            (lift_g, thrust_n, payload)
        );
        // The verdict of the single run: its structural checks and the aerodynamic ones.
        let wa_tip = single.tip_amplitude_m;
        let spec = aero.variant("consistent", &case.file).unwrap();
        let model = v.model.with_drive_hz(c.frequency_hz);
        let average = WingAerodynamics {
            constants: &aero.constants,
            options: spec.options,
            sampling: aero.sampling,
            shape: &model.mode,
            omega_rad_s: 2.0 * PI * c.frequency_hz,
            chord_m: case.beam.substrate.width_m,
            phase_points: aero.phase_points,
        }
        .average(
            wa_tip,
            aero.operating.flight_speed_m_s,
            aero.operating.theta_a_rad,
        )
        .unwrap();
        let mut checks = single.validity.checks.clone();
        checks.extend(aero_validity(&average, wa_tip, case.length_m(), &aero.constants).checks);
        let verdict = Validity::new(checks);
        let names: Vec<&str> = verdict.failures().map(|c| c.name).collect();
        assert_eq!(c.up.failed_checks, names);
        assert_eq!(c.up.model_holds, verdict.ok);
    }
}

/// The continuation's folds (upper, lower) and the slow sweeps' jumps (up, down) at 120 V (Hz),
/// computed as `data/beyond.csv` reports them (`beyond::continuation`, `beyond::slow_sweep`).
type Pair = (Option<f64>, Option<f64>);
fn beyond_at_120_v(v: &ResolvedVariant) -> (Pair, Pair) {
    let text = crate::inputs::source::embedded("figures.toml").unwrap();
    let s = crate::inputs::figures::FigureSettings::load(&text)
        .unwrap()
        .beyond;
    let response = crate::beyond::continuation(&v.model, &[120.0], &s).unwrap();
    let sweep = crate::beyond::slow_sweep(&v.model, 120.0, 0, &s).unwrap();
    (
        crate::beyond::folds(&response[0]),
        crate::beyond::jumps(&sweep),
    )
}

/// On the paper's file (`paper`), the map's row at 120 V has the continuation's folds of
/// `data/beyond.csv` (`upper_fold_frequency_120V`, `lower_fold_frequency_120V`, computed here by
/// the same functions: the same
/// bordered Newton solve from another bracket, to 1e-5 Hz) and its sweeps jump where the
/// slow sweeps do (`jump_up_frequency_120V`, `jump_down_frequency_120V`, within one grid
/// step of 0.1 Hz); at the paper's drive of 41 Hz the model does not hold, failing the same
/// checks as the single run by time integration.
#[test]
fn the_paper_map_reproduces_the_folds_and_jumps_at_120_v() {
    let case = case();
    let v = resolved(&case, "paper");
    let request = MapRequest::new((30.0, 60.0, 301), (120.0, 120.0, 1));
    let map = response_map(&case, &v, &request, &|_| {}).unwrap();
    let row = &map.rows[0];
    let ((upper, lower), (up, down)) = beyond_at_120_v(&v);
    let (upper, lower) = (upper.unwrap(), lower.unwrap());
    assert!(
        (row.folds.upper_hz.unwrap() - upper).abs() < 1e-5,
        "{row:?}"
    );
    assert!(
        (row.folds.lower_hz.unwrap() - lower).abs() < 1e-5,
        "{row:?}"
    );
    let (up, down) = (up.unwrap(), down.unwrap());
    let step = map.frequencies_hz[1] - map.frequencies_hz[0];
    assert!(
        (row.sweep_jumps.up_hz.unwrap() - up).abs() <= step,
        "{row:?}"
    );
    assert!(
        (row.sweep_jumps.down_hz.unwrap() - down).abs() <= step,
        "{row:?}"
    );
    // Between the folds both directions are reported; outside they agree.
    for c in &row.cells {
        let inside = c.frequency_hz > lower + step && c.frequency_hz < upper - step;
        let outside = c.frequency_hz < lower - step || c.frequency_hz > upper + step;
        assert!(!inside || c.down.is_some(), "{} Hz", c.frequency_hz);
        assert!(!outside || c.down.is_none(), "{} Hz", c.frequency_hz);
    }
    let at_drive = row
        .cells
        .iter()
        .find(|c| (c.frequency_hz - 41.0).abs() < 1e-9)
        .unwrap();
    assert!(!at_drive.model_holds());
    let mut options = v.model.options;
    options.amplitude_source = AmplitudeSource::TimeIntegration;
    let single = steady_result(&v.model.with_options(options).unwrap(), 120.0).unwrap();
    for name in single.validity.failures().map(|c| c.name) {
        assert!(
            at_drive.up.failed_checks.contains(&name),
            "{name}: {:?}",
            at_drive.up.failed_checks
        );
    }
    assert!(at_drive
        .up
        .failed_checks
        .contains(&"neglected_inertia_shift"));
}

/// Every bad field is an input error naming the origin, the key and the rule.
#[test]
fn bad_requests_name_the_key_and_the_rule() {
    let good = MapRequest::new((20.0, 80.0, 10), (10.0, 120.0, 5));
    assert!(good.plan().is_ok());
    let cases: Vec<(MapRequest, &str, &str)> = vec![
        (
            MapRequest {
                from_hz: -1.0,
                ..good.clone()
            },
            "from_hz",
            "Hz",
        ),
        (
            MapRequest {
                to_hz: f64::NAN,
                ..good.clone()
            },
            "to_hz",
            "Hz",
        ),
        (
            MapRequest {
                to_hz: 10.0,
                ..good.clone()
            },
            "to_hz",
            "above from_hz",
        ),
        (
            MapRequest {
                frequencies: 1,
                ..good.clone()
            },
            "frequencies",
            "[2, 2001]",
        ),
        (
            MapRequest {
                from_v: 0.0,
                ..good.clone()
            },
            "from_v",
            "V",
        ),
        (
            MapRequest {
                to_v: 2e6,
                ..good.clone()
            },
            "to_v",
            "V",
        ),
        (
            MapRequest {
                to_v: 5.0,
                ..good.clone()
            },
            "to_v",
            "at least from_v",
        ),
        (
            MapRequest {
                voltages: 1,
                ..good.clone()
            },
            "voltages",
            "exactly when",
        ),
        (
            MapRequest {
                voltages: 5000,
                ..good.clone()
            },
            "voltages",
            "[1, 2001]",
        ),
        (
            MapRequest {
                speed_m_s: Some(0.0),
                ..good.clone()
            },
            "speed_m_s",
            "m/s",
        ),
        (
            MapRequest {
                theta_a_rad: Some(2.0),
                ..good.clone()
            },
            "theta_a_rad",
            "rad",
        ),
        (
            MapRequest {
                model: MapModel::Exact { links: 1 },
                ..good.clone()
            },
            "model.links",
            "[8, 512]",
        ),
        (
            MapRequest {
                aero_variant: Some(" ".into()),
                ..good.clone()
            },
            "aero_variant",
            "must name",
        ),
    ];
    for (request, key, rule) in cases {
        match request.plan() {
            Err(Error::InvalidParameter {
                file,
                key: k,
                rule: r,
                ..
            }) => {
                assert_eq!((file.as_str(), k.as_str()), ("map request", key));
                assert!(r.contains(rule), "{key}: {r}");
            }
            other => panic!("{key}: {other:?}"),
        }
    }
    // An aerodynamic configuration that flies another structure.
    let case = case();
    let v = resolved(&case, "consistent");
    let request = MapRequest {
        aero_variant: Some("paper".into()),
        ..MapRequest::new((60.0, 70.0, 2), (90.0, 90.0, 1))
    };
    let e = response_map(&case, &v, &request, &|_| {}).unwrap_err();
    assert!(
        matches!(&e, Error::InvalidParameter { key, rule, .. } if key == "aero_variant" && rule.contains("`paper`")),
        "{e}"
    );
    assert_eq!(e.kind(), piezowing_model::error::ErrorKind::Input);
}
