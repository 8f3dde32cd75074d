//! The adaptive, error-controlled Dormand–Prince 5(4) Runge–Kutta method, generic over the
//! state: the two-state single-mode model of Eq. (11) ([`ModalState`]) and the many-state
//! models beyond the paper ([`PhaseVector`]) share one implementation.
//!
//! # References
//! J. R. Dormand, P. J. Prince, "A family of embedded Runge–Kutta formulae", J. Comput. Appl.
//! Math. 6 (1980) 19–26, doi:10.1016/0771-050X(80)90013-3 (the coefficients below);
//! E. Hairer, S. P. Nørsett, G. Wanner, Solving Ordinary Differential Equations I, 2nd ed.,
//! Springer 1993, §II.4 (step-size control).

use crate::error::{Error, Result};

/// A state the integrator can advance: linear combinations, a scaled error norm, a size.
///
/// Every state is "mechanical": generalised coordinates and their rates. Rates are measured
/// against `absolute · rate_scale` so that one tolerance serves both.
pub trait OdeState: Clone {
    /// `out = base + h Σ cᵢ kᵢ` (`base` = 0 when `None`), summed in the order given so that
    /// the result does not depend on how the stages are written out.
    fn combine_into(out: &mut Self, base: Option<&Self>, h: f64, terms: &[(f64, &Self)]);
    /// RMS over the components of err / (absolute + relative · size), rates with
    /// `absolute · rate_scale`; the size is each component's max(|y0|, |y1|) for
    /// [`ModalState`], the largest coordinate's (or rate's) for [`PhaseVector`].
    fn error_norm(err: &Self, y0: &Self, y1: &Self, tol: &Tolerances, rate_scale: f64) -> f64;
    /// The largest |coordinate| (for the divergence bound); NaN if any component is not finite.
    fn max_abs_coordinate(&self) -> f64;
}

