//! An L-stable, stiffly accurate singly diagonally implicit Runge–Kutta method of order 4
//! (SDIRK4, five stages, γ = 1/4) for mechanical systems in mass-matrix form
//!
//!   M(q) q̈ = g(t, q, q̇),
//!
//! with fixed equal steps. Written for the link chain of the geometrically exact wing, whose
//! stiffness-proportional damping makes the highest chain modes overdamped with eigenvalues
//! of order −10⁷…−10⁸ s⁻¹: an explicit method would need ~10⁵ steps per forcing period, this
//! one needs ~10² (the fast modes are damped by L-stability, R(∞) = 0).
//!
//! Each stage is solved for its acceleration A (dof unknowns, not 2·dof): with the stage
//! velocity V = Z_v + hγ A and position Q = Z_q + hγ Z_v + (hγ)² A, the residual
//! M(Q) A − g(t, Q, V) is driven to zero by simplified Newton with the iteration matrix
//! E ≈ M(q_n) + hγ D + (hγ)² S (D ≈ −∂g/∂q̇, S ≈ −∂g/∂q; symmetric positive definite, one
//! factorisation per step, reused by every Newton iteration of its five stages: a dense
//! Cholesky factor by default, or the system's own structured one). M(q)⁻¹ is never formed.
//!
//! Fixed steps (no error control) on purpose: the period map of a forced system is then a
//! smooth function of the initial state, so that finite-difference monodromy columns in
//! Newton shooting are clean; the step count per period is a numerical setting whose
//! convergence the tests show.
//!
//! # References
//! E. Hairer, G. Wanner, Solving Ordinary Differential Equations II, 2nd ed., Springer 1996,
//! §IV.6, Table 6.5 (the SDIRK4 coefficients below, Eq. 6.16) and §IV.8 (simplified Newton).

use crate::error::{Error, Result};
use crate::numerics::dopri5::{OdeState, PhaseVector};
use crate::numerics::linalg::{cholesky, cholesky_solve_in_place};
use crate::numerics::newton::Termination;

/// A mechanical system M(q) q̈ = g(t, q, q̇) with `dof` generalised coordinates.
pub trait MechanicalSystem {
    /// The number of generalised coordinates.
    fn dof(&self) -> usize;
    /// `out = M(q) a` (the generalised inertia forces of the accelerations a).
    fn mass_times(&self, q: &[f64], a: &[f64], out: &mut [f64]);
    /// `out = g(t, q, v)`: every generalised force except the inertia M(q) q̈.
    fn force(&self, t: f64, q: &[f64], v: &[f64], out: &mut [f64]);
    /// `out = M(q) a − g(t, q, v)`, the residual of a stage. The default calls
    /// [`Self::mass_times`] and [`Self::force`]; a system may share work between the two.
    fn residual(&self, t: f64, q: &[f64], v: &[f64], a: &[f64], out: &mut [f64]) {
        self.mass_times(q, a, out);
        let mut g = vec![0.0; out.len()];
        self.force(t, q, v, &mut g);
        for (o, gi) in out.iter_mut().zip(&g) {
            *o -= gi;
        }
    }
    /// The Newton iteration matrix E (row-major dof × dof, symmetric positive definite), an
    /// approximation of ∂/∂a [M(Q) a − g(t, Q, V)] with Q = q + c² a, V = v + c a at c = hγ:
    /// typically M(q) + c D + c² S with D ≈ −∂g/∂v and S ≈ −∂g/∂q.
    fn iteration_matrix(&self, q: &[f64], v: &[f64], c: f64, out: &mut [f64]);
    /// Factorise the iteration matrix E at (q, v, c) into `factor`, in whatever layout
    /// [`Self::solve_iteration`] reads. The default builds the dense E of
    /// [`Self::iteration_matrix`] and its Cholesky factor (O(dof³)); a system with a
    /// structured E (the link chain's articulated-body recursion) overrides both.
    fn factor_iteration(&self, q: &[f64], v: &[f64], c: f64, factor: &mut Vec<f64>) -> Result<()> {
        let n = self.dof();
        let mut e = vec![0.0; n * n];
        self.iteration_matrix(q, v, c, &mut e);
        *factor = cholesky(&e, n)?;
        Ok(())
    }
    /// Solve E x = b in place with a factor of [`Self::factor_iteration`] (default: the
    /// dense Cholesky factor, O(dof²)).
    fn solve_iteration(&self, factor: &[f64], b: &mut [f64]) {
        cholesky_solve_in_place(factor, self.dof(), b);
    }
}

