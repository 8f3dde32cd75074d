//! The book's explorer (the core's `api::explore`, and the crate `src/explorer` that exports
//! it), natively: what it computes for an operating point is what the `piezowing` commands it
//! prints compute, bit for bit, for every control (the wing's geometry, the PZT's d31, the
//! model form, the aerodynamic configuration, the lift curves); its data survive the trip
//! through JSON exactly; a bad input is an input error, never a panic, also across the
//! module's exports. (The same module compiled to WebAssembly is driven in Chromium by
//! `make book-check`, scripts/explorer-check.py.)

mod common;

use std::panic::{catch_unwind, AssertUnwindSafe};

use serde_json::{json, Value};

use piezowing_explorer::ffi::{
    piezowing_alloc, piezowing_curves, piezowing_explore, piezowing_free, piezowing_load,
    piezowing_reply_len, piezowing_reply_ptr,
};
use piezowing_explorer::{explore, read_data, ExploreRequest as Inputs, ExplorerData, Panel};
use piezowing_model::error::ErrorKind;
use piezowing_model::structure::beam::Actuation;
use piezowing_replication::figures::explorer_data;

fn data() -> ExplorerData {
    explorer_data(&common::context()).unwrap()
}

/// The inputs of a configuration at its own values, at `voltage_v`.
fn start(data: &ExplorerData, name: &str, voltage_v: f64) -> Inputs {
    let c = data.configuration(name).unwrap();
    let Actuation::D31 { d31_m_v } = c.beam.piezo.actuation else {
        panic!("{name} is actuated by d31")
    };
    Inputs {
        configuration: name.into(),
        voltage_v: Some(voltage_v),
        drive_hz: Some(c.drive_hz),
        piezo_length_m: Some(c.beam.piezo.layer.length_m),
        piezo_thickness_m: Some(c.beam.piezo.layer.thickness_m),
        d31_m_v: Some(d31_m_v),
        substrate_thickness_m: Some(c.beam.substrate.thickness_m),
        wing_length_m: Some(c.beam.substrate.length_m),
        chord_m: Some(c.beam.substrate.width_m),
        damping_ratio: Some(c.damping.ratio),
        theta_a_deg: Some(c.aero.theta_a_deg),
        flight_speed_m_s: Some(c.aero.flight_speed_m_s),
        aero_variant: None,
        form: None,
        aero_options: Default::default(),
    }
}

