//! Lagrange's equations of the link chain in absolute link angles θ, forced by the piezo
//! couple and damped in proportion to the stiffness:
//!
//!   Σ_l G_kl cos(θ_k − θ_l) θ̈_l + Σ_l G_kl sin(θ_k − θ_l) θ̇_l² + (K θ)_k + α (K θ̇)_k
//!     = Γ V cos(Ωt) (w_k − w_{k+1}),
//!
//! from T = ½ Σᵢ (mᵢ|ċᵢ|² + Iᵢθ̇ᵢ²) = ½ Σ_kl G_kl cos(θ_k − θ_l) θ̇_k θ̇_l (cᵢ the link
//! centroids), V = ½ Σ_J k_J (θ_J − θ_{J−1})², the piezo work Γ V(t) Σ_J w_J (θ_J − θ_{J−1})
//! (see [`chain`](super::chain)) and the dissipation function ½ α θ̇ᵀ K θ̇ with α = 2ζ/ω₁
//! (ω₁ the chain's own first frequency, so mode 1 has exactly the configuration's ζ and mode
//! n has ζ ωₙ/ω₁; the relative joint rates make it frame-indifferent). No rotation is
//! truncated: the only approximations are the discretisation and inextensibility.
//!
//! # References
//! Lagrange's equations of a planar open chain in absolute angles: e.g. L. Meirovitch,
//! Methods of Analytical Dynamics, McGraw-Hill 1970, §4.3 (the multiple pendulum); Rayleigh's
//! dissipation function and stiffness-proportional damping: R. W. Clough, J. Penzien,
//! Dynamics of Structures, 2nd ed., McGraw-Hill 1993, §12-5.

use std::cell::RefCell;
use std::f64::consts::PI;

use crate::error::Result;
use crate::numerics::dopri5::PhaseVector;
use crate::numerics::linalg::{cholesky, cholesky_solve_in_place};
use crate::numerics::math;
use crate::numerics::periodic_orbit::{PeriodMap, Subspace};
use crate::numerics::sdirk::{step_guides, MechanicalSystem, Sdirk4, SdirkSettings};
use crate::structure::exact::chain::LinkChain;

/// How the SDIRK stage equations of the chain are solved (the same equations, the same
/// answer to rounding: the tests compare the two).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StageSolver {
    /// The articulated-body recursion of [`recursive`](super::recursive): O(M) per
    /// factorisation and per solve.
    #[default]
    Recursive,
    /// The dense iteration matrix of [`MechanicalSystem::iteration_matrix`] and its
    /// Cholesky factor: O(M³) per step, O(M²) per Newton iteration (the reference).
    Dense,
}

/// The forced, damped chain at one voltage and drive.
#[derive(Debug, Clone)]
pub struct ForcedChain<'a> {
    pub chain: &'a LinkChain,
    /// α = 2ζ/ω₁ (s): C = α K.
    pub stiffness_damping_s: f64,
    /// V (V).
    pub voltage_v: f64,
    /// Ω (rad/s).
    pub drive_rad_s: f64,
    /// Equal SDIRK4 steps per forcing period.
    pub steps_per_period: usize,
    pub sdirk: SdirkSettings,
    pub stage_solver: StageSolver,
    /// Link-angle shapes of the Newton subspace (the first linear modes, xᵀ G x = 1).
    pub newton_shapes: &'a [Vec<f64>],
    /// Buffers of the stage residual and the forces, kept between calls so that they allocate
    /// nothing (the residual runs several times per SDIRK stage).
    pub scratch: RefCell<ChainScratch>,
    /// The last period integrated: its start and its stage accelerations, the guesses of the
    /// next period's stages if it starts nearby ([`GUIDE_DISTANCE`]).
    pub last_period: RefCell<Option<PeriodGuide>>,
}

/// A period of the chain: the state it started from and every stage acceleration of its steps.
#[derive(Debug, Clone, Default)]
pub struct PeriodGuide {
    start: Vec<f64>,
    accelerations: Vec<f64>,
}

/// A period starting within this distance of the last one's start (relative, the largest
/// change of a link angle against the largest angle, and the same for the rates) takes that
/// period's stage accelerations as the guesses of its own Newton iterations. Near an orbit
/// (Newton shooting, its finite-difference columns, the recorded cycle) they are far closer
/// than the predictor's extrapolation: about a tenth of the iterations fewer. Far from it (a
/// transient from rest) the predictor is the better guess.
pub const GUIDE_DISTANCE: f64 = 1e-3;