// SDIRK4 of Hairer & Wanner (IV.6.16): γ = 1/4, stiffly accurate (b = last row of A).
const GAMMA: f64 = 0.25;
/// Stages of the method.
pub const STAGES: usize = 5;
const C: [f64; STAGES] = [0.25, 0.75, 11.0 / 20.0, 0.5, 1.0];
const A: [[f64; STAGES]; STAGES] = [
    [0.25, 0.0, 0.0, 0.0, 0.0],
    [0.5, 0.25, 0.0, 0.0, 0.0],
    [17.0 / 50.0, -1.0 / 25.0, 0.25, 0.0, 0.0],
    [371.0 / 1360.0, -137.0 / 2720.0, 15.0 / 544.0, 0.25, 0.0],
    [25.0 / 24.0, -49.0 / 48.0, 125.0 / 16.0, -85.0 / 12.0, 0.25],
];

/// A guide of whole steps ([`Sdirk4::advance_guided`]) if it holds `steps` steps of `dof`
/// coordinates, and the [`STAGES`] × `dof` stage accelerations of each of its steps.
pub fn step_guides(
    guide: Option<&[f64]>,
    steps: usize,
    dof: usize,
) -> impl Iterator<Item = Option<&[f64]>> {
    let per_step = STAGES * dof;
    let guide = guide.filter(|g| g.len() == steps * per_step);
    (0..steps).map(move |i| guide.map(|g| &g[i * per_step..(i + 1) * per_step]))
}

/// Settings of the stage equations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SdirkSettings {
    /// A stage is converged when the last Newton correction of its acceleration, or the error
    /// still expected after it from the observed contraction, is below `tolerance` times the
    /// acceleration (max norm), in at most `max_iterations` Newton iterations (else the step
    /// fails). Default 1e-12 in 20: the period map is then smooth to ~1e-12 relative, far
    /// below the finite-difference increments of the shooting.
    pub newton: Termination,
    /// Stage accelerations (of this step and the previous one) through which each stage's
    /// initial guess is interpolated; 0: the previous stage's acceleration. Default 3 (a
    /// quadratic: on the 64-link chain at 120 V it saves a fifth of the Newton iterations
    /// against 0 or 1 node, and 4 nodes save no more).
    pub predictor_nodes: usize,
}

impl Default for SdirkSettings {
    fn default() -> Self {
        Self {
            newton: Termination {
                tolerance: 1e-12,
                max_iterations: 20,
            },
            predictor_nodes: 3,
        }
    }
}

/// Counters of one integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SdirkStats {
    pub steps: usize,
    pub newton_iterations: usize,
    pub factorisations: usize,
}

/// An SDIRK4 integrator with its buffers.
#[derive(Debug, Clone)]
pub struct Sdirk4 {
    pub settings: SdirkSettings,
    pub stats: SdirkStats,
    dof: usize,
    stage_velocity: Vec<Vec<f64>>,
    stage_acceleration: Vec<Vec<f64>>,
    zq: Vec<f64>,
    zv: Vec<f64>,
    q: Vec<f64>,
    v: Vec<f64>,
    residual: Vec<f64>,
    /// The factor of the step's iteration matrix ([`MechanicalSystem::factor_iteration`]).
    factor: Vec<f64>,
    /// The last stage acceleration of the previous step: the first stage's initial guess.
    last_acceleration: Vec<f64>,
    /// The buffer of a stage's initial guess (kept, so that a step allocates nothing).
    guess: Vec<f64>,
    /// The previous step's stage accelerations and its size (s), for the predictor.
    previous_acceleration: Vec<Vec<f64>>,
    previous_step_s: Option<f64>,
}

