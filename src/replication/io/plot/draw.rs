//! Drawing a chart with plotters: the title, each panel's axes, regions, series, the
//! paper's references and the legend (placed by [`super::legend`]).

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::legend::{legend_size, place_legend};
use super::*;

/// The outline of a marker of `size` pixels around (0, 0), as a polygon (a circle as a
/// 16-gon), so that every marker is one element type.
fn marker_points(marker: Marker, size: i32) -> Vec<(i32, i32)> {
    match marker {
        Marker::Circle => (0..16)
            .map(|k| {
                let a = std::f64::consts::PI * k as f64 / 8.0;
                (
                    (size as f64 * a.cos()).round() as i32,
                    (size as f64 * a.sin()).round() as i32,
                )
            })
            .collect(),
        Marker::Triangle => vec![(0, -size - 1), (size + 1, size), (-size - 1, size)],
        Marker::Square => vec![(-size, -size), (size, -size), (size, size), (-size, size)],
        Marker::Diamond => {
            let d = size + 2;
            vec![(0, -d), (d, 0), (0, d), (-d, 0)]
        }
    }
}

/// A closed outline through `points` (for the paper's values: a model's filled marker beneath
/// stays visible).
fn closed(points: Vec<(i32, i32)>) -> Vec<(i32, i32)> {
    let mut p = points.clone();
    p.push(points[0]);
    p
}

/// A categorical chart with its categories turned into rows: category k at y = n − 1 − k, so
/// that the first is drawn at the top (other charts are returned as they are).
fn with_category_rows(chart: &Chart) -> std::borrow::Cow<'_, Chart> {
    if chart.y_categories.is_empty() {
        return std::borrow::Cow::Borrowed(chart);
    }
    let top = chart.y_categories.len() as f64 - 1.0;
    let mut c = chart.clone();
    for s in &mut c.series {
        for p in &mut s.points {
            p.1 = top - p.1;
        }
    }
    for r in &mut c.references {
        match r {
            Reference::Horizontal { y, .. } | Reference::Point { y, .. } => *y = top - *y,
            Reference::Vertical { .. } => {}
        }
    }
    std::borrow::Cow::Owned(c)
}

/// Draw the title (one line per `\n`) centred at the top of `area`, in a font that fits
/// its width; returns the height it takes.
fn draw_title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    size: u32,
) -> std::result::Result<u32, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let (w, _) = area.dim_in_pixel();
    let lines: Vec<&str> = title.lines().collect();
    let mut font_size = size;
    while font_size > 11 {
        let font: TextStyle = ("sans-serif", font_size).into_font().into();
        let widest = lines
            .iter()
            .map(|l| area.estimate_text_size(l, &font).map(|s| s.0))
            .collect::<std::result::Result<Vec<_>, _>>()?
            .into_iter()
            .max()
            .unwrap_or(0);
        if widest + 2 * MARGIN <= w {
            break;
        }
        font_size -= 1;
    }
    let style = TextStyle::from(("sans-serif", font_size).into_font())
        .pos(Pos::new(HPos::Center, VPos::Top));
    let line_h = font_size + 5;
    for (i, l) in lines.iter().enumerate() {
        area.draw(&Text::new(
            *l,
            ((w / 2) as i32, 8 + (i as u32 * line_h) as i32),
            style.clone(),
        ))?;
    }
    Ok(lines.len().max(1) as u32 * line_h + 11)
}

