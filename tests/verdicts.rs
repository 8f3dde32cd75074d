//! One verdict for every number (issue 28, item 5): a table of subcommands × model forms ×
//! points outside the envelope (over the coercive field, over-rotation, over Mach with the
//! flapping, two forms disagreeing, stalled flow), each asserting that the verdict names the
//! failed check, and the same question inside the envelope, asserting that it holds. Through
//! the library functions the command line calls (`api::*`), and `--strict` through the
//! binary.

mod common;

use piezowing_core::api::aero::{aero, AeroRequest, Kinematics};
use piezowing_core::api::map::{map, MapQuestion};
use piezowing_core::api::structure::{structure, StructureRequest};
use piezowing_core::api::{Configuration, Inputs};
use piezowing_core::inputs::flags::file_override;
use piezowing_core::inputs::overrides::Overrides;
use piezowing_core::map::MapRequest;
use piezowing_core::model_forms::ModelForm;
use piezowing_replication::model::validity::Validity;

/// The checkout's wing file with flags (`--voltage`, `--frequency-hz`, `--speed`, ...).
fn inputs(flags: &[(&'static str, f64)]) -> Inputs {
    Inputs {
        config: Some(common::data_dir().join("wing.toml")),
        overrides: Overrides {
            sets: vec![],
            flags: flags
                .iter()
                .filter_map(|&(f, v)| file_override(f, v))
                .collect(),
        },
    }
}

fn configuration(variant: &str) -> Configuration {
    Configuration {
        variant: Some(variant.into()),
        ..Default::default()
    }
}

/// The verdicts of `structure` in `form`: the single mode's results and the form's.
fn structure_verdicts(variant: &str, form: ModelForm, volts: f64) -> Vec<Validity> {
    let a = structure(&StructureRequest {
        inputs: inputs(&[("--voltage", volts)]),
        configuration: configuration(variant),
        form,
    })
    .unwrap();
    let mut out: Vec<Validity> = a.results.iter().map(|r| r.validity.clone()).collect();
    out.extend(
        a.model_form
            .iter()
            .flat_map(|f| f.results.iter().map(|r| r.validity.clone())),
    );
    out
}

/// The verdicts of `aero` on explicit kinematics.
fn aero_verdicts(flags: &[(&'static str, f64)], tip_m: f64) -> Vec<Validity> {
    let a = aero(&AeroRequest {
        inputs: inputs(flags),
        configuration: configuration("paper"),
        kinematics: Kinematics::Explicit {
            tip_amplitude_m: tip_m,
        },
        ..Default::default()
    })
    .unwrap();
    a.results.iter().map(|p| p.validity.clone()).collect()
}

/// The verdict (of the answer's last result) fails and names `check`; `None`: it holds.
fn assert_verdict(case: &str, verdicts: &[Validity], check: Option<&str>) {
    let last = verdicts
        .last()
        .unwrap_or_else(|| panic!("{case}: no result"));
    match check {
        Some(name) => assert!(
            !last.ok && last.failures().any(|c| c.name == name),
            "{case}: expected {name} to fail, got {}",
            if last.ok { "ok".into() } else { last.summary() }
        ),
        None => assert!(last.ok, "{case}: expected to hold: {}", last.summary()),
    }
}

const MODES: ModelForm = ModelForm::Modes { n: 3 };
const EXACT: ModelForm = ModelForm::Exact { links: 16 };

#[test]
fn every_form_of_structure_names_the_drive_field_and_holds_inside() {
    for form in [ModelForm::Single, MODES, EXACT] {
        let case = format!("structure --model {} --voltage 300", form.spelling());
        let v = structure_verdicts("consistent", form, 300.0);
        assert_verdict(&case, &v, Some("drive_field_over_coercive"));
        // Every result of the answer (the single mode's and the form's) names it.
        assert!(v
            .iter()
            .all(|x| x.failures().any(|c| c.name == "drive_field_over_coercive")));
    }
    for form in [ModelForm::Single, MODES] {
        let case = format!("structure --model {} --voltage 20", form.spelling());
        assert_verdict(&case, &structure_verdicts("consistent", form, 20.0), None);
    }
}

#[test]
fn over_rotation_is_named_in_every_form() {
    for (form, check) in [
        (ModelForm::Single, "tip_over_length"),
        (MODES, "tip_over_length"),
        (EXACT, "chord_angle"),
    ] {
        let case = format!(
            "structure --variant paper --model {} --voltage 300",
            form.spelling()
        );
        assert_verdict(
            &case,
            &structure_verdicts("paper", form, 300.0),
            Some(check),
        );
    }
}

#[test]
fn two_forms_that_disagree_fail_the_single_mode_and_agreeing_ones_hold() {
    let a = structure_verdicts("paper", EXACT, 60.0);
    assert!(
        a[0].failures().any(|c| c.name == "model_forms_disagree"),
        "structure --model exact --voltage 60: {}",
        a[0].summary()
    );
    // At 1 V the paper's wing bends little: the single mode and the exact wing of 64 links
    // agree within the tolerance (3.3%; at 16 links the chain itself is 5.8% off).
    let b = structure_verdicts("paper", ModelForm::Exact { links: 64 }, 1.0);
    assert!(
        b[0].checks
            .iter()
            .any(|c| c.name == "model_forms_disagree" && c.ok),
        "paper at 1 V, 64 links: {}",
        b[0].summary()
    );
}

#[test]
fn aero_names_mach_with_the_flapping_and_stalled_flow() {
    let fast = [
        ("--speed", 100.0),
        ("--frequency-hz", 1500.0),
        ("--theta-a-deg", 0.0),
    ];
    assert_verdict(
        "aero over Mach with flapping",
        &aero_verdicts(&fast, 0.006),
        Some("mach_number"),
    );
    let slow = [
        ("--speed", 100.0),
        ("--frequency-hz", 40.0),
        ("--theta-a-deg", 0.0),
    ];
    let v = aero_verdicts(&slow, 0.006);
    let mach = v[0]
        .checks
        .iter()
        .find(|c| c.name == "mach_number")
        .unwrap();
    assert!(mach.ok, "at 40 Hz the flapping adds little: {}", mach.value);
    assert_verdict(
        "aero stalled",
        &aero_verdicts(&[], 0.035),
        Some("attached_flow"),
    );
    assert_verdict("aero inside", &aero_verdicts(&[], 0.002), None);
}

#[test]
fn map_cells_name_the_drive_field_and_have_no_payload_without_thrust() {
    let question = |from_v: f64, to_v: f64| MapQuestion {
        inputs: inputs(&[]),
        configuration: configuration("consistent"),
        request: MapRequest::new((38.0, 44.0, 3), (from_v, to_v, 2)),
    };
    let over = map(&question(300.0, 600.0), &|_| {}).unwrap();
    for c in over.map.cells() {
        assert!(
            c.up.failed_checks.contains(&"drive_field_over_coercive"),
            "{} Hz, {} V: {:?}",
            c.frequency_hz,
            c.voltage_v,
            c.up.failed_checks
        );
        let a = c.up.aero.expect("the map flies its cells");
        assert_eq!(a.payload_g.is_some(), a.thrust_n > 0.0, "{a:?}");
    }
    let inside = map(&question(10.0, 20.0), &|_| {}).unwrap();
    for c in inside.map.cells() {
        assert!(
            !c.up.failed_checks.contains(&"drive_field_over_coercive"),
            "{:?}",
            c.up.failed_checks
        );
    }
}

/// `--strict` on a map with failing cells exits 1 and says how many.
#[test]
fn strict_map_exits_one_with_the_count() {
    let dir = common::Scratch::new("verdict-map");
    let dir_arg = dir.path().to_string_lossy().to_string();
    let out = common::run_in(
        env!("CARGO_BIN_EXE_piezowing"),
        &[
            "map",
            "--variant",
            "consistent",
            "--from",
            "38",
            "--to",
            "44",
            "--frequencies",
            "3",
            "--from-voltage",
            "300",
            "--to-voltage",
            "600",
            "--voltages",
            "2",
            "--strict",
            "--out",
            &dir_arg,
        ],
        dir.path(),
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("6 of 6 map cells"), "{err}");
    assert!(err.contains("drive_field_over_coercive"), "{err}");
}
