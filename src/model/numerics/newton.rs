//! The one settings-and-termination pattern of the Newton iterations (the periodic-orbit
//! shooting of any state size, the pseudo-arclength corrector, the fold solve) and the one
//! report each gives back: iterations, the last correction (the residual of the stopping
//! test) and the cost in evaluations of the problem's map, in the manner of argmin's
//! executor state (iterations, cost, termination reason) and diffsol's solver statistics.

use serde::Serialize;

/// When a Newton iteration stops: a correction below `tolerance` (in the norm its problem
/// states) ends it converged; `max_iterations` without that is an error, never an answer.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Termination {
    /// Converged when the correction's norm is below this (dimensionless: the problem's
    /// scaled unknowns, or relative to the orbit's size).
    pub tolerance: f64,
    pub max_iterations: usize,
}

impl Default for Termination {
    /// 1e-9, at most 10 iterations. The monodromy of the variational equations is the exact
    /// derivative of the discrete one-period map (its step sequence frozen), so the
    /// corrections keep shrinking quadratically below the integration error and this is
    /// reached in two to four iterations from a continuation predictor.
    fn default() -> Self {
        Self {
            tolerance: 1e-9,
            max_iterations: 10,
        }
    }
}

/// What a converged Newton iteration spent and how close it ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct SolveReport {
    pub iterations: usize,
    /// Evaluations of the problem's map (for a shooting: periods integrated, plain or with
    /// their variational equations).
    pub evaluations: usize,
    /// The last correction, in the norm of the stopping test (below the tolerance).
    pub correction: f64,
    /// The first correction, in the same norm: how far the start was.
    pub first_correction: f64,
}
