//! Figures with plotters: line charts as SVG (for the book) and PNG, with the embedded DejaVu
//! Sans font (no system font lookup), written atomically. Deterministic: the same data give
//! byte-identical files.
//!
//! What the renderer guarantees a reader, whatever the data:
//! - the legend hides no curve, marker or reference: it goes to the first corner of the plot
//!   that holds no data, and the y range grows upwards until one does ([`place_legend`]);
//! - every quoted value of the paper ([`Reference`]) has its own dash pattern or marker, and
//!   its legend swatch is drawn in that same style ([`ReferenceStyle`]);
//! - tick labels have as many decimals as the tick step needs and never read "-0.0"
//!   ([`tick_label`]);
//! - a title that is too long for the figure is set in a smaller font, not clipped.

use piezowing_core::files::atomic::{stage, stage_bytes, Staged};
use piezowing_model::error::{Error, Result};
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;
use std::sync::Once;

mod draw;
mod heatmap;
mod labels;
mod legend;

use draw::draw;
pub use heatmap::{heatmap_svg, stage_heatmap, viridis, HeatLine, HeatMap, HeatPanel};
pub use labels::{input_words, quantity_words, quoted};
pub use legend::Corner;

static FONT: Once = Once::new();

/// DejaVu Sans, shipped in `assets/fonts` (its licence permits redistribution).
pub(crate) fn register_font() {
    FONT.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
        // A font that fails to parse is a build defect, caught by every figure test.
        plotters::style::register_font("sans-serif", FontStyle::Normal, bytes)
            .unwrap_or_else(|_| panic!("embedded DejaVuSans.ttf is not a valid font"));
    });
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LineStyle {
    Solid,
    Dashed,
    /// Short dashes: a second broken style, distinct from `Dashed`.
    Dotted,
    /// Open squares, no line: a second marker style, distinct from `Points`.
    Squares,
    /// Markers only, no line.
    Points,
}

/// The marker of a [`LineStyle::Points`] series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// A filled circle.
    Circle,
    /// A filled triangle.
    Triangle,
    /// A filled square.
    Square,
    /// A filled diamond.
    Diamond,
}

/// One curve.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: LineStyle,
    /// Index into the palette; series with the same colour belong together.
    pub colour: usize,
    /// The marker of a points series.
    pub marker: Marker,
}

impl Series {
    pub fn new(label: &str, points: Vec<(f64, f64)>, style: LineStyle, colour: usize) -> Self {
        Self {
            label: label.to_string(),
            points,
            style,
            colour,
            marker: Marker::Circle,
        }
    }

    /// The same series drawn with another marker.
    pub fn with_marker(mut self, marker: Marker) -> Self {
        self.marker = marker;
        self
    }
}

/// A filled rectangle [x0, x1] × [y0, y1]; the first region of a colour with a label puts it
/// in the legend.
#[derive(Debug, Clone)]
pub struct Region {
    pub x: (f64, f64),
    pub y: (f64, f64),
    /// Index into the region palette.
    pub colour: usize,
    pub label: String,
}

/// Light colours for regions, distinct from the line palette.
const REGION_PALETTE: [RGBColor; 6] = [
    RGBColor(200, 235, 200),
    RGBColor(255, 221, 170),
    RGBColor(244, 187, 187),
    RGBColor(210, 200, 240),
    RGBColor(190, 220, 245),
    RGBColor(225, 225, 225),
];

/// A quoted value of the paper, drawn as a reference.
#[derive(Debug, Clone)]
pub enum Reference {
    /// Horizontal dashed line at y.
    Horizontal { y: f64, label: String },
    /// Vertical dashed line at x.
    Vertical { x: f64, label: String },
    /// A marked point.
    Point { x: f64, y: f64, label: String },
}

impl Reference {
    /// The legend entry ("" for none).
    pub fn label(&self) -> &String {
        match self {
            Reference::Horizontal { label, .. }
            | Reference::Vertical { label, .. }
            | Reference::Point { label, .. } => label,
        }
    }
}

/// A line chart, optionally with further panels below it.
#[derive(Debug, Clone)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// Filled rectangles drawn under the series (a map of verdicts over a plane).
    pub regions: Vec<Region>,
    pub series: Vec<Series>,
    pub references: Vec<Reference>,
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    /// Further panels drawn below this one, each with its own axes, title and legend (for a
    /// configuration whose numbers are orders of magnitude apart from the first panel's).
    pub panels: Vec<Chart>,
    /// The same scale on both axes (a drawing of geometry, such as Fig. 9).
    pub equal_aspect: bool,
    /// A categorical y axis: y = 0, 1, … are the categories of this list (drawn top down).
    pub y_categories: Vec<String>,
    /// The legend in a band below the plot instead of a corner of it (a map that fills its
    /// plot, or a legend too long for any corner): the figure grows by the band's height.
    pub legend_below: bool,
    /// A figure size other than [`FIGURE_SIZE`] (one-panel charts only: a drawing to scale
    /// whose shape the data fix).
    pub size: Option<(u32, u32)>,
}