/// Run a command the explorer printed, with `--json`.
fn native(command: &str) -> Value {
    let argv: Vec<&str> = command.split_whitespace().collect();
    assert_eq!(argv[0], "piezowing", "{command}");
    let mut args = argv[1..].to_vec();
    args.push("--json");
    let out = common::piezowing(&args);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{command}: {}",
        common::stderr(&out)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// −0.0 as 0.0 everywhere, as the command line writes its JSON.
fn clean(v: Value) -> Value {
    match v {
        Value::Number(n) if n.as_f64().is_some_and(|x| x == 0.0 && x.is_sign_negative()) => {
            json!(0.0)
        }
        Value::Array(a) => Value::Array(a.into_iter().map(clean).collect()),
        Value::Object(o) => Value::Object(o.into_iter().map(|(k, x)| (k, clean(x))).collect()),
        v => v,
    }
}

/// Every number, verdict and word of `page` equals the command line's, exactly.
fn assert_same(page: &Value, cli: &Value, what: &str) {
    assert_eq!(
        &clean(page.clone()),
        cli,
        "{what}: explorer {page} vs command line {cli}"
    );
}

#[test]
fn the_explorer_computes_what_its_commands_compute() {
    let data = data();
    let mut points = vec![];
    for name in ["paper", "consistent"] {
        for v in [90.0, 120.0] {
            points.push(start(&data, name, v));
        }
    }
    let mut jump = start(&data, "paper", 120.0);
    jump.drive_hz = Some(50.0);
    let mut resonance = start(&data, "consistent", 90.0);
    resonance.drive_hz = Some(66.5);
    let mut wing = start(&data, "paper", 90.0);
    wing.piezo_length_m = Some(0.012);
    wing.substrate_thickness_m = Some(150e-6);
    let mut flight = start(&data, "consistent", 60.0);
    flight.damping_ratio = Some(0.05);
    flight.theta_a_deg = Some(-3.0);
    flight.flight_speed_m_s = Some(4.5);
    // The wing's size and the PZT: thickness, d31, length and chord; the weight follows.
    let mut patch = start(&data, "consistent", 90.0);
    patch.piezo_thickness_m = Some(150e-6);
    patch.d31_m_v = Some(-250e-12);
    let mut planform = start(&data, "paper", 90.0);
    planform.wing_length_m = Some(0.05);
    planform.chord_m = Some(0.012);
    // The better forms, and another aerodynamic configuration.
    let mut modes = start(&data, "consistent", 90.0);
    modes.form = Some("modes:3".into());
    let mut exact = start(&data, "consistent", 120.0);
    exact.form = Some("exact".into());
    // DeLaurier's options: strip theory along the span on the paper's wing, the post-stall
    // regime off on the consistent one.
    let mut strips = start(&data, "paper", 90.0);
    strips
        .aero_options
        .insert("span_model".into(), "strip_integration".into());
    let mut attached = start(&data, "consistent", 60.0);
    attached
        .aero_options
        .insert("separated_flow".into(), "false".into());
    points.extend([
        jump, resonance, wing, flight, patch, planform, modes, exact, strips, attached,
    ]);
    // Random requests (a fixed seed, so a failure is reproducible): every input the page sends,
    // drawn within the ranges a reader's controls reach.
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut uniform = |lo: f64, hi: f64| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        lo + (hi - lo) * (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for k in 0..4 {
        let name = if k % 2 == 0 { "paper" } else { "consistent" };
        let mut r = start(&data, name, uniform(20.0, 150.0));
        r.piezo_length_m = Some(uniform(0.005, 0.015));
        r.substrate_thickness_m = Some(uniform(120e-6, 300e-6));
        r.damping_ratio = Some(uniform(0.01, 0.08));
        r.theta_a_deg = Some(uniform(-5.0, 10.0));
        r.flight_speed_m_s = Some(uniform(2.0, 10.0));
        r.piezo_thickness_m = Some(uniform(120e-6, 300e-6));
        r.d31_m_v = Some(uniform(-400e-12, -150e-12));
        r.wing_length_m = Some(uniform(0.03, 0.05));
        r.chord_m = Some(uniform(0.008, 0.014));
        points.push(r);
    }
    for inputs in &points {
        let e = explore(&data, inputs).unwrap();
        let what = format!("{inputs:?}");
        let structure = native(&e.commands.structure);
        let Panel::Ok(s) = &e.structure else {
            panic!("{what}: {:?}", e.structure)
        };
        assert_same(&json!(s), &structure["results"][0], &what);
        let model = &structure["model"];
        assert_same(
            &json!(e.model.first_natural_frequency_hz),
            &model["first_natural_frequency_hz"],
            &what,
        );
        assert_same(
            &json!(e.model.damping_ratio),
            &model["damping_ratio"],
            &what,
        );
        assert_same(
            &json!(e.model.damping_kind),
            &model["damping"]["kind"],
            &what,
        );
        assert_same(&json!(e.model.coefficients), &model["coefficients"], &what);
        let aero = native(&e.commands.aero);
        let Panel::Ok(a) = &e.aero else {
            panic!("{what}: {:?}", e.aero)
        };
        let row = &aero["results"][0];
        for (mine, key) in [
            (a.point.lift_n, "lift_n"),
            (a.point.lift_g, "lift_g"),
            (a.point.thrust_n, "thrust_n"),
            (a.point.payload_pair_g, "payload_pair_g"),
            (a.point.reduced_frequency, "reduced_frequency"),
            (a.point.stalled_fraction, "stalled_fraction"),
            (a.point.tip_amplitude_m, "tip_amplitude_m"),
            (a.point.frequency_hz, "frequency_hz"),
            (e.model.pair_weight_g, "pair_weight_g"),
        ] {
            assert_same(&json!(mine), &row[key], &format!("{what}: {key}"));
        }
        assert_same(&json!(a.point.validity), &row["validity"], &what);
        assert_eq!(a.pair_lift_n, 2.0 * a.point.lift_n);
        if inputs.form.is_some() {
            let Some(Panel::Ok(f)) = &e.model_form else {
                panic!("{what}: {:?}", e.model_form)
            };
            assert_same(&json!(f), &structure["model_form"], &what);
        }
        // A point of each lift curve is the `aero` command at that speed or pitch.
        let Some(Panel::Ok(curves)) = &e.curves else {
            panic!("{what}: {:?}", e.curves)
        };
        let k = curves.speed.values.len() / 3;
        // The aero command with its `--speed` (if any) replaced by the curve's value.
        let mut words: Vec<String> = vec![];
        let mut it = e.commands.aero.split(' ');
        while let Some(w) = it.next() {
            if w == "--speed" {
                it.next();
            } else {
                words.push(w.to_string());
            }
        }
        let at_speed = native(&format!(
            "{} --speed {}",
            words.join(" "),
            curves.speed.values[k]
        ));
        assert_same(
            &json!(curves.speed.points[k].lift_n),
            &at_speed["results"][0]["lift_n"],
            &format!("{what}: the speed curve at {}", curves.speed.values[k]),
        );
        let response = native(&e.commands.frequency_response);
        let Panel::Ok(r) = &e.response else {
            panic!("{what}: {:?}", e.response)
        };
        let rows = response["results"].as_array().unwrap();
        assert_eq!(rows.len(), r.frequencies_hz.len(), "{what}");
        for ((row, f), branches) in rows.iter().zip(&r.frequencies_hz).zip(&r.branches) {
            assert_same(&json!(f), &row["frequency_hz"], &what);
            let cli: Vec<(Value, Value)> = row["branches"]
                .as_array()
                .unwrap()
                .iter()
                .map(|b| (b["amplitude_m"].clone(), b["stable"].clone()))
                .collect();
            let mine: Vec<(Value, Value)> = branches
                .iter()
                .map(|b| (json!(b.amplitude_m), json!(b.stable)))
                .collect();
            assert_eq!(mine, cli, "{what} at {f} Hz");
        }
    }
}

#[test]
fn unchanged_values_print_no_option_and_the_damping_follows_the_command_line() {
    let data = data();
    let e = explore(&data, &start(&data, "paper", 90.0)).unwrap();
    assert_eq!(
        e.commands.structure,
        "piezowing structure --variant paper --voltage 90"
    );
    assert_eq!(e.model.damping_kind, "calibrated");
    let mut changed = start(&data, "paper", 90.0);
    changed.piezo_length_m = Some(0.012);
    let e = explore(&data, &changed).unwrap();
    assert!(
        e.commands
            .structure
            .contains("--set structure.piezo.length=0.012 --keep-damping"),
        "{}",
        e.commands.structure
    );
    assert_eq!(e.model.damping_kind, "kept_from_calibration");
    changed.damping_ratio = Some(0.03);
    let e = explore(&data, &changed).unwrap();
    assert!(e.commands.structure.contains("--damping-ratio 0.03"));
    assert_eq!(e.model.damping_kind, "given");
    let mut pitch = start(&data, "consistent", 90.0);
    pitch.theta_a_deg = Some(-2.5);
    let e = explore(&data, &pitch).unwrap();
    assert!(
        e.commands.aero.ends_with("--theta-a-deg=-2.5"),
        "{}",
        e.commands.aero
    );
    assert_eq!(e.model.damping_kind, "assumed");
}

#[test]
fn the_data_survive_json_exactly() {
    let data = data();
    let text = serde_json::to_string_pretty(&data).unwrap();
    assert_eq!(read_data(&text).unwrap(), data);
    let mut other = data.clone();
    other.schema_version += 1;
    let e = read_data(&serde_json::to_string(&other).unwrap()).unwrap_err();
    assert!(e.to_string().contains("schema_version"), "{e}");
    assert_eq!(e.kind(), ErrorKind::Input);
}

#[test]
fn bad_inputs_are_messages_and_extreme_ones_do_not_panic() {
    let data = data();
    let base = start(&data, "consistent", 90.0);
    type Edit = fn(&mut Inputs);
    let refused: Vec<(&str, Edit)> = vec![
        ("--voltage", |i| i.voltage_v = Some(-1.0)),
        ("voltage", |i| i.voltage_v = None),
        ("drive.frequency", |i| i.drive_hz = Some(0.0)),
        ("structure.piezo.length", |i| i.piezo_length_m = Some(0.05)),
        ("structure.piezo.length", |i| i.piezo_length_m = Some(-0.01)),
        ("structure.substrate.thickness", |i| {
            i.substrate_thickness_m = Some(2.0)
        }),
        ("--damping-ratio", |i| i.damping_ratio = Some(1.0)),
        ("--theta-a-deg", |i| i.theta_a_deg = Some(80.0)),
        ("--speed", |i| i.flight_speed_m_s = Some(0.0)),
        ("configuration", |i| i.configuration = "mine".into()),
        ("structure.piezo.thickness", |i| {
            i.piezo_thickness_m = Some(0.0)
        }),
        ("structure.piezo.actuation.d31", |i| i.d31_m_v = Some(1.0)),
        ("structure.substrate.length", |i| {
            i.wing_length_m = Some(-0.04)
        }),
        ("chord", |i| i.chord_m = None),
        ("--model", |i| i.form = Some("fourier".into())),
        ("span_model", |i| {
            i.aero_options
                .insert("span_model".into(), "nonsense".into());
        }),
    ];
    for (key, edit) in refused {
        let mut i = base.clone();
        edit(&mut i);
        let e = explore(&data, &i).unwrap_err();
        assert!(e.to_string().contains(key), "{key}: {e}");
        assert_eq!(e.kind(), ErrorKind::Input, "{key}: {e}");
    }
    // Accepted by the rules, however odd: each is a result or a panel's message.
    let extreme: Vec<Edit> = vec![
        |i| i.voltage_v = Some(1e-9),
        |i| i.voltage_v = Some(1e6),
        |i| i.drive_hz = Some(1e-3),
        |i| i.drive_hz = Some(1e7),
        |i| i.piezo_length_m = Some(1e-9),
        |i| i.piezo_length_m = Some(0.04),
        |i| i.substrate_thickness_m = Some(1e-9),
        |i| i.substrate_thickness_m = Some(1.0),
        |i| i.damping_ratio = Some(0.0),
        |i| i.damping_ratio = Some(0.999),
        |i| i.flight_speed_m_s = Some(1e-9),
        |i| i.flight_speed_m_s = Some(1e6),
        |i| i.theta_a_deg = Some(57.29),
    ];
    for name in ["paper", "consistent"] {
        for (n, edit) in extreme.iter().enumerate() {
            let mut i = start(&data, name, 90.0);
            edit(&mut i);
            let outcome = catch_unwind(AssertUnwindSafe(|| explore(&data, &i)));
            assert!(outcome.is_ok(), "{name}, extreme input {n} panicked: {i:?}");
        }
    }
    let mut zero = start(&data, "paper", 90.0);
    zero.damping_ratio = Some(0.0);
    let e = explore(&data, &zero).unwrap();
    assert!(matches!(e.structure, Panel::Error(_)) && matches!(e.response, Panel::Error(_)));
}

/// Call an export with `text` and read its reply.
fn call(export: unsafe extern "C" fn(*const u8, usize) -> u32, text: &str) -> (u32, Value) {
    let bytes = text.as_bytes();
    let ptr = piezowing_alloc(bytes.len());
    // SAFETY: `ptr` has room for `bytes.len()` bytes; the export reads them, then they are freed.
    let status = unsafe {
        std::ptr::copy_nonoverlapping(bytes.as_ptr(), ptr, bytes.len());
        let status = export(ptr, bytes.len());
        piezowing_free(ptr, bytes.len());
        status
    };
    // SAFETY: the reply stays valid until the next call on this thread.
    let reply = unsafe { std::slice::from_raw_parts(piezowing_reply_ptr(), piezowing_reply_len()) };
    (status, serde_json::from_slice(reply).unwrap())
}

#[test]
fn the_exports_answer_in_json_and_refuse_garbage() {
    let data = data();
    let (status, reply) = call(piezowing_explore, "{}");
    assert_eq!(status, 1);
    assert!(
        reply["error"]["message"]
            .as_str()
            .unwrap()
            .contains("no explorer data"),
        "{reply}"
    );
    assert_eq!(reply["error"]["kind"], "input", "{reply}");
    let (status, reply) = call(piezowing_load, "not json");
    assert_eq!(status, 1, "{reply}");
    let (status, reply) = call(piezowing_load, &serde_json::to_string(&data).unwrap());
    assert_eq!((status, reply), (0, json!({"ok": ["paper", "consistent"]})));
    let (status, reply) = call(piezowing_explore, "{\"configuration\": 3}");
    assert_eq!(status, 1);
    assert!(
        reply["error"]["message"]
            .as_str()
            .unwrap()
            .starts_with("inputs"),
        "{reply}"
    );
    assert_eq!(reply["error"]["kind"], "input", "{reply}");
    let (status, reply) = curves();
    assert_eq!(status, 1, "no curves after a refused request: {reply}");
    assert_eq!(reply["error"]["kind"], "input", "{reply}");
    // The point first, then its curves: together the one-call redraw.
    let inputs = start(&data, "consistent", 90.0);
    let text = json!(inputs);
    let (status, reply) = call(piezowing_explore, &text.to_string());
    assert_eq!(status, 0, "{reply}");
    let mut direct = explore(&data, &inputs).unwrap();
    let drawn_after = direct.curves.take();
    assert_eq!(reply["ok"], json!(direct));
    assert!(
        reply["ok"].get("curves").is_none(),
        "the point comes without its curves"
    );
    let (status, reply) = curves();
    assert_eq!(status, 0, "{reply}");
    assert_eq!(Some(reply), drawn_after.map(|c| json!(c)));
    // SAFETY: a null pointer is refused before it is read.
    assert_eq!(unsafe { piezowing_explore(std::ptr::null(), 0) }, 1);
}

/// The lift curves of the last redraw, and its reply.
fn curves() -> (u32, Value) {
    let status = piezowing_curves();
    // SAFETY: the reply stays valid until the next call on this thread.
    let reply = unsafe { std::slice::from_raw_parts(piezowing_reply_ptr(), piezowing_reply_len()) };
    (status, serde_json::from_slice(reply).unwrap())
}
