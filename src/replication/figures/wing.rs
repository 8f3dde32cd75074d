//! Figs. 8–10: the wing's tip deflection at 41 Hz, the flapping-angle construction and the
//! flapping angle over one cycle (configuration `paper`, with `consistent` in a panel of its
//! own where its numbers are a hundredth of the paper's).

use std::f64::consts::PI;

use piezowing_model::error::{Error, Result};
use piezowing_model::numerics::dopri5::ModalState;
use piezowing_model::numerics::periodic::{time_history, tolerances};

use crate::io::plot::{Chart, LineStyle, Reference, Series};
use crate::io::table::Table;
use crate::product::{Figure, Product};
use piezowing_core::context::Context;
use piezowing_core::quantities::{Quantity, Volts};
use piezowing_model::structure::options::FlappingAngleReading;

/// One configuration's panel of Fig. 8 and its data.
struct TipHistoryPanel {
    chart: Chart,
    /// The time column (s).
    t: Vec<f64>,
    /// (CSV column, values) of each curve.
    columns: Vec<(String, Vec<f64>)>,
}

/// One configuration's panel of Fig. 8: the time history from rest and the multiple-scales
/// steady state at each voltage, with the paper's quoted amplitudes where they are on the
/// panel's scale.
fn tip_history_panel(
    ctx: &Context,
    config: &str,
    title: &str,
    with_paper_values: bool,
) -> Result<TipHistoryPanel> {
    let model = &ctx.variant(config)?.model;
    let case = &ctx.inputs.wing;
    let s = ctx.inputs.figures.fig08;
    let mut chart = Chart::new(title, "time t (s)", "tip deflection v(l, t) (mm)");
    let mut t_column = vec![];
    let mut columns = vec![];
    let suffix = if config == "paper" {
        String::new()
    } else {
        format!("_{config}")
    };
    for (i, &v) in case.drive.voltages_v.iter().enumerate() {
        let history = time_history(
            &model.reduced(v),
            ModalState::default(),
            s.cycles_shown,
            s.samples_per_cycle,
            tolerances(&case.integration, model.length_m),
        )?;
        let t: Vec<f64> = history.iter().map(|(t, _)| *t).collect();
        let tip: Vec<f64> = history.iter().map(|(_, y)| y.q * 1e3).collect();
        // No stable branch is a model failure, not a NaN column.
        let b = model.steady_response(v).mms.ok_or(Error::NoStableBranch {
            voltage_v: v,
            drive_hz: model.drive_hz(),
        })?;
        let mms: Vec<f64> = t
            .iter()
            .map(|&t| 1e3 * b.amplitude_m * (model.drive_rad_s * t + b.phase_rad).cos())
            .collect();
        chart.series.push(Series::new(
            &format!("{v:.0} V, time integration from rest"),
            t.iter().copied().zip(tip.iter().copied()).collect(),
            LineStyle::Solid,
            i,
        ));
        chart.series.push(Series::new(
            &format!("{v:.0} V, multiple scales steady state"),
            t.iter().copied().zip(mms.iter().copied()).collect(),
            LineStyle::Dashed,
            i,
        ));
        if t_column.is_empty() {
            t_column = t;
        } else if t_column.len() != t.len() {
            return Err(Error::NonFinite {
                what: format!("Fig. 8: time grids of the voltages differ ({config})"),
            });
        }
        columns.push((format!("tip_{v:.0}V_integration_mm{suffix}"), tip));
        columns.push((format!("tip_{v:.0}V_mms_mm{suffix}"), mms));
        if with_paper_values {
            if let Some(t) = ctx.inputs.targets.get(Quantity::TipAmplitude(Volts::of(v))) {
                chart.references.push(Reference::Horizontal {
                    y: t.value,
                    label: format!("paper: {} mm at {v:.0} V", t.value),
                });
            }
        }
    }
    Ok(TipHistoryPanel {
        chart,
        t: t_column,
        columns,
    })
}

