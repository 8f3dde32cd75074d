//! One test per rule of the uncertainty file.

use super::*;
use crate::inputs::case::load_case_file;
use crate::inputs::source::embedded;

fn wing() -> CaseFile {
    load_case_file(&embedded("wing.toml").unwrap(), &[]).unwrap()
}

fn load(text: &str) -> Result<Uncertainty> {
    load_uncertainty(
        &SourceText {
            name: "u.toml".into(),
            text: text.into(),
        },
        &wing(),
    )
}

fn one(key: &str, unit: &str, distribution: &str) -> String {
    format!(
        "title = \"t\"\n[[inputs]]\nname = \"x\"\nkey = \"{key}\"\nunit = \"{unit}\"\n\
         distribution = {distribution}\nsource = \"assumed: test\"\n"
    )
}

/// The error's text names the file, the key and the rule.
fn fails(text: &str, key: &str, rule: &str) {
    let e = load(text).unwrap_err();
    assert_eq!(e.kind(), piezowing_model::error::ErrorKind::Input, "{e}");
    let m = e.to_string();
    assert!(
        m.contains("u.toml") && m.contains(key) && m.contains(rule),
        "{m}"
    );
}

const T: &str = "structure.substrate.thickness";

#[test]
fn the_shipped_file_is_valid_with_a_damping_for_consistent_only() {
    let u = load_uncertainty(&embedded("uncertainty.toml").unwrap(), &wing()).unwrap();
    assert!(u.inputs.len() >= 10);
    assert_eq!(u.for_variant("consistent").len(), u.inputs.len());
    assert_eq!(u.for_variant("paper").len(), u.inputs.len() - 1);
}

#[test]
fn inverted_bounds_are_refused() {
    fails(
        &one(T, "m", "{ kind = \"uniform\", min = 3e-4, max = 1e-4 }"),
        "inputs[0].distribution.min/max",
        "inverted",
    );
}

#[test]
fn a_negative_standard_deviation_is_refused() {
    fails(
        &one(
            T,
            "m",
            "{ kind = \"normal\", mean = 2e-4, std = -1e-5, min = 1e-4, max = 3e-4 }",
        ),
        "inputs[0].distribution.std",
        "> 0",
    );
    fails(
        &one(
            T,
            "m",
            "{ kind = \"log_normal\", median = 2e-4, sigma_ln = -0.1, min = 1e-4, max = 3e-4 }",
        ),
        "inputs[0].distribution.sigma_ln",
        "> 0",
    );
}

#[test]
fn an_unknown_input_key_is_refused() {
    fails(
        &one(
            "structure.substrate.colour",
            "m",
            "{ kind = \"uniform\", min = 1.0, max = 2.0 }",
        ),
        "inputs[0].key",
        "not a key",
    );
    // The damping of a calibrated configuration is not an input.
    fails(
        &one(
            "variants.paper.damping.ratio",
            "1",
            "{ kind = \"uniform\", min = 0.01, max = 0.02 }",
        ),
        "inputs[0].key",
        "not a key",
    );
}

#[test]
fn a_distribution_reaching_a_non_physical_value_is_refused() {
    fails(
        &one(
            T,
            "m",
            "{ kind = \"normal\", mean = 2e-4, std = 1e-4, min = -1e-4, max = 5e-4 }",
        ),
        "inputs[0].distribution.min",
        "may not take",
    );
    fails(
        &one(
            "variants.consistent.damping.ratio",
            "1",
            "{ kind = \"uniform\", min = 0.01, max = 1.5 }",
        ),
        "inputs[0].distribution.max",
        "below critical",
    );
}

#[test]
fn a_log_normal_needs_positive_values() {
    fails(
        &one(
            "structure.piezo.start",
            "m",
            "{ kind = \"log_normal\", median = 1e-4, sigma_ln = 0.1, min = 0.0, max = 1e-3 }",
        ),
        "inputs[0].distribution.min",
        "positive",
    );
}

#[test]
fn a_mean_outside_the_bounds_is_refused() {
    fails(
        &one(
            T,
            "m",
            "{ kind = \"normal\", mean = 5e-4, std = 1e-5, min = 1e-4, max = 3e-4 }",
        ),
        "inputs[0].distribution.mean",
        "[min, max]",
    );
}

#[test]
fn d31_keeps_its_sign() {
    fails(
        &one(
            "structure.piezo.actuation.d31",
            "m/V",
            "{ kind = \"uniform\", min = -3e-10, max = 3e-10 }",
        ),
        "inputs[0].distribution",
        "keeps its sign",
    );
    assert!(load(&one(
        "structure.piezo.actuation.d31",
        "m/V",
        "{ kind = \"uniform\", min = -3.5e-10, max = -2.5e-10 }"
    ))
    .is_ok());
}

#[test]
fn the_unit_must_be_the_keys() {
    fails(
        &one(T, "mm", "{ kind = \"uniform\", min = 0.1, max = 0.3 }"),
        "inputs[0].unit",
        "\"m\"",
    );
}

#[test]
fn a_source_is_required() {
    let text =
        one(T, "m", "{ kind = \"uniform\", min = 1e-4, max = 3e-4 }").replace("assumed: test", " ");
    fails(&text, "inputs[0].source", "source");
}

#[test]
fn a_key_is_perturbed_once_and_names_are_unique() {
    let a = one(T, "m", "{ kind = \"uniform\", min = 1e-4, max = 3e-4 }");
    let b = a
        .replace("title = \"t\"\n", "")
        .replace("name = \"x\"", "name = \"y\"");
    fails(&format!("{a}{b}"), "inputs[1].key", "once");
    let c = a
        .replace("title = \"t\"\n", "")
        .replace(T, "structure.piezo.thickness");
    fails(&format!("{a}{c}"), "inputs[1].name", "unique");
}

#[test]
fn unknown_fields_and_an_empty_list_are_refused() {
    let text = one(T, "m", "{ kind = \"uniform\", min = 1e-4, max = 3e-4 }") + "colour = \"red\"\n";
    let e = load(&text).unwrap_err().to_string();
    assert!(e.contains("u.toml") && e.contains("colour"), "{e}");
    let e = load(&one(
        T,
        "m",
        "{ kind = \"uniform\", min = 1e-4, max = 3e-4, mode = 2e-4 }",
    ))
    .unwrap_err()
    .to_string();
    assert!(e.contains("mode"), "{e}");
    assert!(load("title = \"t\"\ninputs = []\n").is_err());
}
