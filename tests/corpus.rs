//! A corpus of unusual but valid wings and drives (longer and shorter wings, piezo 5–40 mm,
//! substrate 50–2000 µm, 1e-6–1e4 V, 0.5–1e4 Hz, explicit tip amplitudes 0–1 m), each run
//! through `structure`, `frequency-response` and `aero`. Every run ends either in a clear
//! error (exit 1 or 2, a message, nothing on stdout) or in results whose verdicts are right:
//! every check's `ok` is its value against its limit, a result is `ok` only if every check
//! is, a calibration is reported only below its tolerance, no tip amplitude beyond the
//! truncation's limit goes unflagged, and a structural result that says it holds agrees with
//! time integration of Eq. (11) from rest, run separately.

mod common;

use std::path::Path;
use std::process::Output;

use common::{check_names, run_in};
use serde_json::Value;

/// One case: what it is, and the global arguments (overrides and flags) it adds.
struct Case {
    what: &'static str,
    args: &'static [&'static str],
}

const CASES: &[Case] = &[
    Case {
        what: "an 80 mm wing, damping kept",
        args: &["--keep-damping", "--set", "structure.substrate.length=0.08"],
    },
    Case {
        what: "an 80 mm wing, damping re-fitted",
        args: &["--set", "structure.substrate.length=0.08"],
    },
    Case {
        what: "a 50 mm wing, damping re-fitted",
        args: &["--set", "structure.substrate.length=0.05"],
    },
    Case {
        what: "a 20 mm wing, damping kept",
        args: &["--keep-damping", "--set", "structure.substrate.length=0.02"],
    },
    Case {
        what: "a 5 mm piezo, damping kept",
        args: &["--keep-damping", "--set", "structure.piezo.length=0.005"],
    },
    Case {
        what: "a 40 mm piezo over the whole wing, damping kept",
        args: &["--keep-damping", "--set", "structure.piezo.length=0.04"],
    },
    Case {
        what: "a 40 mm piezo, damping re-fitted",
        args: &["--set", "structure.piezo.length=0.04"],
    },
    Case {
        what: "a 12 mm piezo, damping kept",
        args: &["--keep-damping", "--set", "structure.piezo.length=0.012"],
    },
    Case {
        what: "a 50 um substrate, damping kept",
        args: &[
            "--keep-damping",
            "--set",
            "structure.substrate.thickness=50e-6",
        ],
    },
    Case {
        what: "a 2000 um substrate, damping kept",
        args: &[
            "--keep-damping",
            "--set",
            "structure.substrate.thickness=2000e-6",
        ],
    },
    Case {
        what: "a 0.5 Hz drive",
        args: &["--keep-damping", "--set", "drive.frequency=0.5"],
    },
    Case {
        what: "a 10 kHz drive",
        args: &["--keep-damping", "--set", "drive.frequency=1e4"],
    },
    Case {
        what: "a 43 Hz drive, near the jump region",
        args: &["--keep-damping", "--set", "drive.frequency=43"],
    },
    Case {
        what: "1 uV",
        args: &["--set", "drive.voltages.values=[1e-6]"],
    },
    Case {
        what: "10 kV",
        args: &["--set", "drive.voltages.values=[1e4]"],
    },
    Case {
        what: "1 mV, 1 V and 300 V",
        args: &["--set", "drive.voltages.values=[1e-3, 1, 300]"],
    },
    Case {
        what: "consistent near its resonance",
        args: &["--variant", "consistent", "--set", "drive.frequency=66"],
    },
    Case {
        what: "consistent at 10 kV",
        args: &[
            "--variant",
            "consistent",
            "--set",
            "drive.voltages.values=[1e4]",
        ],
    },
    Case {
        what: "consistent with a 5 mm piezo at 20 Hz",
        args: &[
            "--variant",
            "consistent",
            "--set",
            "structure.piezo.length=0.005",
            "--set",
            "drive.frequency=20",
        ],
    },
    Case {
        what: "a damping ratio of 0.001",
        args: &["--damping-ratio", "0.001"],
    },
    Case {
        what: "a damping ratio of 0.5",
        args: &["--damping-ratio", "0.5"],
    },
    Case {
        what: "the paper with the auto amplitude source",
        args: &["--amplitude-source", "auto"],
    },
    Case {
        what: "the paper with every term kept, damping kept",
        args: &[
            "--keep-damping",
            "--set",
            "variants.paper.options.inertia_nonlinearity=true",
        ],
    },
];

/// `aero` with an explicit tip amplitude (m) and frequency (Hz).
const TIPS: &[(&str, &str)] = &[
    ("0", "41"),
    ("1e-6", "41"),
    ("0.01", "41"),
    ("0.03", "0.5"),
    ("1", "41"),
    ("0.5", "1e4"),
];