/// Fig. 8: tip deflection at the drive for each voltage, time integration from rest and the
/// multiple-scales steady state a cos(Ωt − γ_m): the `paper` configuration, and below it
/// `consistent` on its own scale (its amplitudes are a hundredth of the paper's).
pub fn fig08(ctx: &Context) -> Result<Vec<Product>> {
    let drive_hz = ctx.variant("paper")?.model.drive_hz();
    let TipHistoryPanel {
        mut chart,
        t,
        mut columns,
    } = tip_history_panel(
        ctx,
        "paper",
        &format!("Wing tip deflection at {drive_hz:.0} Hz (paper Fig. 8): configuration ‘paper’"),
        true,
    )?;
    let quoted: Vec<String> = ctx
        .inputs
        .wing
        .drive
        .voltages_v
        .iter()
        .filter_map(|&v| {
            ctx.inputs
                .targets
                .get(Quantity::TipAmplitude(Volts::of(v)))
                .map(|t| format!("{} mm", t.value))
        })
        .collect();
    let TipHistoryPanel {
        chart: consistent,
        t: t_c,
        columns: columns_c,
    } = tip_history_panel(
        ctx,
        "consistent",
        &format!(
            "configuration ‘consistent’ (own scale; the paper's {} are far off it)",
            quoted.join(" and ")
        ),
        false,
    )?;
    if t_c.len() != t.len() {
        return Err(Error::NonFinite {
            what: "Fig. 8: the configurations' time grids differ".into(),
        });
    }
    columns.extend(columns_c);
    chart.panels.push(consistent);
    let mut table = Table::new("fig08").float("t_s", t);
    for (name, values) in columns {
        table = table.float(&name, values);
    }
    Ok(vec![Product::Figure(Figure {
        name: "fig08".into(),
        table,
        chart,
    })])
}

/// Fig. 9: the deflected wing at its largest tip deflection (the highest voltage, `paper`),
/// drawn from the computed mode: the points (s + u(s), v(s)) with the inextensibility
/// shortening u of Eq. (3); and both readings of the flapping angle: the paper's line from the
/// root to (l, v(l)), a point the inextensible wing never reaches, and the chord from the root
/// to where the tip really is.
pub fn fig09(ctx: &Context) -> Result<Vec<Product>> {
    let model = &ctx.variant("paper")?.model;
    let v_max = ctx
        .inputs
        .wing
        .drive
        .voltages_v
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let a = model.amplitude(v_max)?;
    let l = model.length_m;
    let n = 81;
    let (mut s_mm, mut x_mm, mut y_mm) = (vec![], vec![], vec![]);
    let mut shortening = 0.0;
    let mut prev_slope2 = 0.0;
    for i in 0..n {
        let s = l * i as f64 / (n - 1) as f64;
        let slope2 = (a * model.mode.slope(s)).powi(2);
        if i > 0 {
            // Trapezoid rule for u = −½∫v'² ds.
            shortening += 0.5 * (slope2 + prev_slope2) * l / (n - 1) as f64 * 0.5;
        }
        prev_slope2 = slope2;
        s_mm.push(s * 1e3);
        x_mm.push((s - shortening) * 1e3);
        y_mm.push(a * model.mode.phi(s) * 1e3);
    }
    let paper = model.tip_over_length_angle_rad(a);
    let chord = model.chord_angle_rad(a);
    let x_tip = l - 0.5 * a * a * model.tip_shortening_per_m2;
    let mut chart = Chart::new(
        &format!(
            "Flapping angle from the deflected wing (paper Fig. 9), {v_max:.0} V, ‘paper’:\ntan β = v(l)/l gives {:.1}°, the chord to the true tip {:.1}°",
            paper.to_degrees(),
            chord.to_degrees()
        ),
        "span coordinate (mm)",
        "deflection (mm)",
    );
    chart.series.push(Series::new(
        "undeformed wing",
        vec![(0.0, 0.0), (l * 1e3, 0.0)],
        LineStyle::Solid,
        5,
    ));
    chart.series.push(Series::new(
        "deflected wing (s + u, v)",
        x_mm.iter().copied().zip(y_mm.iter().copied()).collect(),
        LineStyle::Solid,
        0,
    ));
    chart.series.push(Series::new(
        "tan β = v(l)/l: root to (l, v(l))",
        vec![(0.0, 0.0), (l * 1e3, a * 1e3)],
        LineStyle::Dashed,
        1,
    ));
    chart.series.push(Series::new(
        "(l, v(l)): not on the wing",
        vec![(l * 1e3, a * 1e3)],
        LineStyle::Points,
        1,
    ));
    chart.series.push(Series::new(
        "chord: root to the true tip",
        vec![(0.0, 0.0), (x_tip * 1e3, a * 1e3)],
        LineStyle::Dashed,
        2,
    ));
    chart.series.push(Series::new(
        "true tip (l + u(l), v(l))",
        vec![(x_tip * 1e3, a * 1e3)],
        LineStyle::Points,
        2,
    ));
    chart.x_range = Some((-2.0, l * 1e3 * 1.1));
    chart.y_range = Some((-2.0, a * 1e3 * 1.15));
    // A drawing of the wing: an angle on the page is the angle of the wing. The figure is
    // as tall as the drawing needs, so that the span axis ends just past the wing.
    chart.equal_aspect = true;
    chart.size = Some((900, 740));
    Ok(vec![Product::Figure(Figure {
        name: "fig09".into(),
        table: Table::new("fig09")
            .float("s_mm", s_mm)
            .float("x_mm", x_mm)
            .float("v_mm", y_mm),
        chart,
    })])
}

