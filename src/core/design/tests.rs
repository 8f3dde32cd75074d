//! Tests of the design search: the design file's rules, the margins, the bounds and field
//! limit of every answer, the design file's round trip, and the search on the paper's file.

use std::time::Instant;

use super::bounds::load_bounds;
use super::candidate::{DesignParams, Problem};
use crate::inputs::case::{load_case, Case};
use crate::inputs::source::{embedded, SourceText};
use crate::inputs::targets::PaperTargets;
use piezowing_model::structure::steady::steady_result;

fn targets() -> PaperTargets {
    PaperTargets::load(&embedded("paper_targets.toml").unwrap()).unwrap()
}

fn case() -> Case {
    load_case(&embedded("wing.toml").unwrap(), &[]).unwrap()
}

fn design_text() -> SourceText {
    embedded(super::DESIGN_FILE).unwrap()
}

use piezowing_model::error::{Error, ErrorKind};
use piezowing_model::structure::mms;

use super::bounds::DesignBounds;
use super::candidate::single_valued_margin;
use super::file::design_file_text;
use super::rows::design_rows;
use super::search::{multi_start, Goal};

fn bounds() -> DesignBounds {
    load_bounds(&design_text(), &targets()).unwrap()
}

/// The design file with one replacement.
fn edited(from: &str, to: &str) -> SourceText {
    let t = design_text();
    assert!(t.text.contains(from), "{from}");
    SourceText {
        name: "bad_design.toml".into(),
        text: t.text.replacen(from, to, 1),
    }
}

#[test]
fn design_file_reads_its_target_from_the_paper_targets() {
    let b = bounds();
    let t = targets();
    let quoted = t
        .get(crate::quantities::Quantity::parse("flap_angle_90V").unwrap())
        .unwrap();
    assert_eq!(b.target.flap_angle_deg, quoted.value);
    assert_eq!(
        b.field_limit.limit_v_m(),
        b.field_limit.fraction * b.field_limit.coercive_field_v_m
    );
    assert_eq!(b.configuration, "consistent");
    assert!(!b.free().is_empty());
}

