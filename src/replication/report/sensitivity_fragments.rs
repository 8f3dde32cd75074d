//! The fragments of the chapter "How sure is each number": the committed sensitivity studies
//! (`data/sensitivity_<config>.json`, written by `piezowing sensitivity`) as tables, with the
//! command that made each one and whether its input digest is today's. The studies are too
//! slow for `make figures`; this reads what they wrote and never reruns them.

use std::path::{Path, PathBuf};

use serde_json::Value;

use piezowing_model::error::{Error, Result};

use super::format::{fmt_sig, markdown_table};
use crate::product::Product;
use crate::sensitivity_files::output::Record;
use crate::sensitivity_files::{is_current, read_sidecar};
use piezowing_core::context::{Inputs, CONFIGURATIONS};
use piezowing_core::sensitivity::StudyInputs;

/// A total index below this is not listed among an output's drivers.
const DRIVER_ST: f64 = 0.05;
/// At most this many drivers per output.
const MAX_DRIVERS: usize = 3;

/// The folder of the committed studies: `data/` beside the parameter folder, for a run of the
/// paper's own files; `None` otherwise.
fn study_dir(inputs: &Inputs) -> Option<PathBuf> {
    if inputs.own_wing.is_some() {
        return None;
    }
    inputs
        .source
        .dir
        .as_ref()
        .and_then(|d| d.parent())
        .map(Path::to_path_buf)
}

fn read_json(path: &Path) -> Result<Option<Value>> {
    // The study's JSON grows with its outputs, not its samples: a parameter file's limit x 16.
    let read = piezowing_core::inputs::source::read_bounded(
        path,
        16 * piezowing_core::inputs::source::MAX_FILE_BYTES,
        "a study's JSON",
    );
    match read.map(|s| s.text) {
        Ok(t) => serde_json::from_str(&t)
            .map(Some)
            .map_err(|e| Error::Unreadable {
                file: path.display().to_string(),
                message: e.to_string(),
            }),
        Err(_) if !path.exists() => Ok(None),
        Err(e) => Err(e),
    }
}

fn num(v: &Value, key: &str) -> f64 {
    v.get(key).and_then(Value::as_f64).unwrap_or(f64::NAN)
}

/// One fragment per configuration (`sensitivity_<config>`) and the register of the uncertain
/// inputs (`sensitivity_inputs`).
pub fn fragments(inputs: &Inputs) -> Result<Vec<Product>> {
    let dir = study_dir(inputs);
    let sidecar = match &dir {
        Some(d) => Some(read_sidecar(&d.join("sensitivity.toml"))?),
        None => None,
    };
    // The inputs of a recorded study: the wing file with its command's --set overrides.
    let study_inputs = |record: &Record| -> Result<StudyInputs> {
        StudyInputs::load(
            &inputs.source.read("wing.toml")?,
            &record.overrides(),
            &inputs.source.read("paper_targets.toml")?,
            &inputs.source.read("uncertainty.toml")?,
        )
    };
    let mut out = vec![];
    let mut register = None;
    for config in CONFIGURATIONS {
        let study = match &dir {
            Some(d) => read_json(&d.join(format!("sensitivity_{config}.json")))?,
            None => None,
        };
        let text = match (&study, &sidecar) {
            (Some(s), Some(side)) => {
                let record = side.studies.get(config);
                let current = match record {
                    Some(r) => is_current(side, &study_inputs(r)?, config),
                    None => false,
                };
                if config == "consistent" {
                    register = Some((inputs_markdown(s), register_markdown(s)));
                }
                study_markdown(config, s, record, current)
            }
            _ => format!(
                "No committed study of `{config}` applies to this run (a wing of your own, or no \
                 `data/sensitivity_{config}.json`): run `piezowing sensitivity --variant {config}`.\n"
            ),
        };
        out.push(Product::Fragment {
            name: format!("sensitivity_{config}"),
            text,
        });
    }
    let none = || "No committed study applies to this run.\n".to_string();
    let (inputs_text, register_text) = register.unwrap_or_else(|| (none(), none()));
    out.push(Product::Fragment {
        name: "sensitivity_inputs".into(),
        text: inputs_text,
    });
    out.push(Product::Fragment {
        name: "sensitivity_register".into(),
        text: register_text,
    });
    Ok(out)
}

/// A count as an integer.
fn count(x: f64) -> String {
    if x.is_finite() {
        format!("{}", x.round() as i64)
    } else {
        "?".into()
    }
}

/// A fraction as a percentage.
fn percent(x: f64) -> String {
    if x.is_finite() {
        format!("{:.1}%", 100.0 * x)
    } else {
        "—".into()
    }
}

/// A value with its unit, `—` where absent.
fn with_unit(x: f64, unit: &str) -> String {
    if x.is_finite() {
        format!("{} {unit}", fmt_sig(x))
    } else {
        "—".into()
    }
}