/// `out[i] = base[i] + h Σ_j c_j values(k_j)[i]` (`base` = 0 when `None`) for every `i` of
/// `out`: [`OdeState::combine_into`] for states stored as values. Each sum is formed in the
/// order of `terms` from +0, as a scalar loop would, but term by term over contiguous values
/// (accumulated in `out` itself).
#[inline(always)]
pub fn combine_values<'a, S: 'a>(
    out: &mut [f64],
    base: Option<&[f64]>,
    h: f64,
    terms: &[(f64, &'a S)],
    values: impl Fn(&'a S) -> &'a [f64],
) {
    out.iter_mut().for_each(|o| *o = 0.0);
    for &(c, k) in terms {
        for (o, v) in out.iter_mut().zip(values(k)) {
            *o += c * v;
        }
    }
    match base {
        Some(b) => out.iter_mut().zip(b).for_each(|(o, b)| *o = b + h * *o),
        None => out.iter_mut().for_each(|o| *o = 0.0 + h * *o),
    }
}

/// A first-order system y' = f(t, y).
pub trait System<S: OdeState> {
    /// Write f(t, y) into `dy`.
    fn rhs_into(&self, t: f64, y: &S, dy: &mut S);
}

/// State of a single-mode model: the generalised coordinate and its rate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ModalState {
    /// q (m): the tip deflection, since φ(l) = 1.
    pub q: f64,
    /// q̇ (m/s).
    pub q_dot: f64,
}

impl OdeState for ModalState {
    fn combine_into(out: &mut Self, base: Option<&Self>, h: f64, terms: &[(f64, &Self)]) {
        let (mut q, mut q_dot) = (0.0, 0.0);
        for &(c, k) in terms {
            q += c * k.q;
            q_dot += c * k.q_dot;
        }
        let b = base.copied().unwrap_or_default();
        *out = ModalState {
            q: b.q + h * q,
            q_dot: b.q_dot + h * q_dot,
        };
    }

    fn error_norm(err: &Self, y0: &Self, y1: &Self, tol: &Tolerances, rate_scale: f64) -> f64 {
        let sc_q = tol.absolute + tol.relative * y0.q.abs().max(y1.q.abs());
        let sc_v = tol.absolute * rate_scale + tol.relative * y0.q_dot.abs().max(y1.q_dot.abs());
        (0.5 * ((err.q / sc_q).powi(2) + (err.q_dot / sc_v).powi(2))).sqrt()
    }

    fn max_abs_coordinate(&self) -> f64 {
        if self.q.is_finite() && self.q_dot.is_finite() {
            self.q.abs()
        } else {
            f64::NAN
        }
    }
}

/// State of a many-degree-of-freedom model: n coordinates followed by their n rates.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PhaseVector(pub Vec<f64>);

impl PhaseVector {
    /// A zero state of `dof` degrees of freedom (2·dof components).
    pub fn zeros(dof: usize) -> Self {
        PhaseVector(vec![0.0; 2 * dof])
    }
    /// The number of degrees of freedom.
    pub fn dof(&self) -> usize {
        self.0.len() / 2
    }
    /// The coordinates.
    pub fn coordinates(&self) -> &[f64] {
        &self.0[..self.dof()]
    }
    /// The rates.
    pub fn rates(&self) -> &[f64] {
        &self.0[self.dof()..]
    }
}

impl OdeState for PhaseVector {
    fn combine_into(out: &mut Self, base: Option<&Self>, h: f64, terms: &[(f64, &Self)]) {
        let n = terms.first().map(|t| t.1 .0.len()).unwrap_or(0);
        out.0.resize(n, 0.0);
        combine_values(&mut out.0, base.map(|b| b.0.as_slice()), h, terms, |k| &k.0);
    }

    /// Norm-wise in each half: every coordinate's error is measured against the largest
    /// coordinate of y0 and y1, every rate's against the largest rate. The coordinates
    /// (modal amplitudes, link angles) add up to one deformation, and its accuracy is what
    /// is wanted. Measured against its own size, a coordinate a hundred times smaller than
    /// the leading one would be held to a hundred times tighter absolute error, which the
    /// deformation does not resolve; in the N-mode model those are the small, stiff high
    /// functions, and they would set the step.
    fn error_norm(err: &Self, y0: &Self, y1: &Self, tol: &Tolerances, rate_scale: f64) -> f64 {
        let n = err.0.len();
        let dof = n / 2;
        let largest = |range: std::ops::Range<usize>| {
            range
                .map(|i| y0.0[i].abs().max(y1.0[i].abs()))
                .fold(0.0, f64::max)
        };
        let coordinate_size = tol.absolute + tol.relative * largest(0..dof);
        let rate_size = tol.absolute * rate_scale + tol.relative * largest(dof..n);
        let sum: f64 = err
            .0
            .iter()
            .enumerate()
            .map(|(i, e)| {
                let sc = if i < dof { coordinate_size } else { rate_size };
                (e / sc).powi(2)
            })
            .sum();
        (sum / n.max(1) as f64).sqrt()
    }

    fn max_abs_coordinate(&self) -> f64 {
        if self.0.iter().any(|v| !v.is_finite()) {
            return f64::NAN;
        }
        self.coordinates().iter().fold(0.0, |m, v| m.max(v.abs()))
    }
}

/// Tolerances and limits of the adaptive integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    pub relative: f64,
    /// Absolute tolerance of the coordinates (their unit); rates use absolute · rate_scale.
    pub absolute: f64,
    /// |coordinate| beyond which the solution is declared divergent.
    pub divergence_bound: f64,
}

/// Counters of one integration, for benchmarks and the verification chapter.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stats {
    pub accepted_steps: usize,
    pub rejected_steps: usize,
    pub rhs_evaluations: usize,
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, other: Self) {
        self.accepted_steps += other.accepted_steps;
        self.rejected_steps += other.rejected_steps;
        self.rhs_evaluations += other.rhs_evaluations;
    }
}

