//! One set of rules for every way in (issue 16): a value given by a flag passes the rule of
//! the file key it stands for, with the same message; the physical limits the flags used to
//! skip; options a subcommand does not honour are refused; no exit 0 with an impossible
//! answer; under `--json` every run prints exactly one document, errors included.

mod common;

use std::process::Output;

use common::{piezowing, run_in, Scratch};
use piezowing_core::inputs::flags::{FlagTarget, FLAGS};
use serde_json::Value;

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn code(o: &Output) -> i32 {
    o.status.code().unwrap_or(-1)
}

/// The rule part of a bad-input message: everything after the value.
fn rule_of(message: &str, key: &str) -> String {
    let at = message
        .find(&format!("{key} = "))
        .unwrap_or_else(|| panic!("no `{key} = ` in {message}"));
    let rest = &message[at..];
    rest[rest.find(": ").expect("a rule") + 2..]
        .lines()
        .next()
        .unwrap()
        .to_string()
}

/// Every flag that stands for a file key fails, on a value outside the key's hard range,
/// with the message of that key's rule — the same rule as `--set KEY=VALUE` — and names the
/// flag; every flag with a rule of its own names the flag and the rule.
#[test]
fn every_flag_passes_the_rule_of_its_key() {
    for spec in &FLAGS {
        for command in spec.commands {
            let bad = "1e300";
            let mut args: Vec<String> = vec![command.to_string()];
            if spec.flag == "--tip-amplitude" || spec.flag == "--frequency-hz" {
                args.extend(["--tip-amplitude", "0.01", "--frequency-hz", "41"].map(String::from));
                let i = args.iter().position(|a| a == spec.flag).unwrap();
                args[i + 1] = bad.into();
            } else {
                args.extend([spec.flag.to_string(), bad.to_string()]);
            }
            let refs: Vec<&str> = args.iter().map(String::as_str).collect();
            let by_flag = piezowing(&refs);
            let msg = stderr(&by_flag);
            assert_eq!(code(&by_flag), 2, "{command} {}: {msg}", spec.flag);
            assert!(msg.contains(spec.flag), "names the flag: {msg}");
            match spec.target {
                FlagTarget::FileKey { key, list, .. } => {
                    let set = if list {
                        format!("{key}=[{bad}]")
                    } else {
                        format!("{key}={bad}")
                    };
                    let by_set = piezowing(&[command, "--set", &set]);
                    assert_eq!(code(&by_set), 2, "{}", stderr(&by_set));
                    let full = if list {
                        format!("{key}.values[0]")
                    } else {
                        key.to_string()
                    };
                    assert_eq!(
                        rule_of(&msg, &full),
                        rule_of(&stderr(&by_set), &full),
                        "{} and --set {key} break the same rule",
                        spec.flag
                    );
                }
                FlagTarget::Rule { quantity, rule } => {
                    assert!(msg.contains(quantity), "{msg}");
                    assert!(msg.contains(rule.reason), "{msg}");
                }
            }
        }
    }
}

/// The cases the issue measured: each is bad input now, or a result whose verdict names the
/// failed check (and an error under --strict).
#[test]
fn the_physical_limits_hold_whichever_way_a_value_comes_in() {
    let bad: [&[&str]; 7] = [
        &[
            "aero",
            "--tip-amplitude",
            "0.01",
            "--frequency-hz",
            "41",
            "--speed",
            "1000",
            "--strict",
        ],
        &["aero", "--tip-amplitude", "0.01", "--frequency-hz", "1e9"],
        &[
            "aero",
            "--tip-amplitude",
            "-0.005",
            "--frequency-hz",
            "41",
            "--strict",
        ],
        &["aero", "--set", "aero.constants.air_density_kg_m3=1e6"],
        &[
            "frequency-response",
            "--from",
            "1e300",
            "--to",
            "1e301",
            "--points",
            "2",
            "--strict",
        ],
        &["structure", "--voltage", "-3"],
        &["structure", "--damping-ratio", "1.5"],
    ];
    for args in bad {
        let o = piezowing(args);
        assert_eq!(code(&o), 2, "{args:?}: {}", stderr(&o));
    }
    // 20 um of PZT at 200 V is 10 V/um, far beyond PZT-5H's coercive field.
    let field = [
        "structure",
        "--voltage",
        "200",
        "--set",
        "structure.piezo.thickness=20e-6",
    ];
    let o = piezowing(&field);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("drive_field_over_coercive"));
    let mut strict = field.to_vec();
    strict.push("--strict");
    let o = piezowing(&strict);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(stderr(&o).contains("drive_field_over_coercive"));
    // A 1 m plunge on a 40 mm wing: the tip checks fail, not only the attached flow.
    let o = piezowing(&[
        "aero",
        "--tip-amplitude",
        "1",
        "--frequency-hz",
        "41",
        "--json",
    ]);
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let failed: Vec<&str> = v["results"][0]["validity"]["checks"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["ok"] == false)
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert!(failed.contains(&"tip_over_length"), "{failed:?}");
}

