//! The fragments of the chapter "Where the model holds": the table of every check with its
//! limit, what a failure means and where the limit comes from (from
//! [`piezowing_model::validity::ALL_CHECKS`]), the verdicts at the paper's operating points,
//! and the share of each validity map where every check passes.

use std::fmt::Write as _;

use piezowing_model::choice::Choice;
use piezowing_model::error::Result;
use piezowing_model::structure::steady::steady_result;
use piezowing_model::validity::ALL_CHECKS;

use super::format::{fmt_sig, markdown_table};
use crate::product::Product;
use piezowing_core::context::{Context, CONFIGURATIONS};

/// The chapter's fragments.
pub fn fragments(ctx: &Context) -> Result<Vec<Product>> {
    Ok(vec![
        Product::Fragment {
            name: "validity_limits".into(),
            text: limits_table(),
        },
        Product::Fragment {
            name: "validity_points".into(),
            text: operating_points(ctx)?,
        },
    ])
}

/// Every check: name, limit, the meaning of a failure, the reason for the limit.
fn limits_table() -> String {
    let rows: Vec<Vec<String>> = ALL_CHECKS
        .iter()
        .map(|c| {
            vec![
                format!("`{}`", c.name),
                if c.limit.is_nan() {
                    "the configuration's stall angle".into()
                } else {
                    fmt_sig(c.limit)
                },
                c.meaning.to_string(),
                c.reason.to_string(),
            ]
        })
        .collect();
    markdown_table(
        &[
            "check",
            "limit",
            "a failure means",
            "where the limit comes from",
        ],
        &rows,
    )
}

/// The structural verdict at each of the file's voltages at the drive, both configurations:
/// the value of every check against its limit.
fn operating_points(ctx: &Context) -> Result<String> {
    let mut rows = vec![];
    for name in CONFIGURATIONS {
        let model = &ctx.variant(name)?.model;
        for &v in &ctx.inputs.wing.drive.voltages_v {
            let r = steady_result(model, v)?;
            let failed: Vec<String> = r
                .validity
                .failures()
                .map(|c| format!("`{}` {} > {}", c.name, fmt_sig(c.value), fmt_sig(c.limit)))
                .collect();
            rows.push(vec![
                format!("`{name}`"),
                format!("{v:.0}"),
                fmt_sig(r.tip_amplitude_m * 1e3),
                r.method.spelling().to_string(),
                if r.validity.ok { "yes" } else { "**no**" }.into(),
                if failed.is_empty() {
                    "—".into()
                } else {
                    failed.join("; ")
                },
            ]);
        }
    }
    let mut s = markdown_table(
        &[
            "configuration",
            "voltage (V)",
            "tip amplitude (mm)",
            "from",
            "every check passes",
            "failed checks (value > limit)",
        ],
        &rows,
    );
    let _ = writeln!(
        s,
        "\nAt the drive, {} Hz, with each configuration's damping and amplitude source \
         (`piezowing structure --variant NAME` prints the same checks; `--json` gives them as \
         `validity` objects).",
        fmt_sig(ctx.variant("paper")?.model.drive_hz())
    );
    Ok(s)
}
