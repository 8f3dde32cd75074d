//! The assumption register: every input that is assumed (its source says so) or taken from
//! DeLaurier rather than from the paper, moved by −10% and +10% (by an absolute step where the
//! baseline is zero), with the change of the headline numbers of both configurations; and
//! the values the paper gives that the model records but does not use.

use std::fmt::Write as _;

use rayon::prelude::*;

use piezowing_model::aero::flight::grams_force;
use piezowing_model::error::Result;

use super::format::{fmt_sig, markdown_table};
use piezowing_core::context::{Context, CONFIGURATIONS};
use piezowing_core::inputs::case::load_case;
use piezowing_core::inputs::overrides::parse_table;
use piezowing_core::resolve::resolve_variant;

/// Relative step of the register.
pub const RELATIVE_STEP: f64 = 0.10;

/// The absolute step for a zero baseline, by unit: 1 mm, 1°, 0.01.
fn absolute_step(unit: &str) -> Option<f64> {
    match unit {
        "m" => Some(1e-3),
        "rad" => Some(1f64.to_radians()),
        "1" => Some(0.01),
        _ => None,
    }
}

/// One input of the register.
#[derive(Debug, Clone, PartialEq)]
pub struct RegisterInput {
    pub file: &'static str,
    pub key: String,
    pub value: f64,
    pub unit: String,
    pub source: String,
}

/// Every `{ value, unit, source, used }` of a TOML table, with its dotted key.
pub fn quantities(table: &toml::Table, prefix: &str, out: &mut Vec<(String, toml::Table)>) {
    for (k, v) in table {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        if let toml::Value::Table(t) = v {
            if t.contains_key("source") && (t.contains_key("value") || t.contains_key("values")) {
                out.push((key, t.clone()));
            } else {
                quantities(t, &key, out);
            }
        }
    }
}

