//! Pseudo-arclength continuation of a curve H(u) = 0, H: ℝ³ → ℝ² (two unknowns and one
//! parameter, all scaled to comparable units): tangent predictor, Newton corrector on the
//! bordered system, adaptive step length with limits, and the turning points of the
//! parameter (where the tangent's parameter component changes sign).
//!
//! Deterministic: the same curve and settings give the same points, bit for bit.
//!
//! # References
//! H. B. Keller, "Numerical solution of bifurcation and nonlinear eigenvalue problems", in
//! Applications of Bifurcation Theory, Academic Press 1977, 359–384 (pseudo-arclength);
//! R. Seydel, Practical Bifurcation and Stability Analysis, 3rd ed., Springer 2010, §4.4–4.6
//! (tangent predictor, step-length control by the corrector's iteration count);
//! E. L. Allgower, K. Georg, Introduction to Numerical Continuation Methods, SIAM 2003, §6.1.

use serde::Serialize;

use crate::error::{Error, Result};
use crate::numerics::linalg::lu_solve;
use crate::numerics::math;
use crate::numerics::newton::Termination;

/// A curve H(u) = 0 in ℝ³; `u[2]` is the parameter.
pub trait Curve {
    /// H(u) and its Jacobian ∂H_i/∂u_j.
    fn evaluate(&self, u: [f64; 3]) -> Result<([f64; 2], [[f64; 3]; 2])>;
}

/// Step-length control of [`trace`], in the scaled unknowns.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ArclengthSettings {
    /// First step length.
    pub initial_step: f64,
    /// Below this the continuation gives up (an error).
    pub min_step: f64,
    /// Upper limit, so that the curve stays resolved where it is straight.
    pub max_step: f64,
    /// Newton iterations per step aimed at: fewer lengthen the next step, more shorten it
    /// (by their ratio, bounded to [½, 2]).
    pub target_iterations: usize,
    /// Largest angle between successive tangents (rad): a larger turn halves the step, so
    /// that the predictor cannot jump between nearby branches.
    pub max_turn_rad: f64,
    /// Most points of one curve (an error beyond).
    pub max_points: usize,
    /// The corrector.
    pub newton: Termination,
}

impl Default for ArclengthSettings {
    /// Steps between 1e-8 and 0.01 starting at 0.005, three Newton iterations aimed at, a turn
    /// of at most 0.1 rad per step, at most 20 000 points; chosen for scaled unknowns of order
    /// one over a curve of length of order one to ten.
    fn default() -> Self {
        Self {
            initial_step: 5e-3,
            min_step: 1e-8,
            max_step: 1e-2,
            target_iterations: 3,
            max_turn_rad: 0.1,
            max_points: 20_000,
            newton: Termination::default(),
        }
    }
}

/// One converged point of the curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CurvePoint {
    pub u: [f64; 3],
    /// Unit tangent, oriented along the direction of continuation.
    pub tangent: [f64; 3],
    /// Newton iterations of its corrector.
    pub iterations: usize,
}

