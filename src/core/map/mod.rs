//! Response maps (issue 17, item 2): a wing's steady response over drive frequency × voltage,
//! as an experimenter with a stepped-sine drive would measure it.
//!
//! Per voltage row, the drive frequency is swept up from rest over the grid and then down
//! again, each step integrated to its periodic steady state of Eq. (11) from the state the
//! previous one ended in (`structure::sweep::sweep_up_down`), so that a hardening wing stays
//! on its branch until the branch ends and the two directions disagree in the jump region.
//! Each cell carries the up sweep's values and, where the down sweep's differ, those too: the
//! tip amplitude, both flapping-angle readings, DeLaurier's lift and thrust and the payload of
//! a pair at one flight point, and the verdict of the same checks a single `structure` and
//! `aero` run gives there. Each row carries the jump lines: the folds of Eq. (11) (located by
//! the continuation's fold solve from the sweeps' jumps, else by the continuation over the
//! row's range: [`FoldLine`]) and the jumps the sweeps see.
//! Optionally the geometrically exact wing is computed on the same cells and a cell where it
//! and the cubic single mode differ by more than [`EXACT_DIFFERENCE_LIMIT`] is marked.
//!
//! Entry point: [`response_map`] computes (rows in parallel, with rayon); the pipeline's
//! `map_files` writes the CSV, SVG and PNG.
//!
//! | file | content |
//! |---|---|
//! | `request.rs` | [`MapRequest`] and its validation |
//! | `row.rs` | one voltage row: sweeps, folds, cells |

mod request;
mod row;

#[cfg(test)]
mod tests;

use rayon::prelude::*;
use serde::Serialize;

use piezowing_model::error::{Error, Result};
use piezowing_model::structure::sweep::SweepSettings;

use crate::beyond::exact_wing;
use crate::inputs::case::Case;
use crate::resolve::ResolvedVariant;

pub use request::{FieldNames, MapModel, MapRequest, Plan, EXACT_LINKS, MAX_GRID_POINTS};

/// Relative difference between the cubic single mode and the exact wing beyond which a cell
/// is marked (issue 17: 3%, below the 5% model-form tolerance `validity::MODEL_FORM_TOLERANCE`
/// so that a map shows where the cubic truncation starts to drift before it fails).
pub const EXACT_DIFFERENCE_LIMIT: f64 = 0.03;

/// The aerodynamics of one cell (DeLaurier's cycle averages, one wing; the payload is a
/// pair's, Fig. 15).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CellAero {
    /// Mean lift of one wing (N).
    pub lift_n: f64,
    /// The same as gram-force (g).
    pub lift_g: f64,
    /// Mean thrust of one wing (N).
    pub thrust_n: f64,
    /// Twice the lift minus the weight of the pair (g); none where the mean thrust is not
    /// positive (no cruise, so no payload: the headline values' rule).
    pub payload_g: Option<f64>,
}

/// The values of one cell on one branch (the up or the down sweep's steady state).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CellValues {
    /// First-harmonic tip amplitude of the steady state (m).
    pub tip_amplitude_m: f64,
    /// The paper's flapping angle, tan β = v(l)/l (deg).
    pub flap_angle_tip_over_length_deg: f64,
    /// The root-to-tip chord angle of the inextensible wing (deg).
    pub flap_angle_chord_deg: f64,
    /// Lift, thrust and payload at the map's flight point.
    pub aero: Option<CellAero>,
    /// Every check passed (`model holds: yes`).
    pub model_holds: bool,
    /// The names of the failed checks (`validity::ALL_CHECKS`), in the order a single run
    /// lists them.
    pub failed_checks: Vec<&'static str>,
}

/// The exact wing on one cell: its sweeps up and down from rest, like the cubic model's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ExactCell {
    /// First-harmonic tip amplitude, swept up (m).
    pub tip_up_m: f64,
    /// Swept down, where it differs from the up value (m).
    pub tip_down_m: Option<f64>,
    /// The larger, over the two directions, of |cubic − exact| / exact.
    pub relative_difference: f64,
    /// `relative_difference` > [`EXACT_DIFFERENCE_LIMIT`].
    pub differs_from_cubic: bool,
}

