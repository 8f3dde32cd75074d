//! Figs. 11–15: the aerodynamics against the flapping-axis pitch and the flight speed, drawn
//! from the sweeps the context computes once: the `paper` configuration solid, `consistent`
//! dashed beside it. Figs. 11–14 compare a pair with a pair: a configuration whose span
//! integral reports one wing is drawn doubled (the pair of identical wings), one that reads
//! Eq. 24's factor two already reports the pair; Fig. 15 is each configuration's payload.

use piezowing_model::aero::flight::{grams_force, payload_g, FlightSweeps, Sweep};
use piezowing_model::aero::options::SpanIntegral;
use piezowing_model::error::Result;

use crate::io::plot::{quoted, Chart, LineStyle, Reference, Series};
use crate::io::table::Table;
use crate::product::{Figure, Product};
use piezowing_core::context::Context;
use piezowing_core::quantities::{Quantity, Tenths, Volts};

/// The aerodynamic configurations drawn, each with its line style.
const DRAWN: [(&str, LineStyle); 2] = [
    ("paper", LineStyle::Solid),
    ("consistent", LineStyle::Dashed),
];

/// Curves closer than this fraction of the chart's y span are drawn as one.
const COINCIDENT: f64 = 0.005;

pub fn fig11(ctx: &Context) -> Result<Vec<Product>> {
    theta_a_figure(ctx, true)
}

pub fn fig12(ctx: &Context) -> Result<Vec<Product>> {
    theta_a_figure(ctx, false)
}

pub fn fig13(ctx: &Context) -> Result<Vec<Product>> {
    speed_figure(ctx, SpeedFigure::Lift)
}

pub fn fig14(ctx: &Context) -> Result<Vec<Product>> {
    speed_figure(ctx, SpeedFigure::Thrust)
}

pub fn fig15(ctx: &Context) -> Result<Vec<Product>> {
    speed_figure(ctx, SpeedFigure::Payload)
}

/// The factor that makes a configuration's reported forces those of a pair: 2 for a span
/// integral over one wing, 1 for Eq. 24's factor two (already the pair).
fn pair_factor(ctx: &Context, config: &str) -> Result<f64> {
    let aero = ctx.inputs.wing.aero()?;
    Ok(
        match aero
            .variant(config, &ctx.inputs.wing.file)?
            .options
            .span_integral
        {
            SpanIntegral::OneWing => 2.0,
            SpanIntegral::Eq24FactorTwo => 1.0,
        },
    )
}

