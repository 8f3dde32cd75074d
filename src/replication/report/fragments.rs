//! The Markdown fragments of the book (`book/src/generated/*.md`): tables and sentences with
//! numbers, written from the report so that no number in the book is typed by hand.

use std::f64::consts::PI;
use std::fmt::Write as _;

use piezowing_model::aero::flight::grams_force;
use piezowing_model::choice::Choice;
use piezowing_model::error::Result;
use piezowing_model::structure::options::AmplitudeSource;

use super::format::shown;
use super::format::{fmt_percent, fmt_plain, fmt_sig, markdown_table};
use super::search_fragments::{ablation_markdown, aero_search_markdown, structure_search_markdown};
use super::Report;
use crate::product::Product;
use piezowing_core::context::{Context, CONFIGURATIONS};
use piezowing_core::headline::{HeadlineValue, ValueKind};
use piezowing_core::inputs::targets::{PaperTargets, ToleranceKind};
use piezowing_core::quantities::Quantity;

fn fragment(name: &str, text: String) -> Product {
    Product::Fragment {
        name: name.into(),
        text,
    }
}

/// Every fragment of the report.
pub fn all(report: &Report, ctx: &Context, mismatches: &[String]) -> Result<Vec<Product>> {
    Ok(vec![
        fragment(
            "headline_table",
            headline_markdown(report, &ctx.inputs.targets),
        ),
        fragment(
            "structure_search",
            structure_search_markdown(&report.structure_trials, mismatches),
        ),
        fragment("aero_search", aero_search_markdown(&report.aero_trials)),
        fragment("aero_ablation", ablation_markdown(&report.ablation)),
        fragment("aero_numbers", aero_numbers_markdown(report)),
        fragment("structure_numbers", structure_numbers(ctx)?),
        fragment("coefficients", coefficients(ctx)?),
        fragment("calibration", calibration(ctx)?),
        fragment("microcantilever", microcantilever(ctx)?),
        fragment(
            "verification",
            super::verification::verification_markdown(ctx)?,
        ),
    ])
}

/// The numbers beyond the paper, both configurations side by side, each with the verdict of
/// the result it comes from.
pub fn beyond_markdown(beyond: &[HeadlineValue]) -> String {
    let mut rows = vec![];
    let mut seen: Vec<Quantity> = vec![];
    for v in beyond {
        // The design's rows have their own table (chapter "Design your own wing").
        let design = matches!(
            v.quantity,
            Quantity::Design(_) | Quantity::DesignLift(_) | Quantity::DesignPayload(_)
        );
        if design || seen.contains(&v.quantity) {
            continue;
        }
        seen.push(v.quantity);
        let mut row = vec![format!("`{}` ({})", v.quantity, v.quantity.unit())];
        for config in CONFIGURATIONS {
            match beyond
                .iter()
                .find(|r| r.quantity == v.quantity && r.config == config)
            {
                Some(r) => row.extend([shown(r), holds(r)]),
                None => row.extend(["—".to_string(), "—".to_string()]),
            }
        }
        rows.push(row);
    }
    let mut s = markdown_table(
        &[
            "quantity (unit)",
            "`paper`",
            "model holds",
            "`consistent`",
            "model holds",
        ],
        &rows,
    );
    s.push_str(
        "\nAll from `data/beyond.csv`. \"none in range\": no fold or jump in the continuation's or \
         the sweep's range. The exact wing has no small-rotation limit to check: its verdict is \
         `exact_discretisation`, its tip at the configured links against the Richardson limit at \
         the highest voltage (the convergence below; for the calibrated wing at its own \
         damping).\n",
    );
    s
}

