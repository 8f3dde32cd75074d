//! Beyond the paper: the multiple-scales frequency response of each configuration, every
//! branch (stable solid, unstable dashed) at each voltage, the backbone, the operating point
//! and the time-integration check there.

use std::f64::consts::PI;

use piezowing_model::error::Result;
use piezowing_model::numerics::dopri5::ModalState;
use piezowing_model::structure::mms;

use crate::io::plot::{quoted, Chart, LineStyle, Reference, Series};
use crate::io::table::Table;
use crate::product::{Figure, Product};
use piezowing_core::context::Context;

pub fn paper(ctx: &Context) -> Result<Vec<Product>> {
    let to = ctx.inputs.figures.frequency_response.to_hz;
    Ok(vec![Product::Figure(frequency_response(ctx, "paper", to)?)])
}

pub fn consistent(ctx: &Context) -> Result<Vec<Product>> {
    let to = ctx.inputs.figures.frequency_response.consistent_to_hz;
    Ok(vec![Product::Figure(frequency_response(
        ctx,
        "consistent",
        to,
    )?)])
}

/// Frequency response of one configuration from the figure settings' start to `to_hz`.
fn frequency_response(ctx: &Context, configuration: &str, to_hz: f64) -> Result<Figure> {
    let v = ctx.variant(configuration)?;
    let fr = ctx.inputs.figures.frequency_response;
    let model = &v.model;
    let n = fr.points;
    let freqs: Vec<f64> = (0..n)
        .map(|i| fr.from_hz + (to_hz - fr.from_hz) * i as f64 / (n - 1) as f64)
        .collect();
    let name = format!("freq_response_{configuration}");
    let mut table = Table::new(&name).float("f_hz", freqs.clone());
    let mut chart = Chart::new(
        &format!(
            "Frequency response, configuration {} (f1 = {:.1} Hz, ζ = {:.4})",
            quoted(configuration),
            model.coefficients.frequency_hz(),
            model.damping_ratio
        ),
        "drive frequency (Hz)",
        "tip amplitude a (mm)",
    );
    let mut a_max: f64 = 0.0;
    for (i, &volt) in ctx.inputs.wing.drive.voltages_v.iter().enumerate() {
        let mut cols: [Vec<Option<f64>>; 3] = [vec![], vec![], vec![]];
        let mut stab: [Vec<Option<f64>>; 3] = [vec![], vec![], vec![]];
        for &f in &freqs {
            let (eq, b) = model.mms_at(volt, 2.0 * PI * f);
            let slots = mms::branch_slots(&eq, &b);
            for k in 0..3 {
                let a = slots[k].map(|b| b.amplitude_m * 1e3);
                if let Some(a) = a {
                    a_max = a_max.max(a);
                }
                cols[k].push(a);
                stab[k].push(slots[k].map(|b| if b.stable { 1.0 } else { 0.0 }));
            }
        }
        // Stable and unstable parts as separate polylines.
        for k in 0..3 {
            for (style, want) in [(LineStyle::Solid, 1.0), (LineStyle::Dashed, 0.0)] {
                let mut run: Vec<(f64, f64)> = vec![];
                let mut first = true;
                let mut flush = |run: &mut Vec<(f64, f64)>, chart: &mut Chart| {
                    if run.len() > 1 {
                        let label = if first && k == 0 && want == 1.0 {
                            format!("{volt:.0} V (solid stable, dashed unstable)")
                        } else {
                            String::new()
                        };
                        first = false;
                        chart
                            .series
                            .push(Series::new(&label, run.clone(), style, i));
                    }
                    run.clear();
                };
                for (j, &f) in freqs.iter().enumerate() {
                    match (stab[k][j], cols[k][j]) {
                        (Some(s), Some(a)) if s == want => run.push((f, a)),
                        _ => flush(&mut run, &mut chart),
                    }
                }
                flush(&mut run, &mut chart);
            }
        }
        let [a0, a1, a2] = cols;
        let [s0, s1, s2] = stab;
        table = table
            .optional(&format!("a1_{volt:.0}V_mm"), a0)
            .optional(&format!("stable1_{volt:.0}V"), s0)
            .optional(&format!("a2_{volt:.0}V_mm"), a1)
            .optional(&format!("stable2_{volt:.0}V"), s1)
            .optional(&format!("a3_{volt:.0}V_mm"), a2)
            .optional(&format!("stable3_{volt:.0}V"), s2);
        // Time-integration check at the operating point.
        if let Ok(st) = model.integrate_from(volt, ModalState::default()) {
            chart.series.push(Series::new(
                if i == 0 {
                    "time integration from rest at the drive"
                } else {
                    ""
                },
                vec![(model.drive_hz(), st.first_harmonic_m * 1e3)],
                LineStyle::Points,
                i,
            ));
        }
    }
    let backbone: Vec<(f64, f64)> = (0..=100)
        .map(|j| {
            let a = a_max * 1.05e-3 * j as f64 / 100.0;
            (
                mms::backbone_rad_s(&model.coefficients, a, model.options.mms_equation)
                    / (2.0 * PI),
                a * 1e3,
            )
        })
        .filter(|(f, _)| *f >= fr.from_hz && *f <= to_hz)
        .collect();
    chart
        .series
        .push(Series::new("backbone", backbone, LineStyle::Dashed, 5));
    chart.references.push(Reference::Vertical {
        x: model.drive_hz(),
        label: format!("operating point {:.0} Hz", model.drive_hz()),
    });
    chart.y_range = Some((0.0, (a_max * 1.1).max(1e-6)));
    Ok(Figure { name, table, chart })
}