/// A run that computes no steady state is an error naming the point, in text and JSON.
#[test]
fn no_answer_without_a_steady_state() {
    let o = piezowing(&[
        "structure",
        "--keep-damping",
        "--set",
        "drive.frequency=1e-310",
        "--json",
    ]);
    assert_ne!(code(&o), 0, "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["error"]["message"].is_string(), "{v}");
    assert!(!String::from_utf8_lossy(&o.stdout).contains("NaN"));
}

/// Options are per subcommand: one a subcommand does not honour is refused (exit 2).
#[test]
fn options_that_do_not_apply_are_refused() {
    for args in [
        &["figures", "--damping-ratio", "0.02"][..],
        &["figures", "--amplitude-source", "mms"],
        &["figures", "--strict"],
        &["figures", "--variant", "consistent"],
        &["params", "--strict"],
        &["frequency-response", "--amplitude-source", "mms"],
    ] {
        let o = piezowing(args);
        assert_eq!(code(&o), 2, "{args:?}: {}", stderr(&o));
    }
}

/// Under --json every run prints exactly one document: an answer, or an error with its kind.
#[test]
fn every_json_run_prints_one_document() {
    let cases: [(&[&str], i32, &str); 4] = [
        (&["structure", "--voltage", "1e300", "--json"], 2, "input"),
        (&["structure", "--no-such-option", "--json"], 2, "input"),
        (&["aero", "--variant", "nope", "--json"], 2, "input"),
        (&["structure", "--variant", "consistent", "--json"], 0, ""),
    ];
    for (args, exit, kind) in cases {
        let o = piezowing(args);
        assert_eq!(code(&o), exit, "{args:?}: {}", stderr(&o));
        let v: Value = serde_json::from_slice(&o.stdout)
            .unwrap_or_else(|e| panic!("{args:?}: one JSON document: {e}"));
        if exit == 0 {
            assert!(v["results"].is_array() && v["checks"].is_array(), "{v}");
        } else {
            assert_eq!(v["error"]["kind"], kind, "{v}");
        }
    }
}

/// A plain --set on a calibrated configuration says that the calibration re-fitted the
/// damping, from which ratio to which; --keep-damping keeps it and says nothing.
#[test]
fn a_set_says_what_the_calibration_did() {
    let o = piezowing(&["structure", "--set", "structure.piezo.length=0.012"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("re-fitted the damping ratio") && e.contains("--keep-damping"),
        "{e}"
    );
    let o = piezowing(&[
        "structure",
        "--keep-damping",
        "--set",
        "structure.piezo.length=0.012",
    ]);
    assert!(!stderr(&o).contains("re-fitted"), "{}", stderr(&o));
}

/// `params --keys` lists every settable key with unit, rule and value, and every key with a
/// named rule is refused outside it by `--set`.
#[test]
fn params_lists_the_keys_and_their_rules_hold() {
    let o = piezowing(&["params", "--keys", "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let keys = v["keys"].as_array().unwrap();
    assert!(keys
        .iter()
        .any(|k| k["key"] == "structure.substrate.length"));
    let mut ruled = 0;
    for k in keys.iter().filter(|k| k["rule"].is_string()) {
        let key = k["key"].as_str().unwrap();
        let value = if k["value"].as_str().unwrap().starts_with('[') {
            "[1e300]"
        } else {
            "1e300"
        };
        let o = piezowing(&["params", "--keys", "--set", &format!("{key}={value}")]);
        assert_eq!(code(&o), 2, "--set {key}={value}: {}", stderr(&o));
        ruled += 1;
    }
    assert!(ruled >= 20, "{ruled} keys with a rule");
}

/// `params --set` writes the changed file, which the other commands read back.
#[test]
fn params_writes_the_changed_file() {
    let dir = Scratch::new("params-set");
    let out = dir.path().join("mine");
    let o = piezowing(&[
        "params",
        "--set",
        "structure.substrate.length=0.06",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = std::fs::read_to_string(out.join("wing.toml")).unwrap();
    assert!(text.contains("0.06"), "{text}");
    let o = run_in(
        env!("CARGO_BIN_EXE_piezowing"),
        &[
            "structure",
            "--config",
            out.join("wing.toml").to_str().unwrap(),
            "--variant",
            "consistent",
        ],
        dir.path(),
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
}
