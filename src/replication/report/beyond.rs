//! The fragments of the chapter "How far the model holds": continuation against multiple
//! scales, the folds and the jumps, the cubic single mode against N modes and the exact wing,
//! and what these comparisons say of the validity limits the command line applies.

use std::fmt::Write as _;

use piezowing_model::error::Result;
use piezowing_model::motion::tip_over_length_angle_rad;
use piezowing_model::numerics::dopri5::ModalState;
use piezowing_model::structure::multimode::DEFAULT_BASIS;
use piezowing_model::structure::options::StructuralOptions;
use piezowing_model::validity::{
    Check, MODAL_CONVERGENCE, MODEL_FORM_TOLERANCE as MODEL_FORM_DISAGREEMENT,
    SINGLE_MODE_TRUNCATION, TIP_OVER_LENGTH_LIMIT, TIP_SLOPE_LIMIT,
};

use super::format::{fmt_percent, fmt_sig, markdown_table};
use crate::product::Product;
use piezowing_core::beyond::{folds, jumps};
use piezowing_core::context::{Context, CONFIGURATIONS};

/// The chapter's fragments.
pub fn fragments(ctx: &Context) -> Result<Vec<Product>> {
    Ok(vec![
        Product::Fragment {
            name: "beyond_folds".into(),
            text: folds_table(ctx)?,
        },
        Product::Fragment {
            name: "beyond_forms".into(),
            text: forms_table(ctx)?,
        },
        Product::Fragment {
            name: "beyond_truncation".into(),
            text: truncation(ctx)?,
        },
        Product::Fragment {
            name: "beyond_convergence".into(),
            text: convergence(ctx)?,
        },
        Product::Fragment {
            name: "beyond_limits".into(),
            text: limits(ctx)?,
        },
        Product::Fragment {
            name: "beyond_calibrated".into(),
            text: calibrated(ctx)?,
        },
    ])
}

/// The exact wing calibrated as the paper's model is: its fitted ζ, and its tips and angles
/// at the file's voltages against the paper's and the cubic model's.
fn calibrated(ctx: &Context) -> Result<String> {
    let mut s = String::new();
    let targets = &ctx.inputs.targets;
    for name in CONFIGURATIONS {
        let Some(c) = ctx.exact_calibrated(name)? else {
            continue;
        };
        let v = ctx.variant(name)?;
        let l = v.model.length_m;
        let cal = &c.calibration;
        let cubic_zeta = v.model.damping_ratio;
        let at_cubic_zeta = ctx.exact_at_drive(name)?;
        let grid = ctx.comparison_voltages();
        let mut rows = vec![];
        for (volt, r) in &c.at_voltages {
            let volts = piezowing_core::quantities::Volts::of(*volt);
            let quoted = |q| {
                targets
                    .get(q)
                    .map(|t| fmt_sig(t.value))
                    .unwrap_or_else(|| "—".into())
            };
            let exact_at_cubic = grid
                .iter()
                .position(|x| x == volt)
                .map(|k| fmt_sig(at_cubic_zeta[k].tip_first_harmonic_m * 1e3))
                .unwrap_or_else(|| "—".into());
            rows.push(vec![
                format!("{volt:.0}"),
                quoted(piezowing_core::quantities::Quantity::TipAmplitude(volts)),
                fmt_sig(v.amplitude(*volt)? * 1e3),
                exact_at_cubic,
                fmt_sig(r.tip_first_harmonic_m * 1e3),
                quoted(piezowing_core::quantities::Quantity::FlapAngle(volts)),
                fmt_sig(tip_over_length_angle_rad(r.tip_first_harmonic_m, l).to_degrees()),
                fmt_sig(r.chord_angle_rad.max_abs().to_degrees()),
            ]);
        }
        s.push_str(&markdown_table(
            &[
                "voltage (V)",
                "paper: tip (mm)",
                &format!("`{name}` cubic, ζ = {} (mm)", fmt_sig(cubic_zeta)),
                &format!("exact wing, ζ = {} (mm)", fmt_sig(cubic_zeta)),
                &format!("exact wing, ζ = {} (mm)", fmt_sig(cal.damping_ratio)),
                "paper: angle (deg)",
                "exact, own ζ: tan β = v/l (deg)",
                "exact, own ζ: chord angle (deg)",
            ],
            &rows,
        ));
        let _ = writeln!(
            s,
            "\nThe exact wing's ζ = {} is fitted to `{}` = {} mm at {:.0} V, {} Hz, from rest \
             (residual {:.1e}, tolerance {:.0e}; {} steady states, {} periods), in the bracket \
             of the cubic model's calibration; the cubic single mode of `{name}` needs ζ = {} \
             for the same target. Both fits are named calibrations ([the \
             report](report.md#the-numbers) counts the cubic one; the exact wing's is a number \
             beyond the paper, `damping_ratio_exact_calibrated` in `data/headline.csv`).",
            fmt_sig(cal.damping_ratio),
            cal.target,
            fmt_sig(cal.target_m * 1e3),
            cal.voltage_v,
            fmt_sig(cal.drive_hz),
            cal.relative_residual,
            cal.tolerance,
            cal.evaluations,
            cal.periods,
            fmt_sig(cubic_zeta),
        );
        let conv: Vec<String> = c
            .convergence
            .by_links
            .iter()
            .map(|(m, a)| format!("{m} links: {} mm", fmt_sig(a * 1e3)))
            .collect();
        let _ = writeln!(
            s,
            "\nAt its own ζ and {:.0} V the calibrated wing converges as {}; Richardson limit {} mm, \
             {} from the finest.",
            ctx.top_voltage(),
            conv.join(", "),
            fmt_sig(c.convergence.richardson_m * 1e3),
            fmt_percent(c.convergence.relative_error()).trim_start_matches('+'),
        );
    }
    if s.is_empty() {
        s.push_str(
            "No configuration of this run has a calibrated damping ratio, so the exact wing is \
             not calibrated.\n",
        );
    }
    Ok(s)
}

