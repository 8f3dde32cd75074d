//! Heat maps with plotters: a value over a regular grid of cells as colours of one sequential
//! scale (viridis, whose lightness rises monotonically, so the map reads in grey scale too),
//! with a colour bar, lines over the cells, hatched cells (a diagonal pattern in black or
//! white, whichever contrasts with the cell) and marked cells (a dot). Deterministic: the
//! same data give byte-identical SVG and PNG.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::*;
use piezowing_core::files::atomic::{stage, stage_bytes, Staged};

/// A line over a heat map.
#[derive(Debug, Clone)]
pub struct HeatLine {
    /// Its legend entry.
    pub label: String,
    /// Data coordinates; a break in a line is a new line.
    pub points: Vec<(f64, f64)>,
    pub dashed: bool,
}

/// One panel: values on the cells of the grid `x` × `y` (cell centres, ascending).
#[derive(Debug, Clone)]
pub struct HeatPanel {
    pub title: String,
    /// Row-major: `values[j * x.len() + i]` at (x[i], y[j]); finite.
    pub values: Vec<f64>,
    /// Cells drawn hatched (same layout).
    pub hatched: Vec<bool>,
    /// Cells drawn with a dot (same layout).
    pub marked: Vec<bool>,
    pub lines: Vec<HeatLine>,
}

/// A figure of heat maps stacked, sharing the grid, the axes and one colour scale.
#[derive(Debug, Clone)]
pub struct HeatMap {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// The colour bar's label (with the unit).
    pub value_label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub panels: Vec<HeatPanel>,
    /// One line under the title saying what the hatching, the dots and the lines mean.
    pub key: String,
}

/// Colour levels of the scale (cells are quantised to them, and adjacent cells of one level
/// in a row are drawn as one rectangle).
const LEVELS: usize = 64;
/// Width of the colour bar's column (px).
const BAR_AREA: u32 = 110;
/// Spacing of the hatch lines (px, along x).
const HATCH_SPACING: i32 = 7;