impl Chart {
    /// Set the y range from the data the series show (from 0 to `headroom` × their largest
    /// y, the headroom leaving room for the legend), and name in the title every horizontal
    /// line or marked point that then lies off the axis, instead of drawing it clamped.
    pub fn fit_y_to_series(&mut self, headroom: f64) {
        let top = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .filter(|y| y.is_finite())
            .fold(0.0f64, f64::max);
        if top > 0.0 {
            self.y_range = Some((0.0, top * headroom));
        }
        self.name_off_axis();
    }

    /// Move every horizontal line or marked point outside the y range out of the plot and
    /// into the title ("off the axis: wing length 40 mm"), so that no reference is drawn
    /// clamped to the edge of the axis.
    pub fn name_off_axis(&mut self) {
        let Some((lo, hi)) = self.y_range else {
            return;
        };
        let mut off = vec![];
        self.references.retain(|r| match r {
            Reference::Horizontal { y, label } | Reference::Point { y, label, .. }
                if *y > hi || *y < lo =>
            {
                off.push(label.clone());
                false
            }
            _ => true,
        });
        if !off.is_empty() {
            self.title
                .push_str(&format!("\noff the axis: {}", off.join("; ")));
        }
    }

    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.to_string(),
            x_label: x_label.to_string(),
            y_label: y_label.to_string(),
            regions: Vec::new(),
            series: Vec::new(),
            references: Vec::new(),
            x_range: None,
            y_range: None,
            panels: Vec::new(),
            equal_aspect: false,
            y_categories: Vec::new(),
            legend_below: false,
            size: None,
        }
    }
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(120, 120, 120),
];
const REFERENCE: RGBColor = RGBColor(40, 40, 40);

fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Width of a figure in pixels.
pub const FIGURE_WIDTH: u32 = 900;
/// Height of a one-panel figure in pixels.
pub const PANEL_HEIGHT: u32 = 560;
/// Height of each panel of a figure with more than one.
pub const STACKED_PANEL_HEIGHT: u32 = 500;
/// Size in pixels of a one-panel figure.
pub const FIGURE_SIZE: (u32, u32) = (FIGURE_WIDTH, PANEL_HEIGHT);

const MARGIN: u32 = 16;
const X_LABEL_AREA: u32 = 48;
const Y_LABEL_AREA: u32 = 72;
const TITLE_FONT: u32 = 22;
const PANEL_TITLE_FONT: u32 = 18;
const LEGEND_FONT: u32 = 14;
const LEGEND_SWATCH: u32 = 30;
const LEGEND_MARGIN: u32 = 10;
const LEGEND_INSET: u32 = 5;
/// Labels the tick algorithm is asked for on each axis.
const TICKS: usize = 10;

/// The size in pixels of a figure: its width, and one panel height per panel, each with the
/// band of a legend below it.
pub fn figure_size(chart: &Chart) -> (u32, u32) {
    if chart.panels.is_empty() {
        let (w, h) = chart.size.unwrap_or(FIGURE_SIZE);
        (w, h + legend_band(chart))
    } else {
        let panels = std::iter::once(chart).chain(&chart.panels);
        (
            FIGURE_WIDTH,
            panels.map(|p| STACKED_PANEL_HEIGHT + legend_band(p)).sum(),
        )
    }
}

/// The height of the legend band below a chart's plot (0 for a legend in a corner).
pub(crate) fn legend_band(chart: &Chart) -> u32 {
    if !chart.legend_below {
        return 0;
    }
    match legend::legend_size(chart) {
        Ok((_, h)) if h > 0 => h + 2 * LEGEND_INSET,
        _ => 0,
    }
}

/// The dash pattern and marker that tell the paper's quoted values of one chart apart: the
/// k-th reference of a chart is drawn with the k-th style.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceStyle {
    /// Dash length and gap of a reference line (px).
    pub dash: (u32, u32),
    pub marker: Marker,
}

const REFERENCE_STYLES: [ReferenceStyle; 4] = [
    ReferenceStyle {
        dash: (10, 4),
        marker: Marker::Diamond,
    },
    ReferenceStyle {
        dash: (3, 3),
        marker: Marker::Triangle,
    },
    ReferenceStyle {
        dash: (18, 5),
        marker: Marker::Square,
    },
    ReferenceStyle {
        dash: (6, 2),
        marker: Marker::Circle,
    },
];