fn hz(x: Option<f64>) -> String {
    x.map(|f| format!("{f:.2}"))
        .unwrap_or_else(|| "none".into())
}

/// Folds of the continuation, jumps of the sweeps, and the multiple-scales three-branch
/// window, per configuration and voltage.
fn folds_table(ctx: &Context) -> Result<String> {
    let mut rows = vec![];
    for name in CONFIGURATIONS {
        let model = &ctx.variant(name)?.model;
        let window = ctx.inputs.figures.beyond.continuation;
        for response in ctx.continuation(name)? {
            let v = response.voltage_v;
            let (upper, lower) = folds(response);
            // The multiple-scales window with three branches, on a 0.01 Hz grid.
            let n = ((window.to_hz - window.from_hz) / 0.01) as usize;
            let three: Vec<f64> = (0..=n)
                .map(|i| window.from_hz + 0.01 * i as f64)
                .filter(|&f| model.mms_at(v, 2.0 * std::f64::consts::PI * f).1.len() == 3)
                .collect();
            let mms = match (three.first(), three.last()) {
                (Some(a), Some(b)) => format!("{a:.2}–{b:.2}"),
                _ => "none".into(),
            };
            let peak = response
                .points
                .iter()
                .map(|p| p.first_harmonic_m)
                .fold(0.0f64, f64::max);
            rows.push(vec![
                format!("`{name}`"),
                format!("{v:.0}"),
                hz(lower),
                hz(upper),
                mms,
                fmt_sig(peak * 1e3),
                response.period_integrations.to_string(),
            ]);
        }
    }
    let mut s = markdown_table(
        &[
            "configuration",
            "voltage (V)",
            "lower fold (Hz)",
            "upper fold (Hz)",
            "multiple scales: three branches (Hz)",
            "largest orbit (mm)",
            "one-period integrations",
        ],
        &rows,
    );
    for name in CONFIGURATIONS {
        let sw = ctx.slow_sweep(name)?;
        let (up, down) = jumps(sw);
        let what = match (up, down) {
            (Some(u), Some(d)) => format!(
                "the sweep up jumps at {u:.2} Hz, the sweep down at {d:.2} Hz (each the middle of \
                 the step across which it jumps), a hysteresis band {:.2} Hz wide",
                u - d
            ),
            (None, None) => "neither sweep jumps: the response is single-valued".into(),
            (u, d) => format!(
                "the sweep up jumps at {} Hz, the sweep down at {} Hz",
                hz(u),
                hz(d)
            ),
        };
        let _ = writeln!(
            s,
            "\n`{name}`, slow sweeps at {:.0} V in steps of {} Hz: {what}.",
            sw.voltage_v,
            fmt_sig(sw.step_hz),
        );
    }
    // The same continuation with every term of the cubic model kept (k3 included).
    for name in CONFIGURATIONS {
        let all = ctx.continuation_all_terms(name)?;
        let (upper, lower) = folds(all);
        let peak = all
            .points
            .iter()
            .max_by(|a, b| a.first_harmonic_m.total_cmp(&b.first_harmonic_m));
        let unstable = all.points.iter().filter(|p| !p.stable).count();
        let _ = writeln!(
            s,
            "\n`{name}` with every term of the cubic model kept (k3 included), at {:.0} V: \
             {}, {unstable} unstable orbits on the path; the largest orbit {} mm at {} Hz.",
            all.voltage_v,
            match (lower, upper) {
                (None, None) => "no fold (a single-valued response)".to_string(),
                _ => format!("lower fold {} Hz, upper fold {} Hz", hz(lower), hz(upper)),
            },
            peak.map(|p| fmt_sig(p.first_harmonic_m * 1e3))
                .unwrap_or_else(|| "—".into()),
            peak.map(|p| fmt_sig(p.drive_hz))
                .unwrap_or_else(|| "—".into()),
        );
    }
    Ok(s)
}