/// One bad value per rule: exit 2, naming the file, the key and the rule.
#[test]
fn bad_design_files_name_file_key_and_rule() {
    let cases: &[(&str, &str, &str, &str)] = &[
        ("configuration = \"consistent\"", "configuration = \"\"", "configuration", "must name"),
        ("key = \"flap_angle_90V\"", "key = \"tip_amplitude_90V\"", "target.key", "flap_angle_<N>V"),
        ("key = \"flap_angle_90V\"", "key = \"flap_angle_60V\"", "target.key", "is not in"),
        ("source = \"the paper's headline flapping angle (Section 4, on Fig. 10, and Conclusions), reached here at the wing file's drive frequency and at most the voltage bound below\"", "source = \"\"", "target.source", "needs a source"),
        ("tolerance = { value = 0.01", "tolerance = { value = 0.0", "target.tolerance", "must be finite"),
        ("peak_tolerance = { value = 0.02, unit = \"1\"", "peak_tolerance = { value = 0.02, unit = \"%\"", "target.peak_tolerance.unit", "must be \"1\""),
        ("patch_length = { min = 2e-3, max = 20e-3, unit = \"m\"", "patch_length = { min = 2e-3, max = 20e-3, unit = \"mm\"", "bounds.patch_length.unit", "must be \"m\""),
        ("source = \"assumed: from a 2 mm strip to half the 40 mm wing; commercial PZT-5H plates are cut to any length in this range\"", "source = \" \"", "bounds.patch_length.source", "needs a source"),
        ("piezo_thickness = { min = 100e-6", "piezo_thickness = { min = -1e-6", "bounds.piezo_thickness.min", "must be finite"),
        ("substrate_thickness = { min = 25e-6, max = 250e-6", "substrate_thickness = { min = 25e-6, max = 2.0", "bounds.substrate_thickness.max", "must be finite"),
        ("voltage = { min = 10.0, max = 120.0", "voltage = { min = 130.0, max = 120.0", "bounds.voltage.max", "must be >="),
        ("patch_length = { min = 2e-3, max = 20e-3", "patch_length = { min = 2e-3, max = 45e-3", "bounds.patch_length.max", "must fit"),
        ("coercive_field = { value = 0.80e6, unit = \"V/m\"", "coercive_field = { value = 0.80, unit = \"V/um\"", "field_limit.coercive_field.unit", "must be \"V/m\""),
        ("coercive_field = { value = 0.80e6", "coercive_field = { value = 0.0", "field_limit.coercive_field", "must be finite"),
        ("fraction = { value = 0.5", "fraction = { value = 1.5", "field_limit.fraction", "coercive field"),
        ("kind = \"case_wing\"\nsource = \"issue 17", "kind = \"fixed\"\nmass = { value = -1.0, unit = \"kg\", source = \"s\" }\n#", "mass_budget.mass", "must be finite"),
        ("kind = \"case_wing\"\nsource = \"issue 17: the mass of the paper's wing and actuator (Table 2, computed from the wing file)\"", "kind = \"case_wing\"\nsource = \"\"", "mass_budget.source", "needs a source"),
        ("grid_points = 6", "grid_points = 1", "search.grid_points", "must be in [2,"),
        ("starts = 8", "starts = 0", "search.starts", "must be in [1,"),
        ("max_evaluations = 600", "max_evaluations = 5", "search.max_evaluations", "must be in [10,"),
        ("agreement = { value = 0.01", "agreement = { value = 2.0", "search.agreement", "must be finite"),
        ("tradeoff_fractions = [0.25,", "tradeoff_fractions = [1.25,", "search.tradeoff_fractions", "in (0, 1]"),
        ("tradeoff_fractions = [0.25, 0.375", "tradeoff_fractions = [0.25, 0.2", "search.tradeoff_fractions", "strictly ascending"),
        ("[search]", "unknown = 1\n[search]", "", ""),
        ("fraction = { value = 0.5", "fraction = { value = 0.01", "bounds.voltage.min", "no design lies within both"),
    ];
    for (from, to, key, rule) in cases {
        let e = load_bounds(&edited(from, to), &targets()).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::Input, "{e}");
        assert_eq!(e.kind().exit_code(), 2);
        let text = e.to_string();
        assert!(text.contains("bad_design.toml"), "{text}");
        match &e {
            Error::InvalidParameter {
                key: k, rule: r, ..
            } => {
                assert!(!key.is_empty(), "expected a parse error, got {text}");
                assert_eq!(k, key, "{text}");
                assert!(r.contains(rule), "{text}");
            }
            Error::Unreadable { .. } => {
                assert!(key.is_empty(), "expected {key}, got {text}");
            }
            other => panic!("{other}"),
        }
    }
}

/// The single-valued margin is ≥ 0 exactly where Eq. (13) has one solution.
#[test]
fn single_valued_margin_counts_the_solutions() {
    use piezowing_model::structure::galerkin::GalerkinCoefficients;
    use piezowing_model::structure::options::MmsEquation;
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut one, mut three) = (0, 0);
    for _ in 0..2000 {
        let w = 100.0;
        let c = GalerkinCoefficients {
            modal_mass_kg: 1.0,
            modal_stiffness_n_m: w * w,
            omega_rad_s: w,
            k1: 0.0,
            k2: (next() - 0.3) * 2e5,
            k3: 0.0,
            k4: -1.0,
        };
        let drive = w * (0.8 + 0.4 * next());
        let eq = mms::response_equation(
            &c,
            0.5 + 4.0 * next(),
            200.0 * next(),
            drive,
            MmsEquation::Derived,
        );
        let n = mms::branches(&eq).len();
        let m = single_valued_margin(&eq);
        if m.abs() < 1e-9 {
            continue;
        }
        assert_eq!(m >= 0.0, n == 1, "margin {m}, {n} solutions, {eq:?}");
        if n == 1 {
            one += 1
        } else {
            three += 1
        }
    }
    assert!(one > 100 && three > 100, "{one} {three}");
}