/// The flapping angle (deg) of one configuration over one steady cycle at each voltage,
/// resampled onto the normalised cycle time `phase` (time integration from rest, the
/// configuration's reading).
fn flapping_cycles(ctx: &Context, config: &str, phase: &[f64]) -> Result<Vec<(f64, Vec<f64>)>> {
    let model = &ctx.variant(config)?.model;
    ctx.inputs
        .wing
        .drive
        .voltages_v
        .iter()
        .map(|&v| {
            let steady = model.integrate_from(v, ModalState::default())?;
            // Resample the recorded cycle onto t/T (linear interpolation).
            let rec = &steady.last_cycle;
            let period = 2.0 * PI / model.drive_rad_s;
            let beta = phase
                .iter()
                .map(|&p| {
                    let t = p * period;
                    let k = rec
                        .partition_point(|(tk, _)| *tk <= t)
                        .clamp(1, rec.len() - 1);
                    let (t0, y0) = rec[k - 1];
                    let (t1, y1) = rec[k];
                    let w = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
                    let q = y0.q + w * (y1.q - y0.q);
                    model.flapping_angle_rad(q).to_degrees()
                })
                .collect();
            Ok((v, beta))
        })
        .collect()
}

/// Fig. 10: the flapping angle over one steady cycle (time integration from rest, each
/// configuration with its own reading) against the normalised cycle time t/T: `paper` with
/// a labelled stand-in for the dragonfly of Zeng et al. (no measured data available: a
/// sinusoid of assumed amplitude), and below it `consistent` on its own scale.
pub fn fig10(ctx: &Context) -> Result<Vec<Product>> {
    let s = ctx.inputs.figures.fig10;
    let n = s.samples_per_cycle;
    let phase: Vec<f64> = (0..=n).map(|i| i as f64 / n as f64).collect();
    let mut table = Table::new("fig10").float("t_over_T", phase.clone());
    // The reading in words, not its identifier.
    let reading = |config: &str| -> Result<&'static str> {
        Ok(match ctx.variant(config)?.model.options.flapping_angle {
            FlappingAngleReading::TipOverLength => "tan β = v(l)/l",
            FlappingAngleReading::ChordAngle => "the chord to the true tip",
        })
    };
    let drive_hz = ctx.variant("paper")?.model.drive_hz();
    let mut chart = Chart::new(
        &format!(
            "Flapping angle over one cycle (paper Fig. 10): ‘paper’, reading {}",
            reading("paper")?
        ),
        "normalised time t/T",
        "flapping angle β (deg)",
    );
    for (i, (v, beta)) in flapping_cycles(ctx, "paper", &phase)?
        .into_iter()
        .enumerate()
    {
        chart.series.push(Series::new(
            &format!("smart wing, {v:.0} V, {drive_hz:.0} Hz"),
            phase.iter().copied().zip(beta.iter().copied()).collect(),
            LineStyle::Solid,
            i,
        ));
        table = table.float(&format!("beta_{v:.0}V_deg"), beta);
        if let Some(t) = ctx.inputs.targets.get(Quantity::FlapAngle(Volts::of(v))) {
            chart.references.push(Reference::Horizontal {
                y: t.value,
                label: format!("paper: {}° at {v:.0} V", t.value),
            });
        }
    }
    let amp = s.dragonfly_amplitude_rad.to_degrees();
    let dragonfly: Vec<f64> = phase.iter().map(|p| amp * (2.0 * PI * p).cos()).collect();
    chart.series.push(Series::new(
        &format!(
            "STAND-IN for dragonfly (Zeng et al.): assumed ±{amp:.0}°, {:.0} Hz, not data",
            s.dragonfly_frequency_hz
        ),
        phase
            .iter()
            .copied()
            .zip(dragonfly.iter().copied())
            .collect(),
        LineStyle::Dashed,
        5,
    ));
    table = table.float("beta_dragonfly_standin_deg", dragonfly);
    let mut consistent = Chart::new(
        &format!(
            "configuration ‘consistent’, reading {} (own scale)",
            reading("consistent")?
        ),
        "normalised time t/T",
        "flapping angle β (deg)",
    );
    for (i, (v, beta)) in flapping_cycles(ctx, "consistent", &phase)?
        .into_iter()
        .enumerate()
    {
        consistent.series.push(Series::new(
            &format!("‘consistent’, {v:.0} V, {drive_hz:.0} Hz"),
            phase.iter().copied().zip(beta.iter().copied()).collect(),
            LineStyle::Solid,
            i,
        ));
        table = table.float(&format!("beta_{v:.0}V_deg_consistent"), beta);
    }
    chart.panels.push(consistent);
    Ok(vec![Product::Figure(Figure {
        name: "fig10".into(),
        table,
        chart,
    })])
}