impl Sdirk4 {
    /// An integrator for systems with `dof` coordinates.
    pub fn new(dof: usize, settings: SdirkSettings) -> Self {
        Self {
            settings,
            stats: SdirkStats::default(),
            dof,
            stage_velocity: vec![vec![0.0; dof]; STAGES],
            stage_acceleration: vec![vec![0.0; dof]; STAGES],
            zq: vec![0.0; dof],
            zv: vec![0.0; dof],
            q: vec![0.0; dof],
            v: vec![0.0; dof],
            residual: vec![0.0; dof],
            factor: Vec::new(),
            last_acceleration: vec![0.0; dof],
            guess: Vec::with_capacity(dof),
            previous_acceleration: vec![vec![0.0; dof]; STAGES],
            previous_step_s: None,
        }
    }

    /// The initial guess of stage i's acceleration (into `guess`) by Lagrange interpolation
    /// through the [`SdirkSettings::predictor_nodes`] stage accelerations nearest in time
    /// among the previous step's (at t_n + (c_j − 1) h_prev) and this step's solved ones (at
    /// t_n + c_j h); false (guess untouched) without a previous step or with 0 nodes.
    fn predict(&self, i: usize, h: f64, guess: &mut [f64]) -> bool {
        let k = self.settings.predictor_nodes;
        let Some(hp) = self.previous_step_s else {
            return false;
        };
        if k == 0 {
            return false;
        }
        let target = C[i] * h;
        // (time from t_n (s), stage, from this step), on the stack.
        let mut all = [(0.0, 0, false); 2 * STAGES];
        let count = STAGES + i;
        for (slot, node) in all.iter_mut().zip(
            (0..STAGES)
                .map(|j| ((C[j] - 1.0) * hp, j, false))
                .chain((0..i).map(|j| (C[j] * h, j, true))),
        ) {
            *slot = node;
        }
        let nodes = &mut all[..count];
        nodes.sort_by(|a, b| (a.0 - target).abs().total_cmp(&(b.0 - target).abs()));
        let nodes = &nodes[..k.min(count)];
        guess.iter_mut().for_each(|g| *g = 0.0);
        for (m, &(tm, j, current)) in nodes.iter().enumerate() {
            let weight: f64 = nodes
                .iter()
                .enumerate()
                .filter(|(l, _)| *l != m)
                .map(|(_, &(tl, _, _))| (target - tl) / (tm - tl))
                .product();
            let source = if current {
                &self.stage_acceleration[j]
            } else {
                &self.previous_acceleration[j]
            };
            for (g, a) in guess.iter_mut().zip(source) {
                *g += weight * a;
            }
        }
        true
    }

    // ANCHOR: sdirk_step
    /// One SDIRK4 step of size h from (t, y), y = (q, q̇) as a [`PhaseVector`], in place.
    pub fn step(
        &mut self,
        sys: &impl MechanicalSystem,
        t: f64,
        y: &mut PhaseVector,
        h: f64,
    ) -> Result<()> {
        self.step_guided(sys, t, y, h, None, None)
    }

