//! Beyond the paper, "How far the model holds": the cubic single mode against N modes and
//! the geometrically exact wing, at the drive over the voltage and at the highest voltage
//! over frequency.

use piezowing_model::error::Result;
use piezowing_model::structure::continuation::FrequencyResponse;
use piezowing_model::structure::model::StructuralModel;
use piezowing_model::structure::multimode::ModalConvergence;

use super::curves::{runs, Rows};
use crate::io::plot::{quoted, Chart, LineStyle, Reference, Series};
use crate::product::{Figure, Product};
use piezowing_core::context::Context;
use piezowing_core::inputs::figures::Window;
use piezowing_core::quantities::{Quantity, Volts};

pub fn forms_paper(ctx: &Context) -> Result<Vec<Product>> {
    Ok(vec![
        Product::Figure(forms_at_drive(ctx, "paper")?),
        Product::Figure(forms_over_frequency(ctx, "paper")?),
    ])
}

pub fn forms_consistent(ctx: &Context) -> Result<Vec<Product>> {
    Ok(vec![
        Product::Figure(forms_at_drive(ctx, "consistent")?),
        Product::Figure(forms_over_frequency(ctx, "consistent")?),
    ])
}

/// Tip amplitude against voltage at the drive: the cubic single mode by multiple scales and
/// by time integration, N modes, the exact wing.
fn forms_at_drive(ctx: &Context, name: &str) -> Result<Figure> {
    let v = ctx.variant(name)?;
    let model = &v.model;
    let voltages = ctx.comparison_voltages();
    let cubic_voltages = ctx.cubic_voltages();
    let cubic = ctx.cubic_at_drive(name)?;
    let exact = ctx.exact_at_drive(name)?;
    let modes = ctx.modes_at_drive(name)?;
    let file_voltages = &ctx.inputs.wing.drive.voltages_v;
    let fig = format!("model_forms_{name}");
    let mut chart = Chart::new(
        &format!(
            "Tip amplitude at {:.0} Hz, {}: cubic single mode, N modes, exact wing",
            model.drive_hz(),
            quoted(name)
        ),
        "voltage amplitude (V)",
        "tip amplitude, first harmonic (mm)",
    );
    let mut rows = Rows::default();
    let [mms, integration] = cubic_series(&mut rows, model.drive_hz(), &cubic_voltages, cubic);
    let ex: Vec<(f64, f64)> = voltages
        .iter()
        .zip(exact)
        .map(|(&volt, r)| (volt, r.tip_first_harmonic_m * 1e3))
        .collect();
    for (&volt, r) in voltages.iter().zip(exact) {
        rows.push(
            "exact_wing",
            volt,
            model.drive_hz(),
            r.tip_first_harmonic_m,
            None,
        );
    }
    chart.series.push(mms);
    chart.series.push(integration);
    chart.series.push(Series::new(
        &format!(
            "geometrically exact wing ({} links)",
            ctx.exact_wing(name)?.chain.links()
        ),
        ex,
        LineStyle::Solid,
        2,
    ));
    let convergence = ctx.modal_convergence(name)?;
    push_modes(
        &mut chart,
        &mut rows,
        model.drive_hz(),
        (file_voltages, modes),
        convergence,
    );
    push_paper_tips_and_limit(&mut chart, ctx, model);
    // The axis spans the curves drawn; a paper value or limit far above them is named.
    chart.fit_y_to_series(1.6);
    Ok(Figure {
        table: rows.table(&fig, "drive_hz"),
        name: fig,
        chart,
    })
}

/// The cubic single mode at the drive (`drive_hz`) over `voltages`, by multiple scales and by
/// time integration: their rows, and their two series.
fn cubic_series(
    rows: &mut Rows,
    drive_hz: f64,
    voltages: &[f64],
    cubic: &[(Option<f64>, Option<f64>)],
) -> [Series; 2] {
    let mut mms = vec![];
    let mut integration = vec![];
    for (&volt, &(a_mms, a_int)) in voltages.iter().zip(cubic) {
        if let Some(a) = a_mms {
            rows.push("cubic_mms", volt, drive_hz, a, None);
            mms.push((volt, a * 1e3));
        }
        if let Some(a) = a_int {
            rows.push("cubic_integration", volt, drive_hz, a, None);
            integration.push((volt, a * 1e3));
        }
    }
    [
        Series::new(
            "cubic single mode, multiple scales (Eq. 13)",
            mms,
            LineStyle::Dashed,
            0,
        ),
        Series::new(
            "cubic single mode, time integration (Eq. 11)",
            integration,
            LineStyle::Solid,
            0,
        ),
    ]
}

