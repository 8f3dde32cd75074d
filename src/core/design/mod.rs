//! Design your own wing (issue 17): the unimorph and wing that reach a target flapping angle
//! at the case's drive under a configuration's physics (`consistent` by default), within the
//! bounds of a design file and subject to the PZT's field limit, a mass budget and the
//! validity checks of the model, confirmed by the geometrically exact wing.
//!
//! | file | content |
//! |---|---|
//! | [`bounds`] | the design file, validated once |
//! | [`candidate`] | a candidate's wing, its screening by multiple scales, its margins |
//! | [`search`] | the coarse grid and the multi-start COBYLA search |
//! | [`evaluate`] | a design evaluated in full (time integration, continuation, exact wing) |
//! | [`result`] | the typed result |
//! | [`file`] | the design's parameter file |
//! | [`rows`] | its rows of `data/beyond.csv` |
//! | [`record`] | those rows committed with their command and input digest |
//! | [`tradeoff`] | the largest reachable angle against the field limit |

pub mod bounds;
pub mod candidate;
pub mod evaluate;
pub mod file;
pub mod record;
pub mod result;
pub mod rows;
pub mod search;
pub mod tradeoff;

#[cfg(test)]
mod tests;

use std::time::Instant;

use serde::Serialize;

use piezowing_model::error::{Error, Result};

use crate::inputs::case::Case;

pub use bounds::{load_bounds, DesignBounds, Variable};
pub use candidate::DesignParams;
pub use evaluate::{evaluate_design, Verification};
pub use file::write_design_file;
pub use result::DesignResult;
pub use rows::design_rows;

use candidate::Problem;
use evaluate::{evaluate, settle_voltage};
use search::{agreeing, best, binding, multi_start, Goal, SearchSummary, Start};

/// The design file's name among the parameter files.
pub const DESIGN_FILE: &str = "design.toml";

/// What the search finds: a design, or the best reachable one and what binds it.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
pub enum DesignOutcome {
    /// A design meeting the target and every check.
    Found(Box<DesignResult>),
    /// No design within the bounds: the largest angle that meets every other constraint,
    /// evaluated in full, and the constraints and bounds active there.
    Unreachable {
        best: Box<DesignResult>,
        binding: Vec<String>,
    },
}

impl DesignOutcome {
    /// As a result: the design, or [`Error::NoDesign`] (a model-kind error: exit code 1).
    pub fn into_result(self) -> Result<DesignResult> {
        match self {
            DesignOutcome::Found(r) => Ok(*r),
            DesignOutcome::Unreachable { best, binding } => {
                let (starts, starts_agreeing) = best
                    .search
                    .as_ref()
                    .map_or((0, 0), |s| (s.starts, s.starts_agreeing));
                Err(Error::NoDesign {
                    target: format!(
                        "a flapping angle of {} deg at {} Hz",
                        best.target_flap_angle_deg, best.drive_hz
                    ),
                    best_flap_angle_deg: best.flap_angle_deg,
                    starts,
                    starts_agreeing,
                    binding: binding.join(" "),
                })
            }
        }
    }
}

/// Search the design of `case` under `bounds` and verify the winner with the exact wing.
/// `progress` is called with the number of steps done since its last call (grid cells and
/// local searches). With no design within the bounds, [`Error::NoDesign`] says what binds
/// and the best reachable angle (see [`search_design`] for that design itself).
pub fn design(
    case: &Case,
    bounds: &DesignBounds,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<DesignResult> {
    search_design(case, bounds, progress)?.into_result()
}

/// The search: first the largest angle that meets every constraint but the target (how far
/// the bounds reach); if that reaches the target, the lightest wing that meets it, its
/// voltage settled by the configuration's own method; each evaluated in full.
pub fn search_design(
    case: &Case,
    bounds: &DesignBounds,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<DesignOutcome> {
    let clock = Instant::now();
    let problem = Problem::new(case, bounds)?;
    let summary =
        |goal: Goal, cells: usize, screened: usize, runs: &[Start], best: &Start| SearchSummary {
            grid_cells: cells,
            grid_screened: screened,
            starts: runs.len(),
            feasible_starts: runs.iter().filter(|r| r.feasible).count(),
            starts_agreeing: agreeing(&problem, goal, best, runs),
            evaluations: runs.iter().map(|r| r.evaluations).sum(),
        };
    let (cells, screened, runs) = multi_start(&problem, Goal::LargestAngle, progress)?;
    let Some(reach) = best(&problem, Goal::LargestAngle, &runs) else {
        return Err(Error::NoDesign {
            target: target_text(&problem),
            best_flap_angle_deg: runs.iter().map(|r| r.screen.angle_deg).fold(0.0, f64::max),
            starts: runs.len(),
            starts_agreeing: 0,
            binding: "no design meets the constraints other than the target (peak_at_drive, drive_field, mass_budget, tip_over_length, tip_slope, coexisting_stable_states) within the bounds".into(),
        });
    };
    let reachable = reach.screen.angle_deg >= problem.target_angle_deg;
    if !reachable {
        let mut best = evaluate(case, &problem, &reach.found, Verification::WithExactWing)?;
        best.search = Some(summary(Goal::LargestAngle, cells, screened, &runs, reach));
        best.elapsed_s = Some(clock.elapsed().as_secs_f64());
        let mut bound_by = binding(&problem, Goal::LargestAngle, reach);
        if bound_by.is_empty() {
            bound_by.push("the fixed parameters (no constraint and no free bound binds)".into());
        }
        return Ok(DesignOutcome::Unreachable {
            binding: bound_by,
            best: Box::new(best),
        });
    }
    let (cells, screened, runs) = multi_start(&problem, Goal::LightestMeetingTarget, progress)?;
    let Some(winner) = best(&problem, Goal::LightestMeetingTarget, &runs) else {
        return Err(Error::NoDesign {
            target: target_text(&problem),
            best_flap_angle_deg: reach.screen.angle_deg,
            starts: runs.len(),
            starts_agreeing: 0,
            binding: "the target is reachable but no local search for the lightest wing met every constraint".into(),
        });
    };
    // The search screens by multiple scales; the configuration's own answer (time
    // integration) sets the voltage, then every check is made on it.
    let settled = settle_voltage(&problem, &winner.found)?;
    let mut result = evaluate(case, &problem, &settled, Verification::WithExactWing)?;
    result.search = Some(summary(
        Goal::LightestMeetingTarget,
        cells,
        screened,
        &runs,
        winner,
    ));
    result.elapsed_s = Some(clock.elapsed().as_secs_f64());
    if !result.validity.ok {
        let binding = result
            .validity
            .failures()
            .map(|c| c.name.to_string())
            .collect();
        return Ok(DesignOutcome::Unreachable {
            best: Box::new(result),
            binding,
        });
    }
    Ok(DesignOutcome::Found(Box::new(result)))
}

/// The target as a phrase for messages.
fn target_text(problem: &Problem) -> String {
    format!(
        "a flapping angle of {} deg at {} Hz",
        problem.target_angle_deg, problem.drive_hz
    )
}
