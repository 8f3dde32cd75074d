//! The book's fragments of the option searches and the ablation: which readings of the
//! printed model were tried, what each gives, and which one the file's `paper` configuration is.

use std::fmt::Write as _;

use super::format::shown;
use super::format::{fmt_percent, fmt_sig, markdown_table};
use super::AblationRow;
use piezowing_core::quantities::Quantity;
use piezowing_core::search::aero::{self as aero_search, AeroTrial};
use piezowing_core::search::structure::{self as structure_search, StructuralTrial};

/// The options whose value differs between rows, and the (option, value) pairs every row
/// shares: a table of combinations shows the first as columns and states the second once.
fn varying_options(rows: &[Vec<(&'static str, &'static str)>]) -> (Vec<usize>, Vec<String>) {
    let Some(first) = rows.first() else {
        return (vec![], vec![]);
    };
    let mut varying = vec![];
    let mut shared = vec![];
    for (i, (name, value)) in first.iter().enumerate() {
        if rows.iter().all(|r| r[i].1 == *value) {
            shared.push(format!("`{name} = {value}`"));
        } else {
            varying.push(i);
        }
    }
    (varying, shared)
}

/// Describe a set of failed combinations by the option values that fail wherever they occur:
/// "all 24 with `stiffness = composite`, …" (a greedy cover; whatever it cannot group is
/// counted at the end).
fn describe_failures(all: &[Vec<(&'static str, &'static str)>], failed: &[bool]) -> String {
    let mut open: Vec<usize> = (0..all.len()).collect();
    let mut parts = vec![];
    loop {
        let mut best: Option<(usize, &'static str, &'static str)> = None;
        if let Some(&first) = open.first() {
            for (k, (name, _)) in all[first].iter().enumerate() {
                let mut values: Vec<&'static str> = open.iter().map(|&i| all[i][k].1).collect();
                values.sort_unstable();
                values.dedup();
                for value in values {
                    let with: Vec<usize> = open
                        .iter()
                        .copied()
                        .filter(|&i| all[i][k].1 == value)
                        .collect();
                    if with.iter().all(|&i| failed[i])
                        && best.is_none_or(|(n, _, _)| with.len() > n)
                    {
                        best = Some((with.len(), name, value));
                    }
                }
            }
        }
        let Some((n, name, value)) = best else { break };
        parts.push(format!("all {n} with `{name} = {value}`"));
        open.retain(|&i| all[i].iter().all(|(k, v)| !(*k == name && *v == value)));
        if !open.iter().any(|&i| failed[i]) {
            break;
        }
    }
    let left = open.iter().filter(|&&i| failed[i]).count();
    if left > 0 {
        parts.push(format!("{left} others"));
    }
    parts.join("; ")
}

pub(super) fn structure_search_markdown(
    trials: &[StructuralTrial],
    mismatches: &[String],
) -> String {
    let claims: Vec<Quantity> = trials
        .iter()
        .find(|t| !t.residuals.is_empty())
        .map(|t| t.residuals.iter().map(|r| r.0).collect())
        .unwrap_or_default();
    let mut sorted: Vec<&StructuralTrial> = trials.iter().collect();
    sorted.sort_by(|a, b| {
        a.score
            .unwrap_or(f64::INFINITY)
            .total_cmp(&b.score.unwrap_or(f64::INFINITY))
    });
    let options = |t: &StructuralTrial| -> Vec<(&'static str, &'static str)> {
        t.options
            .spellings()
            .into_iter()
            .filter(|(k, _)| !matches!(*k, "piezo_quadratic" | "amplitude_source"))
            .collect()
    };
    let fitted: Vec<&StructuralTrial> = sorted
        .iter()
        .copied()
        .filter(|t| t.damping_ratio.is_ok())
        .collect();
    let fitted_options: Vec<Vec<(&'static str, &'static str)>> =
        fitted.iter().map(|t| options(t)).collect();
    let (varying, shared) = varying_options(&fitted_options);
    let mut header: Vec<String> = varying
        .iter()
        .map(|&i| fitted_options[0][i].0.replace('_', " "))
        .collect();
    header.extend(["f1 (Hz)".into(), "fitted ζ".into()]);
    for c in &claims {
        header.push(format!("`{c}` ({})", c.unit()));
    }
    header.push("score".into());
    let rows: Vec<Vec<String>> = fitted
        .iter()
        .zip(&fitted_options)
        .map(|(t, o)| {
            let mut r: Vec<String> = varying.iter().map(|&i| o[i].1.to_string()).collect();
            r.push(fmt_sig(t.f1_hz));
            r.push(match &t.damping_ratio {
                Ok(z) => fmt_sig(*z),
                Err(_) => "unreachable".into(),
            });
            for i in 0..claims.len() {
                r.push(match t.residuals.get(i) {
                    Some((_, v, res)) if v.is_finite() => {
                        format!("{} ({})", fmt_sig(*v), fmt_percent(*res))
                    }
                    Some(_) => "none".into(),
                    None => "—".into(),
                });
            }
            r.push(
                t.score
                    .map(|x| format!("{x:.4}"))
                    .unwrap_or_else(|| "—".into()),
            );
            r
        })
        .collect();
    let headers: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut s = format!(
        "{} of the {} distinct combinations reach the calibration target with some ζ in the \
         bracket; they are, best first (score: Σ r² over the claims, r the relative error):\n\n",
        fitted.len(),
        trials.len()
    );
    s.push_str(&markdown_table(&headers, &rows));
    if !shared.is_empty() {
        let _ = writeln!(s, "\nAll of them have {}.", shared.join(", "));
    }
    let all: Vec<Vec<(&'static str, &'static str)>> = trials.iter().map(options).collect();
    let failed: Vec<bool> = trials.iter().map(|t| t.damping_ratio.is_err()).collect();
    let n_failed = failed.iter().filter(|f| **f).count();
    if n_failed > 0 {
        let _ = writeln!(
            s,
            "\nThe other {n_failed} cannot reach it at any ζ in the bracket: {}. Every \
             combination, with its first natural frequency, is in \
             [`data/structure_option_search.csv`](data/structure_option_search.csv).",
            describe_failures(&all, &failed)
        );
    }
    let _ = writeln!(
        s,
        "\nThe count is of distinct combinations: with Eq. (13) as printed, k3 does not act, \
         so those pairs are one."
    );
    if let Some(b) = structure_search::best(trials) {
        let _ = writeln!(s, "\nBest: {}.", b.options.describe());
    }
    for m in mismatches {
        let _ = writeln!(s, "\n**Mismatch:** {m}.");
    }
    s
}

