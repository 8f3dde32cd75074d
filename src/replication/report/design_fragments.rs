//! The fragment of the chapter "Design your own wing" that shows the committed design
//! search: its rows of `data/beyond.csv` with their verdicts, the command that made them and
//! what it cost; or why there are none.

use piezowing_model::choice::Choice;

use super::format::{fmt_sig, markdown_table};
use super::fragments::holds;
use crate::io::plot::{Chart, LineStyle, Reference, Series};
use crate::io::table::Table;
use crate::product::Figure;
use piezowing_core::design::record::{Committed, RECORD_FILE};
use piezowing_core::design::tradeoff::TradeoffPoint;
use piezowing_core::quantities::Quantity;

/// The design record as the book shows it.
pub fn design_record_markdown(committed: &Committed) -> String {
    match committed {
        Committed::Absent => format!(
            "No design record applies to this run (a wing of your own, or no `data/{RECORD_FILE}`): \
             run `piezowing design --record data` to make one.\n"
        ),
        Committed::Stale(r) => format!(
            "The committed `data/{RECORD_FILE}` was made from other inputs than today's (its digest \
             differs), so its rows are left out of `data/beyond.csv`: rerun `{}`.\n",
            r.command
        ),
        Committed::Current { record, rows } => {
            let table: Vec<Vec<String>> = rows
                .iter()
                .map(|v| {
                    let what = match v.quantity {
                        Quantity::Design(d) => d.meaning().to_string(),
                        Quantity::DesignLift(u) => format!("the design's lift at {u} m/s (one wing)"),
                        Quantity::DesignPayload(u) => format!("the design pair's payload at {u} m/s"),
                        q => q.describe(),
                    };
                    vec![
                        format!("`{}`", v.quantity.key()),
                        what,
                        match (v.value, v.quantity.unit()) {
                            (None, _) => "—".into(),
                            (Some(x), "1") => format!("{x}"),
                            (Some(x), unit) => format!("{} {unit}", fmt_sig(x)),
                        },
                        holds(v),
                    ]
                })
                .collect();
            let none = rows
                .iter()
                .any(|v| v.quantity == Quantity::Design(piezowing_core::quantities::DesignQuantity::NoDesign));
            let mut s = if none {
                "No design within the bounds meets the target; the rows after `design_none` are the \
                 best reachable design's (\"the design\" below), whose verdict fails its target.\n\n"
                    .to_string()
            } else {
                String::new()
            };
            s.push_str(&markdown_table(&["row", "what", "value", "model holds"], &table));
            s.push_str(&format!(
                "\nRows of `data/beyond.csv` (configuration `consistent`), from `data/{RECORD_FILE}`: \
                 made by `{}` in {} s on {} cores; its input digest ({}) equals today's.\n",
                record.command,
                fmt_sig(record.wall_time_s),
                record.cores,
                record.digest
            ));
            s
        }
    }
}

/// The trade-off of the committed design search as a figure (`figures/design_tradeoff.svg`,
/// `data/design_tradeoff.csv`): the largest reachable flapping angle, and the mass it takes,
/// against the field limit; `None` without a current record or without trade-off points.
pub fn tradeoff_figure(committed: &Committed) -> Option<Figure> {
    let Committed::Current { record, rows } = committed else {
        return None;
    };
    let t = &record.tradeoff;
    let target_deg = record.target_flap_angle_deg?;
    let case_field_v_per_um = rows
        .iter()
        .find(|r| {
            r.quantity
                == Quantity::Design(piezowing_core::quantities::DesignQuantity::CaseDriveField)
        })?
        .value?;
    if t.is_empty() {
        return None;
    }
    let field: Vec<f64> = t.iter().map(|p| p.field_limit_v_per_um).collect();
    let points = |f: &dyn Fn(&TradeoffPoint) -> Option<f64>| -> Vec<(f64, f64)> {
        t.iter()
            .filter_map(|p| f(p).map(|y| (p.field_limit_v_per_um, y)))
            .collect()
    };
    let table = Table::new("design_tradeoff")
        .float("field_limit_v_per_um", field)
        .float(
            "fraction_of_coercive",
            t.iter().map(|p| p.fraction_of_coercive).collect(),
        )
        .optional(
            "best_flap_angle_deg",
            t.iter().map(|p| p.best_flap_angle_deg).collect(),
        )
        .optional("mass_g", t.iter().map(|p| p.mass_g).collect())
        .optional(
            "piezo_thickness_um",
            t.iter().map(|p| p.piezo_thickness_um).collect(),
        )
        .optional("voltage_v", t.iter().map(|p| p.voltage_v).collect());
    let mut chart = Chart::new(
        "The paper's wing redesigned under ‘consistent’ physics: the largest reachable flapping angle\nagainst the drive-field limit (multiple-scales screening of the design search)",
        "drive-field limit (V/µm)",
        "largest reachable flapping angle (deg)",
    );
    chart.series.push(Series::new(
        "largest reachable angle",
        points(&|p| p.best_flap_angle_deg),
        LineStyle::Solid,
        0,
    ));
    chart.references.push(Reference::Horizontal {
        y: target_deg,
        label: format!("target {} deg", fmt_sig(target_deg)),
    });
    chart.references.push(Reference::Vertical {
        x: case_field_v_per_um,
        label: format!(
            "the paper's own drive field {} V/µm",
            fmt_sig(case_field_v_per_um)
        ),
    });
    chart.fit_y_to_series(1.3);
    // Grams and millimetres each on an axis of their own.
    let mut mass = Chart::new(
        "Its mass (wing and actuator)",
        "drive-field limit (V/µm)",
        "mass (g)",
    );
    mass.series.push(Series::new(
        "mass of the wing and actuator",
        points(&|p| p.mass_g),
        LineStyle::Dashed,
        1,
    ));
    mass.fit_y_to_series(1.3);
    let mut thickness = Chart::new(
        "Its PZT thickness",
        "drive-field limit (V/µm)",
        "PZT thickness (µm)",
    );
    thickness.series.push(Series::new(
        "PZT thickness",
        points(&|p| p.piezo_thickness_um),
        LineStyle::Dotted,
        2,
    ));
    thickness.fit_y_to_series(1.3);
    chart.panels.push(mass);
    chart.panels.push(thickness);
    Some(Figure {
        name: "design_tradeoff".into(),
        table,
        chart,
    })
}

