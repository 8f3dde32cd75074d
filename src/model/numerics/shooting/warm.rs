//! The stable periodic orbit that the motion from a nearby state settles on, by Newton
//! shooting from that state (a warm start: the previous step of a stepped-sine sweep), with
//! the variational monodromy instead of forcing cycles of transient.

use super::*;

/// Largest first Newton correction from a warm start, relative to the orbit it points to,
/// for which the start is taken to lie in that orbit's basin. A step of a sweep that ends on
/// another branch (a jump) starts farther away and is left to time integration. Chosen well
/// below the separation of coexisting branches (tens of per cent in the jump regions of the
/// configurations) and above the change of a resonant orbit over one step of a fine grid.
pub const WARM_START_REACH: f64 = 0.1;

/// Newton iterations from a warm start before it is given up (quadratic convergence reaches
/// 1e-7 from a correction of [`WARM_START_REACH`] in four).
const WARM_START_ITERATIONS: usize = 8;

/// Contraction of successive Newton corrections at or below which the iteration counts as
/// quadratically convergent (the error estimate of [`warm_start_orbit`]); a slower one, near
/// a fold where the Jacobian is nearly singular, is extrapolated geometrically.
const QUADRATIC_CONTRACTION: f64 = 0.1;

/// A stable orbit reached from a warm start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WarmOrbit {
    /// The fixed point y0 = φ_T(y0) at forcing phase zero (m, m/s).
    pub start: ModalState,
    /// The estimated remaining error, relative to the orbit's size.
    pub correction: f64,
    /// Periods integrated (one per iteration).
    pub periods: usize,
    /// The integrations' counters, summed.
    pub stats: Stats,
}

/// The state and its monodromy Φ = ∂y/∂y0 along one period: [q, q̇, Φ00, Φ01, Φ10, Φ11].
/// The variational equations of [`FlowSensitivities`] to first order without the drive
/// sensitivity, which Newton's method at a fixed drive does not need.
#[derive(Debug, Clone, Copy, PartialEq)]
struct StateAndMonodromy {
    values: [f64; 6],
}

impl OdeState for StateAndMonodromy {
    fn combine_into(out: &mut Self, base: Option<&Self>, h: f64, terms: &[(f64, &Self)]) {
        for i in 0..out.values.len() {
            let mut sum = 0.0;
            for &(c, k) in terms {
                sum += c * k.values[i];
            }
            out.values[i] = base.map_or(0.0, |b| b.values[i]) + h * sum;
        }
    }

    /// The error of the state alone, as [`FlowSensitivities`]: the same steps as a plain
    /// integration of the state.
    fn error_norm(err: &Self, y0: &Self, y1: &Self, tol: &Tolerances, rate_scale: f64) -> f64 {
        let state = |x: &Self| ModalState {
            q: x.values[0],
            q_dot: x.values[1],
        };
        ModalState::error_norm(&state(err), &state(y0), &state(y1), tol, rate_scale)
    }

    fn max_abs_coordinate(&self) -> f64 {
        if self.values.iter().all(|v| v.is_finite()) {
            self.values[0].abs()
        } else {
            f64::NAN
        }
    }
}

/// y' = f and Φ' = f_y Φ.
struct Linearised<'a, M> {
    model: &'a M,
}

impl<M: DriveFamily> System<StateAndMonodromy> for Linearised<'_, M> {
    fn rhs_into(&self, t: f64, x: &StateAndMonodromy, dx: &mut StateAndMonodromy) {
        let v = &x.values;
        let y = ModalState {
            q: v[0],
            q_dot: v[1],
        };
        let (dy, f_y) = self.model.rhs_and_jacobian(t, &y);
        let rate = mat_mul(&f_y, &[[v[2], v[3]], [v[4], v[5]]]);
        dx.values = [
            dy.q, dy.q_dot, rate[0][0], rate[0][1], rate[1][0], rate[1][1],
        ];
    }
}

/// The one-period map from `start` and its monodromy matrix, as [`period_map`] computes them
/// (the same steps and numbers), without the drive's derivatives.
struct MonodromyPeriod {
    end: ModalState,
    start: ModalState,
    monodromy: Matrix2,
    stats: Stats,
}

impl MonodromyPeriod {
    fn residual(&self) -> [f64; 2] {
        [self.end.q - self.start.q, self.end.q_dot - self.start.q_dot]
    }
}

