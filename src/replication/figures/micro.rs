//! Figs. 6–7: the microcantilever of Mahmoodi & Jalili (Table 1), tip deflection from rest
//! driven at its first natural frequency. The paper quotes no number for these figures.

use piezowing_model::error::{Error, Result};
use piezowing_model::numerics::dopri5::ModalState;
use piezowing_model::numerics::periodic::{time_history, tolerances};

use crate::io::plot::{Chart, LineStyle, Series};
use crate::io::table::Table;
use crate::product::{Figure, Product};
use piezowing_core::context::Context;

pub fn fig06(ctx: &Context) -> Result<Vec<Product>> {
    history(ctx, "fig06", 0, 6)
}

pub fn fig07(ctx: &Context) -> Result<Vec<Product>> {
    history(ctx, "fig07", 1, 7)
}

/// Tip deflection from rest at the `voltage_index`-th voltage of `microcantilever.toml`.
fn history(
    ctx: &Context,
    name: &str,
    voltage_index: usize,
    paper_figure: u8,
) -> Result<Vec<Product>> {
    let case = &ctx.inputs.micro;
    let settings = ctx.inputs.figures.fig06_07;
    let v = ctx.micro()?;
    let voltage =
        *case
            .drive
            .voltages_v
            .get(voltage_index)
            .ok_or_else(|| Error::InvalidParameter {
                file: case.file.clone(),
                key: "drive.voltages.values".into(),
                value: format!("{:?}", case.drive.voltages_v),
                rule: format!(
                    "needs at least {} entries (Figs. 6 and 7)",
                    voltage_index + 1
                ),
            })?;
    let history = time_history(
        &v.model.reduced(voltage),
        ModalState::default(),
        settings.cycles_shown,
        settings.samples_per_cycle,
        tolerances(&case.integration, v.model.length_m),
    )?;
    let steady = v.model.steady_response(voltage);
    let t_ms: Vec<f64> = history.iter().map(|(t, _)| t * 1e3).collect();
    let tip_um: Vec<f64> = history.iter().map(|(_, y)| y.q * 1e6).collect();
    let mut chart = Chart::new(
        &format!(
            "Microcantilever tip deflection, {voltage} V at {:.2} kHz (paper Fig. {paper_figure})",
            v.model.drive_hz() / 1e3,
        ),
        "time t (ms)",
        "tip deflection v(l, t) (µm)",
    );
    chart.series.push(Series::new(
        "time integration of Eq. (11), from rest",
        t_ms.iter().copied().zip(tip_um.iter().copied()).collect(),
        LineStyle::Solid,
        0,
    ));
    if let Some(b) = steady.mms {
        let a = b.amplitude_m * 1e6;
        let t_end = *t_ms.last().unwrap_or(&1.0);
        chart.series.push(Series::new(
            "multiple scales steady amplitude ±a",
            vec![(0.0, a), (t_end, a)],
            LineStyle::Dashed,
            1,
        ));
        chart.series.push(Series::new(
            "",
            vec![(0.0, -a), (t_end, -a)],
            LineStyle::Dashed,
            1,
        ));
    }
    Ok(vec![Product::Figure(Figure {
        name: name.to_string(),
        table: Table::new(name).float("t_ms", t_ms).float("tip_um", tip_um),
        chart,
    })])
}
