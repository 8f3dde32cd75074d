//! Every key a `--set` may change in a wing file, with its current value, its unit and the
//! rule it is checked by (`piezowing params --keys`).

use serde::Serialize;

use piezowing_model::error::Result;

use crate::api::{load, Inputs};
use crate::inputs::overrides::parse_table_with;
use crate::inputs::quantity::{envelope, key_under, show, Rule};

/// The named rule of each numeric key (a `*` matches one part of the key). The checker of the
/// case file applies the same rules; a test sets every key of this table outside its rule.
pub const KEY_RULES: [(&str, &Rule); 22] = [
    ("structure.*.youngs_modulus", &envelope::YOUNGS_MODULUS),
    ("structure.*.length", &envelope::LENGTH),
    ("structure.*.width", &envelope::LENGTH),
    ("structure.*.thickness", &envelope::THICKNESS),
    ("structure.*.density", &envelope::DENSITY),
    ("structure.*.poissons_ratio", &envelope::POISSON),
    ("structure.*.quoted_mass", &envelope::MASS),
    ("structure.piezo.start", &envelope::START),
    ("structure.piezo.actuation.d31", &envelope::D31),
    ("structure.piezo.actuation.h31", &envelope::H31),
    (
        "structure.piezo.actuation.permittivity",
        &envelope::PERMITTIVITY,
    ),
    ("structure.piezo.coercive_field", &envelope::COERCIVE_FIELD),
    ("drive.frequency", &envelope::FREQUENCY),
    ("drive.frequency_ratio", &envelope::FREQUENCY_RATIO),
    ("drive.voltages", &envelope::VOLTAGE),
    ("variants.*.damping.ratio", &envelope::DAMPING_RATIO),
    ("aero.operating.flight_speed", &envelope::FLIGHT_SPEED),
    ("aero.operating.speed_sweep_*", &envelope::FLIGHT_SPEED),
    ("aero.operating.theta_a", &envelope::ANGLE),
    ("aero.operating.theta_a_*", &envelope::ANGLE),
    ("aero.constants.air_density_kg_m3", &envelope::AIR_DENSITY),
    (
        "aero.constants.air_kinematic_viscosity_m2_s",
        &envelope::KINEMATIC_VISCOSITY,
    ),
];

/// The rules of the keys that are counts or numerical settings, in words (their checker
/// uses the same constants); looked up before [`KEY_RULES`], whose patterns would match some
/// of them (`speed_sweep_points` is a count, not a speed).
pub fn setting_rule(key: &str) -> Option<String> {
    use crate::inputs::aero::{MAX_PHASE_POINTS, MAX_SWEEP_POINTS};
    use crate::inputs::case::{
        ABSOLUTE_TOLERANCE, MAX_CYCLES, RELATIVE_TOLERANCE, SAMPLES_PER_CYCLE, STEADY_TOLERANCE,
    };
    use piezowing_model::aero::options::MAX_STRIPS;
    let count =
        |(lo, hi, why): (usize, usize, &str)| format!("a whole number in [{lo}, {hi}] ({why})");
    let open = |(lo, hi): (f64, f64), why: &str| format!("in ({}, {}) ({why})", show(lo), show(hi));
    Some(match key {
        "aero.operating.speed_sweep_points" | "aero.operating.theta_a_sweep_points" => {
            count((3, MAX_SWEEP_POINTS, "points of a sweep"))
        }
        "aero.operating.phase_points" => {
            count((8, MAX_PHASE_POINTS, "phase points of a cycle average"))
        }
        "aero.search.phase_points" => count((
            8,
            MAX_PHASE_POINTS,
            "phase points of the search's cycle averages",
        )),
        "aero.span.strips" | "aero.search.strips" => {
            count((1, MAX_STRIPS, "strips of the span integral"))
        }
        "aero.search.sweep_coarsening" => count((
            1,
            100,
            "the search's sweeps have 1/coarsening of the points",
        )),
        "aero.span.section_fraction" => {
            "in (0, 1] (a position along the span over the length)".into()
        }
        "integration.relative_tolerance" => {
            open(RELATIVE_TOLERANCE, "relative tolerance of the integrator")
        }
        "integration.absolute_tolerance" => open(
            ABSOLUTE_TOLERANCE,
            "times the static deflection |k4| V / omega^2",
        ),
        "integration.steady_tolerance" => open(
            STEADY_TOLERANCE,
            "cycle-to-cycle change that counts as steady",
        ),
        "integration.max_cycles" => count(MAX_CYCLES),
        "integration.samples_per_cycle" => count(SAMPLES_PER_CYCLE),
        _ => return None,
    })
}