impl PeriodGuide {
    /// The guesses for a period from `start`, if it lies within [`GUIDE_DISTANCE`] (never
    /// after a start at rest: 0/0 is not within it).
    fn near(&self, start: &[f64]) -> Option<&[f64]> {
        let n = start.len() / 2;
        let distance = |range: std::ops::Range<usize>| {
            let (size, change) = self.start[range.clone()]
                .iter()
                .zip(&start[range])
                .fold((0.0f64, 0.0f64), |(s, c), (a, b)| {
                    (s.max(a.abs()), c.max((a - b).abs()))
                });
            change / size
        };
        let close = self.start.len() == start.len()
            && distance(0..n) <= GUIDE_DISTANCE
            && distance(n..2 * n) <= GUIDE_DISTANCE;
        close.then_some(self.accelerations.as_slice())
    }
}

/// (sin θ, cos θ) of every link angle into `trig`.
fn fill_trig(trig: &mut Vec<(f64, f64)>, q: &[f64]) {
    trig.clear();
    trig.extend(q.iter().map(|&t| math::sin_cos(t)));
}

/// The buffers of [`ForcedChain`]'s residual and forces (their contents are never read across
/// calls).
#[derive(Debug, Clone, Default)]
pub struct ChainScratch {
    trig: Vec<(f64, f64)>,
    force: Vec<f64>,
    squared: Vec<f64>,
    centripetal: Vec<f64>,
    damping: Vec<f64>,
}

impl ForcedChain<'_> {
    /// V(t) = V cos Ωt (V).
    pub fn voltage_at(&self, t: f64) -> f64 {
        self.voltage_v * math::cos(self.drive_rad_s * t)
    }

    /// The forcing period 2π/Ω (s).
    pub fn period_s(&self) -> f64 {
        2.0 * PI / self.drive_rad_s
    }

    /// The step size (s).
    pub fn step_s(&self) -> f64 {
        self.period_s() / self.steps_per_period as f64
    }

    /// Power of the piezo couple, V(t) Γ Σ_k (w_k − w_{k+1}) θ̇_k (W).
    pub fn input_power_w(&self, t: f64, rate: &[f64]) -> f64 {
        self.voltage_at(t)
            * self
                .chain
                .piezo_torque_per_volt
                .iter()
                .zip(rate)
                .map(|(a, b)| a * b)
                .sum::<f64>()
    }

    /// The integrand of the piezo work integrated by parts over a period,
    /// −V̇(t) Γ Σ_k (w_k − w_{k+1}) θ_k (W): ∮ V τᵀθ̇ dt = −∮ V̇ τᵀθ dt for a periodic orbit.
    /// It uses the angles, not the rates: the concentrated couple drives the overdamped
    /// chain modes quasi-statically, whose large reactive power V τᵀθ̇ would turn small rate
    /// errors of the time stepping into apparent work.
    pub fn input_power_by_parts_w(&self, t: f64, angle: &[f64]) -> f64 {
        let voltage_rate = -self.voltage_v * self.drive_rad_s * math::sin(self.drive_rad_s * t);
        -voltage_rate
            * self
                .chain
                .piezo_torque_per_volt
                .iter()
                .zip(angle)
                .map(|(a, b)| a * b)
                .sum::<f64>()
    }

    /// Power dissipated by the damping, α θ̇ᵀ K θ̇ (W).
    pub fn dissipated_power_w(&self, rate: &[f64]) -> f64 {
        let mut kv = vec![0.0; rate.len()];
        self.chain.stiffness_times(rate, &mut kv);
        self.stiffness_damping_s * rate.iter().zip(&kv).map(|(a, b)| a * b).sum::<f64>()
    }

    /// One period from `state` at a cycle boundary, every step recorded: steps_per_period + 1
    /// states (the first is `state`).
    pub fn record_cycle(&self, state: &[f64]) -> Result<Vec<PhaseVector>> {
        let h = self.step_s();
        let mut y = PhaseVector(state.to_vec());
        let mut integrator = Sdirk4::new(self.chain.links(), self.sdirk);
        let mut out = Vec::with_capacity(self.steps_per_period + 1);
        out.push(y.clone());
        let last = self.last_period.borrow();
        let guide = last.as_ref().and_then(|g| g.near(state));
        for (i, g) in step_guides(guide, self.steps_per_period, self.chain.links()).enumerate() {
            integrator.step_guided(self, i as f64 * h, &mut y, h, g, None)?;
            out.push(y.clone());
        }
        Ok(out)
    }

    /// Integrate `cycles` periods from `state` at t = 0 (a transient from rest, say).
    pub fn integrate_cycles(&self, state: &[f64], cycles: usize) -> Result<Vec<f64>> {
        let h = self.step_s();
        let mut y = PhaseVector(state.to_vec());
        let mut integrator = Sdirk4::new(self.chain.links(), self.sdirk);
        let mut last = self.last_period.take();
        let mut record = Vec::new();
        for c in 0..cycles {
            let start = y.0.clone();
            integrator.advance_guided(
                self,
                c as f64 * self.period_s(),
                &mut y,
                h,
                self.steps_per_period,
                last.as_ref().and_then(|g| g.near(&start)),
                &mut record,
            )?;
            let accelerations = std::mem::take(&mut record);
            if let Some(old) = last.replace(PeriodGuide {
                start,
                accelerations,
            }) {
                record = old.accelerations;
            }
        }
        self.last_period.replace(last);
        Ok(y.0)
    }
}

