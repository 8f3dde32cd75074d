//! The study's figures (plotters, SVG and PNG, the embedded font): per output, the bars of S1
//! and ST of each input with their 95% bootstrap intervals; and per output, the histogram of
//! its samples with the nominal value, the paper's value and the 5–95% band.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use piezowing_model::error::{Error, Result};

use crate::io::plot::{input_words, quantity_words, quoted, register_font, tick_label, tick_step};
use piezowing_core::files::atomic::{stage, stage_bytes, Staged};
use piezowing_core::sensitivity::study::Study;

/// Two panels a row, so that at the book's 750 px column a label is still ~11 px high.
const PANEL: (u32, u32) = (540, 340);
const COLUMNS: usize = 2;
const CAPTION_FONT: u32 = 17;
const LABEL_FONT: u32 = 14;

/// Which figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Indices,
    Distributions,
}

fn size(study: &Study) -> (u32, u32) {
    let rows = study.outputs.len().div_ceil(COLUMNS) as u32;
    (PANEL.0 * COLUMNS as u32, PANEL.1 * rows + 40)
}

fn grid<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    study: &Study,
    title: &str,
    kind: Kind,
) -> std::result::Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (top, body) = root.split_vertically(40);
    top.draw(&Text::new(
        title.to_string(),
        (10, 10),
        ("sans-serif", 17).into_font(),
    ))
    .map_err(|e| e.to_string())?;
    let rows = study.outputs.len().div_ceil(COLUMNS);
    for (k, area) in body.split_evenly((rows, COLUMNS)).iter().enumerate() {
        if k < study.outputs.len() {
            match kind {
                Kind::Indices => indices_panel(area, study, k)?,
                Kind::Distributions => distribution_panel(area, study, k)?,
            }
        }
    }
    root.present().map_err(|e| e.to_string())
}

/// S1 (upper bar) and ST (lower bar) of each input for output k, whiskers ± the interval:
/// horizontal bars, so that every input's name has a row of its own.
fn indices_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    study: &Study,
    k: usize,
) -> std::result::Result<(), String> {
    let o = &study.outputs[k];
    let d = study.inputs.len();
    let caption = format!("{} ({})", quantity_words(&o.output), o.unit);
    let Some(ix) = &o.indices else {
        area.draw(&Text::new(
            format!("{caption}: no spread, no indices"),
            (20, 40),
            ("sans-serif", CAPTION_FONT).into_font(),
        ))
        .map_err(|e| e.to_string())?;
        return Ok(());
    };
    let top = ix
        .iter()
        .map(|r| (r.s1.value + r.s1.conf).max(r.st.value + r.st.conf))
        .fold(1.0f64, f64::max)
        .min(1.5);
    let names: Vec<String> = study.inputs.iter().map(|i| input_words(&i.name)).collect();
    // Input j on row d − 1 − j: the first input at the top.
    let row = |j: usize| (d - 1 - j) as f64;
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", CAPTION_FONT))
        .margin(8)
        .x_label_area_size(40)
        .y_label_area_size(150)
        .build_cartesian_2d(-0.05f64..top, -0.5f64..(d as f64 - 0.5))
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .disable_y_mesh()
        .y_labels(d)
        .y_label_formatter(&|y| {
            let i = y.round();
            if (y - i).abs() < 1e-9 && i >= 0.0 && (i as usize) < d {
                names[d - 1 - i as usize].clone()
            } else {
                String::new()
            }
        })
        .label_style(("sans-serif", LABEL_FONT))
        .x_labels(6)
        .x_desc("Sobol index")
        .axis_desc_style(("sans-serif", LABEL_FONT))
        .x_label_formatter(&|x| format!("{x:.1}"))
        .draw()
        .map_err(|e| e.to_string())?;
    for (j, r) in ix.iter().enumerate() {
        let y = row(j);
        for (dy, v, colour) in [(0.02, r.s1, BLUE.mix(0.8)), (-0.38, r.st, RED.mix(0.7))] {
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(0.0, y + dy), (v.value, y + dy + 0.36)],
                    colour.filled(),
                )))
                .map_err(|e| e.to_string())?;
            let ym = y + dy + 0.18;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(v.value - v.conf, ym), (v.value + v.conf, ym)],
                    BLACK.stroke_width(1),
                )))
                .map_err(|e| e.to_string())?;
        }
    }
    Ok(())
}