// Dormand–Prince 5(4) tableau.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error coefficients: 5th-order minus embedded 4th-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output of Shampine (1986), as in Hairer, Nørsett & Wanner (1993), §II.6 (DOPRI5's
// CONTD5): y(t + θh) = y + θ(y₁ − y) + θ(1−θ)[r₃ + θ(r₄ + (1−θ) h Σ dᵢkᵢ)], of order 4.
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Stage buffers of one step.
#[derive(Debug, Clone)]
struct Stages<S> {
    k: [S; 7],
    stage: S,
    y_new: S,
    err: S,
}

impl<S: OdeState> Stages<S> {
    fn new(template: &S) -> Self {
        Self {
            k: std::array::from_fn(|_| template.clone()),
            stage: template.clone(),
            y_new: template.clone(),
            err: template.clone(),
        }
    }

    // ANCHOR: dopri_step
    /// One Dormand–Prince step of size h from (t, y), with k[0] = f(t, y) on entry: leaves
    /// the new state in `y_new`, f(t + h, y_new) in k[6] and the error estimate in `err`.
    fn step(&mut self, sys: &impl System<S>, t: f64, y: &S, h: f64) {
        let Stages {
            k,
            stage,
            y_new,
            err,
        } = self;
        let [k1, k2, k3, k4, k5, k6, k7] = k;
        S::combine_into(stage, Some(y), h, &[(A21, k1)]);
        sys.rhs_into(t + C2 * h, stage, k2);
        S::combine_into(stage, Some(y), h, &[(A31, k1), (A32, k2)]);
        sys.rhs_into(t + C3 * h, stage, k3);
        S::combine_into(stage, Some(y), h, &[(A41, k1), (A42, k2), (A43, k3)]);
        sys.rhs_into(t + C4 * h, stage, k4);
        S::combine_into(
            stage,
            Some(y),
            h,
            &[(A51, k1), (A52, k2), (A53, k3), (A54, k4)],
        );
        sys.rhs_into(t + C5 * h, stage, k5);
        S::combine_into(
            stage,
            Some(y),
            h,
            &[(A61, k1), (A62, k2), (A63, k3), (A64, k4), (A65, k5)],
        );
        sys.rhs_into(t + h, stage, k6);
        S::combine_into(
            y_new,
            Some(y),
            h,
            &[(B1, k1), (B3, k3), (B4, k4), (B5, k5), (B6, k6)],
        );
        sys.rhs_into(t + h, y_new, k7);
        S::combine_into(
            err,
            None,
            h,
            &[(E1, k1), (E3, k3), (E4, k4), (E5, k5), (E6, k6), (E7, k7)],
        );
    }
    // ANCHOR_END: dopri_step

    /// The dense output of the step of size h just taken from `y`, at y(t + θh), θ ∈ [0, 1]:
    /// Shampine's interpolant written as y + h Σ wᵢ(θ) kᵢ, with y₁ − y = h Σ bᵢ kᵢ, so that
    /// a = θ²(3 − 2θ) weighs the step, s = θ²(1 − θ)² the dᵢ; w = b at θ = 1, 0 at θ = 0.
    fn dense_into(&self, out: &mut S, y: &S, h: f64, theta: f64) {
        let [k1, _, k3, k4, k5, k6, k7] = &self.k;
        let one_minus = 1.0 - theta;
        let a = theta * theta * (3.0 - 2.0 * theta);
        let s = theta * theta * one_minus * one_minus;
        S::combine_into(
            out,
            Some(y),
            h,
            &[
                (a * B1 + theta * one_minus * one_minus + D1 * s, k1),
                (a * B3 + D3 * s, k3),
                (a * B4 + D4 * s, k4),
                (a * B5 + D5 * s, k5),
                (a * B6 + D6 * s, k6),
                (-theta * theta * one_minus + D7 * s, k7),
            ],
        );
    }
}

