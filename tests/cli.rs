//! The command line as a user meets it: the README's commands, exit codes, JSON, odd inputs.

mod common;

use common::{check_names, piezowing, stderr, stdout};

fn json(args: &[&str]) -> serde_json::Value {
    let out = piezowing(args);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {}", stderr(&out));
    serde_json::from_str(&stdout(&out)).unwrap_or_else(|e| panic!("{args:?}: not JSON: {e}"))
}

#[test]
fn aero_with_explicit_kinematics_prints_json() {
    let v = json(&[
        "aero",
        "--tip-amplitude",
        "0.024",
        "--frequency-hz",
        "41",
        "--speed",
        "6.2",
        "--theta-a-deg",
        "7",
        "--json",
    ]);
    let p = &v["results"][0];
    assert!(p["lift_n"].as_f64().unwrap() > 0.0);
    assert_eq!(p["frequency_hz"].as_f64().unwrap(), 41.0);
    assert!(p["voltage_v"].is_null());
    assert_eq!(v["command"], "aero");
    assert_eq!(v["structure_variant"], "paper");
}

#[test]
fn aero_rejects_a_non_positive_speed_with_exit_2() {
    let out = piezowing(&["aero", "--speed", "-1"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let e = stderr(&out);
    assert!(e.contains("--speed") && e.contains("(0, 340]"), "{e}");
    assert!(!e.contains("panicked"));
}

#[test]
fn aero_rejects_an_unknown_aero_variant() {
    let out = piezowing(&["aero", "--aero-variant", "nope"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("nope"));
}

#[test]
fn conflicting_variants_are_refused() {
    let out = piezowing(&["aero", "--variant", "consistent", "--aero-variant", "paper"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("conflicts"), "{}", stderr(&out));
    let out = piezowing(&[
        "aero",
        "--voltage",
        "90",
        "--tip-amplitude",
        "0.01",
        "--frequency-hz",
        "41",
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
}

#[test]
fn keep_damping_shows_the_effect_of_a_change() {
    let base = json(&["structure", "--voltage", "90", "--json"]);
    let refit = json(&[
        "structure",
        "--set",
        "structure.piezo.length=0.012",
        "--voltage",
        "90",
        "--json",
    ]);
    let kept = json(&[
        "structure",
        "--set",
        "structure.piezo.length=0.012",
        "--keep-damping",
        "--voltage",
        "90",
        "--json",
    ]);
    let tip = |v: &serde_json::Value| v["results"][0]["tip_amplitude_m"].as_f64().unwrap();
    // Re-fitting masks the change: 24 mm again; keeping the damping shows it.
    assert!((tip(&refit) - 0.024).abs() < 1e-9);
    assert!(
        (tip(&kept) - tip(&base)).abs() > 1e-4,
        "{} vs {}",
        tip(&kept),
        tip(&base)
    );
    assert_eq!(kept["model"]["damping"]["kind"], "kept_from_calibration");
    assert_eq!(
        kept["model"]["damping_ratio"],
        base["model"]["damping_ratio"]
    );
}

#[test]
fn every_result_carries_validity_and_strict_refuses_failures() {
    let v = json(&["structure", "--json"]);
    for r in v["results"].as_array().unwrap() {
        let val = &r["validity"];
        assert!(val["ok"].is_boolean() && val["checks"].is_array(), "{r}");
    }
    // The paper's own operating point fails its checks: --strict makes that an error.
    let out = piezowing(&["structure", "--voltage", "90", "--strict"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("validity"), "{}", stderr(&out));
    // The consistent configuration at 41 Hz passes.
    let out = piezowing(&["structure", "--variant", "consistent", "--strict"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

#[test]
fn negative_numbers_are_values_not_flags() {
    let out = piezowing(&["frequency-response", "--from", "-10", "--to", "50"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("--from"), "{}", stderr(&out));
    // A negative pitch is a value of every subcommand's flag, as a separate word too.
    let v = json(&["aero", "--theta-a-deg", "-3", "--voltage", "60", "--json"]);
    assert_eq!(v["results"].as_array().map(Vec::len), Some(1));
    let split = json(&["aero", "--theta-a-deg=-3", "--voltage", "60", "--json"]);
    assert_eq!(v["results"], split["results"]);
}

/// A changed layer weighs what it is: its quoted mass follows it (density × volume), so the
/// payload falls by the added wing's weight, and the run says so; the paper's own file, whose
/// quoted masses equal density × volume, says nothing.
#[test]
fn a_changed_layer_carries_its_own_mass_into_the_payload() {
    let says = |v: &serde_json::Value| {
        v["warnings"].as_array().is_some_and(|w| {
            w.iter().any(|x| {
                x.as_str()
                    .is_some_and(|s| s.contains("quoted_mass") && s.contains("follows"))
            })
        })
    };
    let plain = json(&["aero", "--voltage", "60", "--json"]);
    assert!(!says(&plain), "{plain}");
    let at = |length: &str| {
        json(&[
            "aero",
            "--set",
            &format!("structure.substrate.length={length}"),
            "--keep-damping",
            "--tip-amplitude",
            "0.01",
            "--frequency-hz",
            "41",
            "--json",
        ])
    };
    let (short, long) = (at("0.04"), at("0.05"));
    assert!(says(&long), "{long}");
    // A 10 mm longer Mylar wing (1240 kg/m³, 10 mm chord, 200 µm): the pair weighs
    // 2 × 1240 × 0.010 × 0.010 × 200e-6 kg = 49.6 mg more.
    let weight = |v: &serde_json::Value| v["results"][0]["pair_weight_g"].as_f64().unwrap();
    let added_g = weight(&long) - weight(&short);
    assert!(
        (added_g - 0.0496).abs() < 1e-9,
        "{added_g} g: {short} {long}"
    );
}

/// Piped, `piezowing sensitivity` draws no progress bar (it is for a terminal): standard
/// error stays empty for a whole run and for a shard, and the rows are all there.
#[test]
fn sensitivity_is_silent_on_stderr_when_piped() {
    let dir = common::Scratch::new("sens-piped");
    let out_dir = dir.path().display().to_string();
    let shard = dir.path().join("shard.jsonl").display().to_string();
    for args in [
        vec![
            "sensitivity",
            "--variant",
            "paper",
            "--base-samples",
            "4",
            "--out",
            &out_dir,
        ],
        vec![
            "sensitivity",
            "--variant",
            "paper",
            "--base-samples",
            "4",
            "--shard",
            "1/2",
            "--shard-out",
            &shard,
        ],
    ] {
        let out = piezowing(&args);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {}", stderr(&out));
        assert_eq!(stderr(&out), "", "{args:?}");
        assert!(stdout(&out).contains("rows"), "{args:?}: {}", stdout(&out));
    }
}

/// A lattice coarse enough for a test of the command (its numbers are not the point).
const COARSE_LATTICE: [&str; 6] = [
    "--chordwise",
    "2",
    "--spanwise",
    "6",
    "--steps-per-cycle",
    "30",
];

#[test]
fn uvlm_gives_the_pair_at_rest_and_flapping_with_their_verdicts() {
    // The pair at rest: the steady lattice holds (attached flow at 7 degrees).
    let v = json(&["uvlm", "--chordwise", "4", "--spanwise", "12", "--json"]);
    assert_eq!(v["command"], "uvlm");
    let r = &v["results"][0];
    let lift = r["lift_g"].as_f64().unwrap();
    assert!(lift > 0.9 && lift < 1.2, "{r}");
    assert!(r["thrust_n"].as_f64().unwrap() < 0.0, "{r}");
    assert_eq!(r["validity"]["ok"], true, "{r}");
    // Flapping rigidly at 31 degrees: thrust, and the leading-edge suction beyond its
    // critical value, so the answer is outside its assumptions; the cycle check is there.
    let mut args = vec!["uvlm", "--flap-amplitude-deg", "31"];
    args.extend(COARSE_LATTICE);
    let mut with_json = args.to_vec();
    with_json.push("--json");
    let v = json(&with_json);
    let r = &v["results"][0];
    assert!(r["thrust_n"].as_f64().unwrap() > 0.0, "{r}");
    assert_eq!(r["validity"]["ok"], false, "{r}");
    let names = check_names(r);
    assert_eq!(names, ["uvlm_leading_edge_suction", "uvlm_cycle_change"]);
    let text = stdout(&piezowing(&args));
    assert!(
        text.contains("rigid flapping") && text.contains("outside"),
        "{text}"
    );
}

#[test]
fn uvlm_bends_the_wing_in_its_configurations_mode_with_both_verdicts() {
    let run = |extra: &[&str]| {
        let mut args = vec!["uvlm", "--bending", "--json"];
        args.extend(COARSE_LATTICE);
        args.extend(extra);
        json(&args)
    };
    let v = run(&["--voltage", "90"]);
    let r = &v["results"][0];
    assert_eq!(r["motion"], "bending", "{r}");
    assert_eq!(r["configuration"], "paper", "{r}");
    // `paper` is calibrated to the paper's 24 mm at 90 V.
    assert!(
        (r["tip_amplitude_m"].as_f64().unwrap() - 0.024).abs() < 1e-6,
        "{r}"
    );
    let air = r["air_damping_ratio"].as_f64().unwrap();
    assert!(air > 0.02 && air < 0.5, "{r}");
    assert!(r["wing_mean_power_w"].as_f64().unwrap() > 0.0, "{r}");
    let names = check_names(r);
    for name in ["drive_field_over_coercive", "uvlm_leading_edge_suction"] {
        assert!(names.contains(&name), "{names:?}");
    }
    // Without --voltage, one row a voltage of the file; another configuration's tip.
    let all = run(&["--variant", "consistent"]);
    let rows = all["results"].as_array().unwrap();
    assert!(rows.len() > 1, "{all}");
    assert!(rows.iter().all(|r| r["configuration"] == "consistent"));
    for bad in [
        &["uvlm", "--bending", "--voltage", "1e7"][..],
        &["uvlm", "--bending", "--variant", "nonsense"],
        &["uvlm", "--bending", "--flap-amplitude-deg", "20"],
    ] {
        let out = piezowing(bad);
        assert_eq!(out.status.code(), Some(2), "{bad:?}: {}", stderr(&out));
        assert!(!stderr(&out).contains("panicked"), "{bad:?}");
    }
}

#[test]
fn uvlm_refuses_bad_meshes_and_amplitudes_with_exit_2() {
    let cases: [&[&str]; 4] = [
        &["uvlm", "--chordwise", "0"],
        &["uvlm", "--flap-amplitude-deg", "95"],
        &["uvlm", "--flap-amplitude-deg", "NaN"],
        &["uvlm", "--flap-amplitude-deg", "20", "--frequency-hz", "-4"],
    ];
    for args in cases {
        let out = piezowing(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(!stderr(&out).contains("panicked"), "{args:?}");
    }
}
