//! Every model form on the command line (issue 17, item 1): `structure --model modes:N` and
//! `--model exact:LINKS` give the numbers `data/beyond.csv` reports for the same forms (the
//! N-mode and exact wing's rows of the paper's file), each with its verdict.

mod common;

use piezowing_core::api::structure::{structure, StructureRequest};
use piezowing_core::api::{Configuration, Inputs};
use piezowing_core::headline::beyond_values;
use piezowing_core::model_forms::ModelForm;
use piezowing_core::quantities::{Quantity, Volts};

fn answer(variant: &str, form: ModelForm) -> Vec<(f64, f64, bool)> {
    let request = StructureRequest {
        inputs: Inputs {
            config: Some(common::data_dir().join("wing.toml")),
            ..Default::default()
        },
        configuration: Configuration {
            variant: Some(variant.into()),
            ..Default::default()
        },
        form,
    };
    let a = structure(&request).unwrap();
    a.model_form
        .expect("a better form answers")
        .results
        .iter()
        .map(|r| (r.voltage_v, r.tip_amplitude_m, r.validity.ok))
        .collect()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * b.abs()
}

#[test]
fn model_exact_and_modes_agree_with_the_rows_of_beyond_csv() {
    let ctx = common::context();
    let beyond = &ctx.inputs.figures.beyond;
    let mut compared = 0;
    for variant in ["paper", "consistent"] {
        let rows = beyond_values(&ctx, variant).unwrap();
        let row = |q: Quantity| {
            rows.iter().find(|r| r.quantity == q).and_then(|r| {
                r.value
                    .map(|v| (v, r.validity.as_ref().is_none_or(|x| x.ok)))
            })
        };
        for (v, tip_m, ok) in answer(
            variant,
            ModelForm::Exact {
                links: beyond.links,
            },
        ) {
            let Some((mm, holds)) = row(Quantity::TipAmplitudeExact(Volts::of(v))) else {
                continue;
            };
            assert!(
                close(tip_m * 1e3, mm),
                "{variant} {v} V exact: {} vs {mm} mm",
                tip_m * 1e3
            );
            assert_eq!(ok, holds, "{variant} {v} V exact verdict");
            compared += 1;
        }
        for (v, tip_m, _) in answer(
            variant,
            ModelForm::Modes {
                n: beyond.max_modes,
            },
        ) {
            if let Some((mm, _)) = row(Quantity::TipAmplitudeModes(Volts::of(v))) {
                assert!(
                    close(tip_m * 1e3, mm),
                    "{variant} {v} V modes: {} vs {mm} mm",
                    tip_m * 1e3
                );
                compared += 1;
            }
        }
    }
    // Both forms at the voltages beyond.csv reports (the exact wing at 90 and 120 V, the N
    // modes at 90 V), for both configurations.
    assert!(compared >= 6, "only {compared} values compared");
}

/// The frequency response in a better form swept up and down, at the drive, equals the
/// structure answer's at the same voltage (the same form from rest at one frequency).
#[test]
fn the_exact_response_at_the_drive_is_the_structure_answer() {
    use piezowing_core::api::response::{response, ResponseRequest};
    let inputs = Inputs {
        config: Some(common::data_dir().join("wing.toml")),
        overrides: piezowing_core::inputs::overrides::Overrides::sets(&[
            "drive.voltages=[90.0]".to_string()
        ]),
    };
    let form = ModelForm::Exact { links: 16 };
    let r = response(
        &ResponseRequest {
            inputs: inputs.clone(),
            configuration: Configuration::default(),
            from_hz: 41.0,
            to_hz: 42.0,
            points: 2,
            form,
        },
        &|_| {},
    )
    .unwrap();
    let f = r.model_form.unwrap();
    let up = f
        .points
        .iter()
        .find(|p| p.direction == "up" && p.drive_hz == 41.0)
        .unwrap();
    let s = structure(&StructureRequest {
        inputs,
        configuration: Configuration::default(),
        form,
    })
    .unwrap();
    let tip = s.model_form.unwrap().results[0].tip_amplitude_m;
    assert!(
        close(up.tip_amplitude_m, tip),
        "{} vs {tip}",
        up.tip_amplitude_m
    );
}

/// `aero --model` flies the better form's tip: the same tips as `structure --model`.
#[test]
fn aero_flies_the_tip_of_the_model_form() {
    use piezowing_core::api::aero::{aero, AeroRequest};
    let inputs = Inputs {
        config: Some(common::data_dir().join("wing.toml")),
        ..Default::default()
    };
    let form = ModelForm::Modes { n: 2 };
    let a = aero(&AeroRequest {
        inputs: inputs.clone(),
        form,
        ..Default::default()
    })
    .unwrap();
    assert!(a.model_form.is_some());
    let tips: Vec<f64> = answer("paper", form).iter().map(|t| t.1).collect();
    assert_eq!(a.results.len(), tips.len());
    for (p, t) in a.results.iter().zip(&tips) {
        assert!(close(p.tip_amplitude_m, *t), "{} vs {t}", p.tip_amplitude_m);
    }
}

#[test]
fn a_bad_model_form_is_exit_2_naming_the_flag() {
    for bad in ["modes:1", "exact:2", "fem", "modes:"] {
        let o = common::piezowing(&["structure", "--model", bad]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        assert!(
            common::stderr(&o).contains("--model"),
            "{bad}: {}",
            common::stderr(&o)
        );
    }
}

/// Every command that takes a model form spells the single mode `single`: the map's JSON with
/// `--model single` is its JSON with `cubic` (the older spelling); `sensitivity` refuses a bad
/// form with exit 2 naming `--model`, before any row is evaluated.
#[test]
fn single_is_the_single_mode_everywhere() {
    let scratch = common::Scratch::new("forms-single");
    let run = |model: &str| {
        let out = scratch.path().join(model);
        let o = common::piezowing(&[
            "map",
            "--json",
            "--frequencies",
            "3",
            "--voltages",
            "2",
            "--model",
            model,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
        std::fs::read(out.join("map.csv")).unwrap()
    };
    assert_eq!(run("single"), run("cubic"));
    let o = common::piezowing(&["sensitivity", "--model", "modes:1", "--base-samples", "2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        common::stderr(&o).contains("--model"),
        "{}",
        common::stderr(&o)
    );
}