fn run(args: &[String]) -> Output {
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    // From the checkout, so that data/params/ is found as a user's clone would find it.
    run_in(
        env!("CARGO_BIN_EXE_piezowing"),
        &a,
        Path::new(env!("CARGO_MANIFEST_DIR")),
    )
}

/// A failed run is a clear error: exit 1 or 2, a message naming what failed, no output.
fn assert_clear_error(what: &str, o: &Output) {
    let code = o.status.code();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        matches!(code, Some(1) | Some(2)),
        "{what}: exit {code:?}: {err}"
    );
    // Input warnings (a quoted mass a changed layer no longer has) may come first.
    assert!(
        err.lines().any(|l| l.starts_with("piezowing: error")),
        "{what}: {err}"
    );
    assert!(
        err.trim().len() > 30,
        "{what}: a message says what failed: {err}"
    );
    // No half output: nothing, or (under --json) exactly one error document.
    if !o.stdout.is_empty() {
        let doc: Value = serde_json::from_slice(&o.stdout)
            .unwrap_or_else(|e| panic!("{what}: one JSON document on an error: {e}"));
        assert!(doc["error"]["message"].is_string(), "{what}: {doc}");
        assert!(doc.get("results").is_none(), "{what}: {doc}");
    }
}

/// Every validity object in a document: each check's verdict is its value against its limit
/// (NaN, printed null, fails), the verdict is the conjunction, and no tip amplitude beyond
/// the truncation's limit is unflagged. Returns the number of validity objects seen.
fn assert_verdicts(what: &str, v: &Value) -> usize {
    let mut seen = 0;
    match v {
        Value::Object(o) => {
            if let Some(val) = o.get("validity") {
                seen += 1;
                let checks = val["checks"].as_array().expect("checks");
                let mut all = true;
                for c in checks {
                    let ok = c["ok"].as_bool().unwrap();
                    let expected = match (c["value"].as_f64(), c["limit"].as_f64()) {
                        (Some(x), Some(l)) => x <= l,
                        _ => false,
                    };
                    assert_eq!(ok, expected, "{what}: {c}");
                    all &= ok;
                }
                assert_eq!(val["ok"].as_bool(), Some(all), "{what}: {val}");
                if let Some(a) = o.get("tip_amplitude_m").and_then(Value::as_f64) {
                    assert!(a.is_finite() && a >= 0.0, "{what}: tip {a}");
                }
            }
            for x in o.values() {
                seen += assert_verdicts(what, x);
            }
        }
        Value::Array(a) => {
            for x in a {
                seen += assert_verdicts(what, x);
            }
        }
        _ => {}
    }
    seen
}

/// A calibrated damping ratio is reported only below its tolerance.
fn assert_calibration(what: &str, doc: &Value) {
    let d = &doc["model"]["damping"];
    if matches!(
        d["kind"].as_str(),
        Some("calibrated") | Some("kept_from_calibration")
    ) {
        let r = d["relative_residual"].as_f64().unwrap().abs();
        let tol = d["tolerance"].as_f64().unwrap();
        assert!(r <= tol, "{what}: residual {r} above {tol}");
    }
}

/// Each structural result that holds (every check passes) agrees with time integration of
/// Eq. (11) from rest, computed by a separate run; and a tip that reached beyond the length
/// is never reported as holding.
fn assert_structure(what: &str, doc: &Value, integrated: Option<&Value>) {
    for r in doc["results"].as_array().unwrap() {
        let holds = r["validity"]["ok"].as_bool().unwrap();
        let tip_over_length = r["validity"]["checks"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["name"] == "tip_over_length")
            .expect("every steady result checks the tip against the length");
        if tip_over_length["value"].as_f64().is_none_or(|x| x > 1.0) {
            assert!(
                !holds,
                "{what}: a tip beyond the wing reported as holding: {r}"
            );
        }
        if !holds {
            continue;
        }
        let Some(other) = integrated else { continue };
        let v = r["voltage_v"].as_f64().unwrap();
        let ti = other["results"]
            .as_array()
            .unwrap()
            .iter()
            .find(|x| x["voltage_v"].as_f64() == Some(v))
            .expect("the same voltage");
        let (a, b) = (
            r["tip_amplitude_m"].as_f64().unwrap(),
            ti["tip_amplitude_m"].as_f64().unwrap(),
        );
        assert!(
            (a - b).abs() <= 0.05 * b.abs() + 1e-15,
            "{what} at {v} V: holds, but {a} m against {b} m by time integration"
        );
    }
}