/// A traced curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TracedCurve {
    pub points: Vec<CurvePoint>,
    /// Indices i where the tangent's parameter component changes sign between points i and
    /// i + 1: the parameter turns there (a fold).
    pub turning_points: Vec<usize>,
    /// Steps rejected and retried shorter.
    pub rejected_steps: usize,
    /// Evaluations of H.
    pub evaluations: usize,
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: &[f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// A converged corrector.
struct Corrected {
    u: [f64; 3],
    jacobian: [[f64; 3]; 2],
    iterations: usize,
}

// ANCHOR: corrector
/// Newton's method on the bordered system H(u) = 0, nᵀ(u − anchor) = 0: with n the tangent
/// and the anchor the predicted point this is Keller's pseudo-arclength corrector; with
/// n = e₃ it fixes the parameter (natural continuation).
fn correct(
    curve: &impl Curve,
    guess: [f64; 3],
    normal: [f64; 3],
    anchor: [f64; 3],
    newton: &Termination,
    evaluations: &mut usize,
) -> Result<Corrected> {
    let mut u = guess;
    let mut last = f64::INFINITY;
    for iteration in 1..=newton.max_iterations {
        let (h, j) = curve.evaluate(u)?;
        *evaluations += 1;
        let constraint = normal[0] * (u[0] - anchor[0])
            + normal[1] * (u[1] - anchor[1])
            + normal[2] * (u[2] - anchor[2]);
        let system = [
            j[0][0], j[0][1], j[0][2], j[1][0], j[1][1], j[1][2], normal[0], normal[1], normal[2],
        ];
        let delta =
            lu_solve(&system, 3, &[-h[0], -h[1], -constraint]).map_err(|_| Error::Singular {
                what: "pseudo-arclength corrector",
            })?;
        for k in 0..3 {
            u[k] += delta[k];
        }
        last = norm(&[delta[0], delta[1], delta[2]]);
        if !last.is_finite() {
            return Err(Error::NonFinite {
                what: "pseudo-arclength correction".into(),
            });
        }
        if last < newton.tolerance {
            return Ok(Corrected {
                u,
                jacobian: j,
                iterations: iteration,
            });
        }
    }
    Err(Error::NotConverged {
        what: "pseudo-arclength corrector",
        iterations: newton.max_iterations,
        detail: format!("last correction {last:.3e} at parameter {:.9}", u[2]),
    })
}
// ANCHOR_END: corrector

/// The unit tangent of H(u) = 0 with the Jacobian J: [J; rᵀ] τ = e₃, normalised, so that
/// τ·r > 0 (r the previous tangent, or ±e₃ at the start).
fn tangent(jacobian: &[[f64; 3]; 2], reference: [f64; 3]) -> Result<[f64; 3]> {
    let j = jacobian;
    let system = [
        j[0][0],
        j[0][1],
        j[0][2],
        j[1][0],
        j[1][1],
        j[1][2],
        reference[0],
        reference[1],
        reference[2],
    ];
    let t = lu_solve(&system, 3, &[0.0, 0.0, 1.0]).map_err(|_| Error::Singular {
        what: "continuation tangent (a branch point?)",
    })?;
    let n = norm(&[t[0], t[1], t[2]]);
    Ok([t[0] / n, t[1] / n, t[2] / n])
}

// ANCHOR: predictor_corrector
/// Trace the curve H(u) = 0 from `start` (corrected at its parameter `start[2]`) towards
/// `parameter_end`, by Keller's pseudo-arclength continuation: predictor u + Δs τ along the
/// unit tangent τ, corrector on H = 0 and τᵀ(u − u_pred) = 0, Δs adapted to the corrector's
/// iteration count within [min_step, max_step] and halved on a failed corrector or a turn of
/// the tangent beyond `max_turn_rad`. It ends when the parameter leaves the interval between
/// the start and the end; the last point is then corrected onto that boundary.
pub fn trace(
    curve: &impl Curve,
    start: [f64; 3],
    parameter_end: f64,
    settings: &ArclengthSettings,
) -> Result<TracedCurve> {
    let s = settings;
    if !(s.min_step > 0.0 && s.min_step <= s.initial_step && s.initial_step <= s.max_step) {
        return Err(Error::invalid(
            "arclength steps",
            format!("{} <= {} <= {}", s.min_step, s.initial_step, s.max_step),
            "must satisfy 0 < min_step <= initial_step <= max_step",
        ));
    }
    let (lo, hi) = (start[2].min(parameter_end), start[2].max(parameter_end));
    let direction = if parameter_end >= start[2] { 1.0 } else { -1.0 };
    let mut evaluations = 0;
    let e3 = [0.0, 0.0, 1.0];
    let first = correct(curve, start, e3, start, &s.newton, &mut evaluations)?;
    let mut tau = tangent(&first.jacobian, [0.0, 0.0, direction])?;
    let mut points = vec![CurvePoint {
        u: first.u,
        tangent: tau,
        iterations: first.iterations,
    }];
    let mut ds = s.initial_step;
    let mut rejected = 0;
    loop {
        if points.len() >= s.max_points {
            return Err(Error::NotConverged {
                what: "pseudo-arclength continuation",
                iterations: s.max_points,
                detail: format!(
                    "points used up at parameter {:.9}",
                    points[points.len() - 1].u[2]
                ),
            });
        }
        let u = points[points.len() - 1].u;
        let predicted = [u[0] + ds * tau[0], u[1] + ds * tau[1], u[2] + ds * tau[2]];
        let attempt = correct(
            curve,
            predicted,
            tau,
            predicted,
            &s.newton,
            &mut evaluations,
        )
        .and_then(|c| {
            let t = tangent(&c.jacobian, tau)?;
            Ok((c, t))
        });
        let accepted = match attempt {
            Ok((c, t)) if math::acos(dot(&t, &tau).clamp(-1.0, 1.0)) <= s.max_turn_rad => {
                Some((c, t))
            }
            _ => None,
        };
        let Some((c, t)) = accepted else {
            rejected += 1;
            ds *= 0.5;
            if ds < s.min_step {
                return Err(Error::NotConverged {
                    what: "pseudo-arclength continuation",
                    iterations: rejected,
                    detail: format!("step below {:.1e} at parameter {:.9}", s.min_step, u[2]),
                });
            }
            continue;
        };
        if c.u[2] > hi || c.u[2] < lo {
            // Past the interval: correct onto its boundary from the chord's crossing.
            let bound = if c.u[2] > hi { hi } else { lo };
            let f = (bound - u[2]) / (c.u[2] - u[2]);
            let guess = [
                u[0] + f * (c.u[0] - u[0]),
                u[1] + f * (c.u[1] - u[1]),
                bound,
            ];
            let end = correct(curve, guess, e3, guess, &s.newton, &mut evaluations)?;
            let t_end = tangent(&end.jacobian, tau)?;
            points.push(CurvePoint {
                u: end.u,
                tangent: t_end,
                iterations: end.iterations,
            });
            break;
        }
        points.push(CurvePoint {
            u: c.u,
            tangent: t,
            iterations: c.iterations,
        });
        tau = t;
        let factor = (s.target_iterations as f64 / c.iterations as f64).clamp(0.5, 2.0);
        ds = (ds * factor).clamp(s.min_step, s.max_step);
    }
    let turning_points = points
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0].tangent[2] * w[1].tangent[2] < 0.0)
        .map(|(i, _)| i)
        .collect();
    Ok(TracedCurve {
        points,
        turning_points,
        rejected_steps: rejected,
        evaluations,
    })
}
// ANCHOR_END: predictor_corrector