/// What the committed design rests on, from `data/params/design.toml` and the record: the
/// drive-field limit (a derating of the coercive field), which parameters the search varies
/// and which it holds fixed, and what the design's lift and payload are beside the same wing
/// as a still plate. `None` without a current record.
pub fn design_assumptions_markdown(
    ctx: &piezowing_core::context::Context,
    committed: &Committed,
) -> piezowing_model::error::Result<String> {
    let Committed::Current { rows, .. } = committed else {
        return Ok(String::new());
    };
    let bounds = piezowing_core::design::load_bounds(
        &ctx.inputs
            .source
            .read(piezowing_core::design::DESIGN_FILE)?,
        &ctx.inputs.targets,
    )?;
    let f = &bounds.field_limit;
    let mut s = format!(
        "**What the design rests on** (`data/params/{}`). The drive field V/t_p is held below {} \
         of PZT-5H's coercive field {} V/µm, that is {} V/µm: the derating is an assumption \
         (\"{}\"), and the answer moves with it (the trade-off figure below).",
        piezowing_core::design::DESIGN_FILE,
        fmt_sig(f.fraction),
        fmt_sig(f.coercive_field_v_m * 1e-6),
        fmt_sig(f.limit_v_m() * 1e-6),
        f.source
    );
    let names = |fixed: bool| -> Vec<String> {
        piezowing_core::design::Variable::ALL
            .iter()
            .filter(|v| bounds.bound(**v).is_fixed() == fixed)
            .map(|v| format!("`{}`", v.spelling()))
            .collect()
    };
    let (free, fixed) = (names(false), names(true));
    s.push_str(&format!(
        " The search varies {}; it does not vary {}, each fixed at its bound (min = max in the \
         file).",
        free.join(", "),
        if fixed.is_empty() {
            "anything else".to_string()
        } else {
            fixed.join(", ")
        }
    ));
    let value = |q: Quantity| rows.iter().find(|v| v.quantity == q).and_then(|v| v.value);
    let u =
        piezowing_core::quantities::Tenths::of(ctx.inputs.wing.aero()?.operating.flight_speed_m_s);
    let still = super::survival::baseline(ctx, &bounds.configuration)?.still_g;
    if let (Some(lift), Some(payload)) = (
        value(Quantity::DesignLift(u)),
        value(Quantity::DesignPayload(u)),
    ) {
        s.push_str(&format!(
            " The design's lift, {} g of one wing at {u} m/s, is {} the {} g that the paper's wing \
             carries there as a still plate under the same `{}` aerodynamics: {}. Its payload, {} \
             g, is twice that lift less two wings' weight, computed as for a glide: the record \
             carries no thrust, so it is not a payload the pair is shown to carry in level \
             flight.",
            fmt_sig(lift),
            if lift < still { "below" } else { "above" },
            fmt_sig(still),
            bounds.configuration,
            if lift < still {
                "the lift is the gliding plate's, and the flapping does not add to it"
            } else {
                "the flapping adds to the gliding plate's lift"
            },
            fmt_sig(payload)
        ));
    }
    s.push('\n');
    Ok(s)
}