/// Whether the model holds where a value was computed: "yes", or "**no**" with the failed
/// checks' names.
pub fn holds(v: &HeadlineValue) -> String {
    match &v.validity {
        None => "not checked".into(),
        Some(x) if x.ok => "yes".into(),
        Some(x) => format!(
            "**no**: {}",
            x.failures()
                .map(|c| format!("`{}`", c.name))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// A configuration's cells of the headline table: "value (error)", whether it reproduces,
/// and whether the model holds where it was computed.
fn cell(v: Option<&HeadlineValue>, targets: &PaperTargets) -> [String; 3] {
    let Some(v) = v else {
        return ["—".into(), "—".into(), "—".into()];
    };
    let value = shown(v);
    let Some(t) = targets.get(v.quantity) else {
        return [value, "—".into(), holds(v)];
    };
    let err = match (t.tolerance_kind, v.value) {
        (_, None) => return [value, "**no**".into(), holds(v)],
        (ToleranceKind::Sign, _) => "sign".into(),
        (ToleranceKind::Absolute, Some(x)) => format!("{:+.2} {}", x - t.value, t.unit),
        (ToleranceKind::Relative, Some(x)) => fmt_percent((x - t.value) / t.value),
    };
    let repro = match (v.reproduces(t), v.kind) {
        (true, ValueKind::Calibrated) => "yes (fitted)".into(),
        (true, ValueKind::FromCalibration) => "yes (from the fit)".into(),
        (true, ValueKind::Derived) => "yes (derived)".into(),
        (true, _) => "yes".into(),
        (false, ValueKind::SweepEnd) => "**no** (no maximum)".into(),
        (false, ValueKind::Derived) => "**no** (derived)".into(),
        (false, _) => "**no**".into(),
    };
    [format!("{value} ({err})"), repro, holds(v)]
}

/// Which row of the opening page's counts a kind belongs to: 0 independent predictions (a
/// sweep end is a miss), 1 the calibration target and what is computed from it alone, 2
/// numbers derived from a prediction, 3 the claims the option searches scored.
pub fn count_slot(kind: ValueKind) -> usize {
    match kind {
        ValueKind::Prediction | ValueKind::SweepEnd | ValueKind::Beyond => 0,
        ValueKind::Calibrated | ValueKind::FromCalibration => 1,
        ValueKind::Derived => 2,
        ValueKind::Selected => 3,
    }
}

/// The counts of a configuration: (reproduced, of) for predictions, the calibration target
/// with what follows from it, and derived numbers. Each claim of the paper is counted once
/// ([`Quantity::claim`]: the signs of the thrust at the check angle at three voltages are one
/// claim), and it is reproduced when every number of it is.
pub fn counts(
    values: &[HeadlineValue],
    config: &str,
    targets: &PaperTargets,
) -> [(usize, usize); 4] {
    // (slot, claim) → reproduced so far.
    let mut claims: Vec<(usize, String, bool)> = vec![];
    for v in values.iter().filter(|v| v.config == config) {
        let Some(t) = targets.get(v.quantity) else {
            continue;
        };
        let (slot, claim, ok) = (count_slot(v.kind), v.quantity.claim(), v.reproduces(t));
        match claims.iter_mut().find(|c| c.0 == slot && c.1 == claim) {
            Some(c) => c.2 &= ok,
            None => claims.push((slot, claim, ok)),
        }
    }
    let mut out = [(0, 0); 4];
    for (slot, _, ok) in claims {
        out[slot].1 += 1;
        out[slot].0 += usize::from(ok);
    }
    out
}

/// The report's numbers: one table per configuration (so that each fits the page), every
/// number the paper quotes beside the configuration's, then the counts and tolerances.
fn headline_markdown(report: &Report, targets: &PaperTargets) -> String {
    let mut s = String::new();
    for config in CONFIGURATIONS {
        let mut rows = vec![];
        for v in report.values.iter().filter(|v| v.config == config) {
            let quoted = match targets.get(v.quantity) {
                Some(t) if t.tolerance_kind == ToleranceKind::Sign => "negative".to_string(),
                Some(t) => fmt_sig(t.value),
                None => "—".into(),
            };
            let mut row = vec![format!("`{}` ({})", v.quantity, v.quantity.unit()), quoted];
            row.extend(cell(Some(v), targets));
            rows.push(row);
        }
        let _ = writeln!(s, "The `{config}` configuration:\n");
        s.push_str(&markdown_table(
            &[
                "quantity (unit)",
                "the paper",
                "model (error)",
                "reproduced",
                "model holds",
            ],
            &rows,
        ));
        s.push('\n');
    }
    for config in CONFIGURATIONS {
        let [p, c, d, selected] = counts(&report.values, config, targets);
        let trusted = report
            .values
            .iter()
            .filter(|v| v.config == config && targets.get(v.quantity).is_some())
            .filter(|v| v.validity.as_ref().is_some_and(|x| x.ok))
            .count();
        let quoted = report
            .values
            .iter()
            .filter(|v| v.config == config && targets.get(v.quantity).is_some())
            .count();
        let _ = writeln!(
            s,
            "\nThe `{config}` configuration, each claim of the paper counted once (the signs of \
             the thrust at the check angle are one claim): {} of {} independent predictions \
             reproduced within our tolerances; {} of {} selected claims (scored by the option \
             search that chose the reading, so not independent); {} of {} for the calibration \
             target and what is computed from it alone (matched by construction); {} of {} \
             derived numbers (flapping angles from tip amplitudes, the payload from the lift). \
             Of its {quoted} numbers the paper quotes, {trusted} were computed where every check \
             of the model passes.",
            p.0, p.1, selected.0, selected.1, c.0, c.1, d.0, d.1,
        );
    }
    let _ = writeln!(
        s,
        "\nOur tolerances, not the paper's (it states none; `data/params/paper_targets.toml`): \
         {}. A maximum at the end of its sweep is no maximum and never counts as reproduced. \"Model holds\" is the verdict of the result \
         the number comes from (its checks and their limits are in [Where the model \
         holds](validity.md)): a reproduced number computed where the model's assumptions fail \
         matches the paper without being a trustworthy answer.",
        tolerance_groups(targets)
    );
    s
}

/// The tolerances of the targets, grouped, in words: "±5% for the other 8 numbers; ±1.5 deg
/// for flapping angle at 90 V, flapping angle at 120 V; …".
pub fn tolerance_groups(targets: &PaperTargets) -> String {
    let mut groups: Vec<(String, Vec<String>)> = vec![];
    for (q, t) in &targets.targets {
        let what = match t.tolerance_kind {
            ToleranceKind::Relative => format!("±{}%", fmt_plain(100.0 * t.tolerance)),
            ToleranceKind::Absolute => format!("±{} {}", fmt_plain(t.tolerance), t.unit),
            ToleranceKind::Sign => "the sign".to_string(),
        };
        match groups.iter_mut().find(|g| g.0 == what) {
            Some(g) => g.1.push(q.describe()),
            None => groups.push((what, vec![q.describe()])),
        }
    }
    // The largest group last, as "the other" numbers.
    groups.sort_by_key(|g| g.1.len());
    groups
        .into_iter()
        .map(|(what, names)| {
            if names.len() <= 3 {
                format!("{what} for {}", names.join(", "))
            } else {
                format!("{what} for the other {} numbers", names.len())
            }
        })
        .collect::<Vec<_>>()
        .join("; ")
}

fn aero_numbers_markdown(report: &Report) -> String {
    let mut s = String::new();
    for config in CONFIGURATIONS {
        let _ = writeln!(s, "- configuration `{config}`:");
        for v in report.values.iter().filter(|v| v.config == config) {
            if matches!(
                v.quantity,
                Quantity::Lift(..)
                    | Quantity::Thrust(..)
                    | Quantity::Payload(..)
                    | Quantity::SpeedAtMaxLift(_)
                    | Quantity::ThetaAtMaxLift(_)
                    | Quantity::ThrustAtAngle(..)
            ) {
                let _ = writeln!(
                    s,
                    "  - `{}` = {}{}",
                    v.quantity,
                    match v.value {
                        Some(_) => format!("{} {}", shown(v), v.quantity.unit()),
                        None => shown(v),
                    },
                    if v.kind == ValueKind::SweepEnd {
                        " (at the sweep end: no interior maximum)"
                    } else {
                        ""
                    }
                );
            }
        }
    }
    s
}

fn structure_numbers(ctx: &Context) -> Result<String> {
    let case = &ctx.inputs.wing;
    let mut s = String::new();
    for name in CONFIGURATIONS {
        let v = ctx.variant(name)?;
        let m = &v.model;
        let _ =
            writeln!(
            s,
            "- `{}`: first natural frequency {} Hz (Galerkin Rayleigh quotient; the mode's own \
             characteristic value {} Hz), drive {} Hz, damping ratio ζ = {}{}.",
            v.name,
            fmt_sig(m.coefficients.frequency_hz()),
            fmt_sig(m.mode.characteristic_omega_rad_s / (2.0 * PI)),
            fmt_sig(m.drive_hz()),
            fmt_sig(m.damping_ratio),
            if v.calibration().is_some() { " (calibrated)" } else { " (assumed)" }
        );
        for &volt in &case.drive.voltages_v {
            let r = m.steady_response(volt);
            let ti = r.integration.as_ref().ok().map(|t| t.first_harmonic_m);
            let a = r.amplitude.as_ref().ok().copied();
            let _ = writeln!(
                s,
                "  - {volt:.0} V: tip amplitude {} mm by multiple scales, {} mm by time \
                 integration from rest; flapping angle {}° ({}, from the {} amplitude).",
                r.mms
                    .map(|b| fmt_sig(b.amplitude_m * 1e3))
                    .unwrap_or_else(|| "—".into()),
                ti.map(|a| fmt_sig(a * 1e3)).unwrap_or_else(|| "—".into()),
                a.map(|a| fmt_sig(m.flapping_angle_rad(a).to_degrees()))
                    .unwrap_or_else(|| "—".into()),
                m.options.flapping_angle.spelling(),
                match m.options.amplitude_source {
                    AmplitudeSource::Mms => "multiple-scales",
                    AmplitudeSource::TimeIntegration => "time-integration",
                    AmplitudeSource::Auto => "automatically chosen",
                }
            );
        }
    }
    let (p, c) = (ctx.variant("paper")?, ctx.variant("consistent")?);
    let top = case.drive.voltages_v.last().copied().unwrap_or(1.0);
    let _ = writeln!(
        s,
        "- The consistent first frequency is {}× the drive frequency; its tip amplitude at \
         the highest voltage is {}× the `paper` one.",
        fmt_sig(c.model.coefficients.frequency_hz() / c.model.drive_hz()),
        fmt_sig(c.amplitude(top)? / p.amplitude(top)?)
    );
    Ok(s)
}

fn coefficients(ctx: &Context) -> Result<String> {
    let (pv, cv) = (ctx.variant("paper")?, ctx.variant("consistent")?);
    let (p, c) = (&pv.model.coefficients, &cv.model.coefficients);
    let rows: Vec<Vec<String>> = [
        ("modal mass M", "kg", p.modal_mass_kg, c.modal_mass_kg),
        (
            "modal stiffness K",
            "N/m",
            p.modal_stiffness_n_m,
            c.modal_stiffness_n_m,
        ),
        ("ω", "rad/s", p.omega_rad_s, c.omega_rad_s),
        ("μ = 2ζω", "1/s", pv.model.mu_per_s(), cv.model.mu_per_s()),
        ("k1", "1/(V·m·s²)", p.k1, c.k1),
        ("k2", "1/(m²·s²)", p.k2, c.k2),
        ("k3", "1/m²", p.k3, c.k3),
        ("k4", "m/(V·s²)", p.k4, c.k4),
    ]
    .iter()
    .map(|(n, u, a, b)| vec![n.to_string(), u.to_string(), fmt_sig(*a), fmt_sig(*b)])
    .collect();
    let mut s = markdown_table(&["coefficient", "unit", "`paper`", "`consistent`"], &rows);
    let sec = &cv.model.sections;
    let covered = sec
        .covered_segment()
        .map(|g| fmt_sig(g.properties.bending_stiffness_n_m2))
        .unwrap_or_else(|| "—".into());
    let _ = writeln!(
        s,
        "\nSection data: neutral-axis shift y_n = {} µm (Eq. 4), piezo moment {} N·m/V, \
         covered-segment stiffness {} N·m² (composite) vs {} N·m² (Mylar alone).",
        fmt_sig(sec.neutral_axis_shift_m * 1e6),
        fmt_sig(sec.piezo_moment_per_volt),
        covered,
        fmt_sig(
            piezowing_model::structure::section::substrate_bending_stiffness(&ctx.inputs.wing.beam)
        ),
    );
    Ok(s)
}

fn calibration(ctx: &Context) -> Result<String> {
    let mut s = String::new();
    let mut count = 0;
    for name in CONFIGURATIONS {
        let v = ctx.variant(name)?;
        if let Some(cal) = v.calibration() {
            count += 1;
            let _ = writeln!(
                s,
                "- `{}`: the damping ratio ζ = {} is fitted (`calibrate_damping`: a scan of {} \
                 evaluations over a log grid, then bisection in log ζ on a bracket where the \
                 branch is continuous) so that the tip amplitude at {:.0} V equals the paper's \
                 `{}` = {} mm; the model then gives {} mm (relative residual {:.1e}, accepted \
                 below {:.0e}). Every other number of this configuration is a prediction.",
                v.name,
                fmt_sig(cal.damping_ratio),
                cal.evaluations,
                cal.voltage_v,
                cal.target,
                fmt_sig(cal.target_m * 1e3),
                fmt_sig(cal.achieved_m * 1e3),
                cal.relative_residual,
                cal.tolerance
            );
        }
    }
    let _ = writeln!(s, "\nCalibrated parameters in total: {count}.");
    Ok(s)
}

fn microcantilever(ctx: &Context) -> Result<String> {
    let mc = ctx.micro()?;
    let mut s = format!(
        "- First natural frequency {} kHz (exact stepped beam); drive at {} kHz; ζ = {} \
         (assumed); piezo moment {} N·m/V.\n",
        fmt_sig(mc.model.coefficients.frequency_hz() / 1e3),
        fmt_sig(mc.model.drive_hz() / 1e3),
        fmt_sig(mc.model.damping_ratio),
        fmt_sig(mc.model.sections.piezo_moment_per_volt)
    );
    for &volt in &ctx.inputs.micro.drive.voltages_v {
        let r = mc.model.steady_response(volt);
        let _ =
            writeln!(
            s,
            "- {volt} V: steady tip amplitude {} µm by time integration, {} µm by multiple scales.",
            r.integration
                .as_ref()
                .map(|t| fmt_sig(t.first_harmonic_m * 1e6))
                .unwrap_or_else(|_| "—".into()),
            r.mms.map(|b| fmt_sig(b.amplitude_m * 1e6)).unwrap_or_else(|| "—".into())
        );
    }
    Ok(s)
}

/// Lift in grams-force, for fragments elsewhere.
pub fn grams(newton: f64) -> String {
    fmt_sig(grams_force(newton))
}
