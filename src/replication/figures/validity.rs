//! "Where the model holds": the validity verdict of the steady response over a grid of drive
//! frequencies and voltages, for each configuration, with the paper's operating points.

use rayon::prelude::*;

use piezowing_model::error::Result;
use piezowing_model::structure::steady::steady_result;
use piezowing_model::validity::Check;

use crate::io::plot::{quoted, Chart, LineStyle, Reference, Region, Series};
use crate::io::table::Table;
use crate::product::{Figure, Product};
use piezowing_core::context::Context;

pub fn paper(ctx: &Context) -> Result<Vec<Product>> {
    Ok(vec![Product::Figure(map(ctx, "paper")?)])
}

pub fn consistent(ctx: &Context) -> Result<Vec<Product>> {
    Ok(vec![Product::Figure(map(ctx, "consistent")?)])
}

/// The verdict classes of the map, most severe first: a cell shows the first that applies.
/// A failed solve is its own class: an error, not a verdict of the model.
pub const CLASSES: [(&str, &str); 6] = [
    (
        "no_steady_state",
        "no steady state: the solve failed (an error, not a verdict)",
    ),
    (
        "large_deflection",
        "the tip or slope beyond what the cubic truncation carries",
    ),
    ("jump_region", "several stable states coexist (jump region)"),
    (
        "neglected_inertia",
        "the dropped inertia term k3 is not small",
    ),
    (
        "multiple_scales",
        "outside the ordering of the first-order expansion, or it disagrees with Eq. (11)",
    ),
    ("valid", "every check passes"),
];

/// The class of a set of checks.
pub fn class(checks: &[Check]) -> usize {
    let failed = |names: &[&str]| checks.iter().any(|c| !c.ok && names.contains(&c.name));
    if failed(&["tip_over_length", "tip_slope"]) {
        1
    } else if failed(&["coexisting_stable_states"]) {
        2
    } else if failed(&["neglected_inertia_shift"]) {
        3
    } else if checks.iter().any(|c| !c.ok) {
        4
    } else {
        5
    }
}

fn map(ctx: &Context, name: &str) -> Result<Figure> {
    let v = ctx.variant(name)?;
    let s = ctx.inputs.figures.validity_map;
    let (nf, nv) = (s.frequencies, s.voltages);
    let df = (s.window.to_hz - s.window.from_hz) / (nf - 1) as f64;
    let dv = s.voltage_to_v / nv as f64;
    let cells: Vec<(f64, f64)> = (0..nv)
        .flat_map(|j| (0..nf).map(move |i| (s.window.from_hz + df * i as f64, dv * (j + 1) as f64)))
        .collect();
    let verdicts: Vec<(usize, String)> = cells
        .par_iter()
        .map(|&(f, volt)| {
            let model = v.model.with_drive_hz(f);
            match steady_result(&model, volt) {
                Ok(r) => (
                    class(&r.validity.checks),
                    r.validity
                        .failures()
                        .map(|c| c.name)
                        .collect::<Vec<_>>()
                        .join(" "),
                ),
                Err(e) => (
                    0,
                    format!(
                        "error: {}",
                        piezowing_core::inputs::source::excerpt(&e.to_string(), 60)
                    ),
                ),
            }
        })
        .collect();
    let fig = format!("validity_map_{name}");
    let mut chart = Chart::new(
        &format!(
            "Where the model holds, {}: validity of the steady tip response",
            quoted(name)
        ),
        "drive frequency (Hz)",
        "voltage amplitude (V)",
    );
    for (&(f, volt), (k, _)) in cells.iter().zip(&verdicts) {
        chart.regions.push(Region {
            x: (f - 0.5 * df, f + 0.5 * df),
            y: (volt - 0.5 * dv, volt + 0.5 * dv),
            // Region palette: green, amber, red, violet, blue, grey.
            colour: match *k {
                5 => 0,
                4 => 1,
                1 => 2,
                3 => 3,
                2 => 4,
                _ => 5,
            },
            label: CLASSES[*k].1.to_string(),
        });
    }
    let drive = v.model.drive_hz();
    let file_voltages = &ctx.inputs.wing.drive.voltages_v;
    chart.series.push(Series::new(
        "the paper's operating points",
        file_voltages.iter().map(|&volt| (drive, volt)).collect(),
        LineStyle::Points,
        5,
    ));
    chart.references.push(Reference::Vertical {
        x: v.model.coefficients.frequency_hz(),
        label: format!(
            "first natural frequency {:.1} Hz",
            v.model.coefficients.frequency_hz()
        ),
    });
    chart.x_range = Some((s.window.from_hz - 0.5 * df, s.window.to_hz + 0.5 * df));
    // The axis ends with the map's last row; the legend goes below the map, which fills
    // its plot.
    chart.y_range = Some((0.5 * dv, s.voltage_to_v + 0.5 * dv));
    chart.legend_below = true;
    let table = Table::new(&fig)
        .float("f_hz", cells.iter().map(|c| c.0).collect())
        .float("voltage_v", cells.iter().map(|c| c.1).collect())
        .text(
            "verdict",
            verdicts
                .iter()
                .map(|(k, _)| CLASSES[*k].0.to_string())
                .collect(),
        )
        .text(
            "failed_checks",
            verdicts.into_iter().map(|(_, f)| f).collect(),
        );
    Ok(Figure {
        name: fig,
        table,
        chart,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use piezowing_model::validity::{COEXISTING, MMS_DETUNING, NEGLECTED_INERTIA, TIP_SLOPE};

    fn name(checks: &[Check]) -> &'static str {
        CLASSES[class(checks)].0
    }

    #[test]
    fn a_cell_shows_its_most_severe_failure() {
        let pass = [MMS_DETUNING.check(0.0), TIP_SLOPE.check(0.0)];
        assert_eq!(name(&pass), "valid");
        assert_eq!(name(&[MMS_DETUNING.check(1.0)]), "multiple_scales");
        assert_eq!(
            name(&[MMS_DETUNING.check(1.0), NEGLECTED_INERTIA.check(1.0)]),
            "neglected_inertia"
        );
        assert_eq!(
            name(&[NEGLECTED_INERTIA.check(1.0), COEXISTING.check(2.0)]),
            "jump_region"
        );
        assert_eq!(
            name(&[COEXISTING.check(2.0), TIP_SLOPE.check(2.0)]),
            "large_deflection"
        );
        // A NaN value is a failure, not a pass.
        assert_eq!(name(&[MMS_DETUNING.check(f64::NAN)]), "multiple_scales");
    }
}