fn draw_panel<DB: DrawingBackend>(
    area: DrawingArea<DB, Shift>,
    chart: &Chart,
    title_size: u32,
) -> std::result::Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let chart: &Chart = &with_category_rows(chart);
    area.fill(&WHITE)?;
    let title_h = draw_title(&area, &chart.title, title_size)?;
    let (_, body) = area.split_vertically(title_h);
    let band = legend_band(chart);
    let (body, legend_area) = {
        let (_, h) = body.dim_in_pixel();
        body.split_vertically(h.saturating_sub(band))
    };
    let (w, h) = body.dim_in_pixel();
    let label_font: TextStyle = ("sans-serif", 15).into_font().into();
    let y_area = y_label_area(&body, chart, &label_font)?;
    let px = (
        w.saturating_sub(2 * MARGIN + y_area).max(1),
        h.saturating_sub(2 * MARGIN + X_LABEL_AREA).max(1),
    );
    let mut range = data_range(chart);
    if chart.equal_aspect {
        range = equalise_aspect(range, px);
    }
    let size = legend_size(chart)?;
    let (corner, mut range) = if size.0 == 0 || band > 0 {
        (Corner::UpperRight, range)
    } else {
        place_legend(chart, size, px, range)
    };
    if chart.equal_aspect {
        // The legend may have grown the y range: widen x again (the legend, anchored to a
        // corner above the data, stays clear of it).
        range = equalise_aspect(range, px);
    }
    let ((x0, x1), (y0, y1)) = range;
    let mut ctx = ChartBuilder::on(&body)
        .margin(MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    draw_mesh(&mut ctx, chart, range)?;
    if !chart.y_categories.is_empty() {
        draw_category_rows(&mut ctx, chart, (x0, x1), &label_font)?;
    }
    draw_elements(&mut ctx, chart, range, false)?;
    if band > 0 {
        // The legend in its band: the same entries, drawn on an empty chart aligned with
        // the plot's left edge.
        let mut key = ChartBuilder::on(&legend_area)
            .margin_left(MARGIN)
            .margin_right(MARGIN)
            .y_label_area_size(y_area)
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)?;
        draw_elements(&mut key, chart, ((0.0, 1.0), (0.0, 1.0)), true)?;
        draw_legend(&mut key, Corner::UpperLeft)?;
    } else if size.0 > 0 {
        draw_legend(&mut ctx, corner)?;
    }
    Ok(())
}

/// The width of the y labels' area: the fixed one, or the widest category name's.
fn y_label_area<DB: DrawingBackend>(
    body: &DrawingArea<DB, Shift>,
    chart: &Chart,
    label_font: &TextStyle,
) -> std::result::Result<u32, Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    Ok(if chart.y_categories.is_empty() {
        Y_LABEL_AREA
    } else {
        let widest = chart
            .y_categories
            .iter()
            .map(|c| body.estimate_text_size(c, label_font).map(|s| s.0))
            .collect::<std::result::Result<Vec<_>, _>>()?
            .into_iter()
            .max()
            .unwrap_or(0);
        widest + 24
    })
}

/// The axes, their labels and the light grid over `range`; a categorical y axis has no
/// ticks of its own (its rows are drawn by `draw_category_rows`).
fn draw_mesh<'a, DB: DrawingBackend + 'a>(
    ctx: &mut Plot<'a, DB>,
    chart: &Chart,
    ((x0, x1), (y0, y1)): ((f64, f64), (f64, f64)),
) -> std::result::Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let x_step = tick_step(x0, x1, TICKS);
    let y_step = tick_step(y0, y1, TICKS);
    let x_fmt = move |v: &f64| tick_label(*v, x_step);
    let y_fmt = move |v: &f64| tick_label(*v, y_step);
    let no_label = |_: &f64| String::new();
    let categorical = !chart.y_categories.is_empty();
    {
        let mut mesh = ctx.configure_mesh();
        mesh.x_desc(chart.x_label.as_str())
            .y_desc(chart.y_label.as_str())
            .x_labels(TICKS)
            .y_labels(TICKS)
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 17))
            .light_line_style(RGBColor(235, 235, 235))
            .x_label_formatter(&x_fmt);
        if categorical {
            mesh.disable_y_mesh()
                .y_labels(0)
                .y_label_formatter(&no_label);
        } else {
            mesh.y_label_formatter(&y_fmt);
        }
        mesh.draw()?;
    }
    Ok(())
}

