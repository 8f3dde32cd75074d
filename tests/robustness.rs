//! Robustness: bad input must give a clear error, the documented exit code and no panic.
//!
//! * The corpus `tests/bad_params/*.toml`: each file is `data/params/wing.toml` with one defect
//!   (a header comment names it; `empty.toml` is empty), written by
//!   `tests/bad_params/regenerate.py`. `structure --config <file>` must exit with 2 (bad input)
//!   and name on stderr the file, the offending key and the rule it breaks.
//! * `--set` overrides, bounded sizes, files that are not regular files, the other parameter
//!   files (`figures.toml`), output failures (a full disk, a closed pipe).
//! * A property test of `load_case` on random mutations of `wing.toml`: never a panic; an error
//!   names the file; a success satisfies the validation rules. `PROPTEST_CASES` overrides the
//!   default of 64 cases; failures are not persisted to disk.

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

use common::{piezowing, stderr, Scratch};
use piezowing_core::inputs::case::load_case;
use piezowing_core::inputs::source::SourceText;
use piezowing_model::structure::model::DriveFrequency;
use proptest::prelude::*;

/// The documented exit code of bad input, spelled out so that a change of it fails.
const EXIT_BAD_INPUT: i32 = 2;

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("bad_params")
}

/// Exit code 2, no panic, and every `needle` on stderr.
fn assert_bad_input(out: &Output, what: &str, needles: &[&str]) {
    let e = stderr(out);
    assert!(!e.contains("panicked"), "{what}: the binary panicked:\n{e}");
    assert_eq!(
        out.status.code(),
        Some(EXIT_BAD_INPUT),
        "{what}: exit code {:?}; stderr:\n{e}",
        out.status.code()
    );
    for needle in needles {
        assert!(
            e.contains(needle),
            "{what}: stderr does not contain {needle:?}:\n{e}"
        );
    }
}

/// Run `structure --config` on a corpus file and check the message: the file as passed, the
/// offending key (None: the file has none, e.g. an empty file) and the rule.
fn check_bad_file(name: &str, key: Option<&str>, rule: &str) {
    let path = corpus_dir().join(name);
    assert!(path.is_file(), "corpus file {} is missing", path.display());
    let path_text = path.display().to_string();
    let out = piezowing(&["structure", "--config", &path_text]);
    let mut needles = vec![path_text.as_str(), rule];
    needles.extend(key);
    assert_bad_input(&out, name, &needles);
}

macro_rules! corpus {
    ($($test:ident: $file:literal, key $key:expr, rule $rule:literal;)*) => {
        /// Every corpus file with a test below.
        const CORPUS_FILES: &[&str] = &[$($file),*];
        $(
            #[test]
            fn $test() {
                check_bad_file($file, $key, $rule);
            }
        )*
    };
}

corpus! {
    // The inline table of `thickness` is not closed; the TOML parser reports the next line.
    malformed_toml: "malformed_toml.toml", key Some("density"), rule "expected `,`";
    unknown_key: "unknown_key.toml", key Some("`colour`"), rule "unknown field";
    missing_key: "missing_key.toml", key Some("`density`"), rule "missing field";
    wrong_type: "wrong_type.toml", key Some("length = { value = \"40 mm\""), rule "expected f64";
    negative_thickness: "negative_thickness.toml", key Some("structure.substrate.thickness = -2e-4"),
        rule "must be finite and in (0, 1] m";
    zero_length: "zero_length.toml", key Some("structure.substrate.length = 0"), rule "must be finite and in (0, 10] m";
    piezo_longer_than_wing: "piezo_longer_than_wing.toml", key Some("structure.piezo.length = 0.05"),
        rule "must be in (0, structure.substrate.length - structure.piezo.start]";
    nan_value: "nan_value.toml", key Some("structure.piezo.youngs_modulus = NaN"), rule "must be finite";
    empty_file: "empty.toml", key None, rule "the file is empty";
    wrong_unit: "wrong_unit.toml", key Some("structure.substrate.length.unit = \"mm\""),
        rule "must be \"m\" (the files are SI)";
    zero_drive_frequency: "zero_drive_frequency.toml", key Some("drive.frequency = 0"), rule "must be finite and in (0,";
    negative_voltage: "negative_voltage.toml", key Some("drive.voltages.values[1] = -90"), rule "must be finite and in [";
    absurd_modulus: "absurd_modulus.toml", key Some("structure.substrate.youngs_modulus = 1e300"), rule "diamond";
    unknown_option_value: "unknown_option_value.toml", key Some("stiffness = \"rubber\""),
        rule "expected \"substrate_only\" or \"composite\"";
    huge_samples_per_cycle: "huge_samples_per_cycle.toml", key Some("integration.samples_per_cycle = 100000000"),
        rule "must be in [16, 4096]";
    stall_angles_reversed: "stall_angles_reversed.toml", key Some("aero.constants.stall_angle_min_rad/stall_angle_max_rad"),
        rule "need stall_angle_min_rad < stall_angle_max_rad";
    constant_without_source: "constant_without_source.toml", key Some("aero.sources.leading_edge_suction_efficiency"),
        rule "every aerodynamic constant needs a source";
    huge_phase_points: "huge_phase_points.toml", key Some("aero.operating.phase_points = 1000000000"),
        rule "must be in [8, 65536]";
    post_stall_as_constant: "post_stall_as_constant.toml", key Some("separated_flow"), rule "unknown field";
}