/// The histogram of output k with the nominal value (black), the paper's (red, dashed) and
/// the 5% and 95% quantiles (grey).
fn distribution_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    study: &Study,
    k: usize,
) -> std::result::Result<(), String> {
    let o = &study.outputs[k];
    let Some(s) = &o.distribution else {
        return Ok(());
    };
    let mut lo = s.min.min(o.nominal.unwrap_or(s.min));
    let mut hi = s.max.max(o.nominal.unwrap_or(s.max));
    if let Some(p) = o.paper {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    // A number every sample shares (a calibration target) has no spread to draw: the axis
    // shows ±1% of it, and the caption says why.
    let scale = hi.abs().max(lo.abs()).max(1e-300);
    let degenerate = hi - lo <= 1e-9 * scale;
    let caption = format!(
        "{} ({}){}",
        quantity_words(&o.output),
        o.unit,
        if degenerate {
            ": every sample the same"
        } else {
            ""
        }
    );
    let pad = if degenerate {
        0.01 * scale
    } else {
        0.05 * (hi - lo)
    };
    let (lo, hi) = (lo - pad, hi + pad);
    let peak = f64::from(*s.histogram.iter().max().unwrap_or(&1)) * 1.1;
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", CAPTION_FONT))
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(56)
        .build_cartesian_2d(lo..hi, 0.0..peak)
        .map_err(|e| e.to_string())?;
    let x_step = tick_step(lo, hi, 5);
    chart
        .configure_mesh()
        .x_labels(5)
        .y_labels(4)
        .y_desc("samples")
        .label_style(("sans-serif", LABEL_FONT))
        .axis_desc_style(("sans-serif", LABEL_FONT))
        .x_label_formatter(&|x| tick_label(*x, x_step))
        .y_label_formatter(&|y| format!("{y:.0}"))
        .draw()
        .map_err(|e| e.to_string())?;
    // The 5–95% band under the bars.
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(s.q05, 0.0), (s.q95, peak)],
            RGBColor(128, 128, 128).mix(0.25).filled(),
        )))
        .map_err(|e| e.to_string())?;
    let bins = s.histogram.len();
    let w = (s.max - s.min) / bins as f64;
    chart
        .draw_series(s.histogram.iter().enumerate().map(|(b, &c)| {
            let x0 = s.min + b as f64 * w;
            Rectangle::new(
                [(x0, 0.0), (x0 + w.max(1e-300), f64::from(c))],
                BLUE.mix(0.5).filled(),
            )
        }))
        .map_err(|e| e.to_string())?;
    let vline = |x: f64| vec![(x, 0.0), (x, peak)];
    for (x, style) in [
        (
            Some(s.q05),
            ShapeStyle::from(&RGBColor(128, 128, 128)).stroke_width(1),
        ),
        (
            Some(s.q95),
            ShapeStyle::from(&RGBColor(128, 128, 128)).stroke_width(1),
        ),
        (o.nominal, BLACK.stroke_width(2)),
    ] {
        if let Some(x) = x {
            chart
                .draw_series(std::iter::once(PathElement::new(vline(x), style)))
                .map_err(|e| e.to_string())?;
        }
    }
    if let Some(p) = o.paper {
        chart
            .draw_series(DashedLineSeries::new(vline(p), 6, 4, RED.stroke_width(2)))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// `sensitivity_<variant>.{svg,png}` and `uncertainty_<variant>.{svg,png}` in `dir`, under
/// temporary names ([`Staged`]).
pub fn stage_figures(study: &Study, dir: &Path) -> Result<Vec<Staged>> {
    let n = study.design.base_samples;
    let t1 = format!(
        "Sobol indices of {}: S1 (blue, upper), ST (red, lower), 95% bootstrap intervals; N = {n}, seed {}",
        quoted(&study.name()),
        study.design.seed
    );
    let t2 = format!(
        "Distributions of {}: nominal (black), paper (red dashed), 5–95% band (grey); N = {n}",
        quoted(&study.name())
    );
    let mut files = stage_pair(
        &dir.join(format!("sensitivity_{}", study.name())),
        study,
        &t1,
        Kind::Indices,
    )?;
    files.extend(stage_pair(
        &dir.join(format!("uncertainty_{}", study.name())),
        study,
        &t2,
        Kind::Distributions,
    )?);
    Ok(files)
}

fn stage_pair(stem: &Path, study: &Study, title: &str, kind: Kind) -> Result<Vec<Staged>> {
    register_font();
    let mut svg = String::new();
    grid(
        SVGBackend::with_string(&mut svg, size(study)).into_drawing_area(),
        study,
        title,
        kind,
    )
    .map_err(|e| Error::Write {
        path: stem.display().to_string(),
        message: e,
    })?;
    let svg = stage_bytes(&stem.with_extension("svg"), svg.as_bytes())?;
    let png = stage(&stem.with_extension("png"), |p| {
        grid(
            BitMapBackend::new(p, size(study)).into_drawing_area(),
            study,
            title,
            kind,
        )
    })?;
    Ok(vec![svg, png])
}
