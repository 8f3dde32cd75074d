//! Beyond the paper, "How far the model holds": the periodic orbits of Eq. (11) by
//! continuation beside every multiple-scales branch, its backbone and slow sweeps.

use std::f64::consts::PI;

use piezowing_model::error::Result;
use piezowing_model::structure::continuation::FrequencyResponse;
use piezowing_model::structure::mms;
use piezowing_model::structure::model::StructuralModel;
use piezowing_model::structure::sweep::Sweep;

use super::curves::{runs, Rows};
use crate::io::plot::{quoted, Chart, LineStyle, Reference, Series};
use crate::product::{Figure, Product};
use piezowing_core::context::Context;
use piezowing_core::inputs::figures::Window;

pub fn continuation_paper(ctx: &Context) -> Result<Vec<Product>> {
    Ok(vec![Product::Figure(continuation(ctx, "paper")?)])
}

pub fn continuation_consistent(ctx: &Context) -> Result<Vec<Product>> {
    Ok(vec![Product::Figure(continuation(ctx, "consistent")?)])
}

/// The continuation figure of one configuration: its periodic orbits of Eq. (11) at each
/// voltage with every multiple-scales branch and the folds, the slow sweeps, the backbone,
/// the wing's length and the paper's drive.
fn continuation(ctx: &Context, name: &str) -> Result<Figure> {
    let v = ctx.variant(name)?;
    let model = &v.model;
    let settings = ctx.inputs.figures.beyond;
    let window = settings.continuation;
    let fig = format!("continuation_{name}");
    let mut chart = Chart::new(
        &format!(
            "Periodic orbits of Eq. (11), {}: continuation, multiple scales, slow sweeps",
            quoted(name)
        ),
        "drive frequency (Hz)",
        "tip amplitude, first harmonic (mm)",
    );
    let mut rows = Rows::default();
    let mut a_max: f64 = 0.0;
    for (i, response) in ctx.continuation(name)?.iter().enumerate() {
        a_max = a_max.max(push_orbits(&mut chart, &mut rows, i, response));
        push_mms_branches(&mut chart, &mut rows, model, window, i, response.voltage_v);
        push_folds(&mut chart, response);
    }
    push_slow_sweeps(&mut chart, &mut rows, ctx.slow_sweep(name)?);
    chart.series.push(backbone_series(model, a_max, window));
    chart.references.push(Reference::Horizontal {
        y: model.length_m * 1e3,
        label: format!("wing length {:.0} mm", model.length_m * 1e3),
    });
    chart.references.push(Reference::Vertical {
        x: model.drive_hz(),
        label: format!("the paper's drive {:.0} Hz", model.drive_hz()),
    });
    chart.x_range = Some((window.from_hz, window.to_hz));
    // Head room for the legend above the curves; the wing length shows where it is in range.
    chart.y_range = Some((0.0, (a_max * 2.1).max(1e-6)));
    chart.name_off_axis();
    Ok(Figure {
        table: rows.table(&fig, "f_hz"),
        name: fig,
        chart,
    })
}

/// The orbits of one voltage (`i`-th colour), solid where stable and dashed where not, into
/// the chart and the table; returns their largest first harmonic (mm).
fn push_orbits(chart: &mut Chart, rows: &mut Rows, i: usize, response: &FrequencyResponse) -> f64 {
    let volt = response.voltage_v;
    let mut a_max: f64 = 0.0;
    let pts: Vec<(f64, f64, bool)> = response
        .points
        .iter()
        .map(|p| (p.drive_hz, p.first_harmonic_m * 1e3, p.stable))
        .collect();
    for p in &response.points {
        rows.push(
            "continuation",
            volt,
            p.drive_hz,
            p.first_harmonic_m,
            Some(p.stable),
        );
        a_max = a_max.max(p.first_harmonic_m * 1e3);
    }
    for (k, (stable, run)) in runs(&pts).into_iter().enumerate() {
        let label = if k == 0 {
            format!("{volt:.0} V, Eq. (11) orbits (solid stable, dashed unstable)")
        } else {
            String::new()
        };
        chart.series.push(Series::new(
            &label,
            run,
            if stable {
                LineStyle::Solid
            } else {
                LineStyle::Dashed
            },
            i,
        ));
    }
    a_max
}