fn number(v: Option<&toml::Value>) -> Option<f64> {
    match v? {
        toml::Value::Float(x) => Some(*x),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// Whether a source marks an input the paper does not give: assumed (also "… (assumed: …)")
/// or taken from DeLaurier's model rather than from the paper.
fn is_assumed(source: &str) -> bool {
    let s = source.to_lowercase();
    s.starts_with("assumed") || s.starts_with("delaurier") || s.contains("(assumed")
}

/// An assumed input whose value is a list (the drive voltages): no single number to move.
#[derive(Debug, Clone, PartialEq)]
pub struct AssumedList {
    pub file: &'static str,
    pub key: String,
    pub values: Vec<f64>,
    pub unit: String,
    pub source: String,
}

/// The inputs of the register, the assumed lists and the recorded-but-unused values of one
/// file.
fn collect(
    file: &'static str,
    table: &toml::Table,
) -> (Vec<RegisterInput>, Vec<AssumedList>, Vec<String>) {
    let mut qs = vec![];
    quantities(table, "", &mut qs);
    let (mut inputs, mut lists, mut unused) = (vec![], vec![], vec![]);
    for (key, q) in qs {
        let source = q
            .get("source")
            .and_then(|v| v.as_str())
            .unwrap_or("")
            .to_string();
        if q.get("used").and_then(|v| v.as_bool()) == Some(false) {
            unused.push(format!("`{file}`: `{key}` ({source})"));
            continue;
        }
        if !is_assumed(&source) {
            continue;
        }
        let unit = q
            .get("unit")
            .and_then(|v| v.as_str())
            .unwrap_or("")
            .to_string();
        if let Some(values) = q.get("values").and_then(|v| v.as_array()) {
            lists.push(AssumedList {
                file,
                key,
                values: values.iter().filter_map(|v| number(Some(v))).collect(),
                unit,
                source,
            });
            continue;
        }
        let Some(value) = number(q.get("value")) else {
            continue;
        };
        inputs.push(RegisterInput {
            file,
            key,
            value,
            unit,
            source,
        });
    }
    if let Some(aero) = table.get("aero").and_then(|a| a.as_table()) {
        let consts = aero.get("constants").and_then(|c| c.as_table());
        if let Some(src) = aero.get("sources").and_then(|s| s.as_table()) {
            for (k, v) in src {
                let text = v.as_str().unwrap_or("");
                if !is_assumed(text) {
                    continue;
                }
                let Some(value) = number(consts.and_then(|c| c.get(k))) else {
                    continue;
                };
                inputs.push(RegisterInput {
                    file,
                    key: format!("aero.constants.{k}"),
                    value,
                    unit: if k.ends_with("_rad") {
                        "rad".into()
                    } else {
                        "SI".into()
                    },
                    source: text.to_string(),
                });
            }
        }
    }
    (inputs, lists, unused)
}

/// (tip at the highest voltage mm, lift g, thrust N) of each configuration under overrides of
/// the wing file.
fn headline_triplets(ctx: &Context, overrides: &[String]) -> Result<Vec<[f64; 3]>> {
    // The register is a committed output: a message in it names the file, not the checkout.
    let mut source = ctx.inputs.source.read("wing.toml")?;
    source.name = "wing.toml".into();
    let case = load_case(&source, overrides)?;
    let aero = case.aero()?;
    let top = case
        .drive
        .voltages_v
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let mut out = vec![];
    for name in CONFIGURATIONS {
        let v = resolve_variant(&case, name, &ctx.inputs.targets)?;
        let tip = v.model.amplitude(top)?;
        let spec = aero.variant(name, &case.file)?;
        let wa = piezowing_core::context::wing_aerodynamics(&case, &v, spec.options)?;
        let a = wa.average(
            tip,
            aero.operating.flight_speed_m_s,
            aero.operating.theta_a_rad,
        )?;
        out.push([tip * 1e3, grams_force(a.mean_lift_n), a.mean_thrust_n]);
    }
    Ok(out)
}

/// The register as a Markdown fragment.
pub fn register(ctx: &Context) -> Result<String> {
    let (text, wing_table) = parse_table(&ctx.inputs.source.read("wing.toml")?, &[])?;
    let _ = text;
    let (_, micro_table) = parse_table(&ctx.inputs.source.read("microcantilever.toml")?, &[])?;
    let (wing_inputs, wing_lists, mut unused) = collect("wing.toml", &wing_table);
    let (micro_inputs, _, micro_unused) = collect("microcantilever.toml", &micro_table);
    unused.extend(micro_unused);
    let base = headline_triplets(ctx, &[])?;
    let rows: Vec<(Vec<String>, Vec<String>)> = wing_inputs
        .par_iter()
        .map(|input| input_row(ctx, input, &base))
        .collect();
    let (rows, notes) = numbered_failures(rows);
    let mut s = markdown_table(
        &[
            "key (`wing.toml`)",
            "value",
            "step",
            "`paper` Δ tip (mm)",
            "`paper` Δ lift (g)",
            "`paper` Δ thrust (N)",
            "`consistent` Δ tip (mm)",
            "`consistent` Δ lift (g)",
            "`consistent` Δ thrust (N)",
        ],
        &rows,
    );
    why_and_base(&mut s, &wing_inputs, &notes, &base);
    other_assumptions(&mut s, &wing_lists, &micro_inputs, unused);
    Ok(s)
}

/// One input's row: its key, value and step, and the change of each configuration's tip,
/// lift and thrust when it moves down and up by the step; with the steps that leave the
/// input's domain.
fn input_row(
    ctx: &Context,
    input: &RegisterInput,
    base: &[[f64; 3]],
) -> (Vec<String>, Vec<String>) {
    let steps: Vec<Option<f64>> = [-1.0, 1.0]
        .iter()
        .map(|&sign| {
            if input.value != 0.0 {
                Some(input.value * (1.0 + sign * RELATIVE_STEP))
            } else {
                absolute_step(&input.unit).map(|d| sign * d)
            }
        })
        .collect();
    let results: Vec<Option<std::result::Result<Vec<[f64; 3]>, String>>> = steps
        .iter()
        .map(|s| {
            s.map(|x| {
                headline_triplets(ctx, &[format!("{}={x:e}", input.key)]).map_err(|e| why_not(&e))
            })
        })
        .collect();
    let mut row = vec![
        format!("`{}`", input.key),
        // A dimensionless value, or one whose unit is in its key, shows no unit.
        match input.unit.as_str() {
            "1" | "SI" | "" => fmt_sig(input.value),
            unit => format!("{} {unit}", fmt_sig(input.value)),
        },
        if input.value == 0.0 {
            absolute_step(&input.unit)
                .map(|d| format!("±{} {}", fmt_sig(d), input.unit))
                .unwrap_or_else(|| "—".into())
        } else {
            format!("±{:.0}%", 100.0 * RELATIVE_STEP)
        },
    ];
    let failures: Vec<String> = results
        .iter()
        .zip(&steps)
        .filter_map(|(r, x)| match (r, x) {
            (Some(Err(e)), Some(x)) => Some(format!("{} = {}: {e}", input.key, fmt_sig(*x))),
            _ => None,
        })
        .collect();
    for (c, _) in CONFIGURATIONS.iter().enumerate() {
        for k in 0..3 {
            let deltas: Vec<Option<std::result::Result<f64, ()>>> = results
                .iter()
                .map(|r| {
                    r.as_ref()
                        .map(|r| r.as_ref().map(|t| t[c][k] - base[c][k]).map_err(|_| ()))
                })
                .collect();
            row.push(delta_cell(&deltas));
        }
    }
    (row, failures)
}

/// The rows with each failed step marked by a number in the step's cell, and those steps as
/// numbered notes.
fn numbered_failures(rows: Vec<(Vec<String>, Vec<String>)>) -> (Vec<Vec<String>>, Vec<String>) {
    let mut notes: Vec<String> = vec![];
    let rows: Vec<Vec<String>> = rows
        .into_iter()
        .map(|(mut row, failures)| {
            if !failures.is_empty() {
                let marks: Vec<String> = failures
                    .into_iter()
                    .map(|f| {
                        notes.push(f);
                        format!("({})", notes.len())
                    })
                    .collect();
                row[2] = format!("{} {}", row[2], marks.join(" "));
            }
            row
        })
        .collect();
    (rows, notes)
}

/// Why each value was chosen, the numbered notes, and what Δ means with the base numbers.
fn why_and_base(
    s: &mut String,
    wing_inputs: &[RegisterInput],
    notes: &[String],
    base: &[[f64; 3]],
) {
    let _ = writeln!(
        s,
        "\nWhy each value was chosen (its `source` in the file):\n"
    );
    for input in wing_inputs {
        let _ = writeln!(s, "- `{}`: {}", input.key, input.source);
    }
    for (i, n) in notes.iter().enumerate() {
        let _ = writeln!(
            s,
            "\n({}) The step leaves the input's domain, so only the other direction is shown: {n}.",
            i + 1
        );
    }
    let _ = writeln!(
        s,
        "\nΔ: the change of a configuration's number at the highest voltage when the input moves \
         down / up by the step (−10% / +10%; an absolute step where the value is zero), the \
         `paper` damping re-calibrated each time; \"n/a\" where the step leaves the input's domain. \
         \"—\": the number does not change at all (the input does not enter it, or, like the \
         stall angles where no section stalls, does not act at the operating point). \
         Base: `paper` tip {} mm, lift {} g, thrust {} N; `consistent` tip {} mm, lift {} g, \
         thrust {} N.",
        fmt_sig(base[0][0]),
        fmt_sig(base[0][1]),
        fmt_sig(base[0][2]),
        fmt_sig(base[1][0]),
        fmt_sig(base[1][1]),
        fmt_sig(base[1][2]),
    );
}

/// The assumed lists, the microcantilever's inputs, and what is recorded but not used.
fn other_assumptions(
    s: &mut String,
    wing_lists: &[AssumedList],
    micro_inputs: &[RegisterInput],
    unused: Vec<String>,
) {
    if !wing_lists.is_empty() {
        let _ = writeln!(
            s,
            "\nAssumed lists (no single value to move; the three numbers above are taken at the \
             highest voltage):\n"
        );
        for l in wing_lists {
            let values: Vec<String> = l.values.iter().map(|v| fmt_sig(*v)).collect();
            let _ = writeln!(
                s,
                "- `{}`: `{}` = [{}] {} ({})",
                l.file,
                l.key,
                values.join(", "),
                l.unit,
                l.source
            );
        }
    }
    if !micro_inputs.is_empty() {
        let _ = writeln!(s, "\nAssumed inputs of the microcantilever (Figs. 6–7 only; no headline number depends on them):\n");
        for i in micro_inputs {
            let _ = writeln!(
                s,
                "- `{}` = {} {} ({})",
                i.key,
                fmt_sig(i.value),
                i.unit,
                i.source
            );
        }
    }
    let _ = writeln!(s, "\nRecorded but not used by the model:\n");
    for u in unused {
        let _ = writeln!(s, "- {u}");
    }
}

/// Why a step of the register cannot be evaluated, without the file's path (the register
/// must read the same in every checkout): the rule it breaks, or the model's failure.
fn why_not(e: &piezowing_model::Error) -> String {
    use piezowing_model::Error;
    match e.root() {
        Error::InvalidParameter { rule, .. } | Error::InvalidInput { rule, .. } => rule.clone(),
        other => piezowing_core::inputs::source::excerpt(&other.to_string(), 120),
    }
}

fn delta_cell(deltas: &[Option<std::result::Result<f64, ()>>]) -> String {
    let parts: Vec<String> = deltas
        .iter()
        .map(|d| match d {
            None => "—".into(),
            Some(Ok(x)) if *x == 0.0 => "0".into(),
            Some(Ok(x)) => format!("{x:+.3e}"),
            Some(Err(())) => "n/a".into(),
        })
        .collect();
    if parts.iter().all(|p| p == "0" || p == "n/a") && parts.iter().any(|p| p == "0") {
        "—".into()
    } else {
        parts.join(" / ")
    }
}