/// The study of one configuration: what was run, each output's distribution against the
/// paper's value, and the inputs that drive it.
fn study_markdown(config: &str, s: &Value, record: Option<&Record>, current: bool) -> String {
    let mut t = study_summary(s, record, current);
    let empty = Vec::new();
    let outputs = s["outputs"].as_array().unwrap_or(&empty);
    let mut dist_rows = vec![];
    let mut driver_rows = vec![];
    for o in outputs {
        let name = o["output"].as_str().unwrap_or("?");
        dist_rows.push(distribution_row(o));
        driver_rows.push(vec![format!("`{name}`"), drivers(&o["indices"])]);
    }
    t += &markdown_table(
        &[
            "output",
            "nominal",
            "mean ± std",
            "5–95% band",
            "the paper (in the band?)",
            "checks fail / in a jump region",
        ],
        &dist_rows,
    );
    t += &format!(
        "\nThe band is the 5% and 95% quantiles of the samples (unit as the nominal). The last \
         column: the fractions of samples whose validity checks fail (configuration `{config}`) \
         and whose drive lies where two stable states coexist.\n\n"
    );
    // Where rows can fail: the 0/1 success indicator, defined on every row.
    if s["success"].is_object() {
        let rate = num(&s["success"], "failure_rate");
        driver_rows.push(vec![
            format!("`success` (no answer in {})", percent(rate)),
            drivers(&s["success"]["indices"]),
        ]);
    }
    t += &markdown_table(
        &["output", "inputs that drive it (largest total index first)"],
        &driver_rows,
    );
    t += &format!(
        "\nTotal (S_T, Jansen) and first-order (S_1, Saltelli 2010) indices with their 95% \
         bootstrap half-widths; inputs with S_T below {DRIVER_ST} are not listed.\n"
    );
    t += &study_notes(s);
    t
}

/// The study's size (base samples, inputs, model runs, failures), how it was made, and
/// whether its input digest is today's.
fn study_summary(s: &Value, record: Option<&Record>, current: bool) -> String {
    let design = &s["design"];
    let (n, d) = (num(design, "base_samples"), num(design, "dimensions"));
    let rows = num(s, "rows");
    let failed = num(s, "failed_rows");
    let mut t = String::new();
    t += &format!(
        "{} base samples over {} inputs: {} model runs, of which {} failed (no steady state or a \
         calibration without a root; counted, never mixed in).",
        count(n),
        count(d),
        count(rows),
        count(failed)
    );
    if let Some(r) = record {
        let (command, wall, cores) = (&r.command, fmt_sig(r.wall_time_s), r.cores);
        t += &match r.shards {
            None => format!(" Made by `{command}` in {wall} s on {cores} cores;"),
            Some(n) => format!(
                " Made by `{command}` from {n} shards whose wall times sum to {wall} s, on up \
                 to {cores} cores each;"
            ),
        };
    }
    t += if current {
        " its input digest equals today's.\n\n"
    } else {
        " **its input digest is not today's: the study is stale** (rerun its command).\n\n"
    };
    t
}

/// One output's row of the distribution table: its nominal value, mean ± std, 5–95% band,
/// the paper's value against the band, and the shares of failed checks and of jumps.
fn distribution_row(o: &Value) -> Vec<String> {
    let name = o["output"].as_str().unwrap_or("?");
    let unit = o["unit"].as_str().unwrap_or("");
    let paper = num(o, "paper");
    let dist = &o["distribution"];
    let (q05, q95) = (num(dist, "q05"), num(dist, "q95"));
    let paper_cell = if !paper.is_finite() {
        "—".to_string()
    } else if !q05.is_finite() {
        with_unit(paper, unit)
    } else if (q05..=q95).contains(&paper) {
        format!("{}: inside", with_unit(paper, unit))
    } else {
        format!("{}: **outside**", with_unit(paper, unit))
    };
    vec![
        format!("`{name}`"),
        with_unit(num(o, "nominal"), unit),
        if dist.is_object() {
            format!(
                "{} ± {}",
                fmt_sig(num(dist, "mean")),
                fmt_sig(num(dist, "std"))
            )
        } else {
            "—".into()
        },
        if q05.is_finite() {
            format!("{} – {}", fmt_sig(q05), fmt_sig(q95))
        } else {
            "—".into()
        },
        paper_cell,
        format!(
            "{} / {}",
            percent(num(o, "invalid_fraction")),
            percent(num(o, "jump_fraction"))
        ),
    ]
}