/// A categorical y axis: a light line and the name of each category, the first at the top.
fn draw_category_rows<'a, DB: DrawingBackend + 'a>(
    ctx: &mut Plot<'a, DB>,
    chart: &Chart,
    (x0, x1): (f64, f64),
    label_font: &TextStyle,
) -> std::result::Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let n = chart.y_categories.len();
    for (i, name) in chart.y_categories.iter().enumerate() {
        // The first category at the top (`with_category_rows`).
        let y = (n - 1 - i) as f64;
        ctx.draw_series(std::iter::once(PathElement::new(
            vec![(x0, y), (x1, y)],
            ShapeStyle::from(&RGBColor(225, 225, 225)).stroke_width(1),
        )))?;
        let style = label_font.clone().pos(Pos::new(HPos::Right, VPos::Center));
        ctx.draw_series(std::iter::once(
            EmptyElement::at((x0, y)) + Text::new(name.clone(), (-8, 0), style),
        ))?;
    }
    Ok(())
}

type Plot<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The legend of everything drawn on `ctx`, in `corner`.
fn draw_legend<'a, DB: DrawingBackend + 'a>(
    ctx: &mut Plot<'a, DB>,
    corner: Corner,
) -> std::result::Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    ctx.configure_series_labels()
        .background_style(WHITE.mix(0.9))
        .border_style(RGBColor(180, 180, 180))
        .label_font(("sans-serif", LEGEND_FONT))
        .legend_area_size(LEGEND_SWATCH)
        .margin(LEGEND_MARGIN)
        .position(corner.position())
        .draw()?;
    Ok(())
}

/// The regions, series and references of `chart` with their legend entries; with
/// `legend_only`, the entries alone (nothing drawn: the legend's band below the plot).
fn draw_elements<'a, DB: DrawingBackend + 'a>(
    ctx: &mut Plot<'a, DB>,
    chart: &Chart,
    ranges: ((f64, f64), (f64, f64)),
    legend_only: bool,
) -> std::result::Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    draw_regions(ctx, chart, legend_only)?;
    for s in &chart.series {
        draw_one_series(ctx, s, legend_only)?;
    }
    draw_references(ctx, chart, ranges, legend_only)
}

/// The chart's shaded regions, one legend entry per colour.
fn draw_regions<'a, DB: DrawingBackend + 'a>(
    ctx: &mut Plot<'a, DB>,
    chart: &Chart,
    legend_only: bool,
) -> std::result::Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let mut labelled_regions = std::collections::BTreeSet::new();
    for r in &chart.regions {
        let c = REGION_PALETTE[r.colour % REGION_PALETTE.len()];
        let anno = ctx.draw_series((!legend_only).then(|| {
            Rectangle::new(
                [(r.x.0, r.y.0), (r.x.1, r.y.1)],
                ShapeStyle::from(&c).filled(),
            )
        }))?;
        if !r.label.is_empty() && labelled_regions.insert(r.colour) {
            anno.label(r.label.as_str()).legend(move |(x, y)| {
                Rectangle::new([(x, y - 6), (x + 24, y + 6)], ShapeStyle::from(&c).filled())
            });
        }
    }
    Ok(())
}

/// One series in its line style or markers, with its legend swatch where it is labelled.
fn draw_one_series<'a, DB: DrawingBackend + 'a>(
    ctx: &mut Plot<'a, DB>,
    s: &Series,
    legend_only: bool,
) -> std::result::Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let c = colour(s.colour);
    let style = ShapeStyle::from(&c).stroke_width(2);
    let pts: Vec<(f64, f64)> = s
        .points
        .iter()
        .copied()
        .filter(|(x, y)| !legend_only && x.is_finite() && y.is_finite())
        .collect();
    let marker = s.marker;
    let filled = ShapeStyle::from(&c).filled();
    let anno = match s.style {
        LineStyle::Solid => ctx.draw_series(LineSeries::new(pts, style))?,
        LineStyle::Dashed => ctx.draw_series(DashedLineSeries::new(pts, 8, 5, style))?,
        LineStyle::Dotted => ctx.draw_series(DashedLineSeries::new(pts, 2, 3, style))?,
        LineStyle::Squares => ctx.draw_series(pts.into_iter().map(move |p| {
            EmptyElement::at(p) + PathElement::new(closed(marker_points(Marker::Square, 3)), style)
        }))?,
        LineStyle::Points => ctx
            .draw_series(pts.into_iter().map(move |p| {
                EmptyElement::at(p) + Polygon::new(marker_points(marker, 5), filled)
            }))?,
    };
    if !s.label.is_empty() {
        let anno = anno.label(s.label.as_str());
        match s.style {
            LineStyle::Points => {
                anno.legend(move |(x, y)| {
                    EmptyElement::at((x + 12, y)) + Polygon::new(marker_points(marker, 5), filled)
                });
            }
            LineStyle::Dashed => {
                anno.legend(move |(x, y)| {
                    DashedPathElement::new(vec![(x, y), (x + 24, y)], 8, 5, style)
                });
            }
            LineStyle::Dotted => {
                anno.legend(move |(x, y)| {
                    DashedPathElement::new(vec![(x, y), (x + 24, y)], 2, 3, style)
                });
            }
            LineStyle::Squares => {
                anno.legend(move |(x, y)| {
                    EmptyElement::at((x + 12, y))
                        + PathElement::new(closed(marker_points(Marker::Square, 3)), style)
                });
            }
            LineStyle::Solid => {
                anno.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
            }
        }
    }
    Ok(())
}