/// The cubic single mode, N modes and the exact wing at the drive, at the file's voltages.
fn forms_table(ctx: &Context) -> Result<String> {
    let rows = forms_rows(ctx)?;
    let max_modes = ctx.inputs.figures.beyond.max_modes;
    let header = forms_header(max_modes);
    // Transposed (one row per model form, one column per configuration and voltage): thirteen
    // columns of forms do not fit the page, six of configurations and voltages do.
    let mut columns: Vec<String> = vec!["model form".into()];
    columns.extend(rows.iter().map(|r| format!("{} at {} V", r[0], r[1])));
    let transposed: Vec<Vec<String>> = (2..header.len())
        .map(|j| {
            std::iter::once(header[j].clone())
                .chain(rows.iter().map(|r| r.get(j).cloned().unwrap_or_default()))
                .collect()
        })
        .collect();
    let headers: Vec<&str> = columns.iter().map(String::as_str).collect();
    let mut s = markdown_table(&headers, &transposed);
    let basis = format!("`{DEFAULT_BASIS}`");
    let _ = writeln!(
        s,
        "\nAll at the drive ({} Hz), the tip amplitude the first harmonic of the transverse tip \
         displacement; each configuration with its own damping ratio (for `paper` the one \
         calibrated on the cubic single mode). The exact wing has {} links; the N-mode models \
         keep every cubic coupling of the configuration's options (for `paper` without the \
         inertia term k3, as its options say), their companion functions {basis}: the first \
         N − 1 exact modes of the stepped beam and the static deflection under the piezo \
         couple, orthogonalised against them (N = 1 is the single mode). `{}` is the change of \
         the tip from {} to {max_modes} modes against its limit of {}; `{}` is the single mode \
         (Eq. 11 integrated from rest) against {max_modes} modes, the check's value that \
         difference plus the {max_modes}-mode tip's last change, against the {} model-form \
         tolerance.",
        fmt_sig(ctx.variant("paper")?.model.drive_hz()),
        ctx.exact_wing("paper")?.chain.links(),
        MODAL_CONVERGENCE.name,
        max_modes - 1,
        pct(MODAL_CONVERGENCE.limit),
        SINGLE_MODE_TRUNCATION.name,
        pct(SINGLE_MODE_TRUNCATION.limit),
    );
    Ok(s)
}

/// One row per configuration and file voltage: the tip of every model form at the drive,
/// the N-mode convergence and single-mode truncation checks, and the exact wing's angles.
fn forms_rows(ctx: &Context) -> Result<Vec<Vec<String>>> {
    let mut rows = vec![];
    let file_voltages = &ctx.inputs.wing.drive.voltages_v;
    let grid = ctx.comparison_voltages();
    let cubic_grid = ctx.cubic_voltages();
    for name in CONFIGURATIONS {
        let v = ctx.variant(name)?;
        let l = v.model.length_m;
        let cubic = ctx.cubic_at_drive(name)?;
        let exact = ctx.exact_at_drive(name)?;
        let modes = ctx.modes_at_drive(name)?;
        let convergence = ctx.modal_convergence(name)?;
        let truncation = ctx.single_mode_truncations(name)?;
        for (i, &volt) in file_voltages.iter().enumerate() {
            let c = cubic_grid.iter().position(|&x| x == volt).map(|k| cubic[k]);
            let e = grid.iter().position(|&x| x == volt).map(|k| &exact[k]);
            let mm = |a: Option<f64>| a.map(|a| fmt_sig(a * 1e3)).unwrap_or_else(|| "—".into());
            let mut row = vec![
                format!("`{name}`"),
                format!("{volt:.0}"),
                mm(c.and_then(|c| c.0)),
                mm(c.and_then(|c| c.1)),
            ];
            for (_, tips) in modes {
                row.push(mm(tips.get(i).copied()));
            }
            row.push(verdict_cell(&convergence[i].check));
            let t = &truncation[i];
            row.push(format!(
                "{:+.2}% ({})",
                100.0 * t.relative_difference,
                verdict_cell(&t.check)
            ));
            row.push(mm(e.map(|e| e.tip_first_harmonic_m)));
            row.push(
                e.map(|e| {
                    format!(
                        "{} / {}",
                        fmt_sig(tip_over_length_angle_rad(e.tip_first_harmonic_m, l).to_degrees()),
                        fmt_sig(e.chord_angle_rad.max_abs().to_degrees())
                    )
                })
                .unwrap_or_else(|| "—".into()),
            );
            row.push(
                e.map(|e| fmt_sig(e.max_link_angle_rad.to_degrees()))
                    .unwrap_or_else(|| "—".into()),
            );
            rows.push(row);
        }
    }
    Ok(rows)
}

