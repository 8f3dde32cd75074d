//! Regression safety: insta snapshots of the numeric results (top-level `snapshots/`), and a
//! test that a 1% change of any physical parameter, and any other value of any option, changes
//! the pinned digest.
//!
//! Numbers are pinned at `SIG` significant digits: a last-bit change of libm does not break
//! them, a model change does. Review a deliberate change with `cargo insta review`.

mod common;

use std::fmt::Write as _;

use piezowing_core::context::{wing_aerodynamics, Context, CONFIGURATIONS};
use piezowing_core::inputs::case::load_case;
use piezowing_core::inputs::overrides::parse_table;
use piezowing_core::resolve::resolve_variant;
use piezowing_model::aero::options::AeroOptions;
use piezowing_model::choice::Choice;
use piezowing_model::structure::options::StructuralOptions;
use piezowing_replication::figures::{self, Product};
use piezowing_replication::io::table::ColumnData;
use piezowing_replication::report::assumptions::quantities;
use piezowing_replication::report::{compute, configuration_mismatches};

const SIG: usize = 6;

fn sig(x: f64) -> String {
    format!("{:.*e}", SIG - 1, x)
}

fn settings() -> insta::Settings {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    s.set_prepend_module_to_snapshot(false);
    s
}

/// The light digest: natural frequencies, Galerkin coefficients, damping, tip amplitudes and
/// flapping angles of both wing configurations, lift and thrust at the operating point, and
/// the microcantilever's steady amplitudes. Fast enough to recompute for every perturbation.
fn digest(wing_overrides: &[String], micro_overrides: &[String]) -> Result<String, String> {
    let source = common::source();
    let e = |e: piezowing_model::Error| e.to_string();
    let case = load_case(&source.read("wing.toml").map_err(e)?, wing_overrides).map_err(e)?;
    let targets = common::targets();
    let aero = case.aero().map_err(e)?;
    let op = aero.operating;
    let mut s = String::new();
    for name in CONFIGURATIONS {
        let v = resolve_variant(&case, name, &targets).map_err(e)?;
        let c = v.model.coefficients;
        let _ = writeln!(
            s,
            "{name}: f1_hz={} M={} K={} k1={} k2={} k3={} k4={} zeta={} drive_hz={}",
            sig(c.frequency_hz()),
            sig(c.modal_mass_kg),
            sig(c.modal_stiffness_n_m),
            sig(c.k1),
            sig(c.k2),
            sig(c.k3),
            sig(c.k4),
            sig(v.model.damping_ratio),
            sig(v.model.drive_hz())
        );
        let wa = wing_aerodynamics(
            &case,
            &v,
            aero.variant(name, &case.file).map_err(e)?.options,
        )
        .map_err(e)?;
        for &volt in &case.drive.voltages_v {
            let a = v.model.amplitude(volt).map_err(e)?;
            let avg = |theta: f64| wa.average(a, op.flight_speed_m_s, theta).map_err(e);
            let at = avg(op.theta_a_rad)?;
            // At twice the stall angle every configuration stalls: the post-stall constants and
            // switch act there (within the sweeps the consistent wing does not stall: its
            // criterion angle is θa·AR/(2+AR) = 12° < 13° at the sweep's 15°).
            let _ = writeln!(
                s,
                "  {volt} V: tip_m={} mms_tip_m={} flap_deg={} lift_n={} thrust_n={} thrust_check_n={} lift_top_theta_n={} lift_stalled_n={}",
                sig(a),
                v.model.mms_amplitude(volt).map(sig).unwrap_or_else(|_| "none".into()),
                sig(v.model.flapping_angle_rad(a).to_degrees()),
                sig(at.mean_lift_n),
                sig(at.mean_thrust_n),
                sig(avg(op.theta_a_check_rad)?.mean_thrust_n),
                sig(avg(op.theta_a_sweep.to)?.mean_lift_n),
                sig(avg(2.0 * aero.constants.stall_angle_max_rad)?.mean_lift_n)
            );
            // The drive field against the coercive field (the check the coercive field feeds).
            for c in piezowing_model::structure::verdict::drive_checks(&v.model, volt) {
                let _ = writeln!(s, "    {}={}", c.name, sig(c.value));
            }
        }
    }
    // The post-stall variant of `paper` (the large plunge stalls): the post-stall constants act
    // there and nowhere in the two configurations at their operating points.
    let paper = resolve_variant(&case, "paper", &targets).map_err(e)?;
    let stalled = AeroOptions {
        separated_flow: true,
        ..aero.variant("paper", &case.file).map_err(e)?.options
    };
    let wa = piezowing_model::aero::flight::WingAerodynamics {
        // Fine phase sampling, so that a small move of the stall angle moves the stalled share.
        phase_points: 1 << 14,
        ..wing_aerodynamics(&case, &paper, stalled).map_err(e)?
    };
    let a = paper.model.amplitude(120.0).map_err(e)?;
    let r = wa
        .average(a, op.flight_speed_m_s, op.theta_a_rad)
        .map_err(e)?;
    let _ = writeln!(
        s,
        "paper, separated flow on, 120 V: lift_n={} thrust_n={}",
        sig(r.mean_lift_n),
        sig(r.mean_thrust_n)
    );
    let _ = writeln!(s, "pair_weight_g={}", sig(case.pair_weight_g()));
    let mc_case = load_case(
        &source.read("microcantilever.toml").map_err(e)?,
        micro_overrides,
    )
    .map_err(e)?;
    let mc = resolve_variant(&mc_case, "consistent", &targets).map_err(e)?;
    let _ = writeln!(
        s,
        "microcantilever: f1_hz={}",
        sig(mc.model.coefficients.frequency_hz())
    );
    for &volt in &mc_case.drive.voltages_v {
        let a = mc.model.amplitude(volt).map_err(e)?;
        let _ = writeln!(s, "  {volt} V: tip_m={}", sig(a));
    }
    Ok(s)
}