/// The reference lines and points across the ranges ((x0, x1), (y0, y1)); in the legend's
/// band every element is drawn with no points: its entry alone.
fn draw_references<'a, DB: DrawingBackend + 'a>(
    ctx: &mut Plot<'a, DB>,
    chart: &Chart,
    ((x0, x1), (y0, y1)): ((f64, f64), (f64, f64)),
    legend_only: bool,
) -> std::result::Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let line = |a: (f64, f64), b: (f64, f64)| if legend_only { vec![] } else { vec![a, b] };
    // An unlabelled reference belongs to the labelled one before it and is drawn in its style.
    let mut k = 0;
    for (i, r) in chart.references.iter().enumerate() {
        if i > 0 && !r.label().is_empty() {
            k += 1;
        }
        let rs = reference_style(k);
        let stroke = ShapeStyle::from(&REFERENCE).stroke_width(2);
        let (dash, gap) = rs.dash;
        let swatch = move |(x, y): (i32, i32)| {
            DashedPathElement::new(vec![(x, y), (x + 24, y)], dash, gap, stroke)
        };
        match r {
            Reference::Horizontal { y, label } => {
                let anno = ctx.draw_series(DashedLineSeries::new(
                    line((x0, *y), (x1, *y)),
                    dash,
                    gap,
                    stroke,
                ))?;
                if !label.is_empty() {
                    anno.label(label.as_str()).legend(swatch);
                }
            }
            Reference::Vertical { x, label } => {
                let anno = ctx.draw_series(DashedLineSeries::new(
                    line((*x, y0), (*x, y1)),
                    dash,
                    gap,
                    stroke,
                ))?;
                if !label.is_empty() {
                    anno.label(label.as_str()).legend(swatch);
                }
            }
            Reference::Point { x, y, label } => {
                let marker = rs.marker;
                let anno = ctx.draw_series((!legend_only).then(|| {
                    EmptyElement::at((*x, *y))
                        + PathElement::new(closed(marker_points(marker, 7)), stroke)
                }))?;
                if !label.is_empty() {
                    anno.label(label.as_str()).legend(move |(x, y)| {
                        EmptyElement::at((x + 12, y))
                            + PathElement::new(closed(marker_points(marker, 6)), stroke)
                    });
                }
            }
        }
    }
    Ok(())
}

pub(super) fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    chart: &Chart,
) -> std::result::Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    if chart.panels.is_empty() {
        draw_panel(root.clone(), chart, TITLE_FONT)?;
    } else {
        // Each panel its height and the band of its legend ([`figure_size`]).
        let mut rest = root.clone();
        for panel in std::iter::once(chart).chain(chart.panels.iter()) {
            let (area, below) = rest.split_vertically(STACKED_PANEL_HEIGHT + legend_band(panel));
            let size = if std::ptr::eq(panel, chart) {
                TITLE_FONT
            } else {
                PANEL_TITLE_FONT
            };
            draw_panel(area, panel, size)?;
            rest = below;
        }
    }
    root.present()?;
    Ok(())
}