/// One Dormand–Prince step of size h from (t, y): (y_new, f(t + h, y_new), error estimate).
/// For benchmarks and order tests; [`Integrator`] reuses its buffers instead.
pub fn dopri_step<S: OdeState>(sys: &impl System<S>, t: f64, y: &S, h: f64) -> (S, S, S) {
    let mut st = Stages::new(y);
    sys.rhs_into(t, y, &mut st.k[0]);
    st.step(sys, t, y, h);
    let [_, _, _, _, _, _, k7] = st.k;
    (st.y_new, k7, st.err)
}

/// A step error below which the step-size factor 0.9 e^(−1/5) exceeds its upper bound 5:
/// 0.9 · (1.8e-4)^(−1/5) ≈ 5.005 (the bound is reached at 0.18^5 ≈ 1.89e-4).
const LARGEST_FACTOR_ERROR: f64 = 1.8e-4;

/// A step error above which the factor is below its lower bound 0.2: (0.9/0.2)^5.
const SMALLEST_FACTOR_ERROR: f64 = 1845.28125;

/// 2^(−r/5) for r = 0, …, 4.
const FIFTH_ROOTS_OF_HALF: [f64; 5] = [
    1.0,
    0.870_550_563_296_124_1,
    0.757_858_283_255_199,
    0.659_753_955_386_447_1,
    0.574_349_177_498_517_4,
];

/// m^(−1/5) on m ∈ [1, 2) as a polynomial in t = 2m − 3: the least-squares fit of degree 5 on
/// 2000 Chebyshev nodes, relative error below 3e-6 (`the_step_factor_is_the_formulas`).
const INVERSE_FIFTH_ROOT_ON_OCTAVE: [f64; 6] = [
    0.922_110_293_581_03,
    -0.061_476_376_246_531_9,
    0.012_252_652_087_007_72,
    -0.002_985_666_034_526_766_5,
    0.000_909_839_375_336_937_5,
    -0.000_262_296_383_376_735_3,
];

/// The step-size factor of the elementary controller, 0.9 e^(−1/5) bounded to [0.2, 5]
/// (Hairer, Nørsett & Wanner 1993, §II.4, Eq. 4.13), e the scaled error of the step.
///
/// Without a call of `pow` (a sixth of a sweep's time): e = m · 2^k with m ∈ [1, 2), and
/// e^(−1/5) = m^(−1/5) · 2^(−r/5) · 2^(−q) for k = 5q + r, the first factor a polynomial, the
/// second from a table, the third exact. The factor is a heuristic — 0.9 is — and 3e-6 of it
/// changes no more than which steps are taken; the operations are IEEE-754's alone, so every
/// target takes the same steps.
fn step_factor(e: f64) -> f64 {
    if e < LARGEST_FACTOR_ERROR {
        return 5.0;
    }
    if e > SMALLEST_FACTOR_ERROR || e.is_nan() {
        return 0.2;
    }
    let bits = e.to_bits();
    let k = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let m = f64::from_bits((bits & ((1u64 << 52) - 1)) | (1023u64 << 52));
    let t = 2.0 * m - 3.0;
    let c = &INVERSE_FIFTH_ROOT_ON_OCTAVE;
    let root_m = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
    let (q, r) = (k.div_euclid(5), k.rem_euclid(5) as usize);
    let two_to_minus_q = f64::from_bits(((1023 - q) as u64) << 52);
    (0.9 * root_m * FIFTH_ROOTS_OF_HALF[r] * two_to_minus_q).clamp(0.2, 5.0)
}

/// An integrator that keeps its step size (and its stage buffers) between calls.
#[derive(Debug, Clone)]
pub struct Integrator<S> {
    pub tolerances: Tolerances,
    pub stats: Stats,
    h: f64,
    /// Scale of the rates relative to the coordinates (≈ the drive frequency, 1/s).
    rate_scale: f64,
    stages: Stages<S>,
}

impl<S: OdeState> Integrator<S> {
    /// An integrator for states shaped like `template`.
    pub fn new(
        tolerances: Tolerances,
        initial_step_s: f64,
        rate_scale_per_s: f64,
        template: &S,
    ) -> Self {
        Self {
            tolerances,
            stats: Stats::default(),
            h: initial_step_s,
            rate_scale: rate_scale_per_s,
            stages: Stages::new(template),
        }
    }