/// The rule of `key` in words: its setting rule, else its named rule.
fn rule_in_words(key: &str) -> Option<String> {
    setting_rule(key).or_else(|| rule_of(key).map(rule_text))
}

/// One settable key.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KeyInfo {
    /// The dotted key a `--set KEY=VALUE` takes.
    pub key: String,
    /// Its current value, as TOML.
    pub value: String,
    pub unit: Option<String>,
    /// The rule its value must meet, where it has a named one.
    pub rule: Option<String>,
}

/// The keys of the inputs' wing file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KeysAnswer {
    pub file: String,
    pub keys: Vec<KeyInfo>,
}

fn matches(pattern: &str, key: &str) -> bool {
    let p: Vec<&str> = pattern.split('.').collect();
    let k: Vec<&str> = key.split('.').collect();
    p.len() == k.len()
        && p.iter().zip(&k).all(|(p, k)| {
            *p == "*"
                || p == k
                || p.strip_suffix('*')
                    .is_some_and(|stem| k.starts_with(stem) && stem.ends_with('_'))
        })
}

/// The named rule of `key`, if it has one.
pub fn rule_of(key: &str) -> Option<&'static Rule> {
    KEY_RULES
        .iter()
        .find(|(pattern, _)| matches(pattern, key))
        .map(|(_, r)| *r)
}

/// A rule in words.
pub fn rule_text(r: &Rule) -> String {
    format!(
        "{}{}, {}] {} ({}); plausible [{}, {}]",
        if r.min_exclusive { "(" } else { "[" },
        show(r.min),
        show(r.max),
        r.unit,
        r.reason,
        show(r.plausible.0),
        show(r.plausible.1)
    )
}

fn walk(prefix: &str, table: &toml::Table, out: &mut Vec<KeyInfo>) {
    for (name, value) in table {
        let key = if prefix.is_empty() {
            name.clone()
        } else {
            format!("{prefix}.{name}")
        };
        match value {
            toml::Value::Table(t) if t.contains_key("value") || t.contains_key("values") => {
                let v = t.get("value").or_else(|| t.get("values"));
                out.push(KeyInfo {
                    value: v.map(|v| v.to_string()).unwrap_or_default(),
                    unit: t.get("unit").and_then(|u| u.as_str()).map(str::to_string),
                    rule: rule_in_words(&key),
                    key,
                });
            }
            toml::Value::Table(t) => walk(&key, t, out),
            other => out.push(KeyInfo {
                value: other.to_string(),
                unit: None,
                rule: rule_in_words(&key),
                key,
            }),
        }
    }
}

/// Every settable key of the wing file (after the run's changes), in the file's order of
/// tables, sources and descriptions left out.
pub fn keys(inputs: &Inputs) -> Result<KeysAnswer> {
    let loaded = load(inputs)?;
    let (_, table) = parse_table_with(&loaded.text, &inputs.overrides)?;
    let mut all = vec![];
    walk("", &table, &mut all);
    all.retain(|k| {
        !(k.key == "title"
            || key_under(&k.key, "aero.sources")
            || k.key.ends_with(".description")
            || k.key.ends_with(".source"))
    });
    Ok(KeysAnswer {
        file: loaded.case.file,
        keys: all,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patterns_match_whole_parts() {
        assert!(matches("structure.*.length", "structure.piezo.length"));
        assert!(!matches(
            "structure.*.length",
            "structure.piezo.length.value"
        ));
        assert!(matches(
            "aero.operating.theta_a_*",
            "aero.operating.theta_a_sweep_to"
        ));
        assert!(!matches(
            "aero.operating.theta_a_*",
            "aero.operating.theta_a"
        ));
        assert_eq!(
            rule_of("variants.paper.damping.ratio"),
            Some(&envelope::DAMPING_RATIO)
        );
        assert!(rule_of("integration.max_cycles").is_none());
        assert!(setting_rule("integration.max_cycles").is_some_and(|r| r.contains("[10, 100000]")));
        assert!(setting_rule("aero.operating.speed_sweep_points")
            .is_some_and(|r| r.contains("[3, 2001]")));
    }
}