/// Over random bounds (sub-intervals of the file's), every answer of the search lies within
/// its bounds and below its field limit.
#[test]
fn the_search_never_leaves_its_bounds_or_field_limit() {
    let case = case();
    let base = bounds();
    let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut tested = 0;
    for _ in 0..10 {
        let mut b = base.clone();
        for bound in b.bounds.iter_mut() {
            if bound.is_fixed() {
                continue;
            }
            let (lo, hi) = (bound.min, bound.max);
            let x = lo + (hi - lo) * next();
            let y = lo + (hi - lo) * next();
            (bound.min, bound.max) = (x.min(y), x.max(y));
        }
        b.field_limit.fraction = 0.5 + 0.5 * next();
        b.search.grid_points = 2;
        b.search.starts = 2;
        b.search.max_evaluations = 60;
        let Ok(problem) = Problem::new(&case, &b) else {
            // Bounds whose lowest voltage over the thickest PZT exceeds the field limit are
            // refused (a rule of the file).
            continue;
        };
        tested += 1;
        for goal in [Goal::LightestMeetingTarget, Goal::LargestAngle] {
            let (_, _, runs) = multi_start(&problem, goal, &|_| {}).unwrap();
            for r in &runs {
                assert!(r.found.within(&b), "{:?} outside {:?}", r.found, b.bounds);
                assert!(
                    r.found.drive_field_v_m() <= b.field_limit.limit_v_m(),
                    "{:?}: field {} > {}",
                    r.found,
                    r.found.drive_field_v_m(),
                    b.field_limit.limit_v_m()
                );
            }
        }
    }
    assert!(
        tested >= 4,
        "only {tested} random bounds admit the field limit"
    );
}

/// The design's parameter file reads back as a case whose model gives the same angle.
#[test]
fn the_design_file_reads_back_with_the_same_angle() {
    let case = case();
    let b = bounds();
    let problem = Problem::new(&case, &b).unwrap();
    let p = DesignParams {
        patch_length_m: 7e-3,
        piezo_thickness_m: 310e-6,
        substrate_thickness_m: 120e-6,
        voltage_v: 100.0,
        ..DesignParams::of_beam(&case.beam, 100.0)
    };
    let text = design_file_text(&embedded("wing.toml").unwrap(), &p, "design.toml").unwrap();
    assert!(text.contains("design: piezowing design"), "{text}");
    let back = load_case(
        &SourceText {
            name: "wing_design.toml".into(),
            text,
        },
        &[],
    )
    .unwrap();
    assert!(back.warnings.is_empty(), "{:?}", back.warnings);
    assert_eq!(back.drive.voltages_v, vec![p.voltage_v]);
    let read = DesignParams::of_beam(&back.beam, p.voltage_v);
    assert_eq!(read, p);
    let resolved = crate::resolve::resolve_variant(&back, "consistent", &targets()).unwrap();
    let again = resolved.steady(p.voltage_v).unwrap();
    let direct = steady_result(&problem.model(&p).unwrap(), p.voltage_v).unwrap();
    assert_eq!(again.flapping_angle_deg, direct.flapping_angle_deg);
    assert_eq!(again.tip_amplitude_m, direct.tip_amplitude_m);
}

/// The search on the paper's file (issue 17's acceptance): a design whose response peaks
/// within the tolerance of the drive, meets the target within every bound, the field limit
/// and the mass budget with every check passing, confirmed by the exact wing; or an error
/// that names what binds. Both are results; its rows follow either way.
#[test]
fn design_of_the_paper_wing() {
    let case = case();
    let b = bounds();
    let t = Instant::now();
    let found = super::search_design(&case, &b, &|_| {}).unwrap();
    eprintln!("design in {:.1} s: {found:#?}", t.elapsed().as_secs_f64());
    let outcome = found.clone().into_result();
    match &outcome {
        Ok(r) => {
            assert!(r.validity.ok, "{}", r.validity.summary());
            assert!(r.params.within(&b));
            assert!(r.drive_field_v_m <= r.field_limit_v_m);
            assert!(r.params.voltage_v <= b.bound(super::Variable::Voltage).max);
            assert!(r.mass_kg <= r.mass_budget_kg);
            assert!((r.response_peak_hz / r.drive_hz - 1.0).abs() <= b.target.peak_tolerance);
            assert!((r.flap_angle_deg / r.target_flap_angle_deg - 1.0).abs() <= b.target.tolerance);
            let e = r.exact.as_ref().expect("the exact wing's confirmation");
            assert!(e.confirmed, "{e:?}");
            let s = r.search.as_ref().unwrap();
            assert!(s.starts_agreeing >= 1 && s.starts_agreeing <= s.starts);
            // Evaluated again as given, the design gives the same numbers.
            let again =
                super::evaluate_design(&case, &b, &r.params, super::Verification::SingleMode)
                    .unwrap();
            assert_eq!(again.flap_angle_deg, r.flap_angle_deg);
            assert_eq!(again.response_peak_hz, r.response_peak_hz);
        }
        Err(Error::NoDesign { binding, .. }) => assert!(!binding.is_empty()),
        Err(e) => panic!("{e}"),
    }
    let rows = design_rows(&found, "consistent");
    let keys: Vec<String> = rows.iter().map(|r| r.quantity.key()).collect();
    let expected: &[&str] = if outcome.is_ok() {
        &[
            "design_flap_angle_deg",
            "design_voltage_v",
            "design_drive_field_v_per_um",
            "design_field_limit_v_per_um",
            "design_f1_hz",
            "design_drive_frequency_hz",
            "design_mass_g",
            "design_mass_budget_g",
            "design_flap_angle_exact_deg",
            "design_lift_6.2mps_g",
            "design_payload_6.2mps_g",
        ]
    } else {
        &["design_none", "design_best_flap_angle_deg"]
    };
    for k in expected {
        assert!(keys.iter().any(|x| x == k), "{k} missing from {keys:?}");
    }
}