/// Viridis at t ∈ [0, 1], linear between 9 anchors of matplotlib's table.
pub fn viridis(t: f64) -> RGBColor {
    const ANCHORS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (ANCHORS.len() - 1) as f64;
    let k = (x.floor() as usize).min(ANCHORS.len() - 2);
    let f = x - k as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (ANCHORS[k], ANCHORS[k + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The colour level of a value in [lo, hi].
fn level(v: f64, lo: f64, hi: f64) -> usize {
    let t = if hi > lo { (v - lo) / (hi - lo) } else { 0.0 };
    ((t * LEVELS as f64).floor().max(0.0) as usize).min(LEVELS - 1)
}

fn level_colour(k: usize) -> RGBColor {
    viridis((k as f64 + 0.5) / LEVELS as f64)
}

/// Black on light cells, white on dark ones (relative luminance).
fn contrast(c: RGBColor) -> RGBColor {
    let y = 0.2126 * c.0 as f64 + 0.7152 * c.1 as f64 + 0.0722 * c.2 as f64;
    if y > 110.0 {
        BLACK
    } else {
        WHITE
    }
}

/// The edges of the cells around ascending centres: midpoints, half a step beyond the ends.
fn edges(c: &[f64]) -> Vec<f64> {
    let n = c.len();
    if n == 1 {
        return vec![c[0] - 0.5, c[0] + 0.5];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(c[0] - 0.5 * (c[1] - c[0]));
    for w in c.windows(2) {
        e.push(0.5 * (w[0] + w[1]));
    }
    e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
    e
}

/// The segments of the global hatch lines x + y = k·spacing (px) inside the rectangle.
fn hatch_segments((x0, y0): (i32, i32), (x1, y1): (i32, i32)) -> Vec<[(i32, i32); 2]> {
    let (x0, x1) = (x0.min(x1), x0.max(x1));
    let (y0, y1) = (y0.min(y1), y0.max(y1));
    let mut out = vec![];
    let first = (x0 + y0).div_euclid(HATCH_SPACING) + 1;
    let mut s = first * HATCH_SPACING;
    while s < x1 + y1 {
        // x + y = s clipped to the rectangle.
        let xa = (s - y1).max(x0);
        let xb = (s - y0).min(x1);
        if xa <= xb {
            out.push([(xa, s - xa), (xb, s - xb)]);
        }
        s += HATCH_SPACING;
    }
    out
}

type DrawResult = std::result::Result<(), Box<dyn std::error::Error>>;

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    map: &HeatMap,
    panel: &HeatPanel,
    (lo, hi): (f64, f64),
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (plot_area, bar_area) = area.split_horizontally(area.dim_in_pixel().0 - BAR_AREA);
    let ex = edges(&map.x);
    let ey = edges(&map.y);
    let (nx, ny) = (map.x.len(), map.y.len());
    let mut ctx = ChartBuilder::on(&plot_area)
        .margin(MARGIN)
        .caption(panel.title.as_str(), ("sans-serif", PANEL_TITLE_FONT))
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(ex[0]..ex[nx], ey[0]..ey[ny])?;
    let x_step = tick_step(ex[0], ex[nx], TICKS);
    let y_step = tick_step(ey[0], ey[ny], TICKS);
    let x_fmt = move |v: &f64| tick_label(*v, x_step);
    let y_fmt = move |v: &f64| tick_label(*v, y_step);
    ctx.configure_mesh()
        .disable_mesh()
        .x_desc(map.x_label.as_str())
        .y_desc(map.y_label.as_str())
        .x_labels(TICKS)
        .y_labels(TICKS)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .draw()?;
    // Cells: runs of one level in a row as one rectangle.
    for j in 0..ny {
        let mut i = 0;
        while i < nx {
            let k = level(panel.values[j * nx + i], lo, hi);
            let mut end = i + 1;
            while end < nx && level(panel.values[j * nx + end], lo, hi) == k {
                end += 1;
            }
            ctx.draw_series(std::iter::once(Rectangle::new(
                [(ex[i], ey[j]), (ex[end], ey[j + 1])],
                ShapeStyle::from(&level_colour(k)).filled(),
            )))?;
            i = end;
        }
    }
    // Hatching and dots, in pixels, on top of the cells.
    let pa = ctx.plotting_area();
    let to_px = |x: f64, y: f64| pa.map_coordinate(&(x, y));
    let px_area = pa.strip_coord_spec();
    let (ox, oy) = px_area.get_base_pixel();
    for j in 0..ny {
        for i in 0..nx {
            let c = contrast(level_colour(level(panel.values[j * nx + i], lo, hi)));
            let a = to_px(ex[i], ey[j + 1]);
            let b = to_px(ex[i + 1], ey[j]);
            if panel.hatched[j * nx + i] {
                for [p, q] in hatch_segments(a, b) {
                    px_area.draw(&PathElement::new(
                        vec![(p.0 - ox, p.1 - oy), (q.0 - ox, q.1 - oy)],
                        ShapeStyle::from(&c).stroke_width(1),
                    ))?;
                }
            }
            if panel.marked[j * nx + i] {
                let m = ((a.0 + b.0) / 2 - ox, (a.1 + b.1) / 2 - oy);
                let r = ((b.0 - a.0).abs().min((b.1 - a.1).abs()) / 4).clamp(1, 4);
                px_area.draw(&Circle::new(m, r, ShapeStyle::from(&c).filled()))?;
            }
        }
    }
    for line in &panel.lines {
        let pts: Vec<(f64, f64)> = line.points.clone();
        // A white casing under a black line: visible on every colour of the scale.
        ctx.draw_series(std::iter::once(PathElement::new(
            pts.clone(),
            ShapeStyle::from(&WHITE).stroke_width(4),
        )))?;
        let style = ShapeStyle::from(&BLACK).stroke_width(2);
        let anno = if line.dashed {
            ctx.draw_series(DashedLineSeries::new(pts, 8, 5, style))?
        } else {
            ctx.draw_series(LineSeries::new(pts, style))?
        };
        if !line.label.is_empty() {
            let dashed = line.dashed;
            anno.label(line.label.as_str()).legend(move |(x, y)| {
                let s = ShapeStyle::from(&BLACK).stroke_width(2);
                if dashed {
                    PathElement::new(vec![(x, y), (x + 8, y)], s)
                } else {
                    PathElement::new(vec![(x, y), (x + 24, y)], s)
                }
            });
        }
    }
    if panel.lines.iter().any(|l| !l.label.is_empty()) {
        ctx.configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", LEGEND_FONT))
            .draw()?;
    }
    draw_bar(&bar_area, map, (lo, hi))
}

/// The colour bar: the levels from lo (bottom) to hi, with ticks and the value's label.
fn draw_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    map: &HeatMap,
    (lo, hi): (f64, f64),
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let hi = if hi > lo { hi } else { lo + 1.0 };
    let mut bar = ChartBuilder::on(area)
        .margin_top(MARGIN + PANEL_TITLE_FONT + 10)
        .margin_bottom(MARGIN + X_LABEL_AREA)
        .margin_right(8)
        .right_y_label_area_size(62)
        .build_cartesian_2d(0.0..1.0, lo..hi)?;
    let step = tick_step(lo, hi, 8);
    let fmt = move |v: &f64| tick_label(*v, step);
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(8)
        .y_desc(map.value_label.as_str())
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 15))
        .y_label_formatter(&fmt)
        .draw()?;
    let dv = (hi - lo) / LEVELS as f64;
    bar.draw_series((0..LEVELS).map(|k| {
        Rectangle::new(
            [(0.0, lo + k as f64 * dv), (1.0, lo + (k + 1) as f64 * dv)],
            ShapeStyle::from(&level_colour(k)).filled(),
        )
    }))?;
    Ok(())
}