#[cfg(test)]
mod tests {
    use super::*;

    /// The circle x² + λ² = 1, y = λ: the parameter λ turns at x = 0, λ = ±1.
    struct Circle;
    impl Curve for Circle {
        fn evaluate(&self, u: [f64; 3]) -> Result<([f64; 2], [[f64; 3]; 2])> {
            Ok((
                [u[0] * u[0] + u[2] * u[2] - 1.0, u[1] - u[2]],
                [[2.0 * u[0], 0.0, 2.0 * u[2]], [0.0, 1.0, -1.0]],
            ))
        }
    }

    #[test]
    fn a_circle_turns_once_and_stays_on_itself() {
        // From λ = −0.5 (x > 0) towards λ = 2: up to the turn at λ = 1, then back down to −0.5.
        let start = [0.75f64.sqrt(), -0.5, -0.5];
        let c = trace(&Circle, start, 2.0, &ArclengthSettings::default()).unwrap();
        assert_eq!(c.turning_points.len(), 1, "{:?}", c.turning_points);
        let i = c.turning_points[0];
        assert!((c.points[i].u[2] - 1.0).abs() < 0.02);
        let last = c.points[c.points.len() - 1].u;
        assert!((last[2] + 0.5).abs() < 1e-12 && last[0] < 0.0, "{last:?}");
        for p in &c.points {
            assert!((p.u[0] * p.u[0] + p.u[2] * p.u[2] - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn bad_step_limits_are_refused() {
        let s = ArclengthSettings {
            min_step: 1.0,
            ..ArclengthSettings::default()
        };
        assert!(trace(&Circle, [1.0, 0.0, 0.0], 1.0, &s).is_err());
    }
}