#[test]
fn digest_snapshot() {
    settings().bind(|| insta::assert_snapshot!("digest", digest(&[], &[]).unwrap()));
}

/// Every headline value (as computed), and the option searches' winners are the file's
/// `paper` configurations.
/// One line per value: key, configuration, value, unit, kind and verdict.
fn values_digest(values: &[piezowing_core::headline::HeadlineValue]) -> String {
    let mut s = String::new();
    for v in values {
        // The verdict is pinned with the number: a change of a limit or a check shows here.
        let verdict = match &v.validity {
            None => "not_checked".to_string(),
            Some(x) if x.ok => "holds".to_string(),
            Some(x) => x.failures().map(|c| c.name).collect::<Vec<_>>().join(" "),
        };
        let _ = writeln!(
            s,
            "{},{},{},{},{},{verdict}",
            v.quantity,
            v.config,
            v.value.map(sig).unwrap_or_else(|| "none".into()),
            v.quantity.unit(),
            v.kind.spelling()
        );
    }
    s
}

/// The numbers beyond the paper (continuation, N modes, the exact wing and its calibration),
/// with their verdicts.
#[test]
fn beyond_snapshot() {
    let ctx = common::context();
    let values: Vec<_> = ["paper", "consistent"]
        .iter()
        .flat_map(|name| piezowing_core::headline::beyond_values(&ctx, name).unwrap())
        .collect();
    assert!(values.len() > 20, "{}", values.len());
    settings().bind(|| insta::assert_snapshot!("beyond", values_digest(&values)));
}

#[test]
fn headline_snapshot() {
    let ctx = common::context();
    let report = compute(&ctx).unwrap();
    let s = values_digest(&report.values);
    let mismatches = configuration_mismatches(&report, &ctx).unwrap();
    assert!(
        mismatches.is_empty(),
        "the `paper` tables of wing.toml must equal the option searches' winners: {mismatches:?}"
    );
    settings().bind(|| insta::assert_snapshot!("headline", s));
}

/// A compact digest of each figure's data: first, middle and last row and column extrema.
#[test]
fn figure_data_snapshot() {
    let ctx: Context = common::context();
    let names: Vec<String> = figures::REGISTRY
        .iter()
        .map(|e| e.name.to_string())
        .filter(|n| n != "headline")
        .collect();
    let built = figures::build(&ctx, &names).unwrap();
    let mut s = String::new();
    for (_, products) in &built {
        for p in products {
            let Product::Figure(f) = p else { continue };
            let _ = writeln!(s, "{}:", f.name);
            for (name, col) in &f.table.columns {
                // An absent value (optional column) is digested as NaN.
                let v: Vec<f64> = match col {
                    ColumnData::Float(v) => v.clone(),
                    ColumnData::Optional(v) => v.iter().map(|x| x.unwrap_or(f64::NAN)).collect(),
                    ColumnData::Text(_) => continue,
                };
                let finite: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
                if finite.is_empty() {
                    continue;
                }
                let min = finite.iter().copied().fold(f64::INFINITY, f64::min);
                let max = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                // Round-off around a zero (e.g. the lift at θa = 0) is not pinned.
                let scale = min.abs().max(max.abs());
                let clean = |x: f64| if x.abs() <= 1e-12 * scale { 0.0 } else { x };
                let pick = |i: usize| v.get(i).map(|x| sig(clean(*x))).unwrap_or_default();
                let _ = writeln!(
                    s,
                    "  {name}: n={} first={} mid={} last={} min={} max={}",
                    v.len(),
                    pick(0),
                    pick(v.len() / 2),
                    pick(v.len() - 1),
                    sig(clean(min)),
                    sig(clean(max))
                );
            }
        }
    }
    settings().bind(|| insta::assert_snapshot!("figure_data", s));
}