/// How each drawn configuration's pair is made, for the titles of Figs. 11–14: "`paper`
/// solid: the pair (Eq. 24's factor two) · `consistent` dashed: the pair (twice one wing)".
fn pair_readings(ctx: &Context) -> Result<String> {
    let parts = DRAWN
        .iter()
        .map(|(config, style)| {
            Ok(format!(
                "{} {}: the pair ({})",
                quoted(config),
                if *style == LineStyle::Solid {
                    "solid"
                } else {
                    "dashed"
                },
                if pair_factor(ctx, config)? == 1.0 {
                    "Eq. 24's factor two"
                } else {
                    "twice one wing"
                }
            ))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(parts.join(" · "))
}

/// What the payload of Fig. 15 (twice the reported lift less two wings' weight) counts for
/// each drawn configuration: "‘paper’ solid: twice Eq. 24's pair, four wings' lift (the
/// paper's payload arithmetic) · ‘consistent’ dashed: twice one wing, the pair".
fn payload_readings(ctx: &Context) -> Result<String> {
    let aero = ctx.inputs.wing.aero()?;
    let parts = DRAWN
        .iter()
        .map(|(config, style)| {
            let spec = aero.variant(config, &ctx.inputs.wing.file)?;
            Ok(format!(
                "{} {}: {}",
                quoted(config),
                if *style == LineStyle::Solid {
                    "solid"
                } else {
                    "dashed"
                },
                match spec.options.span_integral {
                    SpanIntegral::OneWing => "twice one wing, the pair",
                    SpanIntegral::Eq24FactorTwo =>
                        "twice Eq. 24's pair, four wings' lift (the paper's arithmetic)",
                }
            ))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(parts.join(" · "))
}

/// The column suffix of a configuration (`paper` keeps the plain names).
fn suffix(config: &str) -> String {
    if config == "paper" {
        String::new()
    } else {
        format!("_{config}")
    }
}

/// Whether every curve lies within [`COINCIDENT`] of the y span `span` of the first.
fn coincide(curves: &[Vec<f64>], span: f64) -> bool {
    curves.len() > 1
        && curves.iter().all(|c| {
            c.iter()
                .zip(&curves[0])
                .all(|(a, b)| (a - b).abs() <= COINCIDENT * span)
        })
}

/// Add one configuration's curves (one per voltage) to the chart: as one curve labelled for
/// all voltages where they coincide, so that the legend promises no curve it cannot show.
fn push_curves(
    chart: &mut Chart,
    config: &str,
    style: LineStyle,
    x: &[f64],
    curves: &[(f64, String, Vec<f64>)],
    span: f64,
) {
    let ys: Vec<Vec<f64>> = curves.iter().map(|c| c.2.clone()).collect();
    if coincide(&ys, span) {
        let volts: Vec<String> = curves.iter().map(|c| format!("{:.0}", c.0)).collect();
        chart.series.push(Series::new(
            &format!(
                "{}, {} V (the curves coincide)",
                quoted(config),
                volts.join(", ")
            ),
            x.iter().copied().zip(ys[0].iter().copied()).collect(),
            style,
            curves.len().saturating_sub(1),
        ));
        return;
    }
    for (i, (_, label, y)) in curves.iter().enumerate() {
        chart.series.push(Series::new(
            &format!("{}, {label}", quoted(config)),
            x.iter().copied().zip(y.iter().copied()).collect(),
            style,
            i,
        ));
    }
}

/// The y span of every curve of every configuration.
fn span_of(curves: &[Vec<(f64, String, Vec<f64>)>]) -> f64 {
    let (lo, hi) = curves
        .iter()
        .flatten()
        .flat_map(|c| c.2.iter().copied())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
            (a.min(y), b.max(y))
        });
    if hi > lo {
        hi - lo
    } else {
        1.0
    }
}

/// Figs. 11 (lift) and 12 (thrust) against θ_a at the flight speed, one curve per voltage and
/// configuration.
fn theta_a_figure(ctx: &Context, lift: bool) -> Result<Vec<Product>> {
    let op = ctx.inputs.wing.aero()?.operating;
    let deg: Vec<f64> = op
        .theta_a_sweep
        .values()
        .iter()
        .map(|t| t.to_degrees())
        .collect();
    let name = if lift { "fig11" } else { "fig12" };
    let mut table = Table::new(name).float("theta_a_deg", deg.clone());
    let mut chart = Chart::new(
        &format!(
            "Average {} of a pair vs flapping-axis pitch at {} m/s (paper Fig. {})\n{}",
            if lift { "lift" } else { "thrust" },
            op.flight_speed_m_s,
            if lift { 11 } else { 12 },
            pair_readings(ctx)?
        ),
        "flapping-axis pitch θa (deg)",
        if lift {
            "average lift of a pair (g)"
        } else {
            "average thrust of a pair (N)"
        },
    );
    let mut all = vec![];
    for (config, _) in DRAWN {
        let sweeps: &FlightSweeps = ctx.flight(config)?;
        let pair = pair_factor(ctx, config)?;
        let mut curves = vec![];
        for (&(v, tip), s) in sweeps.tips.iter().zip(&sweeps.theta) {
            let y: Vec<f64> = if lift {
                s.lift_n.iter().map(|&x| pair * grams_force(x)).collect()
            } else {
                s.thrust_n.iter().map(|&x| pair * x).collect()
            };
            table = table.float(
                &format!(
                    "{}_{v:.0}V_{}{}",
                    if lift { "lift" } else { "thrust" },
                    if lift { "g" } else { "N" },
                    suffix(config)
                ),
                y.clone(),
            );
            curves.push((v, format!("{v:.0} V (tip {})", tip_label(tip)), y));
        }
        all.push(curves);
    }
    let span = span_of(&all);
    for ((config, style), curves) in DRAWN.iter().zip(&all) {
        push_curves(&mut chart, config, *style, &deg, curves, span);
    }
    let sweeps = ctx.flight("paper")?;
    if let Some(&(v, _)) = sweeps.tips.last() {
        if let Some(t) = ctx
            .inputs
            .targets
            .get(Quantity::ThetaAtMaxLift(Volts::of(v)))
        {
            chart.references.push(Reference::Vertical {
                x: t.value,
                label: if lift {
                    format!("paper: lift maximum at {}°", t.value)
                } else {
                    format!("{}°: the paper's lift maximum", t.value)
                },
            });
        }
    }
    if !lift {
        chart.references.push(Reference::Horizontal {
            y: 0.0,
            label: format!(
                "zero thrust (paper: negative at {:.1}° for all voltages)",
                op.theta_a_check_rad.to_degrees()
            ),
        });
    }
    Ok(vec![Product::Figure(Figure {
        name: name.into(),
        table,
        chart,
    })])
}

/// A tip amplitude for a legend: millimetres with three significant digits.
fn tip_label(tip_m: f64) -> String {
    let mm = tip_m * 1e3;
    if mm >= 10.0 {
        format!("{mm:.1} mm")
    } else if mm >= 1.0 {
        format!("{mm:.2} mm")
    } else {
        format!("{mm:.3} mm")
    }
}

#[derive(Clone, Copy, PartialEq)]
enum SpeedFigure {
    Lift,
    Thrust,
    Payload,
}

/// Figs. 13 (lift), 14 (thrust) and 15 (net lift of a pair) against flight speed at θ_a.
fn speed_figure(ctx: &Context, which: SpeedFigure) -> Result<Vec<Product>> {
    let op = ctx.inputs.wing.aero()?.operating;
    let weight = ctx.inputs.wing.pair_weight_g();
    let speeds = op.speed_sweep.values();
    let (number, what, unit, title) = match which {
        SpeedFigure::Lift => (13, "lift", "g", "Average lift of a pair".to_string()),
        SpeedFigure::Thrust => (14, "thrust", "N", "Average thrust of a pair".to_string()),
        SpeedFigure::Payload => (
            15,
            "net_lift_pair",
            "g",
            "Payload: twice the reported lift less two wings' weight".to_string(),
        ),
    };
    let name = format!("fig{number}");
    let mut table = Table::new(&name).float("speed_m_s", speeds.clone());
    let mut chart = Chart::new(
        &format!(
            "{title} vs flight speed at θa = {:.1}° (paper Fig. {number})\n{}",
            op.theta_a_rad.to_degrees(),
            if which == SpeedFigure::Payload {
                payload_readings(ctx)?
            } else {
                pair_readings(ctx)?
            }
        ),
        "flight speed U (m/s)",
        &match which {
            SpeedFigure::Payload => format!("payload ({unit})"),
            _ => format!("average {what} of a pair ({unit})"),
        },
    );
    let values = |s: &Sweep, pair: f64| -> Vec<f64> {
        match which {
            SpeedFigure::Lift => s.lift_n.iter().map(|&x| pair * grams_force(x)).collect(),
            SpeedFigure::Thrust => s.thrust_n.iter().map(|&x| pair * x).collect(),
            SpeedFigure::Payload => s
                .lift_n
                .iter()
                .map(|&x| payload_g(grams_force(x), weight))
                .collect(),
        }
    };
    let mut all = vec![];
    for (config, _) in DRAWN {
        let sweeps = ctx.flight(config)?;
        let pair = pair_factor(ctx, config)?;
        let mut curves = vec![];
        for (&(v, tip), s) in sweeps.tips.iter().zip(&sweeps.speed) {
            let y = values(s, pair);
            table = table.float(
                &format!("{what}_{v:.0}V_{unit}{}", suffix(config)),
                y.clone(),
            );
            curves.push((v, format!("{v:.0} V (tip {})", tip_label(tip)), y));
        }
        all.push(curves);
    }
    let span = span_of(&all);
    for ((config, style), curves) in DRAWN.iter().zip(&all) {
        push_curves(&mut chart, config, *style, &speeds, curves, span);
    }
    let u = Tenths::of(op.flight_speed_m_s);
    for &(v, _) in &ctx.flight("paper")?.tips {
        let key = match which {
            SpeedFigure::Lift => Quantity::Lift(Volts::of(v), u),
            SpeedFigure::Thrust => Quantity::Thrust(Volts::of(v), u),
            SpeedFigure::Payload => Quantity::Payload(Volts::of(v), u),
        };
        if let Some(t) = ctx.inputs.targets.get(key) {
            chart.references.push(Reference::Point {
                x: op.flight_speed_m_s,
                y: t.value,
                label: format!(
                    "paper: {}{} {} at {v:.0} V",
                    if which == SpeedFigure::Payload {
                        "payload "
                    } else {
                        ""
                    },
                    t.value,
                    t.unit
                ),
            });
        }
    }
    if which == SpeedFigure::Payload {
        chart.references.push(Reference::Horizontal {
            y: 0.0,
            label: "zero payload".into(),
        });
    }
    Ok(vec![Product::Figure(Figure { name, table, chart })])
}
