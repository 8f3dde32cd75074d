//! The trade-off of a design (issue 17, item 4): the largest flapping angle reachable within
//! the bounds as the field limit rises, with the mass and the PZT thickness it takes. Each
//! point is the multi-start search of [`super::search`] for the largest angle under that
//! limit, screened by multiple scales (Eq. 13), as the search ranks its candidates; the full
//! evaluation and the exact wing confirm only the design itself.

use serde::{Deserialize, Serialize};

use piezowing_model::error::Result;

use super::bounds::DesignBounds;
use super::candidate::Problem;
use super::search::{best, multi_start, Goal};
use crate::inputs::case::Case;

/// One point of the trade-off. Its candidate is one the search counts feasible: it meets every
/// constraint of the design file but the target, and passes the screening's validity margins
/// (tip over length, tip slope, a single stable state at the drive); where none does, the
/// values are absent, never a best guess.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TradeoffPoint {
    /// The field limit (V/µm) and its fraction of the coercive field.
    pub field_limit_v_per_um: f64,
    pub fraction_of_coercive: f64,
    /// The largest reachable flapping angle, the configuration's reading (deg); absent where
    /// no candidate meets the other constraints.
    pub best_flap_angle_deg: Option<f64>,
    /// That candidate's mass (g), PZT thickness (µm) and voltage (V).
    pub mass_g: Option<f64>,
    pub piezo_thickness_um: Option<f64>,
    pub voltage_v: Option<f64>,
}

/// The trade-off of `case` under `bounds` at each fraction of the coercive field.
pub fn tradeoff(
    case: &Case,
    bounds: &DesignBounds,
    fractions: &[f64],
) -> Result<Vec<TradeoffPoint>> {
    fractions
        .iter()
        .map(|&fraction| {
            let mut b = bounds.clone();
            b.field_limit.fraction = fraction;
            // A limit no voltage within the bounds can stay under has no candidate at all.
            let runs = match Problem::new(case, &b) {
                Ok(problem) => Some((
                    multi_start(&problem, Goal::LargestAngle, &|_| {})?.2,
                    problem,
                )),
                Err(_) => None,
            };
            let found = runs
                .as_ref()
                .and_then(|(runs, problem)| best(problem, Goal::LargestAngle, runs));
            Ok(TradeoffPoint {
                field_limit_v_per_um: b.field_limit.limit_v_m() * 1e-6,
                fraction_of_coercive: fraction,
                best_flap_angle_deg: found.map(|s| s.screen.angle_deg),
                mass_g: found.map(|s| s.screen.mass_kg * 1e3),
                piezo_thickness_um: found.map(|s| s.found.piezo_thickness_m * 1e6),
                voltage_v: found.map(|s| s.found.voltage_v),
            })
        })
        .collect()
}