/// One cell of the map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapCell {
    pub frequency_hz: f64,
    pub voltage_v: f64,
    /// The up sweep's steady state.
    pub up: CellValues,
    /// The down sweep's, where it differs from the up sweep's (hysteresis): the first
    /// harmonics differ by more than the sweep's gap (`SweepSettings::default`, 1e-3).
    pub down: Option<CellValues>,
    /// The exact wing, if the map was asked for it.
    pub exact: Option<ExactCell>,
}

impl MapCell {
    /// The cell holds on every branch it has.
    pub fn model_holds(&self) -> bool {
        self.up.model_holds && self.down.as_ref().is_none_or(|d| d.model_holds)
    }
}

/// The fold frequencies of Eq. (11) at one voltage (Hz): where the resonant branch arriving
/// from below ends (`upper_hz`) and where the branch arriving from above ends (`lower_hz`);
/// absent where no fold lies in the map's range.
///
/// Where the up and down sweeps disagree, each fold is located by the continuation's fold
/// solve started from the sweep's last orbit before its jump (`structure::sweep::sweep_folds`:
/// a few Newton iterations instead of tracing the whole curve). Where that fails, or where the
/// sweeps agree but multiple scales (Eq. 13) finds several stable states at some cell
/// (`coexisting_stable_states` fails), the continuation of Eq. (11) over the map's range is
/// run and its folds taken. Elsewhere every cell has one stable orbit and the row has no fold
/// to draw. `source` says which.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FoldLine {
    pub upper_hz: Option<f64>,
    pub lower_hz: Option<f64>,
    pub source: FoldSource,
}

/// How a row's folds were found (see [`FoldLine`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FoldSource {
    /// No fold can be on the row: nothing was solved.
    None,
    /// The fold solve from the sweeps' jumps.
    Sweeps,
    /// The continuation over the map's range.
    Continuation,
}

impl FoldSource {
    /// The name in the CSV and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Sweeps => "sweeps",
            Self::Continuation => "continuation",
        }
    }
}

/// The first jump of each sweep direction at one voltage (Hz): the midpoint of the grid step
/// across which the up (down) sweep leaves its branch; absent if it does not.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct JumpPair {
    pub up_hz: Option<f64>,
    pub down_hz: Option<f64>,
}

/// One voltage row of the map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapRow {
    pub voltage_v: f64,
    pub folds: FoldLine,
    pub sweep_jumps: JumpPair,
    /// Ascending in frequency.
    pub cells: Vec<MapCell>,
}

/// A response map: what was mapped, the grids, and the rows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResponseMap {
    /// The parameter file.
    pub file: String,
    /// The structural configuration.
    pub variant: String,
    /// The aerodynamic configuration flown.
    pub aero_variant: String,
    pub model: MapModel,
    /// The configuration's damping ratio ζ.
    pub damping_ratio: f64,
    /// The configuration's own drive frequency (Hz), marked on the map.
    pub drive_hz: f64,
    /// Ascending (Hz).
    pub frequencies_hz: Vec<f64>,
    /// Ascending (V).
    pub voltages_v: Vec<f64>,
    /// Flight speed U (m/s) and flapping-axis pitch θ_a (rad) of the aerodynamics.
    pub speed_m_s: f64,
    pub theta_a_rad: f64,
    /// Relative gap beyond which up and down values count as different.
    pub hysteresis_gap: f64,
    /// Ascending in voltage.
    pub rows: Vec<MapRow>,
    /// Values of the request outside their plausible range, and the file's warnings.
    pub warnings: Vec<String>,
}

impl ResponseMap {
    /// The cell at (frequency index, voltage index).
    pub fn cell(&self, frequency: usize, voltage: usize) -> Option<&MapCell> {
        self.rows.get(voltage)?.cells.get(frequency)
    }

    /// Every cell, row by row (ascending voltage, then frequency).
    pub fn cells(&self) -> impl Iterator<Item = &MapCell> {
        self.rows.iter().flat_map(|r| r.cells.iter())
    }
}