/// The subcommand (the first of `command`), the case's options, then the rest of `command`:
/// options follow their subcommand.
fn with(case: &Case, command: &[&str]) -> Vec<String> {
    // The frequency response is multiple scales only: it takes no amplitude source.
    let mut args: Vec<&str> = vec![];
    let mut given = case.args.iter();
    while let Some(&a) = given.next() {
        if command[0] == "frequency-response" && a == "--amplitude-source" {
            given.next();
            continue;
        }
        args.push(a);
    }
    command[..1]
        .iter()
        .chain(&args)
        .chain(&command[1..])
        .map(|s| s.to_string())
        .collect()
}

fn check_case(case: &Case) -> (bool, bool, bool) {
    let what = case.what;
    let o = run(&with(case, &["structure", "--json"]));
    let structure_ok = o.status.success();
    if structure_ok {
        let doc: Value = serde_json::from_slice(&o.stdout).unwrap();
        assert!(
            assert_verdicts(what, &doc) > 0,
            "{what}: results carry verdicts"
        );
        assert_calibration(what, &doc);
        // The same wing and damping ratio (a re-fit with another amplitude source would
        // find another ratio), its amplitude by time integration from rest.
        let zeta = doc["model"]["damping_ratio"].as_f64().unwrap().to_string();
        let mut args: Vec<String> = vec!["structure".into()];
        let mut given = case.args.iter();
        while let Some(&a) = given.next() {
            match a {
                "--keep-damping" => {}
                "--damping-ratio" | "--amplitude-source" => {
                    given.next();
                }
                _ => args.push(a.to_string()),
            }
        }
        args.extend(
            [
                "--damping-ratio",
                &zeta,
                "--amplitude-source",
                "time_integration",
                "--json",
            ]
            .map(String::from),
        );
        let ti = run(&args);
        let integrated: Option<Value> = ti
            .status
            .success()
            .then(|| serde_json::from_slice(&ti.stdout).unwrap());
        if !ti.status.success() {
            assert_clear_error(what, &ti);
        }
        assert_structure(what, &doc, integrated.as_ref());
    } else {
        assert_clear_error(what, &o);
    }
    let o = run(&with(case, &["frequency-response", "--json"]));
    let response_ok = o.status.success();
    if response_ok {
        let doc: Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_verdicts(what, &doc);
        assert_calibration(what, &doc);
    } else {
        assert_clear_error(what, &o);
    }
    let o = run(&with(case, &["aero", "--json"]));
    let aero_ok = o.status.success();
    if aero_ok {
        let doc: Value = serde_json::from_slice(&o.stdout).unwrap();
        assert!(
            assert_verdicts(what, &doc) > 0,
            "{what}: aero results carry verdicts"
        );
    } else {
        assert_clear_error(what, &o);
    }
    (structure_ok, response_ok, aero_ok)
}

#[test]
fn unusual_wings_and_drives_end_in_a_clear_error_or_in_right_verdicts() {
    assert!(CASES.len() >= 20);
    let outcomes: Vec<(bool, bool, bool)> = std::thread::scope(|s| {
        let handles: Vec<_> = CASES
            .chunks(CASES.len().div_ceil(2))
            .map(|chunk| s.spawn(move || chunk.iter().map(check_case).collect::<Vec<_>>()))
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    for (c, o) in CASES.iter().zip(&outcomes) {
        println!(
            "{:<50} structure {:<5} response {:<5} aero {}",
            c.what, o.0, o.1, o.2
        );
    }
    // The corpus is not all errors: most cases produce results whose verdicts were checked.
    let answered = outcomes.iter().filter(|o| o.0).count();
    assert!(
        answered * 2 > CASES.len(),
        "{answered} of {} answered",
        CASES.len()
    );
}

#[test]
fn explicit_tip_amplitudes_carry_the_aerodynamic_verdicts() {
    for &(tip, hz) in TIPS {
        let what = format!("aero --tip-amplitude {tip} --frequency-hz {hz}");
        let args: Vec<String> = [
            "aero",
            "--json",
            "--tip-amplitude",
            tip,
            "--frequency-hz",
            hz,
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let o = run(&args);
        if !o.status.success() {
            assert_clear_error(&what, &o);
            continue;
        }
        let doc: Value = serde_json::from_slice(&o.stdout).unwrap();
        assert!(assert_verdicts(&what, &doc) > 0);
        let r = &doc["results"][0];
        let names = check_names(r);
        // The structural checks of the motion (the cubic truncation at that tip), then the
        // aerodynamic ones.
        let expected: Vec<&str> = [
            "neglected_inertia_shift",
            "tip_over_length",
            "tip_slope",
            "attached_flow",
            "reduced_frequency",
            "plunge_over_span",
            "mach_number",
        ]
        .to_vec();
        assert_eq!(names, expected, "{what}");
        // A tip amplitude longer than the wing is never reported as holding.
        if tip.parse::<f64>().unwrap() > 0.04 {
            assert_eq!(r["validity"]["ok"], false, "{what}: {r}");
        }
    }
}
