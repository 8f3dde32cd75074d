//! Periodic orbits at a fixed drive: one period of the state with its monodromy (the
//! variational equations without the drive's derivatives), and the shooting of the one
//! periodic-orbit solver ([`newton_shooting`]) on it.

use super::*;
use crate::numerics::periodic_orbit::{self, newton_shooting, ShootingSettings};

/// The state and its monodromy Φ = ∂y/∂y0 along one period: [q, q̇, Φ00, Φ01, Φ10, Φ11].
/// The variational equations of [`FlowSensitivities`] to first order without the drive
/// sensitivity, which Newton's method at a fixed drive does not need.
#[derive(Debug, Clone, Copy, PartialEq)]
struct StateAndMonodromy {
    values: [f64; 6],
}

impl OdeState for StateAndMonodromy {
    fn combine_into(out: &mut Self, base: Option<&Self>, h: f64, terms: &[(f64, &Self)]) {
        combine_values(
            &mut out.values,
            base.map(|b| b.values.as_slice()),
            h,
            terms,
            |k| &k.values,
        );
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
pub(super) struct MonodromyPeriod {
    pub(super) end: ModalState,
    pub(super) start: ModalState,
    pub(super) monodromy: Matrix2,
    pub(super) stats: Stats,
}

impl MonodromyPeriod {
    pub(super) fn residual(&self) -> [f64; 2] {
        [self.end.q - self.start.q, self.end.q_dot - self.start.q_dot]
    }
}

pub(super) fn monodromy_period<M: DriveFamily>(
    model: &M,
    start: ModalState,
    tolerances: Tolerances,
) -> Result<MonodromyPeriod> {
    let drive = model.drive_rad_s();
    let period = crate::numerics::forced::drive_period_s(drive)?;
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

// ANCHOR: shoot
/// A periodic orbit at the model's fixed drive by Newton's method on the shooting residual
/// φ_T(y0) − y0 = 0 with the variational monodromy, (I − M) Δ = φ_T(y0) − y0 (Seydel 2010,
/// §7.1): the one periodic-orbit solver ([`newton_shooting`]) on the two-state map, its
/// correction measured in the units of `scaling` relative to the orbit, from any start (no
/// limit on the first correction). It converges to the orbit nearest the guess whatever its
/// stability.
pub fn shoot<M: DriveFamily>(
    model: &M,
    guess: ModalState,
    scaling: &Scaling,
    termination: &Termination,
    tolerances: Tolerances,
) -> Result<PeriodicOrbit> {
    let map = TwoStateMap {
        model,
        scaling,
        tolerances,
    };
    let settings = ShootingSettings {
        termination: *termination,
        max_first_correction: f64::INFINITY,
        ..ShootingSettings::default()
    };
    let orbit = newton_shooting(&map, &[guess.q, guess.q_dot], &settings)
        .map_err(|e| e.context(format!("at drive {:.6} rad/s", model.drive_rad_s())))?;
    let start = ModalState {
        q: orbit.state[0],
        q_dot: orbit.state[1],
    };
    Ok(PeriodicOrbit {
        start,
        map: period_map(model, start, Derivatives::First, 1, tolerances)?,
        report: orbit.report,
    })
}
// ANCHOR_END: shoot

/// A two-state system at its drive as a one-period map of [`newton_shooting`], its monodromy
/// from the variational equations, its weights the units of the scaling.
struct TwoStateMap<'a, M> {
    model: &'a M,
    scaling: &'a Scaling,
    tolerances: Tolerances,
}

impl<M: DriveFamily> periodic_orbit::PeriodMap for TwoStateMap<'_, M> {
    fn dimension(&self) -> usize {
        2
    }

    fn weights(&self) -> Vec<f64> {
        vec![1.0 / self.scaling.coordinate, 1.0 / self.scaling.rate]
    }

    fn period_map(&self, y: &[f64]) -> Result<Vec<f64>> {
        self.variational_period(y).map(|(p, _)| p)
    }

    fn period_map_and_monodromy(&self, y: &[f64]) -> Option<Result<(Vec<f64>, Vec<f64>)>> {
        Some(self.variational_period(y))
    }
}

impl<M: DriveFamily> TwoStateMap<'_, M> {
    /// φ_T(y) and its monodromy (row-major), from one period of the variational equations.
    fn variational_period(&self, y: &[f64]) -> Result<(Vec<f64>, Vec<f64>)> {
        let start = ModalState {
            q: y[0],
            q_dot: y[1],
        };
        let period = monodromy_period(self.model, start, self.tolerances)?;
        let m = period.monodromy;
        Ok((
            vec![period.end.q, period.end.q_dot],
            vec![m[0][0], m[0][1], m[1][0], m[1][1]],
        ))
    }
}