/// The style of the k-th reference of a chart.
pub fn reference_style(k: usize) -> ReferenceStyle {
    REFERENCE_STYLES[k % REFERENCE_STYLES.len()]
}

/// The step between two tick labels that plotters chooses for `lo..hi` with at most
/// `max_points` labels (a port of its key-point rule: 1, 2 or 5 times a power of ten).
pub fn tick_step(lo: f64, hi: f64, max_points: usize) -> f64 {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return 1.0;
    }
    let rem = |a: f64, b: f64| {
        let r = a - (a / b).floor() * b;
        if (r - b).abs() < f64::EPSILON {
            0.0
        } else {
            r
        }
    };
    let mut scale = 10f64.powf(span.log10().floor());
    if 1 + (span / scale).floor() as usize > max_points {
        scale *= 10.0;
    }
    'outer: loop {
        let old = scale;
        for nxt in [2.0, 5.0, 10.0] {
            let mut left = lo - rem(lo, old / nxt);
            if left < lo {
                left += old / nxt;
            }
            let right = hi - rem(hi, old / nxt);
            let n = 1.0 + (right - left) / old * nxt;
            if n.round() as usize > max_points {
                break 'outer;
            }
            scale = old / nxt;
        }
        scale = old / 10.0;
    }
    scale
}

/// A tick label: as many decimals as the step needs, and "0" (never "-0.0") for zero.
pub fn tick_label(value: f64, step: f64) -> String {
    let decimals = if step > 0.0 && step.is_finite() {
        (-step.log10() - 1e-9).ceil().max(0.0) as usize
    } else {
        0
    };
    let s = format!("{value:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// The data's range with a 5% pad on each side (an explicit range is taken as it is).
fn data_range(chart: &Chart) -> ((f64, f64), (f64, f64)) {
    let mut xs = (f64::INFINITY, f64::NEG_INFINITY);
    let mut ys = (f64::INFINITY, f64::NEG_INFINITY);
    let mut take = |x: f64, y: f64| {
        if x.is_finite() {
            xs = (xs.0.min(x), xs.1.max(x));
        }
        if y.is_finite() {
            ys = (ys.0.min(y), ys.1.max(y));
        }
    };
    for s in &chart.series {
        for &(x, y) in &s.points {
            take(x, y);
        }
    }
    for r in &chart.regions {
        take(r.x.0, r.y.0);
        take(r.x.1, r.y.1);
    }
    for r in &chart.references {
        match r {
            Reference::Horizontal { y, .. } => take(f64::NAN, *y),
            Reference::Vertical { x, .. } => take(*x, f64::NAN),
            Reference::Point { x, y, .. } => take(*x, *y),
        }
    }
    let pad = |(lo, hi): (f64, f64)| {
        if !lo.is_finite() {
            return (0.0, 1.0);
        }
        let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
        (lo - 0.05 * span, hi + 0.05 * span)
    };
    let y = if chart.y_categories.is_empty() {
        chart.y_range.unwrap_or_else(|| pad(ys))
    } else {
        (-0.6, chart.y_categories.len() as f64 - 0.4)
    };
    (chart.x_range.unwrap_or_else(|| pad(xs)), y)
}

/// Widen one axis so that a data unit is as long on both axes of a plot area of `px` pixels.
fn equalise_aspect((x, y): ((f64, f64), (f64, f64)), px: (u32, u32)) -> ((f64, f64), (f64, f64)) {
    let per_px_x = (x.1 - x.0) / px.0 as f64;
    let per_px_y = (y.1 - y.0) / px.1 as f64;
    if per_px_x > per_px_y {
        (x, (y.0, y.0 + per_px_x * px.1 as f64))
    } else {
        ((x.0, x.0 + per_px_y * px.0 as f64), y)
    }
}

/// The chart as SVG text.
pub fn svg_text(chart: &Chart) -> Result<String> {
    register_font();
    let mut text = String::new();
    draw(
        SVGBackend::with_string(&mut text, figure_size(chart)).into_drawing_area(),
        chart,
    )
    .map_err(|e| Error::Write {
        path: format!("{} (SVG)", chart.title),
        message: e.to_string(),
    })?;
    Ok(text)
}

/// Render `chart` to `<stem>.svg` and `<stem>.png` under temporary names ([`Staged`]).
pub fn stage_render(chart: &Chart, stem: &Path) -> Result<Vec<Staged>> {
    let svg = stage_bytes(&stem.with_extension("svg"), svg_text(chart)?.as_bytes())?;
    let png = stage(&stem.with_extension("png"), |p| {
        draw(
            BitMapBackend::new(p, figure_size(chart)).into_drawing_area(),
            chart,
        )
        .map_err(|e| e.to_string())
    })?;
    Ok(vec![svg, png])
}

#[cfg(test)]
mod tests;