/// The sweep steps a map of `request` reports to its progress callback: an up and a down
/// step per cell, and as many again with the exact wing (the bar's length).
pub fn progress_total(request: &MapRequest) -> u64 {
    let cells = request.frequencies as u64 * request.voltages as u64;
    match request.model {
        MapModel::Cubic => 2 * cells,
        MapModel::Exact { .. } => 4 * cells,
    }
}

/// The response map of `variant` (a configuration of `case`, its damping settled) over
/// `request`'s grid: per voltage row, in parallel over the rows (rayon), the stepped-sine
/// sweeps up and down of Eq. (11), the continuation's folds, and each cell's values and
/// verdict (see the module documentation). `progress(n)` is called, from any thread, each
/// time n more sweep steps are done; [`progress_total`] is their number.
///
/// The aerodynamics fly the `[aero.variants]` entry `request.aero_variant` (default: the one
/// named like `variant`), whose `structure` must be `variant`, at the request's speed and θ_a
/// (default: the file's `[aero.operating]`).
///
/// # Errors
/// A bad request: `Error::InvalidParameter` naming `request.origin`, the key, the value and
/// the rule (exit 2). A cell without a steady state (a sweep step, the continuation or the
/// exact wing fails to converge) is an error naming the row and the cell: a map has no
/// unknown cells.
pub fn response_map(
    case: &Case,
    variant: &ResolvedVariant,
    request: &MapRequest,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<ResponseMap> {
    let plan = request.plan()?;
    let aero = case.aero()?;
    let aero_name = request
        .aero_variant
        .clone()
        .unwrap_or_else(|| variant.name.clone());
    let spec = aero.variant(&aero_name, &case.file).map_err(|e| {
        if request.aero_variant.is_some() {
            e
        } else {
            e.context(format!(
                "configuration `{aero_name}` has no [aero.variants.{aero_name}]; name one with aero_variant"
            ))
        }
    })?;
    if spec.structure != variant.name {
        return Err(Error::InvalidParameter {
            file: request.origin.clone(),
            key: "aero_variant".into(),
            value: aero_name,
            rule: format!(
                "flies on the structural configuration `{}`, not on the mapped `{}`",
                spec.structure, variant.name
            ),
        });
    }
    let speed_m_s = plan.speed_m_s.unwrap_or(aero.operating.flight_speed_m_s);
    let theta_a_rad = plan.theta_a_rad.unwrap_or(aero.operating.theta_a_rad);
    let model = &variant.model;
    let exact = plan
        .exact_links
        .map(|links| exact_wing(model, links))
        .transpose()
        .map_err(|e| e.context("the exact wing of the map"))?;
    let setting = row::Setting {
        model,
        frequencies_hz: &plan.frequencies_hz,
        flight: Some(row::Flight {
            wing: crate::context::wing_aerodynamics(case, variant, spec.options)?,
            speed_m_s,
            theta_a_rad,
            pair_weight_g: case.pair_weight_g(),
            constants: &aero.constants,
        }),
        exact: exact.as_ref(),
        gap: SweepSettings::default().hysteresis_gap,
    };
    // rayon stops the other rows at the first error (if several rows fail, which one is
    // reported depends on the scheduling).
    let rows = plan
        .voltages_v
        .par_iter()
        .map(|&v| row::row(&setting, v, progress))
        .collect::<Result<Vec<MapRow>>>()
        .map_err(|e| e.context(format!("the response map of {}", case.file)))?;
    let mut warnings = plan.warnings.clone();
    warnings.extend(case.warnings.iter().cloned());
    Ok(ResponseMap {
        file: case.file.clone(),
        variant: variant.name.clone(),
        aero_variant: aero_name,
        model: request.model,
        damping_ratio: model.damping_ratio,
        drive_hz: model.drive_hz(),
        frequencies_hz: plan.frequencies_hz.clone(),
        voltages_v: plan.voltages_v.clone(),
        speed_m_s,
        theta_a_rad,
        hysteresis_gap: setting.gap,
        rows,
        warnings,
    })
}