/// The model forms' names, as the columns of [`forms_rows`] (transposed into rows).
fn forms_header(max_modes: usize) -> Vec<String> {
    let mut header: Vec<String> = vec![
        "configuration".into(),
        "voltage (V)".into(),
        "cubic, multiple scales (mm)".into(),
        "cubic, time integration (mm)".into(),
    ];
    for n in 1..=max_modes {
        header.push(format!("{n} mode{} (mm)", if n > 1 { "s" } else { "" }));
    }
    header.extend([
        format!(
            "`{}`: {max_modes} against {} modes",
            MODAL_CONVERGENCE.name,
            max_modes - 1
        ),
        format!(
            "1 mode against {max_modes} modes; `{}`",
            SINGLE_MODE_TRUNCATION.name
        ),
        "exact wing (mm)".into(),
        "exact: tan β = v/l / chord angle (deg)".into(),
        "exact: largest link rotation (deg)".into(),
    ]);
    header
}

/// What the N-mode convergence and the single-mode truncation checks find, per
/// configuration, in sentences for the chapter's text.
fn truncation(ctx: &Context) -> Result<String> {
    let mut s = String::new();
    for name in CONFIGURATIONS {
        let conv = ctx.modal_convergence(name)?;
        let trunc = ctx.single_mode_truncations(name)?;
        let volts: Vec<String> = conv.iter().map(|c| format!("{:.0}", c.voltage_v)).collect();
        let n = conv.first().map_or(0, |c| c.mode_count());
        let changes: Vec<String> = conv.iter().map(|c| pct(c.check.value)).collect();
        let diffs: Vec<String> = trunc
            .iter()
            .map(|t| format!("{:+.2}%", 100.0 * t.relative_difference))
            .collect();
        let verdicts: Vec<&str> = trunc
            .iter()
            .map(|t| if t.check.ok { "holds" } else { "fails" })
            .collect();
        let _ = writeln!(
            s,
            "- `{name}` at {} V, {} Hz: {n} modes change the tip by {} from {} modes \
             (`{}` {}, limit {}); the single mode differs from {n} modes by {} \
             (`{}`: {}, limit {}).",
            volts.join(" / "),
            fmt_sig(ctx.variant(name)?.model.drive_hz()),
            changes.join(" / "),
            n.saturating_sub(1),
            MODAL_CONVERGENCE.name,
            if conv.iter().all(|c| c.check.ok) {
                "holds at each"
            } else {
                "fails somewhere"
            },
            pct(MODAL_CONVERGENCE.limit),
            diffs.join(" / "),
            SINGLE_MODE_TRUNCATION.name,
            verdicts.join(" / "),
            pct(SINGLE_MODE_TRUNCATION.limit),
        );
    }
    Ok(s)
}

/// A check's value (a relative difference, as a percentage with two decimals) and verdict.
fn verdict_cell(c: &Check) -> String {
    format!("{} {}", pct(c.value), if c.ok { "holds" } else { "fails" })
}

/// A non-negative fraction as a percentage with two decimals ("0.42%").
fn pct(fraction: f64) -> String {
    format!("{:.2}%", 100.0 * fraction)
}