/// The study's notes as a list (empty where it has none).
fn study_notes(s: &Value) -> String {
    let mut t = String::new();
    let notes: Vec<&str> = s["notes"]
        .as_array()
        .map(|n| n.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    if !notes.is_empty() {
        t += "\nThe study's notes:\n\n";
        for n in notes {
            t += &format!("- {n}\n");
        }
    }
    t
}

/// The inputs that drive an output: those with S_T ≥ [`DRIVER_ST`], largest first.
fn drivers(indices: &Value) -> String {
    match indices.as_array() {
        None => "no indices (see the notes)".to_string(),
        Some(ix) => {
            let mut by_st: Vec<&Value> = ix
                .iter()
                .filter(|r| num(&r["st"], "value") >= DRIVER_ST)
                .collect();
            by_st.sort_by(|a, b| num(&b["st"], "value").total_cmp(&num(&a["st"], "value")));
            if by_st.is_empty() {
                format!("no input with S_T ≥ {DRIVER_ST}")
            } else {
                by_st
                    .iter()
                    .take(MAX_DRIVERS)
                    .map(|r| {
                        format!(
                            "`{}` S_T {} ± {} (S_1 {} ± {})",
                            r["input"].as_str().unwrap_or("?"),
                            fmt_sig(num(&r["st"], "value")),
                            fmt_sig(num(&r["st"], "conf")),
                            fmt_sig(num(&r["s1"], "value")),
                            fmt_sig(num(&r["s1"], "conf")),
                        )
                    })
                    .collect::<Vec<_>>()
                    .join("; ")
            }
        }
    }
}

/// The main outputs of the assumption register's index columns.
const REGISTER_OUTPUTS: [&str; 3] = ["tip_amplitude_120V", "flap_angle_120V", "lift_120V_6.2mps"];

/// The uncertain inputs for the assumption register: each input's range and its first-order
/// and total indices for the main outputs (`consistent`).
fn register_markdown(s: &Value) -> String {
    let empty = Vec::new();
    let outputs = s["outputs"].as_array().unwrap_or(&empty);
    let index = |output: &str, input: &str| -> String {
        outputs
            .iter()
            .find(|o| o["output"].as_str() == Some(output))
            .and_then(|o| o["indices"].as_array())
            .and_then(|ix| ix.iter().find(|r| r["input"].as_str() == Some(input)))
            .map_or("—".into(), |r| {
                format!(
                    "{} / {}",
                    fmt_sig(num(&r["s1"], "value")),
                    fmt_sig(num(&r["st"], "value"))
                )
            })
    };
    let rows: Vec<Vec<String>> = s["inputs"]
        .as_array()
        .unwrap_or(&empty)
        .iter()
        .map(|i| {
            let name = i["name"].as_str().unwrap_or("?");
            let d = &i["distribution"];
            let mut row = vec![
                format!("`{}`", i["key"].as_str().unwrap_or("?")),
                format!(
                    "{} – {} {}",
                    fmt_sig(num(d, "min")),
                    fmt_sig(num(d, "max")),
                    i["unit"].as_str().unwrap_or("")
                ),
            ];
            row.extend(REGISTER_OUTPUTS.iter().map(|o| index(o, name)));
            row
        })
        .collect();
    let mut t = markdown_table(
        &[
            "key",
            "range",
            "tip 120 V: S_1 / S_T",
            "flapping angle 120 V: S_1 / S_T",
            "lift 120 V, 6.2 m/s: S_1 / S_T",
        ],
        &rows,
    );
    t += "
The range is each input's distribution's support (`data/params/uncertainty.toml`); the \
          indices are those of the committed study of `consistent` ([How sure is each \
          number](uncertainty.md)).\n";
    t
}

/// The uncertain inputs as the study read them: distribution and the source of its width.
fn inputs_markdown(s: &Value) -> String {
    let empty = Vec::new();
    let rows: Vec<Vec<String>> = s["inputs"]
        .as_array()
        .unwrap_or(&empty)
        .iter()
        .map(|i| {
            let d = &i["distribution"];
            let unit = i["unit"].as_str().unwrap_or("");
            let dist = match d["kind"].as_str().unwrap_or("?") {
                "uniform" => format!(
                    "uniform [{}, {}] {unit}",
                    fmt_sig(num(d, "min")),
                    fmt_sig(num(d, "max"))
                ),
                "normal" => format!(
                    "normal {} ± {} {unit}, cut to [{}, {}]",
                    fmt_sig(num(d, "mean")),
                    fmt_sig(num(d, "std")),
                    fmt_sig(num(d, "min")),
                    fmt_sig(num(d, "max"))
                ),
                "log_normal" => format!(
                    "log-normal, median {} {unit}, σ_ln {}, cut to [{}, {}]",
                    fmt_sig(num(d, "median")),
                    fmt_sig(num(d, "sigma_ln")),
                    fmt_sig(num(d, "min")),
                    fmt_sig(num(d, "max"))
                ),
                k => k.to_string(),
            };
            vec![
                format!("`{}`", i["name"].as_str().unwrap_or("?")),
                format!("`{}`", i["key"].as_str().unwrap_or("?")),
                dist,
                i["source"].as_str().unwrap_or("").to_string(),
            ]
        })
        .collect();
    let mut t = markdown_table(
        &["input", "key", "distribution", "source of its width"],
        &rows,
    );
    t += "\nFrom `data/params/uncertainty.toml`, as the committed study of `consistent` read it.\n";
    t
}