/// No design within bounds that cannot reach the target: the rows name what binds.
#[test]
fn unreachable_target_is_a_result_naming_what_binds() {
    let case = case();
    let mut b = bounds();
    // A thin patch at a low voltage cannot move the wing 31 degrees.
    let v = super::Variable::Voltage.index();
    b.bounds[v].min = 10.0;
    b.bounds[v].max = 12.0;
    b.search.grid_points = 3;
    b.search.starts = 2;
    let found = super::search_design(&case, &b, &|_| {}).unwrap();
    let outcome = found.clone().into_result();
    let Err(Error::NoDesign {
        binding,
        best_flap_angle_deg,
        ..
    }) = &outcome
    else {
        panic!("{outcome:?}");
    };
    assert!(*best_flap_angle_deg < b.target.flap_angle_deg);
    assert!(!binding.is_empty());
    assert_eq!(outcome.as_ref().unwrap_err().kind().exit_code(), 1);
    let rows = design_rows(&found, "consistent");
    assert_eq!(rows[0].quantity.key(), "design_none");
    let failed: Vec<&str> = rows[0]
        .validity
        .as_ref()
        .unwrap()
        .failures()
        .map(|c| c.name)
        .collect();
    assert_eq!(failed.join(" "), *binding);
}

/// A target within reach (here a lower angle than the paper's) gives a design that passes
/// every check, with the exact wing's confirmation; its rows are the design's numbers.
#[test]
fn a_reachable_target_gives_a_checked_design() {
    let case = case();
    let mut b = bounds();
    b.target.flap_angle_deg = 8.0;
    let found = super::search_design(&case, &b, &|_| {}).unwrap();
    let super::DesignOutcome::Found(r) = &found else {
        panic!("{found:#?}");
    };
    assert!(r.validity.ok, "{}", r.validity.summary());
    assert!(r.params.within(&b));
    assert!(r.drive_field_v_m <= r.field_limit_v_m);
    assert!(r.mass_kg <= r.mass_budget_kg);
    assert!((r.response_peak_hz / r.drive_hz - 1.0).abs() <= b.target.peak_tolerance);
    assert!((r.flap_angle_deg / 8.0 - 1.0).abs() <= b.target.tolerance);
    assert!(r.exact.as_ref().is_some_and(|e| e.confirmed));
    let again =
        super::evaluate_design(&case, &b, &r.params, super::Verification::SingleMode).unwrap();
    assert_eq!(again.flap_angle_deg, r.flap_angle_deg);
    let keys: Vec<String> = design_rows(&found, "consistent")
        .iter()
        .map(|r| r.quantity.key())
        .collect();
    for k in [
        "design_flap_angle_deg",
        "design_voltage_v",
        "design_drive_field_v_per_um",
        "design_field_limit_v_per_um",
        "design_f1_hz",
        "design_drive_frequency_hz",
        "design_mass_g",
        "design_mass_budget_g",
        "design_flap_angle_exact_deg",
        "design_lift_6.2mps_g",
        "design_payload_6.2mps_g",
    ] {
        assert!(keys.iter().any(|x| x == k), "{k} missing from {keys:?}");
    }
}