/// The exact wing's convergence in the links, and its natural frequencies against the
/// stepped Euler–Bernoulli beam.
fn convergence(ctx: &Context) -> Result<String> {
    let mut s = String::new();
    for name in CONFIGURATIONS {
        let c = ctx.exact_convergence(name)?;
        let wing = ctx.exact_wing(name)?;
        let model = &ctx.variant(name)?.model;
        let cells: Vec<String> = c
            .by_links
            .iter()
            .map(|(m, a)| format!("{m} links: {} mm", fmt_sig(a * 1e3)))
            .collect();
        let f1 = wing.natural_frequencies_rad_s()[0] / (2.0 * std::f64::consts::PI);
        let eb = model.mode.characteristic_omega_rad_s / (2.0 * std::f64::consts::PI);
        // The observed order of convergence from the last three link counts (each doubling).
        let order = match c.by_links.as_slice() {
            [.., (_, a), (_, b), (_, d)] => format!("{:.2}", ((a - b) / (b - d)).abs().log2()),
            _ => "not measured (fewer than three link counts)".into(),
        };
        let _ = writeln!(
            s,
            "- `{name}` at {:.0} V, {} Hz: {}; observed order of convergence {order} (the \
             Richardson extrapolation assumes 2), Richardson limit {} mm ({} links are {} from \
             it). First natural frequency of the {}-link chain {} Hz against {} Hz of the \
             stepped Euler–Bernoulli beam ({}).",
            ctx.top_voltage(),
            fmt_sig(model.drive_hz()),
            cells.join(", "),
            fmt_sig(c.richardson_m * 1e3),
            wing.chain.links(),
            fmt_percent(c.by_links.last().map(|x| x.1).unwrap_or(f64::NAN) / c.richardson_m - 1.0),
            wing.chain.links(),
            fmt_sig(f1),
            fmt_sig(eb),
            fmt_percent(f1 / eb - 1.0)
        );
    }
    Ok(s)
}

/// What the comparisons say of the limits: the cubic single mode with every term kept
/// against the exact wing at the drive, over the voltage grid (`paper`'s structure).
fn limits(ctx: &Context) -> Result<String> {
    let v = ctx.variant("paper")?;
    let all_terms = v.model.clone().with_options(StructuralOptions {
        inertia_nonlinearity: true,
        ..v.model.options
    })?;
    let exact = ctx.exact_at_drive("paper")?;
    let grid = ctx.comparison_voltages();
    let l = v.model.length_m;
    let mut rows = vec![];
    let mut first_beyond: Option<f64> = None;
    // The largest disagreement among the points inside both limits, measured not assumed.
    let mut worst_inside: Option<f64> = None;
    for (&volt, e) in grid.iter().zip(exact) {
        let cubic = all_terms
            .integrate_from(volt, ModalState::default())
            .map(|s| s.first_harmonic_m)
            .ok();
        let ex = e.tip_first_harmonic_m;
        let diff = cubic.map(|c| (c - ex) / ex);
        if diff.is_some_and(|d| d.abs() > MODEL_FORM_DISAGREEMENT) && first_beyond.is_none() {
            first_beyond = Some(ex / l);
        }
        let inside =
            ex / l <= TIP_OVER_LENGTH_LIMIT && ex * v.model.max_abs_slope_per_m <= TIP_SLOPE_LIMIT;
        if let (true, Some(d)) = (inside, diff) {
            worst_inside = Some(worst_inside.map_or(d.abs(), |w: f64| w.max(d.abs())));
        }
        rows.push(vec![
            format!("{volt:.0}"),
            fmt_sig(ex * 1e3),
            fmt_sig(ex / l),
            fmt_sig(ex * v.model.max_abs_slope_per_m),
            cubic
                .map(|c| fmt_sig(c * 1e3))
                .unwrap_or_else(|| "—".into()),
            diff.map(fmt_percent).unwrap_or_else(|| "—".into()),
        ]);
    }
    let mut s = markdown_table(
        &[
            "voltage (V)",
            "exact wing (mm)",
            "tip/l",
            "cubic estimate of the slope, a·max|φ'|",
            "cubic single mode, all terms (mm)",
            "cubic − exact",
        ],
        &rows,
    );
    let inside = match worst_inside {
        Some(w) => format!(
            "at the points of this grid inside both limits the cubic model and the exact wing \
             differ by at most {}",
            fmt_percent(w).trim_start_matches('+')
        ),
        None => "no point of this grid lies inside both limits".into(),
    };
    let _ = writeln!(
        s,
        "\nThe `paper` structure and damping at {} Hz, the cubic single mode with every term \
         (k3 kept) integrated from rest. It departs from the exact wing by more than {} first \
         at tip/l = {} on this grid. The command line's limits are tip/l ≤ {} and slope ≤ {} \
         (`piezowing_model::validity`); {inside}.",
        fmt_sig(v.model.drive_hz()),
        fmt_percent(MODEL_FORM_DISAGREEMENT).trim_start_matches('+'),
        first_beyond
            .map(fmt_sig)
            .unwrap_or_else(|| "none (no departure on the grid)".into()),
        TIP_OVER_LENGTH_LIMIT,
        TIP_SLOPE_LIMIT,
    );
    Ok(s)
}