// ANCHOR: chain_lagrange
impl MechanicalSystem for ForcedChain<'_> {
    fn dof(&self) -> usize {
        self.chain.links()
    }

    /// Σ_l G_kl cos(θ_k − θ_l) a_l.
    fn mass_times(&self, q: &[f64], a: &[f64], out: &mut [f64]) {
        let trig: Vec<(f64, f64)> = q.iter().map(|&t| math::sin_cos(t)).collect();
        self.chain.rotated_coupling_times(&trig, a, false, out);
    }

    /// Γ V(t)(w_k − w_{k+1}) − (Kθ)_k − α(Kθ̇)_k − Σ_l G_kl sin(θ_k − θ_l) θ̇_l².
    fn force(&self, t: f64, q: &[f64], v: &[f64], out: &mut [f64]) {
        let mut scratch = self.scratch.borrow_mut();
        let ChainScratch {
            trig,
            squared,
            centripetal,
            damping,
            ..
        } = &mut *scratch;
        fill_trig(trig, q);
        self.force_with(trig, t, q, v, out, [squared, centripetal, damping]);
    }

    /// M(θ)a − g with the sines and cosines of θ computed once for both.
    fn residual(&self, t: f64, q: &[f64], v: &[f64], a: &[f64], out: &mut [f64]) {
        let mut scratch = self.scratch.borrow_mut();
        let ChainScratch {
            trig,
            force,
            squared,
            centripetal,
            damping,
        } = &mut *scratch;
        fill_trig(trig, q);
        force.resize(q.len(), 0.0);
        squared.clear();
        squared.extend(v.iter().map(|x| x * x));
        centripetal.resize(q.len(), 0.0);
        // The mass times a and the velocity-squared terms in one pass over the chain.
        self.chain.rotated_coupling_times_of(
            trig,
            [a, squared],
            [false, true],
            [&mut *out, &mut *centripetal],
        );
        self.forces_given_centripetal(t, q, v, centripetal, force, damping);
        for (o, gi) in out.iter_mut().zip(force.iter()) {
            *o -= gi;
        }
    }

    /// G_kl cos(θ_k − θ_l) + (cα + c²) K_kl: the mass matrix at the step's start plus the
    /// linear damping and stiffness (the velocity-squared terms are left to the iteration).
    fn iteration_matrix(&self, q: &[f64], _v: &[f64], c: f64, out: &mut [f64]) {
        let m = q.len();
        let trig: Vec<(f64, f64)> = q.iter().map(|&t| math::sin_cos(t)).collect();
        let k = &self.chain.joint_stiffness_n_m_rad;
        let scale = c * self.stiffness_damping_s + c * c;
        for i in 0..m {
            for j in 0..m {
                let cos_ij = trig[i].1 * trig[j].1 + trig[i].0 * trig[j].0;
                out[i * m + j] = self.chain.coupling(i, j) * cos_ij;
            }
        }
        for i in 0..m {
            out[i * m + i] += scale * (k[i] + k.get(i + 1).copied().unwrap_or(0.0));
            if i + 1 < m {
                out[i * m + i + 1] -= scale * k[i + 1];
                out[(i + 1) * m + i] -= scale * k[i + 1];
            }
        }
    }

    /// E = M(θ) + (cα + c²) K (kg·m²; c = hγ in s, α in s) factorised by
    /// [`Self::stage_solver`].
    fn factor_iteration(&self, q: &[f64], v: &[f64], c: f64, factor: &mut Vec<f64>) -> Result<()> {
        match self.stage_solver {
            StageSolver::Recursive => {
                let trig: Vec<(f64, f64)> = q.iter().map(|&t| math::sin_cos(t)).collect();
                let scale = c * self.stiffness_damping_s + c * c;
                self.chain.factor_iteration(&trig, scale, factor)
            }
            StageSolver::Dense => {
                let m = q.len();
                let mut e = vec![0.0; m * m];
                self.iteration_matrix(q, v, c, &mut e);
                *factor = cholesky(&e, m)?;
                Ok(())
            }
        }
    }

    /// E x = b: b in N·m, x in rad/s².
    fn solve_iteration(&self, factor: &[f64], b: &mut [f64]) {
        match self.stage_solver {
            StageSolver::Recursive => self.chain.solve_iteration(factor, b),
            StageSolver::Dense => cholesky_solve_in_place(factor, self.chain.links(), b),
        }
    }
}
// ANCHOR_END: chain_lagrange

