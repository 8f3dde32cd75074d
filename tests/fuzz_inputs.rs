//! Fuzzing the inputs of the searches and the shard reader (issue 33): no input may reach a
//! crash. Property tests over the bounds of `design.toml` and the distributions of
//! `uncertainty.toml` (parsed and validated: never a panic, an error names the file), the
//! degenerate design problems (every parameter fixed, or only the tuned substrate free) run
//! through the binary (exit 0, 1 or 2 with a message, never a signal), and random or damaged
//! shard files read and merged (never a panic; a refusal is bad input). `PROPTEST_CASES`
//! overrides the default of 48 cases; failures are not persisted to disk.

mod common;

use std::panic::{catch_unwind, AssertUnwindSafe};

use common::{data_dir, stderr, Scratch};
use piezowing_core::design::{load_bounds, Variable};
use piezowing_core::inputs::case::load_case_file;
use piezowing_core::inputs::source::SourceText;
use piezowing_core::inputs::targets::PaperTargets;
use piezowing_core::inputs::uncertainty::load_uncertainty;
use piezowing_core::sensitivity::{merge_shards, read_shard, StudyInputs, StudySettings};
use piezowing_model::choice::Choice;
use piezowing_model::error::Error;
use proptest::prelude::*;

fn text_of(name: &str) -> String {
    std::fs::read_to_string(data_dir().join(name)).unwrap()
}