/// Each physical parameter of both files, raised by 1%, must change the digest: every input
/// the model records is either used or marked `used = false` (and so listed in the book's
/// assumption register as unused).
#[test]
fn every_used_parameter_moves_the_digest() {
    let base = digest(&[], &[]).unwrap();
    let mut checked = 0;
    let mut unused = vec![];
    for file in ["wing.toml", "microcantilever.toml"] {
        let (_, table) = parse_table(&common::source().read(file).unwrap(), &[]).unwrap();
        let mut qs = vec![];
        quantities(&table, "", &mut qs);
        // The aero constants are plain numbers with their sources in [aero.sources].
        if let Some(c) = table
            .get("aero")
            .and_then(|a| a.get("constants"))
            .and_then(|c| c.as_table())
        {
            for (k, v) in c {
                if let Some(x) = v.as_float() {
                    let mut t = toml::Table::new();
                    t.insert("value".into(), toml::Value::Float(x));
                    qs.push((format!("aero.constants.{k}"), t));
                }
            }
        }
        for (key, q) in qs {
            // Sweep ranges and the section's position are presentation or sampling, covered
            // by the figure snapshot.
            if key.contains("sweep") || key.contains("aero.span") {
                continue;
            }
            if q.get("used").and_then(|v| v.as_bool()) == Some(false) {
                unused.push(key);
                continue;
            }
            let Some(value) = q.get("value").and_then(|v| v.as_float()) else {
                continue; // lists (voltages) are checked below
            };
            // A zero (the patch start, a flat plate's camber) moves by a nearby scale.
            let moved = if value == 0.0 {
                if key.ends_with("start") {
                    1e-4 * 0.04
                } else {
                    1e-3
                }
            } else {
                value * 1.01
            };
            // +1%, or −1% where +1% breaks a rule (a patch as wide as the wing).
            let run = |x: f64| {
                let set = vec![format!("{key}={x:e}")];
                if file == "wing.toml" {
                    digest(&set, &[])
                } else {
                    digest(&[], &set)
                }
            };
            let d = run(moved).or_else(|_| run(2.0 * value - moved));
            match d {
                Ok(d) => assert_ne!(d, base, "{file}: {key} +-1% leaves the digest unchanged"),
                Err(e) => panic!("{file}: {key} +-1% fails: {e}"),
            }
            checked += 1;
        }
    }
    assert!(checked >= 25, "only {checked} parameters checked");
    unused.sort();
    assert_eq!(
        unused,
        vec![
            "structure.piezo.poissons_ratio",
            "structure.piezo.poissons_ratio",
            "structure.substrate.poissons_ratio",
            "structure.substrate.poissons_ratio",
            "structure.tip_mass_width",
        ],
        "the unused parameters changed: update the files' `used = false` and the book"
    );
    for file in ["wing.toml", "microcantilever.toml"] {
        let case = load_case(&common::source().read(file).unwrap(), &[]).unwrap();
        let moved: Vec<String> = case
            .drive
            .voltages_v
            .iter()
            .map(|v| format!("{}", v * 1.01))
            .collect();
        let set = vec![format!("drive.voltages=[{}]", moved.join(","))];
        let d = if file == "wing.toml" {
            digest(&set, &[])
        } else {
            digest(&[], &set)
        }
        .unwrap();
        assert_ne!(d, base, "{file}: voltages +1% leave the digest unchanged");
    }
}

/// Every other value of every option of both wing configurations, structural and
/// aerodynamic, changes the digest: no option is silently ignored or overwritten (as the
/// post-stall switch once was).
#[test]
fn every_option_value_moves_the_digest() {
    let base = digest(&[], &[]).unwrap();
    let case = common::wing(&[]);
    let mut checked = 0;
    for name in CONFIGURATIONS {
        let o: StructuralOptions = case.variant(name).unwrap().options;
        for (field, spelling, _) in o.alternatives() {
            let value = if matches!(spelling, "true" | "false") {
                spelling.to_string()
            } else {
                format!("\"{spelling}\"")
            };
            let set = vec![format!("variants.{name}.options.{field}={value}")];
            if spelling == "auto" {
                // `auto` picks a method per voltage; it equals the configured one where that is
                // the method it picks everywhere (`consistent` at 41 Hz: time integration,
                // since multiple scales fails its ordering there). It must run.
                digest(&set, &[]).unwrap();
                checked += 1;
                continue;
            }
            match digest(&set, &[]) {
                Ok(d) => assert_ne!(
                    d, base,
                    "variants.{name}.options.{field} = {spelling} leaves the digest unchanged"
                ),
                // A reading under which the paper's calibration has no solution is an error,
                // which is a change too.
                Err(e) => assert!(
                    e.contains("calibration"),
                    "variants.{name}.options.{field} = {spelling}: {e}"
                ),
            }
            checked += 1;
        }
        let a: AeroOptions = case
            .aero()
            .unwrap()
            .variant(name, &case.file)
            .unwrap()
            .options;
        for (field, spelling, _) in a.alternatives() {
            let value = if matches!(spelling, "true" | "false") {
                spelling.to_string()
            } else {
                format!("\"{spelling}\"")
            };
            let set = vec![format!("aero.variants.{name}.options.{field}={value}")];
            let d = digest(&set, &[]).unwrap();
            assert_ne!(
                d, base,
                "aero.variants.{name}.options.{field} = {spelling} leaves the digest unchanged"
            );
            checked += 1;
        }
    }
    assert!(
        checked >= 2 * (8 + 6),
        "only {checked} option values checked"
    );
}