impl ForcedChain<'_> {
    /// The generalised forces g of [`MechanicalSystem::force`] given (sin θ, cos θ), with three
    /// buffers (their contents are overwritten).
    fn force_with(
        &self,
        trig: &[(f64, f64)],
        t: f64,
        q: &[f64],
        v: &[f64],
        out: &mut [f64],
        [squared, centripetal, kv]: [&mut Vec<f64>; 3],
    ) {
        squared.clear();
        squared.extend(v.iter().map(|x| x * x));
        centripetal.resize(q.len(), 0.0);
        self.chain
            .rotated_coupling_times(trig, squared, true, centripetal);
        self.forces_given_centripetal(t, q, v, centripetal, out, kv);
    }

    /// The generalised forces g given the velocity-squared terms `centripetal`, with a buffer.
    fn forces_given_centripetal(
        &self,
        t: f64,
        q: &[f64],
        v: &[f64],
        centripetal: &[f64],
        out: &mut [f64],
        kv: &mut Vec<f64>,
    ) {
        let m = q.len();
        kv.resize(m, 0.0);
        self.chain.stiffness_times(v, kv);
        self.chain.stiffness_times(q, out);
        let f = self.voltage_at(t);
        for k in 0..m {
            out[k] = f * self.chain.piezo_torque_per_volt[k]
                - out[k]
                - self.stiffness_damping_s * kv[k]
                - centripetal[k];
        }
    }
}

impl PeriodMap for ForcedChain<'_> {
    fn dimension(&self) -> usize {
        2 * self.chain.links()
    }

    /// Angles in radians, rates over Ω.
    fn weights(&self) -> Vec<f64> {
        let m = self.chain.links();
        (0..2 * m)
            .map(|i| if i < m { 1.0 } else { 1.0 / self.drive_rad_s })
            .collect()
    }

    /// Newton–Picard: the first linear modes in angle and in rate; their duals are the
    /// G-projections (xᵢᵀ G xⱼ = δᵢⱼ).
    fn newton_subspace(&self) -> Subspace {
        let m = self.chain.links();
        let g = self.chain.coupling_matrix();
        let mut basis = Vec::new();
        let mut dual = Vec::new();
        for x in self.newton_shapes {
            let gx: Vec<f64> = (0..m)
                .map(|i| (0..m).map(|j| g[i * m + j] * x[j]).sum())
                .collect();
            let mut b = vec![0.0; 2 * m];
            let mut c = vec![0.0; 2 * m];
            b[..m].copy_from_slice(x);
            c[..m].copy_from_slice(&gx);
            basis.push(b);
            dual.push(c);
            let mut b = vec![0.0; 2 * m];
            let mut c = vec![0.0; 2 * m];
            for i in 0..m {
                b[m + i] = self.drive_rad_s * x[i];
                c[m + i] = gx[i] / self.drive_rad_s;
            }
            basis.push(b);
            dual.push(c);
        }
        Subspace { basis, dual }
    }

    /// The linear forced response at the cycle boundary ([`Self::linear_orbit_state`]), the
    /// sweeps' predictor of the change from one point to the next.
    fn linear_orbit(&self) -> Option<Vec<f64>> {
        self.linear_orbit_state().ok()
    }

    fn period_map(&self, y: &[f64]) -> Result<Vec<f64>> {
        self.integrate_cycles(y, 1)
    }
}
