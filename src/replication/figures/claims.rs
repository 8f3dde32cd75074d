//! Beyond the paper: every number the paper quotes, as the ratio of each configuration's value
//! to the paper's (1 is the paper's value; for a quoted sign, +1 is the same sign and −1 the
//! opposite), one row per claim, so that the whole replication reads at a glance.

use piezowing_model::choice::Choice;
use piezowing_model::error::Result;

use crate::io::plot::{quantity_words, quoted, Chart, LineStyle, Marker, Reference, Series};
use crate::io::table::Table;
use crate::product::{Figure, Product};
use crate::report::configuration_values;
use crate::report::format::fmt_plain;
use piezowing_core::context::{Context, CONFIGURATIONS};
use piezowing_core::headline::{HeadlineValue, ValueKind};
use piezowing_core::inputs::targets::{PaperTargets, ToleranceKind};
use piezowing_core::quantities::Quantity;

/// Where each configuration sits within its row (in rows).
const ROW_OFFSET: [f64; 2] = [-0.17, 0.17];

/// The marker of each kind of headline value.
fn marker(kind: ValueKind) -> Marker {
    match kind {
        // A selected claim is a prediction the option search scored: the same marker, its
        // own legend entry.
        ValueKind::Prediction | ValueKind::Beyond | ValueKind::Selected => Marker::Circle,
        ValueKind::Calibrated | ValueKind::FromCalibration => Marker::Square,
        ValueKind::Derived => Marker::Diamond,
        ValueKind::SweepEnd => Marker::Triangle,
    }
}

/// A model value over the paper's: the ratio of magnitudes, or for a quoted sign the product
/// of the signs; NaN (not drawn) where the model has no value.
fn normalised(v: &HeadlineValue, paper: f64, kind: ToleranceKind) -> f64 {
    v.value.map_or(f64::NAN, |x| match kind {
        ToleranceKind::Sign => x.signum() * paper.signum(),
        _ => x / paper,
    })
}

/// The claims figure: both configurations against every quoted number.
pub fn claims(ctx: &Context) -> Result<Vec<Product>> {
    let targets = &ctx.inputs.targets;
    let mut by_config = vec![];
    for config in CONFIGURATIONS {
        by_config.push(configuration_values(ctx, config)?);
    }
    // The claims, in the order of the headline table.
    let quantities: Vec<_> = by_config[0]
        .iter()
        .filter(|v| targets.get(v.quantity).is_some())
        .map(|v| v.quantity)
        .collect();
    let mut chart = Chart::new(
        "Every number the paper quotes: each configuration's value over the paper's",
        "model value / paper's value (a quoted sign: +1 the same, −1 the opposite)",
        "",
    );
    chart.y_categories = quantities
        .iter()
        .map(|q| {
            let t = targets.get(*q).map(|t| match t.tolerance_kind {
                ToleranceKind::Sign => "negative".to_string(),
                _ => format!("{} {}", fmt_plain(t.value), t.unit),
            });
            format!("{}: {}", quantity_words(&q.key()), t.unwrap_or_default())
        })
        .collect();
    // Seven entries: below the plot, where they take no row of it.
    chart.legend_below = true;
    let mut table = Table::new("claims")
        .text("quantity", quantities.iter().map(|q| q.key()).collect())
        .float(
            "paper_value",
            quantities
                .iter()
                .map(|q| targets.get(*q).map(|t| t.value).unwrap_or(f64::NAN))
                .collect(),
        )
        .text(
            "unit",
            quantities.iter().map(|q| q.unit().to_string()).collect(),
        );
    for (c, (config, values)) in CONFIGURATIONS.iter().zip(&by_config).enumerate() {
        let rows = claim_rows(&quantities, targets, values);
        push_claim_series(&mut chart, c, config, &rows);
        table = table
            .optional(
                &format!("ratio_{config}"),
                // A number the model does not report (a payload without cruise) is empty.
                rows.iter()
                    .map(|r| r.0.is_finite().then_some(r.0))
                    .collect(),
            )
            .text(
                &format!("kind_{config}"),
                rows.iter().map(|r| r.1.spelling().to_string()).collect(),
            );
    }
    chart.references.push(Reference::Vertical {
        x: 1.0,
        label: "the paper's value".into(),
    });
    Ok(vec![Product::Figure(Figure {
        name: "claims".into(),
        table,
        chart,
    })])
}

/// Each claim's value of one configuration over the paper's ([`normalised`]) and its kind (a
/// number computed from the calibration target drawn as the target is).
fn claim_rows(
    quantities: &[Quantity],
    targets: &PaperTargets,
    values: &[HeadlineValue],
) -> Vec<(f64, ValueKind)> {
    quantities
        .iter()
        .map(|q| {
            let t = targets.get(*q).expect("a claim has a target");
            let v = values
                .iter()
                .find(|v| v.quantity == *q)
                .expect("both configurations report every claim");
            // A number computed from the calibration target is drawn as the target is.
            let kind = match v.kind {
                ValueKind::FromCalibration => ValueKind::Calibrated,
                k => k,
            };
            (normalised(v, t.value, t.tolerance_kind), kind)
        })
        .collect()
}

/// One configuration's claims (`c`-th colour) as a series per kind of number, each row a
/// little apart from the other configuration's.
fn push_claim_series(chart: &mut Chart, c: usize, config: &str, rows: &[(f64, ValueKind)]) {
    let kinds = [
        ValueKind::Prediction,
        ValueKind::Selected,
        ValueKind::SweepEnd,
        ValueKind::Derived,
        ValueKind::Calibrated,
    ];
    for kind in kinds {
        let points: Vec<(f64, f64)> = rows
            .iter()
            .enumerate()
            .filter(|(_, r)| r.1 == kind)
            // The configurations a little apart within a row, so that neither hides the
            // other where they agree.
            .map(|(i, r)| (r.0, i as f64 + ROW_OFFSET[c]))
            .collect();
        if points.is_empty() {
            continue;
        }
        let what = match kind {
            ValueKind::Prediction | ValueKind::Beyond => "prediction",
            ValueKind::Selected => "selected by the option search",
            ValueKind::SweepEnd => "sweep end (no maximum)",
            ValueKind::Derived => "derived",
            ValueKind::Calibrated | ValueKind::FromCalibration => "calibrated",
        };
        chart.series.push(
            Series::new(
                &format!("{}, {what}", quoted(config)),
                points,
                LineStyle::Points,
                c,
            )
            .with_marker(marker(kind)),
        );
    }
}