pub(super) fn aero_search_markdown(trials: &[AeroTrial]) -> String {
    let mut sorted: Vec<&AeroTrial> = trials.iter().collect();
    sorted.sort_by(|a, b| a.score.total_cmp(&b.score));
    let top: Vec<&AeroTrial> = sorted.into_iter().take(8).collect();
    let claims: Vec<String> = trials
        .first()
        .map(|t| {
            t.residuals
                .iter()
                .map(|(k, _, _)| format!("`{k}`"))
                .collect()
        })
        .unwrap_or_default();
    let top_options: Vec<Vec<(&'static str, &'static str)>> =
        top.iter().map(|t| t.options.spellings()).collect();
    let (varying, shared) = varying_options(&top_options);
    // Two tables, so that each fits the page: the options of the top eight with their scores,
    // and their residuals claim by claim (the claims' keys spelled with spaces, to wrap).
    let mut header = vec!["rank".to_string()];
    header.extend(
        varying
            .iter()
            .map(|&i| top_options[0][i].0.replace('_', " ")),
    );
    header.push("score".into());
    let rows: Vec<Vec<String>> = top
        .iter()
        .zip(&top_options)
        .enumerate()
        .map(|(i, (t, o))| {
            let mut r = vec![(i + 1).to_string()];
            r.extend(varying.iter().map(|&k| o[k].1.to_string()));
            r.push(format!("{:.3}", t.score));
            r
        })
        .collect();
    let headers: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut s = markdown_table(&headers, &rows);
    let mut header = vec!["rank".to_string()];
    header.extend(claims.iter().map(|c| c.trim_matches('`').replace('_', " ")));
    let rows: Vec<Vec<String>> = top
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let mut r = vec![(i + 1).to_string()];
            r.extend(t.residuals.iter().map(|(_, _, x)| format!("{x:+.2}")));
            r
        })
        .collect();
    let headers: Vec<&str> = header.iter().map(String::as_str).collect();
    s.push_str("\nThe residual r of each claim, by rank:\n\n");
    s.push_str(&markdown_table(&headers, &rows));
    if !shared.is_empty() {
        let _ = writeln!(s, "\nAll eight have {}.", shared.join(", "));
    }
    if let Some(b) = aero_search::best(trials) {
        let _ = writeln!(
            s,
            "\nThe top 8 of {} combinations by score Σ r² (r: relative error of a magnitude; 1 for \
             a maximum that lies at the end of its sweep or a wrong sign); all of them are in \
             [`data/aero_option_search.csv`](data/aero_option_search.csv). Winner: {}.",
            trials.len(),
            b.options.describe()
        );
    }
    s
}

/// The ablation, transposed so that it fits the page: one row per claim, one column per
/// ablation row (the `paper` configuration first, then each option changed alone).
pub(super) fn ablation_markdown(ab: &[AblationRow]) -> String {
    let mut header = vec!["claim".to_string()];
    header.extend(ab.iter().map(|a| {
        if a.option.is_empty() {
            "the `paper` configuration".to_string()
        } else {
            format!("{}: {}", a.option, a.value).replace('_', " ")
        }
    }));
    let keys: Vec<_> = ab
        .first()
        .map(|a| a.values.iter().map(|v| v.quantity).collect())
        .unwrap_or_default();
    let rows: Vec<Vec<String>> = keys
        .iter()
        .map(|q| {
            let mut r = vec![format!("{} ({})", q.describe(), q.unit())];
            r.extend(ab.iter().map(|a| {
                a.values
                    .iter()
                    .find(|v| v.quantity == *q)
                    .map(shown)
                    .unwrap_or_else(|| "—".into())
            }));
            r
        })
        .collect();
    let headers: Vec<&str> = header.iter().map(String::as_str).collect();
    markdown_table(&headers, &rows)
}