fn monodromy_period<M: DriveFamily>(
    model: &M,
    start: ModalState,
    tolerances: Tolerances,
) -> Result<MonodromyPeriod> {
    let drive = model.drive_rad_s();
    let period = crate::numerics::periodic::drive_period_s(drive)?;
    let mut x = StateAndMonodromy {
        values: [start.q, start.q_dot, 1.0, 0.0, 0.0, 1.0],
    };
    let mut integrator = Integrator::new(tolerances, period / 50.0, drive, &x);
    integrator.advance(&Linearised { model }, 0.0, &mut x, period)?;
    let v = x.values;
    Ok(MonodromyPeriod {
        end: ModalState {
            q: v[0],
            q_dot: v[1],
        },
        start,
        monodromy: [[v[2], v[3]], [v[4], v[5]]],
        stats: integrator.stats,
    })
}

/// Newton shooting (M − I) Δ = −(φ_T(y) − y) from `start`, M the variational monodromy
/// (Seydel 2010, §7.1), with the norm |y| = √(q² + (q̇/Ω)²). Returns the orbit when the first
/// correction is at most [`WARM_START_REACH`] of the new iterate, the last below `tolerance`,
/// and the orbit is asymptotically stable (both Floquet multipliers inside the unit circle):
/// the attractor the motion from `start` is heading for. `None` otherwise — a start too far
/// away, no convergence, an unstable orbit, or an iterate where the integration diverges —
/// so that the caller integrates in time instead.
pub fn warm_start_orbit<M: DriveFamily>(
    model: &M,
    start: ModalState,
    tolerance: f64,
    tolerances: Tolerances,
) -> Result<Option<WarmOrbit>> {
    let w = model.drive_rad_s();
    let norm = |q: f64, v: f64| math::hypot(q, v / w);
    let mut y = start;
    let mut stats = Stats::default();
    let mut previous_step = f64::INFINITY;
    for iteration in 0..WARM_START_ITERATIONS {
        let map = match monodromy_period(model, y, tolerances) {
            Ok(map) => map,
            Err(Error::Diverged { .. }) | Err(Error::StepSizeUnderflow { .. }) => return Ok(None),
            Err(e) => return Err(e),
        };
        stats += map.stats;
        let r = map.residual();
        let Ok(delta) = solve2(
            &identity_minus(&map.monodromy),
            [-r[0], -r[1]],
            "warm-start Newton step",
        ) else {
            return Ok(None);
        };
        y = ModalState {
            q: y.q + delta[0],
            q_dot: y.q_dot + delta[1],
        };
        let step = norm(delta[0], delta[1]) / norm(y.q, y.q_dot);
        if !step.is_finite() || (iteration == 0 && step > WARM_START_REACH) {
            return Ok(None);
        }
        // The remaining error of the new iterate from the last two corrections: where they
        // contract by at most QUADRATIC_CONTRACTION the iteration is in Newton's quadratic
        // regime, e_{k+1} ≈ K e_k² with K ≈ Δ_k/Δ_{k−1}², so e_{k+1} ≈ Δ_k ρ², ρ = Δ_k/Δ_{k−1};
        // otherwise extrapolated geometrically, Δ_k ρ/(1 − ρ), as the time integration's test
        // does (which, in the quadratic regime, would integrate one confirming period more).
        let rate = step / previous_step;
        let error = if iteration == 0 || rate >= 1.0 || rate.is_nan() {
            f64::INFINITY
        } else if rate <= QUADRATIC_CONTRACTION {
            step * rate * rate
        } else {
            step * rate / (1.0 - rate)
        };
        previous_step = step;
        if step < tolerance || error < tolerance {
            let stable = is_stable(&floquet_multipliers(&map.monodromy));
            return Ok(stable.then_some(WarmOrbit {
                start: y,
                correction: error.min(step),
                periods: iteration + 1,
                stats,
            }));
        }
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::fixtures::consistent_model;

    /// The monodromy alone takes the steps, and gives the numbers, of the full period map.
    #[test]
    fn the_monodromy_period_is_the_period_maps() {
        let model = consistent_model();
        let reduced = model.reduced(90.0);
        let tol = crate::numerics::periodic::tolerances(&model.integration, model.length_m);
        let start = ModalState {
            q: 1e-4,
            q_dot: -0.02,
        };
        let a = monodromy_period(&reduced, start, tol).unwrap();
        let b = period_map(&reduced, start, Derivatives::First, 1, tol).unwrap();
        assert_eq!((a.end, a.monodromy, a.stats), (b.end, b.monodromy, b.stats));
    }
}