/// N modes at the drive (`drive_hz`) at the file's voltages: every N into the table, the last
/// N drawn, labelled with its convergence check at the worst of the file's voltages.
fn push_modes(
    chart: &mut Chart,
    rows: &mut Rows,
    drive_hz: f64,
    (file_voltages, modes): (&[f64], &[(usize, Vec<f64>)]),
    convergence: &[ModalConvergence],
) {
    for (n, tips) in modes {
        for (&volt, &a) in file_voltages.iter().zip(tips) {
            rows.push(&format!("modes_{n}"), volt, drive_hz, a, None);
        }
    }
    if let (Some((n, tips)), Some(worst)) = (
        modes.last(),
        convergence
            .iter()
            .map(|c| &c.check)
            .max_by(|a, b| a.value.total_cmp(&b.value)),
    ) {
        chart.series.push(Series::new(
            &format!(
                "{n} modes, {} ({n} vs {}: at most {:.2}%, limit {:.0}%)",
                if convergence.iter().all(|c| c.check.ok) {
                    "converged"
                } else {
                    "NOT converged"
                },
                n - 1,
                100.0 * worst.value,
                100.0 * worst.limit
            ),
            file_voltages
                .iter()
                .zip(tips)
                .map(|(&volt, &a)| (volt, a * 1e3))
                .collect(),
            LineStyle::Squares,
            3,
        ));
    }
}

/// The paper's tips at the file's voltages as points, and the cubic single mode's validity
/// limit on tip/l.
fn push_paper_tips_and_limit(chart: &mut Chart, ctx: &Context, model: &StructuralModel) {
    let file_voltages = &ctx.inputs.wing.drive.voltages_v;
    for &volt in file_voltages {
        if let Some(t) = ctx
            .inputs
            .targets
            .get(Quantity::TipAmplitude(Volts::of(volt)))
        {
            chart.references.push(Reference::Point {
                x: volt,
                y: t.value,
                label: format!("paper: {} mm at {volt:.0} V", t.value),
            });
        }
    }
    chart.references.push(Reference::Horizontal {
        y: model.length_m * 1e3 * piezowing_model::validity::TIP_OVER_LENGTH_LIMIT,
        label: format!(
            "validity limit tip/l = {} of the cubic single mode",
            piezowing_model::validity::TIP_OVER_LENGTH_LIMIT
        ),
    });
}

/// The frequency response at the highest voltage: cubic continuation, N = 1 and N modes
/// swept, the exact wing swept, up and down.
fn forms_over_frequency(ctx: &Context, name: &str) -> Result<Figure> {
    let v = ctx.variant(name)?;
    let model = &v.model;
    let i = piezowing_core::beyond::config_index(name)?;
    let settings = ctx.inputs.figures.beyond;
    let window = settings.window[i];
    let top = ctx.top_voltage();
    let fig = format!("response_forms_{name}");
    let mut curves = ResponseCurves {
        chart: Chart::new(
            &format!(
                "Frequency response at {top:.0} V, {}: cubic single mode, N modes, exact wing",
                quoted(name)
            ),
            "drive frequency (Hz)",
            "tip amplitude, first harmonic (mm)",
        ),
        rows: Rows::default(),
        a_max: 0.0,
        top,
        window,
    };
    if let Some(response) = ctx.continuation(name)?.last() {
        curves.orbits(
            response,
            "cubic_continuation",
            "cubic single mode, Eq. (11) orbits (dashed unstable)",
            LineStyle::Solid,
            0,
        );
    }
    if !model.options.inertia_nonlinearity {
        curves.orbits(
            ctx.continuation_all_terms(name)?,
            "cubic_all_terms_continuation",
            "cubic single mode with k3 kept (every term), Eq. (11) orbits",
            LineStyle::Dotted,
            4,
        );
    }
    let at_drive = modes_convergence_note(ctx.modal_convergence(name)?, top, settings.modes, model);
    for (converged, colour) in [(false, 1), (true, 3)] {
        let n = if converged { settings.modes } else { 1 };
        let r = ctx.modes_response(name, converged)?;
        for (dir, pts, style) in [
            ("up", &r.up, LineStyle::Squares),
            ("down", &r.down, LineStyle::Points),
        ] {
            curves.swept(
                format!("modes_{n}_sweep_{dir}"),
                if n > 1 && dir == "up" {
                    format!("{n} modes{at_drive}, swept {dir}")
                } else if n > 1 {
                    format!("{n} modes, swept {dir}")
                } else {
                    format!("1 mode, swept {dir}")
                },
                pts.iter()
                    .map(|p| (p.drive_hz, p.tip_first_harmonic_m, p.spectral_radius))
                    .collect(),
                (style, colour),
            );
        }
    }
    let exact = ctx.exact_response(name)?;
    for (dir, pts, style) in [
        ("up", &exact.up, LineStyle::Solid),
        ("down", &exact.down, LineStyle::Dotted),
    ] {
        curves.swept(
            format!("exact_sweep_{dir}"),
            format!(
                "exact wing ({} links), swept {dir}",
                settings.response_links
            ),
            pts.iter()
                .map(|p| (p.drive_hz, p.tip_first_harmonic_m, p.spectral_radius))
                .collect(),
            (style, 2),
        );
    }
    let ResponseCurves {
        mut chart,
        rows,
        a_max,
        ..
    } = curves;
    chart.references.push(Reference::Horizontal {
        y: model.length_m * 1e3,
        label: format!("wing length {:.0} mm", model.length_m * 1e3),
    });
    chart.references.push(Reference::Vertical {
        x: model.drive_hz(),
        label: format!("the paper's drive {:.0} Hz", model.drive_hz()),
    });
    chart.x_range = Some((window.from_hz, window.to_hz));
    chart.y_range = Some((0.0, a_max * 1.8));
    chart.name_off_axis();
    Ok(Figure {
        table: rows.table(&fig, "f_hz"),
        name: fig,
        chart,
    })
}