    /// [`Self::step`] with the stage accelerations of a nearby trajectory at the same step
    /// (`guide`: [`STAGES`] × dof values, stage by stage) as the initial guesses of Newton's
    /// iterations in place of the predictor, and this step's stage accelerations appended to
    /// `record`. The guesses change the iterations, not the solution (beyond the tolerance).
    pub fn step_guided(
        &mut self,
        sys: &impl MechanicalSystem,
        t: f64,
        y: &mut PhaseVector,
        h: f64,
        guide: Option<&[f64]>,
        mut record: Option<&mut Vec<f64>>,
    ) -> Result<()> {
        let n = self.dof;
        if y.0.len() != 2 * n || sys.dof() != n {
            return Err(Error::invalid(
                "SDIRK state",
                y.0.len(),
                format!("must hold {n} coordinates and {n} rates"),
            ));
        }
        let hg = h * GAMMA;
        let (q0, v0) = y.0.split_at(n);
        sys.factor_iteration(q0, v0, hg, &mut self.factor)?;
        self.stats.factorisations += 1;
        let mut guess = std::mem::take(&mut self.guess);
        guess.clear();
        guess.extend_from_slice(&self.last_acceleration);
        for i in 0..STAGES {
            self.explicit_part(i, h, q0, v0);
            let t_stage = t + C[i] * h;
            let guided = guide
                .filter(|g| g.len() == STAGES * n)
                .map(|g| &g[i * n..(i + 1) * n]);
            if guided.is_none() {
                self.predict(i, h, &mut guess);
            }
            // A guided stage that does not converge is solved again from the predictor's
            // guess: from a very close start the corrections can stall at the rounding floor
            // of the residual, just above the tolerance, where another start's fall below it.
            let attempts = 1 + usize::from(guided.is_some());
            let mut converged = false;
            for attempt in 0..attempts {
                if attempt == 1 {
                    self.predict(i, h, &mut guess);
                }
                match guided {
                    Some(g) if attempt == 0 => self.stage_acceleration[i].copy_from_slice(g),
                    _ => self.stage_acceleration[i].copy_from_slice(&guess),
                }
                converged = self.solve_stage(sys, i, t_stage, hg, (t, y))?;
                if converged {
                    break;
                }
            }
            let acc = &self.stage_acceleration[i];
            if !converged {
                return Err(Error::NotConverged {
                    what: "SDIRK4 stage equations (simplified Newton)",
                    iterations: self.settings.newton.max_iterations,
                    detail: format!("stage {} of the step at t = {t:e} s, h = {h:e} s", i + 1),
                });
            }
            for ((sv, zv), a) in self.stage_velocity[i]
                .iter_mut()
                .zip(&self.zv)
                .zip(acc.iter())
            {
                *sv = zv + hg * a;
            }
            guess.copy_from_slice(acc);
            if let Some(r) = record.as_deref_mut() {
                r.extend_from_slice(acc);
            }
        }
        // Stiffly accurate: y_{n+1} is the last stage.
        let last = STAGES - 1;
        for k in 0..n {
            let v_new = self.stage_velocity[last][k];
            y.0[k] = self.zq[k] + hg * v_new;
            y.0[n + k] = v_new;
        }
        self.last_acceleration
            .copy_from_slice(&self.stage_acceleration[last]);
        std::mem::swap(
            &mut self.previous_acceleration,
            &mut self.stage_acceleration,
        );
        self.previous_step_s = Some(h);
        self.stats.steps += 1;
        self.guess = guess;
        Ok(())
    }

    /// The explicit part of stage i, Z = y_n + h Σ_{j<i} a_ij F_j with F_j = (V_j, A_j), into
    /// `zq`, `zv`: the sums (in j order) accumulated stage by stage over contiguous vectors.
    fn explicit_part(&mut self, i: usize, h: f64, q0: &[f64], v0: &[f64]) {
        self.zq.iter_mut().for_each(|z| *z = 0.0);
        self.zv.iter_mut().for_each(|z| *z = 0.0);
        for (aij, (vj, accj)) in A[i][..i].iter().zip(
            self.stage_velocity[..i]
                .iter()
                .zip(&self.stage_acceleration[..i]),
        ) {
            for (((zq, zv), v), a) in self.zq.iter_mut().zip(&mut self.zv).zip(vj).zip(accj) {
                *zq += aij * v;
                *zv += aij * a;
            }
        }
        for (((zq, zv), q), v) in self.zq.iter_mut().zip(&mut self.zv).zip(q0).zip(v0) {
            *zq = q + h * *zq;
            *zv = v + h * *zv;
        }
    }