fn targets() -> PaperTargets {
    PaperTargets::load(&SourceText {
        name: "paper_targets.toml".into(),
        text: text_of("paper_targets.toml"),
    })
    .unwrap()
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: std::env::var("PROPTEST_CASES")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(48),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// A number as TOML: ordinary, extreme, negative, zero, inf, nan.
fn toml_number() -> impl Strategy<Value = String> {
    prop_oneof![
        (-3.0f64..3.0).prop_map(|e| format!("{:e}", 10f64.powf(e - 3.0))),
        Just("0.0".to_string()),
        Just("-1e-3".to_string()),
        Just("1e300".to_string()),
        Just("1e-300".to_string()),
        Just("inf".to_string()),
        Just("nan".to_string()),
        (0.0f64..1.0).prop_map(|x| format!("{}", 2e-3 + 0.05 * x)),
        (0.0f64..1.0).prop_map(|x| format!("{}", 1e-5 + 5e-4 * x)),
        (0.0f64..200.0).prop_map(|x| format!("{x}")),
    ]
}

/// The `[bounds]` line of `design.toml` for one parameter, with the given ends.
fn bound_line(v: Variable, min: &str, max: &str) -> String {
    format!(
        "{} = {{ min = {min}, max = {max}, unit = \"{}\", source = \"fuzz\" }}",
        v.spelling(),
        v.unit()
    )
}

/// `design.toml` with its `[bounds]` replaced.
fn design_with_bounds(lines: &[String]) -> String {
    let text = text_of("design.toml");
    let mut out = vec![];
    let mut in_bounds = false;
    for line in text.lines() {
        if line.starts_with('[') {
            in_bounds = line.trim() == "[bounds]";
            out.push(line.to_string());
            if in_bounds {
                out.extend(lines.iter().cloned());
            }
            continue;
        }
        if !in_bounds {
            out.push(line.to_string());
        }
    }
    out.join("\n") + "\n"
}

proptest! {
    #![proptest_config(config())]

    /// Any bounds: validated into a design problem or refused as bad input, never a panic.
    #[test]
    fn design_bounds_never_panic(ends in proptest::collection::vec((toml_number(), toml_number(), any::<bool>()), 6)) {
        let lines: Vec<String> = Variable::ALL
            .iter()
            .zip(&ends)
            .map(|(v, (a, b, fixed))| bound_line(*v, a, if *fixed { a } else { b }))
            .collect();
        let source = SourceText { name: "fuzz-design.toml".into(), text: design_with_bounds(&lines) };
        let targets = targets();
        let r = catch_unwind(AssertUnwindSafe(|| load_bounds(&source, &targets)));
        prop_assert!(r.is_ok(), "load_bounds panicked on\n{}", source.text);
        if let Err(e) = r.unwrap() {
            prop_assert!(e.kind().exit_code() == 2, "{e}");
            prop_assert!(e.to_string().contains("fuzz-design.toml"), "{e}");
        }
    }

    /// Any distribution ends in `uncertainty.toml`: validated or refused, never a panic; a
    /// range the wing's rules between keys forbid is refused at the read.
    #[test]
    fn uncertainty_ranges_never_panic(edits in proptest::collection::vec((any::<prop::sample::Index>(), toml_number()), 1..4)) {
        let original = text_of("uncertainty.toml");
        let mut text = original.clone();
        for (at, number) in &edits {
            let spans: Vec<(usize, usize)> = ["min = ", "max = ", "mean = ", "std = "]
                .iter()
                .flat_map(|k| text.match_indices(k).map(|(i, _)| i + k.len()).collect::<Vec<_>>())
                .map(|s| {
                    let e = text[s..].find([',', ' ', '}']).map_or(text.len(), |e| s + e);
                    (s, e)
                })
                .collect();
            if spans.is_empty() {
                break;
            }
            let (s, e) = spans[at.index(spans.len())];
            text.replace_range(s..e, number);
        }
        let wing = SourceText { name: "wing.toml".into(), text: text_of("wing.toml") };
        let case = load_case_file(&wing, &[]).unwrap();
        let source = SourceText { name: "fuzz-uncertainty.toml".into(), text };
        let r = catch_unwind(AssertUnwindSafe(|| load_uncertainty(&source, &case)));
        prop_assert!(r.is_ok(), "load_uncertainty panicked on\n{}", source.text);
        if let Err(e) = r.unwrap() {
            prop_assert!(e.kind().exit_code() == 2, "{e}");
        }
    }

    /// Any bytes as a shard file: read or refused as unreadable, never a panic.
    #[test]
    fn random_shard_files_never_panic(lines in proptest::collection::vec(shard_line(), 0..6)) {
        let dir = Scratch::new("fuzz-shard");
        let path = dir.path().join("s.jsonl");
        std::fs::write(&path, lines.join("\n")).unwrap();
        let r = catch_unwind(|| read_shard(&path));
        prop_assert!(r.is_ok(), "read_shard panicked on {lines:?}");
        if let Err(e) = r.unwrap() {
            prop_assert!(matches!(e, Error::Unreadable { .. }), "{e}");
        }
    }
}

/// A line of a shard file: a header with random ranges, a row of random shape, or noise.
fn shard_line() -> impl Strategy<Value = String> {
    let n = || {
        prop_oneof![
            Just(0usize),
            Just(1),
            Just(3),
            Just(usize::MAX),
            0usize..100
        ]
    };
    prop_oneof![
        (n(), n(), n(), n(), n())
            .prop_map(|(k, sn, total, from, to)| header(k, sn, total, from, to)),
        (n(), 0usize..4, any::<u64>()).prop_map(|(index, len, bits)| {
            format!(
                "{{\"index\":{index},\"bits\":{:?},\"valid\":{:?},\"branches\":[],\"error\":null}}",
                vec![bits; len],
                vec![true; len]
            )
        }),
        "[ -~]{0,40}",
        Just("{}".to_string()),
    ]
}

fn header(k: usize, n: usize, total: usize, from: usize, to: usize) -> String {
    let settings = serde_json::to_string(&StudySettings::default()).unwrap();
    format!(
        "{{\"format\":\"piezowing-sensitivity-shard/2\",\"digest\":\"x\",\"variant\":\"paper\",\"settings\":{settings},\"shard\":{{\"k\":{k},\"n\":{n}}},\"rows_total\":{total},\"from\":{from},\"to\":{to}}}"
    )
}

/// A shard whose header matches the study (its digest) but whose rows have the wrong shape
/// (an edited file) is refused by the merge as bad input, not found by an index out of range.
#[test]
fn a_damaged_shard_with_the_right_digest_is_refused_by_the_merge() {
    let wing = SourceText {
        name: "wing.toml".into(),
        text: text_of("wing.toml"),
    };
    let inputs = StudyInputs::load(
        &wing,
        &[],
        &SourceText {
            name: "paper_targets.toml".into(),
            text: text_of("paper_targets.toml"),
        },
        &SourceText {
            name: "uncertainty.toml".into(),
            text: text_of("uncertainty.toml"),
        },
    )
    .unwrap();
    let settings = StudySettings {
        base_samples: 2,
        ..StudySettings::default()
    };
    let digest = piezowing_core::sensitivity::study::digest(&inputs, "paper", &settings);
    let dims = inputs.uncertainty.for_variant("paper").len();
    let total = 2 * (dims + 2);
    let settings_json = serde_json::to_string(&settings).unwrap();
    let mut text = format!(
        "{{\"format\":\"piezowing-sensitivity-shard/2\",\"digest\":\"{digest}\",\"variant\":\"paper\",\"settings\":{settings_json},\"shard\":{{\"k\":0,\"n\":1}},\"rows_total\":{total},\"from\":0,\"to\":{total},\"wall_time_s\":1.0,\"cores\":1}}\n"
    );
    for i in 0..total {
        text += &format!(
            "{{\"index\":{i},\"bits\":[1],\"valid\":[true],\"branches\":[],\"error\":null}}\n"
        );
    }
    let dir = Scratch::new("damaged-shard");
    let path = dir.path().join("s.jsonl");
    std::fs::write(&path, text).unwrap();
    let shard = read_shard(&path).unwrap();
    let r = catch_unwind(AssertUnwindSafe(|| {
        merge_shards(&inputs, "paper", &settings, &[shard])
    }));
    let e = r.expect("no panic").unwrap_err();
    assert_eq!(e.kind().exit_code(), 2, "{e}");
    assert!(e.to_string().contains("outputs"), "{e}");
}

/// `--merge /dev/zero` and a folder are refused before any read (it once took 6 GB).
#[test]
fn a_merge_of_a_device_or_folder_is_refused_at_once() {
    let dir = Scratch::new("merge-device");
    for bad in ["/dev/zero", dir.path().to_str().unwrap()] {
        if !std::path::Path::new(bad).exists() {
            continue;
        }
        let clock = std::time::Instant::now();
        let out = common::piezowing(&[
            "sensitivity",
            "--variant",
            "paper",
            "--base-samples",
            "4",
            "--merge",
            bad,
            "--out",
            dir.path().to_str().unwrap(),
        ]);
        let e = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{bad}: {e}");
        assert!(e.contains("not a regular file"), "{bad}: {e}");
        assert!(clock.elapsed().as_secs_f64() < 30.0, "{bad}: slow");
    }
}

/// Bounds that leave nothing to search (every parameter fixed; only the substrate thickness
/// free, which is tuned rather than searched) once crashed COBYLA (SIGSEGV): now the fixed
/// design is evaluated, and the run ends with a code of 0, 1 or 2 and a message.
#[test]
fn degenerate_design_problems_end_with_a_message() {
    let fixed = |v: Variable| {
        let (lo, hi) = match v {
            Variable::PatchLength => ("10e-3", "10e-3"),
            Variable::PiezoThickness => ("200e-6", "200e-6"),
            Variable::SubstrateThickness => ("200e-6", "200e-6"),
            Variable::WingLength => ("0.040", "0.040"),
            Variable::Width => ("0.010", "0.010"),
            Variable::Voltage => ("60.0", "60.0"),
        };
        bound_line(v, lo, hi)
    };
    let dir = Scratch::new("degenerate");
    for (name, free) in [
        ("all-fixed", None),
        ("substrate-only", Some(Variable::SubstrateThickness)),
        ("voltage-only", Some(Variable::Voltage)),
    ] {
        let lines: Vec<String> = Variable::ALL
            .iter()
            .map(|&v| match (free, v) {
                (Some(Variable::SubstrateThickness), Variable::SubstrateThickness) => {
                    bound_line(v, "25e-6", "250e-6")
                }
                (Some(Variable::Voltage), Variable::Voltage) => bound_line(v, "10.0", "120.0"),
                _ => fixed(v),
            })
            .collect();
        let path = dir.path().join(format!("{name}.toml"));
        std::fs::write(&path, design_with_bounds(&lines)).unwrap();
        let out = common::piezowing(&["design", "--json", "--bounds", path.to_str().unwrap()]);
        let code = out.status.code();
        assert!(
            matches!(code, Some(0..=2)),
            "{name}: exit {code:?} (a signal?)\n{}",
            stderr(&out)
        );
        let doc: serde_json::Value = serde_json::from_slice(&out.stdout)
            .unwrap_or_else(|e| panic!("{name}: no JSON document ({e}): {}", stderr(&out)));
        assert!(
            doc.get("error").is_some() || doc.get("outcome").is_some(),
            "{name}: {doc}"
        );
    }
}