/// The curves of a frequency response at the highest voltage `top` over `window`, drawn and
/// tabled together, with the largest amplitude drawn (mm) for the axis.
struct ResponseCurves {
    chart: Chart,
    rows: Rows,
    a_max: f64,
    top: f64,
    window: Window,
}

impl ResponseCurves {
    /// One continuation's orbits in the window: rows, and a series per run of stability
    /// (`stable_style` where stable, dashed where not).
    fn orbits(
        &mut self,
        response: &FrequencyResponse,
        curve: &str,
        label: &str,
        stable_style: LineStyle,
        colour: usize,
    ) {
        let window = self.window;
        let pts: Vec<(f64, f64, bool)> = response
            .points
            .iter()
            .filter(|p| p.drive_hz >= window.from_hz && p.drive_hz <= window.to_hz)
            .map(|p| (p.drive_hz, p.first_harmonic_m * 1e3, p.stable))
            .collect();
        for &(f, a, s) in &pts {
            self.rows.push(curve, self.top, f, a * 1e-3, Some(s));
            self.a_max = self.a_max.max(a);
        }
        for (k, (stable, run)) in runs(&pts).into_iter().enumerate() {
            let style = if stable {
                stable_style
            } else {
                LineStyle::Dashed
            };
            self.chart.series.push(Series::new(
                if k == 0 { label } else { "" },
                run,
                style,
                colour,
            ));
        }
    }

    /// A swept response: its rows (stable where the period map's spectral radius is below 1)
    /// and its curve, as (drive Hz, tip first-harmonic amplitude m, spectral radius).
    fn swept(
        &mut self,
        curve: String,
        label: String,
        points: Vec<(f64, f64, f64)>,
        (style, colour): (LineStyle, usize),
    ) {
        for &(hz, a, radius) in &points {
            self.rows.push(&curve, self.top, hz, a, Some(radius < 1.0));
            self.a_max = self.a_max.max(a * 1e3);
        }
        self.chart.series.push(Series::new(
            &label,
            points.iter().map(|&(hz, a, _)| (hz, a * 1e3)).collect(),
            style,
            colour,
        ));
    }
}

/// The N-mode curve's note, N = `modes`: converged in N at the drive (the model-forms
/// table's check, at the file's voltages), not checked over the window.
fn modes_convergence_note(
    convergence: &[ModalConvergence],
    top: f64,
    modes: usize,
    model: &StructuralModel,
) -> String {
    convergence
        .iter()
        .find(|c| c.voltage_v == top && c.mode_count() == modes)
        .map(|c| {
            format!(
                " ({} at {:.0} Hz)",
                if c.check.ok {
                    "converged"
                } else {
                    "NOT converged"
                },
                model.drive_hz(),
            )
        })
        .unwrap_or_else(|| " (N not checked)".into())
}