    // ANCHOR: advance
    /// Advance `y` from t exactly to t_end with error-controlled steps (elementary controller
    /// with safety factor 0.9 and step ratio bounded to [0.2, 5]).
    pub fn advance(&mut self, sys: &impl System<S>, t: f64, y: &mut S, t_end: f64) -> Result<()> {
        self.advance_with(sys, t, y, t_end, |_, _, _, _| {})
    }

    /// [`Self::advance`], telling `on_step` of each accepted step before it is taken up:
    /// (t, h, the state at t, the stages, with the new state at t + h and its rate).
    fn advance_with(
        &mut self,
        sys: &impl System<S>,
        mut t: f64,
        y: &mut S,
        t_end: f64,
        mut on_step: impl FnMut(f64, f64, &S, &Stages<S>),
    ) -> Result<()> {
        let tol = self.tolerances;
        sys.rhs_into(t, y, &mut self.stages.k[0]);
        self.stats.rhs_evaluations += 1;
        while t < t_end {
            let remaining = t_end - t;
            let last = self.h >= remaining;
            let h = if last { remaining } else { self.h };
            if h < 1e-14 * t.abs().max(1e-300) {
                return Err(Error::StepSizeUnderflow { t_s: t, h_s: h });
            }
            self.stages.step(sys, t, y, h);
            self.stats.rhs_evaluations += 6;
            let st = &self.stages;
            let e = S::error_norm(&st.err, y, &st.y_new, &tol, self.rate_scale);
            if !e.is_finite() {
                return Err(Error::Diverged {
                    t_s: t,
                    state: y.max_abs_coordinate(),
                });
            }
            let factor = step_factor(e);
            if e <= 1.0 {
                on_step(t, h, y, st);
                t = if last { t_end } else { t + h };
                let st = &mut self.stages;
                std::mem::swap(y, &mut st.y_new);
                // First same as last: f(t + h, y_new) is the next step's first stage.
                st.k.swap(0, 6);
                self.stats.accepted_steps += 1;
                let size = y.max_abs_coordinate();
                if size.is_nan() || size > tol.divergence_bound {
                    return Err(Error::Diverged {
                        t_s: t,
                        state: size,
                    });
                }
                // A step shortened to land on t_end does not shrink the next one.
                if !last {
                    self.h = h * factor;
                } else {
                    self.h = self.h.max(h * factor);
                }
            } else {
                self.stats.rejected_steps += 1;
                self.h = h * factor.min(1.0);
            }
        }
        Ok(())
    }

    /// Advance `y` from t0 to t0 + duration as [`Self::advance`] does (the same steps), and
    /// sample it at t0 + duration·i/samples, i = 0, …, samples: inside a step from the dense
    /// output (Shampine's interpolant of the step), at the end the state the integration lands on.
    pub fn advance_sampled(
        &mut self,
        sys: &impl System<S>,
        t0: f64,
        y: &mut S,
        duration: f64,
        samples: usize,
    ) -> Result<Vec<(f64, S)>> {
        let time = |i: usize| t0 + duration * i as f64 / samples as f64;
        let mut out = Vec::with_capacity(samples + 1);
        out.push((t0, y.clone()));
        let mut next = 1;
        let t_end = t0 + duration;
        self.advance_with(sys, t0, y, t_end, |t, h, y0, stages| {
            while next < samples && time(next) < t + h {
                let mut sample = y0.clone();
                stages.dense_into(&mut sample, y0, h, (time(next) - t) / h);
                out.push((time(next), sample));
                next += 1;
            }
        })?;
        while next <= samples {
            out.push((time(next), y.clone()));
            next += 1;
        }
        Ok(out)
    }
    // ANCHOR_END: advance
}

#[cfg(test)]
mod tests;