fn draw_map<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, map: &HeatMap) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (w, _) = root.dim_in_pixel();
    let title = TextStyle::from(("sans-serif", TITLE_FONT).into_font())
        .pos(Pos::new(HPos::Center, VPos::Top));
    root.draw(&Text::new(map.title.as_str(), ((w / 2) as i32, 8), title))?;
    let key = TextStyle::from(("sans-serif", LEGEND_FONT).into_font())
        .pos(Pos::new(HPos::Center, VPos::Top));
    root.draw(&Text::new(
        map.key.as_str(),
        ((w / 2) as i32, 14 + TITLE_FONT as i32),
        key,
    ))?;
    let (_, body) = root.split_vertically(TITLE_FONT + LEGEND_FONT + 26);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in map.panels.iter().flat_map(|p| p.values.iter()) {
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    let panels = body.split_evenly((map.panels.len().max(1), 1));
    for (area, panel) in panels.iter().zip(&map.panels) {
        draw_panel(area, map, panel, (lo, hi))?;
    }
    Ok(())
}

/// Refuse a heat map whose layout does not match its grid or whose values are not finite.
fn check(map: &HeatMap) -> Result<()> {
    let n = map.x.len() * map.y.len();
    let bad = map.x.is_empty()
        || map.y.is_empty()
        || map.panels.is_empty()
        || map.panels.iter().any(|p| {
            p.values.len() != n
                || p.hatched.len() != n
                || p.marked.len() != n
                || p.values.iter().any(|v| !v.is_finite())
        });
    if bad {
        return Err(Error::Write {
            path: map.title.clone(),
            message: "a heat map's panels must have one finite value, hatch and mark per cell (a program defect)".into(),
        });
    }
    Ok(())
}

/// The size of a heat-map figure (px): the width of a figure, a panel height per panel.
pub fn heatmap_size(map: &HeatMap) -> (u32, u32) {
    (
        FIGURE_WIDTH,
        STACKED_PANEL_HEIGHT * map.panels.len().max(1) as u32 + 40,
    )
}

/// The heat map as SVG text.
pub fn heatmap_svg(map: &HeatMap) -> Result<String> {
    check(map)?;
    register_font();
    let mut text = String::new();
    draw_map(
        SVGBackend::with_string(&mut text, heatmap_size(map)).into_drawing_area(),
        map,
    )
    .map_err(|e| Error::Write {
        path: format!("{} (SVG)", map.title),
        message: e.to_string(),
    })?;
    Ok(text)
}

/// Render `map` to `<stem>.svg` and `<stem>.png` under temporary names ([`Staged`]).
pub fn stage_heatmap(map: &HeatMap, stem: &Path) -> Result<Vec<Staged>> {
    let svg = heatmap_svg(map)?;
    let svg = stage_bytes(&stem.with_extension("svg"), svg.as_bytes())?;
    let png = stage(&stem.with_extension("png"), |p| {
        draw_map(
            BitMapBackend::new(p, heatmap_size(map)).into_drawing_area(),
            map,
        )
        .map_err(|e| e.to_string())
    })?;
    Ok(vec![svg, png])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scale_darkens_monotonically_and_hatches_stay_in_their_cell() {
        let lum = |c: RGBColor| 0.2126 * c.0 as f64 + 0.7152 * c.1 as f64 + 0.0722 * c.2 as f64;
        let l: Vec<f64> = (0..LEVELS).map(|k| lum(level_colour(k))).collect();
        assert!(l.windows(2).all(|w| w[1] > w[0]), "{l:?}");
        for [p, q] in hatch_segments((10, 20), (30, 27)) {
            for (x, y) in [p, q] {
                assert!(
                    (10..=30).contains(&x) && (20..=27).contains(&y),
                    "{p:?} {q:?}"
                );
                assert_eq!((x + y) % HATCH_SPACING, 0);
            }
        }
        assert_eq!(edges(&[1.0, 2.0, 4.0]), vec![0.5, 1.5, 3.0, 5.0]);
    }
}