/// Every multiple-scales branch of Eq. (13) at voltage `volt`, sampled on a fine grid over
/// the window: every sample into the table, every sixth drawn as a dot.
fn push_mms_branches(
    chart: &mut Chart,
    rows: &mut Rows,
    model: &StructuralModel,
    window: Window,
    i: usize,
    volt: f64,
) {
    let n = 241;
    let mut mms_pts = vec![];
    for j in 0..n {
        let f = window.from_hz + (window.to_hz - window.from_hz) * j as f64 / (n - 1) as f64;
        let (_, branches) = model.mms_at(volt, 2.0 * PI * f);
        for b in branches {
            rows.push("multiple_scales", volt, f, b.amplitude_m, Some(b.stable));
            // Every sixth sample drawn: the dots mark the branches without burying the
            // continuation's curves under them (the CSV keeps every sample).
            if j % 6 == 0 {
                mms_pts.push((f, b.amplitude_m * 1e3));
            }
        }
    }
    chart.series.push(Series::new(
        if i == 0 {
            "multiple-scales branches, Eq. (13) (all)"
        } else {
            ""
        },
        mms_pts,
        LineStyle::Points,
        i,
    ));
}

/// The folds of one voltage's orbits as points, one legend entry for all of them (their
/// frequencies are in the book's table).
fn push_folds(chart: &mut Chart, response: &FrequencyResponse) {
    for f in &response.folds {
        let first = chart
            .references
            .iter()
            .all(|r| !matches!(r, Reference::Point { .. }));
        chart.references.push(Reference::Point {
            x: f.orbit.drive_hz,
            y: f.orbit.first_harmonic_m * 1e3,
            label: if first {
                "folds (saddle-node bifurcations of the orbits)".into()
            } else {
                String::new()
            },
        });
    }
}

/// The slow sweeps up and down by time integration: every step into the table, every fourth
/// drawn.
fn push_slow_sweeps(chart: &mut Chart, rows: &mut Rows, sweep: &Sweep) {
    let volt = sweep.voltage_v;
    for (dir, steps, style, colour) in [
        ("sweep_up", &sweep.up, LineStyle::Squares, 3),
        ("sweep_down", &sweep.down, LineStyle::Points, 4),
    ] {
        for s in steps {
            rows.push(dir, volt, s.drive_hz, s.first_harmonic_m, None);
        }
        let pts: Vec<(f64, f64)> = steps
            .iter()
            .step_by(4)
            .map(|s| (s.drive_hz, s.first_harmonic_m * 1e3))
            .collect();
        chart.series.push(Series::new(
            &format!(
                "{volt:.0} V, slow sweep {} (time integration)",
                if dir == "sweep_up" { "up" } else { "down" }
            ),
            pts,
            style,
            colour,
        ));
    }
}

/// The multiple-scales backbone ω(a) of Eq. (13) up to 1.05 a_max (a_max in mm), within the
/// window.
fn backbone_series(model: &StructuralModel, a_max: f64, window: Window) -> Series {
    let backbone: Vec<(f64, f64)> = (0..=100)
        .map(|j| {
            let a = a_max * 1.05e-3 * j as f64 / 100.0;
            (
                mms::backbone_rad_s(&model.coefficients, a, model.options.mms_equation)
                    / (2.0 * PI),
                a * 1e3,
            )
        })
        .filter(|(f, _)| *f >= window.from_hz && *f <= window.to_hz)
        .collect();
    Series::new("multiple-scales backbone", backbone, LineStyle::Dotted, 5)
}