    /// Simplified Newton on stage i's accelerations from the guess in `stage_acceleration[i]`
    /// (the step's factored iteration matrix): whether it converged within
    /// `newton.max_iterations`. It stops when the correction, or the error still expected
    /// after it with the observed contraction ρ (ρ/(1 − ρ) · correction), is below the
    /// tolerance; ρ is known from the second correction on. `step` (t, y at the step's start)
    /// names a divergence.
    fn solve_stage(
        &mut self,
        sys: &impl MechanicalSystem,
        i: usize,
        t_stage: f64,
        hg: f64,
        step: (f64, &PhaseVector),
    ) -> Result<bool> {
        let tolerance = self.settings.newton.tolerance;
        let acc = &mut self.stage_acceleration[i];
        let mut previous_correction = f64::INFINITY;
        for _ in 0..self.settings.newton.max_iterations {
            for (((v, q), (zv, zq)), a) in self
                .v
                .iter_mut()
                .zip(self.q.iter_mut())
                .zip(self.zv.iter().zip(&self.zq))
                .zip(acc.iter())
            {
                *v = zv + hg * a;
                *q = zq + hg * *v;
            }
            sys.residual(t_stage, &self.q, &self.v, acc, &mut self.residual);
            sys.solve_iteration(&self.factor, &mut self.residual);
            self.stats.newton_iterations += 1;
            let (mut correction, mut size) = (0.0f64, 0.0f64);
            for (a, r) in acc.iter_mut().zip(&self.residual) {
                *a -= r;
                correction = correction.max(r.abs());
                size = size.max(a.abs());
            }
            if !(correction.is_finite() && size.is_finite()) {
                return Err(Error::Diverged {
                    t_s: step.0,
                    state: step.1.max_abs_coordinate(),
                });
            }
            let rho = correction / previous_correction;
            let remaining = if previous_correction.is_finite() && rho < 1.0 {
                correction * rho / (1.0 - rho)
            } else {
                correction
            };
            if correction <= tolerance * size || remaining <= tolerance * size {
                return Ok(true);
            }
            previous_correction = correction;
        }
        Ok(false)
    }
    // ANCHOR_END: sdirk_step

    /// Advance `y` from t0 over `steps` equal steps of size h.
    pub fn advance(
        &mut self,
        sys: &impl MechanicalSystem,
        t0: f64,
        y: &mut PhaseVector,
        h: f64,
        steps: usize,
    ) -> Result<()> {
        self.advance_guided(sys, t0, y, h, steps, None, &mut Vec::new())
    }

    /// [`Self::advance`] guided by a nearby trajectory's stage accelerations over the same
    /// steps (`guide`: steps × [`STAGES`] × dof values, see [`Self::step_guided`]; ignored if
    /// it has another length, [`step_guides`]), recording this one's into `record` (cleared
    /// first).
    #[allow(clippy::too_many_arguments)]
    pub fn advance_guided(
        &mut self,
        sys: &impl MechanicalSystem,
        t0: f64,
        y: &mut PhaseVector,
        h: f64,
        steps: usize,
        guide: Option<&[f64]>,
        record: &mut Vec<f64>,
    ) -> Result<()> {
        record.clear();
        for (i, g) in step_guides(guide, steps, self.dof).enumerate() {
            self.step_guided(sys, t0 + i as f64 * h, y, h, g, Some(record))?;
        }
        Ok(())
    }

    /// Forget the carried stage guess (start a new, independent trajectory): with it, two
    /// integrations from the same state are bit-identical whatever ran before.
    pub fn reset(&mut self) {
        self.last_acceleration.iter_mut().for_each(|a| *a = 0.0);
        self.previous_step_s = None;
    }
}

#[cfg(test)]
mod tests;