#[test]
fn every_corpus_file_has_a_test() {
    let mut on_disk: Vec<String> = std::fs::read_dir(corpus_dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    on_disk.sort();
    let mut listed: Vec<String> = CORPUS_FILES.iter().map(|s| s.to_string()).collect();
    listed.sort();
    assert_eq!(
        on_disk, listed,
        "tests/bad_params/*.toml and the corpus! list differ"
    );
}

/// Each corpus file (but the empty one) is the current wing.toml plus a header comment with at
/// most two changed lines, so that it tests one defect. When wing.toml changes, regenerate the
/// corpus with `python3 tests/bad_params/regenerate.py`.
#[test]
fn corpus_files_differ_from_wing_toml_by_one_defect() {
    let good = std::fs::read_to_string(common::data_dir().join("wing.toml")).unwrap();
    let good: Vec<&str> = good.lines().collect();
    for name in CORPUS_FILES.iter().filter(|n| **n != "empty.toml") {
        let text = std::fs::read_to_string(corpus_dir().join(name)).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert!(
            lines[0].starts_with("# Robustness corpus"),
            "{name}: no header comment naming the defect"
        );
        let body = &lines[1..];
        let added = body.iter().filter(|l| !good.contains(l)).count();
        let removed = good.iter().filter(|l| !body.contains(l)).count();
        assert!(
            added + removed >= 1 && added <= 2 && removed <= 2,
            "{name}: {added} lines added and {removed} removed relative to data/params/wing.toml; \
             run `python3 tests/bad_params/regenerate.py`"
        );
    }
}

#[test]
fn set_with_an_unknown_key_is_bad_input() {
    let out = piezowing(&["structure", "--set", "structure.substrate.colour=1"]);
    assert_bad_input(
        &out,
        "--set unknown key",
        &[
            "--set structure.substrate.colour",
            "no key `structure.substrate.colour`",
        ],
    );
}

#[test]
fn set_of_a_negative_thickness_names_the_key() {
    let out = piezowing(&["structure", "--set", "structure.substrate.thickness=-1"]);
    assert_bad_input(
        &out,
        "--set negative thickness",
        &[
            "structure.substrate.thickness = -1",
            "must be finite and in (0, 1] m",
        ],
    );
}

#[test]
fn set_of_text_for_a_number_names_the_key() {
    let out = piezowing(&["structure", "--set", "structure.piezo.length=abc"]);
    assert_bad_input(
        &out,
        "--set text for a number",
        &["structure.piezo.length", "a number", "abc"],
    );
}

#[test]
fn set_without_equals_sign_is_bad_input() {
    let out = piezowing(&["structure", "--set", "structure.substrate.thickness"]);
    assert_bad_input(&out, "--set without =", &["expected dotted.key=value"]);
}

#[test]
fn unknown_configuration_is_bad_input() {
    let out = piezowing(&["structure", "--variant", "no_such_variant"]);
    assert_bad_input(
        &out,
        "--variant",
        &["no_such_variant", "no such configuration", "paper"],
    );
}

#[test]
fn an_aero_variant_named_after_a_structure_only_is_explained() {
    let scratch = Scratch::new("aerovariant");
    let text = std::fs::read_to_string(common::data_dir().join("wing.toml"))
        .unwrap()
        .replace("[variants.consistent]", "[variants.stiff]")
        .replace("[variants.consistent.options]", "[variants.stiff.options]");
    let path = scratch.path().join("wing.toml");
    std::fs::write(&path, text).unwrap();
    let p = path.display().to_string();
    let out = piezowing(&["aero", "--config", &p, "--variant", "stiff"]);
    // The [aero.variants.consistent] table still names structure `consistent`: a file error.
    assert_bad_input(
        &out,
        "aero variant",
        &["aero.variants.consistent.structure"],
    );
}

#[test]
fn good_file_exits_zero_and_json_names_it() {
    let wing = common::data_dir().join("wing.toml").display().to_string();
    let out = piezowing(&["structure", "--config", &wing]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(common::stdout(&out).contains("first natural frequency"));
    let out = piezowing(&["structure", "--config", &wing, "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let f1 = v["model"]["first_natural_frequency_hz"].as_f64().unwrap();
    assert!(f1.is_finite() && f1 > 0.0);
    assert_eq!(v["file"].as_str(), Some(wing.as_str()));
}

#[test]
fn sizes_are_bounded() {
    let out = piezowing(&["frequency-response", "--points", "100000000"]);
    assert_bad_input(&out, "--points", &["--points", "must be in [2, 20001]"]);
    let out = piezowing(&["aero", "--set", "aero.operating.phase_points=1000000000"]);
    assert_bad_input(
        &out,
        "phase points",
        &["aero.operating.phase_points", "65536"],
    );
    let out = piezowing(&[
        "aero",
        "--set",
        "aero.span.strips=100000",
        "--variant",
        "consistent",
    ]);
    assert_bad_input(&out, "strips", &["aero.span.strips"]);
    let out = piezowing(&["structure", "--set", "integration.max_cycles=1000000000"]);
    assert_bad_input(&out, "cycles", &["integration.max_cycles"]);
}

#[test]
fn a_config_that_is_not_a_regular_file_is_refused_quickly() {
    for special in ["/dev/zero", "/"] {
        if Path::new(special).exists() {
            let out = piezowing(&["structure", "--config", special]);
            assert_bad_input(&out, special, &["not a regular file"]);
        }
    }
    let scratch = Scratch::new("fifo");
    let fifo = scratch.path().join("fifo.toml");
    if std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success())
    {
        let out = piezowing(&["structure", "--config", &fifo.display().to_string()]);
        assert_bad_input(&out, "fifo", &["not a regular file"]);
    }
    // A huge file is refused by size, and its content is never echoed.
    let big = scratch.path().join("big.toml");
    std::fs::write(&big, format!("title = \"{}\"\n", "x".repeat(3 << 20))).unwrap();
    let out = piezowing(&["structure", "--config", &big.display().to_string()]);
    assert_bad_input(&out, "big file", &["larger than the limit"]);
    assert!(
        stderr(&out).len() < 2000,
        "stderr echoes the file: {} bytes",
        stderr(&out).len()
    );
}

#[test]
fn a_long_bad_line_is_truncated_in_the_message() {
    let scratch = Scratch::new("longline");
    let text = std::fs::read_to_string(common::data_dir().join("wing.toml"))
        .unwrap()
        .replacen(
            "title = ",
            &format!("junk {} \ntitle = ", "y".repeat(100_000)),
            1,
        );
    let path = scratch.path().join("wing.toml");
    std::fs::write(&path, text).unwrap();
    let out = piezowing(&["structure", "--config", &path.display().to_string()]);
    assert_bad_input(&out, "long line", &["characters in all"]);
    assert!(
        stderr(&out).len() < 2000,
        "{} bytes of stderr",
        stderr(&out).len()
    );
}

/// figures.toml goes through the same checker: every defect is bad input naming the key.
#[test]
fn figures_toml_is_validated() {
    let cases = [
        (
            "samples_per_cycle = 48",
            "samples_per_cycle = 0",
            "fig08.samples_per_cycle",
        ),
        (
            "samples_per_cycle = 48",
            "samples_per_cycle = 100000000",
            "fig08.samples_per_cycle",
        ),
        ("points = 501", "points = 1", "frequency_response.points"),
        (
            "to = { value = 55.0",
            "to = { value = 20.0",
            "frequency_response.to",
        ),
    ];
    let original = std::fs::read_to_string(common::data_dir().join("figures.toml")).unwrap();
    for (anchor, replacement, key) in cases {
        assert!(original.contains(anchor), "{anchor}");
        let scratch = Scratch::new("figures");
        for f in ["wing.toml", "microcantilever.toml", "paper_targets.toml"] {
            std::fs::copy(common::data_dir().join(f), scratch.path().join(f)).unwrap();
        }
        std::fs::write(
            scratch.path().join("figures.toml"),
            original.replacen(anchor, replacement, 1),
        )
        .unwrap();
        let out_dir = Scratch::new("figures-out");
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_fig08"))
            .args(["--out", &out_dir.path().display().to_string()])
            .env("PIEZOWING_DATA", scratch.path())
            .output()
            .unwrap();
        assert_bad_input(&out, replacement, &[key]);
        assert_eq!(
            std::fs::read_dir(out_dir.path()).unwrap().count(),
            0,
            "{replacement}: an output was written"
        );
    }
}

#[test]
fn output_failures_are_messages() {
    if Path::new("/dev/full").exists() {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_piezowing"))
            .args(["structure"])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdout(full)
            .output()
            .unwrap();
        let e = stderr(&out);
        assert_eq!(out.status.code(), Some(1), "{e}");
        assert!(
            e.contains("standard output") && !e.contains("panicked"),
            "{e}"
        );
    }
    // A closed pipe ends the program quietly.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_piezowing"))
        .args(["frequency-response", "--points", "20000"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    {
        use std::io::Read;
        let mut first = [0u8; 16];
        child
            .stdout
            .as_mut()
            .unwrap()
            .read_exact(&mut first)
            .unwrap();
    }
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let e = stderr(&out);
    assert!(!e.contains("panicked"), "{e}");
    assert_eq!(out.status.code(), Some(0), "{e}");
}

// ---------------------------------------------------------------------------------------------
// Property test of the loader.
// ---------------------------------------------------------------------------------------------

/// One random edit of the parameter text. Positions are fractions in [0, 1) of the current
/// length (of bytes, lines or numbers), so a mutation list stays valid as edits change it.
#[derive(Debug, Clone)]
enum Mutation {
    DeleteBytes { at: f64, len: usize },
    DuplicateLine { at: f64 },
    SwapLines { a: f64, b: f64 },
    ReplaceNumber { at: f64, with: String },
}

/// A number as TOML writes it: NaN, ±inf, negative, huge, tiny, zero, integers past i64.
fn toml_number() -> impl Strategy<Value = String> {
    let float = prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
        Just(1e300),
        -1e3..1e3f64,
        any::<f64>(),
    ]
    .prop_map(|x| {
        if x.is_nan() {
            "nan".to_string()
        } else if x.is_infinite() {
            if x > 0.0 { "inf" } else { "-inf" }.to_string()
        } else {
            format!("{x:?}")
        }
    });
    let integer = prop_oneof![
        any::<i64>().prop_map(|i| i.to_string()),
        Just("18446744073709551616".to_string()),
        (0i64..20).prop_map(|i| i.to_string()),
    ];
    prop_oneof![3 => float, 1 => integer]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (0.0..1.0f64, 1usize..40).prop_map(|(at, len)| Mutation::DeleteBytes { at, len }),
        (0.0..1.0f64).prop_map(|at| Mutation::DuplicateLine { at }),
        (0.0..1.0f64, 0.0..1.0f64).prop_map(|(a, b)| Mutation::SwapLines { a, b }),
        (0.0..1.0f64, toml_number()).prop_map(|(at, with)| Mutation::ReplaceNumber { at, with }),
    ]
}

fn index(fraction: f64, len: usize) -> usize {
    ((fraction * len as f64) as usize).min(len.saturating_sub(1))
}

/// Byte spans of the numeric tokens (runs of `[0-9.eE+-]` with a digit) outside of words.
fn number_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let is_num = |b: u8| b.is_ascii_digit() || b"+-.eE".contains(&b);
    let mut spans = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let word_before = i > 0 && (text[i - 1].is_ascii_alphanumeric() || text[i - 1] == b'_');
        if is_num(text[i]) && !word_before {
            let start = i;
            while i < text.len() && is_num(text[i]) {
                i += 1;
            }
            let word_after = i < text.len() && (text[i].is_ascii_alphanumeric() || text[i] == b'_');
            if text[start..i].iter().any(u8::is_ascii_digit) && !word_after {
                spans.push((start, i));
            }
        } else {
            i += 1;
        }
    }
    spans
}

fn apply(text: &mut Vec<u8>, m: &Mutation) {
    let split_lines =
        |t: &[u8]| -> Vec<Vec<u8>> { t.split(|b| *b == b'\n').map(<[u8]>::to_vec).collect() };
    match m {
        Mutation::DeleteBytes { at, len } => {
            if !text.is_empty() {
                let start = index(*at, text.len());
                let end = (start + len).min(text.len());
                text.drain(start..end);
            }
        }
        Mutation::DuplicateLine { at } => {
            let mut lines = split_lines(text);
            let i = index(*at, lines.len());
            let line = lines[i].clone();
            lines.insert(i, line);
            *text = lines.join(&b'\n');
        }
        Mutation::SwapLines { a, b } => {
            let mut lines = split_lines(text);
            let (i, j) = (index(*a, lines.len()), index(*b, lines.len()));
            lines.swap(i, j);
            *text = lines.join(&b'\n');
        }
        Mutation::ReplaceNumber { at, with } => {
            let spans = number_spans(text);
            if !spans.is_empty() {
                let (start, end) = spans[index(*at, spans.len())];
                text.splice(start..end, with.bytes());
            }
        }
    }
}

fn proptest_config() -> ProptestConfig {
    let default = ProptestConfig::default();
    ProptestConfig {
        cases: if std::env::var_os("PROPTEST_CASES").is_some() {
            default.cases
        } else {
            64
        },
        failure_persistence: None,
        ..default
    }
}

#[test]
fn number_spans_find_the_numbers_of_wing_toml() {
    let text = std::fs::read(common::data_dir().join("wing.toml")).unwrap();
    let numbers: Vec<String> = number_spans(&text)
        .into_iter()
        .map(|(a, b)| String::from_utf8_lossy(&text[a..b]).into_owned())
        .collect();
    for expected in ["4.6e9", "200e-6", "-320e-12", "41.0", "4000", "1e-4"] {
        assert!(
            numbers.iter().any(|n| n == expected),
            "{expected} not found in {numbers:?}"
        );
    }
    assert!(!numbers.iter().any(|n| n == "5H"), "{numbers:?}");
}

proptest! {
    #![proptest_config(proptest_config())]

    /// `load_case` on a mutated `wing.toml` returns (never panics); an error names the file;
    /// a success satisfies the rules the validation promises.
    #[test]
    fn load_case_survives_mutations(mutations in prop::collection::vec(mutation(), 1..5)) {
        let mut text = std::fs::read(common::data_dir().join("wing.toml")).unwrap();
        for m in &mutations {
            apply(&mut text, m);
        }
        let source = SourceText { name: "mutated.toml".into(), text: String::from_utf8_lossy(&text).into_owned() };
        match load_case(&source, &[]) {
            Err(e) => {
                let message = e.to_string();
                prop_assert!(message.contains("mutated.toml"), "the error does not name the file: {}", message);
            }
            Ok(case) => {
                let b = &case.beam;
                for (key, v) in [
                    ("substrate thickness", b.substrate.thickness_m),
                    ("substrate length", b.substrate.length_m),
                    ("substrate modulus", b.substrate.youngs_modulus_pa),
                    ("substrate density", b.substrate.density_kg_m3),
                    ("piezo thickness", b.piezo.layer.thickness_m),
                    ("piezo length", b.piezo.layer.length_m),
                    ("piezo modulus", b.piezo.layer.youngs_modulus_pa),
                ] {
                    prop_assert!(v.is_finite() && v > 0.0, "{} = {} accepted", key, v);
                }
                prop_assert!(b.substrate.youngs_modulus_pa <= 1e13 && b.piezo.layer.youngs_modulus_pa <= 1e13);
                prop_assert!(b.piezo.end_m() <= b.substrate.length_m * (1.0 + 1e-9));
                let f = match case.drive.frequency {
                    DriveFrequency::Hz(f) | DriveFrequency::RatioToFirstNatural(f) => f,
                };
                prop_assert!(f.is_finite() && f > 0.0, "drive {} accepted", f);
                prop_assert!(!case.drive.voltages_v.is_empty());
                prop_assert!(case.drive.voltages_v.iter().all(|v| v.is_finite() && *v > 0.0));
                prop_assert!(case.integration.samples_per_cycle <= 4096);
                prop_assert!(!case.variants.is_empty());
            }
        }
    }
}
