//! Periodic orbits of harmonically forced systems of any size by Newton shooting on the
//! one-period map P (a Poincaré map at the cycle boundaries): P(y) = y. This is the one
//! periodic-orbit solver: the two-state orbits of Eq. (11) ([`crate::numerics::shooting::shoot`])
//! and the N-mode and exact wings' orbits all converge here, under one [`Termination`] and
//! with one [`SolveReport`].
//!
//! The monodromy matrix J = ∂P/∂y enters Newton's method (I − J) Δ = P(y) − y. A map that
//! integrates its variational equations gives J exactly
//! ([`PeriodMap::period_map_and_monodromy`]); otherwise it is built by finite differences,
//! but only in a chosen subspace: J ≈ J B Cᵀ with the basis B
//! (n × r) and its dual C (Cᵀ B = I). With the full basis (r = n) this is Newton's method
//! with a finite-difference Jacobian. With a few slow modes (r ≪ n) it is the Newton–Picard
//! method: Newton in the slow subspace, Picard iteration (y ← P(y)) in its complement,
//! which is exact wherever the complement's Floquet multipliers vanish — true for the link
//! chain, whose stiffness-proportional damping leaves every mode above the second with a
//! multiplier below 1e-4 per period. The correction comes from the Woodbury identity,
//! Δ = F + A (I − Cᵀ A)⁻¹ Cᵀ F with A = J B and F = P(y) − y, so nothing of size n × n is
//! ever factorised. The r × r matrix Cᵀ A is the monodromy restricted to the subspace; its
//! eigenvalues are the orbit's leading Floquet multipliers (stability, folds).
//!
//! # References
//! K. Lust, D. Roose, A. Spence, A. R. Champneys, "An adaptive Newton–Picard algorithm with
//! subspace iteration for computing periodic solutions", SIAM J. Sci. Comput. 19 (1998)
//! 1188–1209; R. Seydel, Practical Bifurcation and Stability Analysis, 3rd ed., Springer 2010,
//! §7.3 (shooting) and §7.4 (Floquet multipliers).

use crate::error::{Error, Result};
use crate::numerics::linalg::{eigenvalues, lu_solve, newton_solve, Complex};
use crate::numerics::math;
use crate::numerics::newton::{SolveReport, Termination};

/// A one-period map of a forced system, with the weights that make its state dimensionless.
pub trait PeriodMap {
    /// The size n of the state.
    fn dimension(&self) -> usize;
    /// Weights w_i such that w_i y_i is dimensionless and O(1) for an O(1) deformation (the
    /// norms of the shooting are RMS norms of w ∘ y).
    fn weights(&self) -> Vec<f64>;
    /// The subspace in which the monodromy is built ([`Subspace::full`] by default).
    fn newton_subspace(&self) -> Subspace {
        Subspace::full(self.dimension())
    }
    /// The state one forcing period after `y` (both at a cycle boundary, V(t) = V cos Ωt
    /// with t = 0 at the boundary).
    fn period_map(&self, y: &[f64]) -> Result<Vec<f64>>;
    /// P(y) and the exact monodromy J = ∂P/∂y (n × n, row-major) from the variational
    /// equations, for a map that integrates them; `None` (the default) where J is built by
    /// finite differences in the Newton subspace.
    fn period_map_and_monodromy(&self, _y: &[f64]) -> Option<Result<(Vec<f64>, Vec<f64>)>> {
        None
    }
    /// A model L (n × n, row-major) of the monodromy outside the Newton subspace, e.g. that
    /// of the equations linearised at rest, or `None` (the default) for Picard iteration
    /// there (L = 0). See [`newton_shooting`].
    fn complement_monodromy(&self) -> Option<Vec<f64>> {
        None
    }
    /// The periodic orbit of the equations linearised at rest, at the cycle boundary (a
    /// predictor for [`sweep`]), or `None` (the default).
    fn linear_orbit(&self) -> Option<Vec<f64>> {
        None
    }
}

/// A basis B of the Newton subspace (columns) and its dual C, with cᵢ · bⱼ = δᵢⱼ.
#[derive(Debug, Clone, PartialEq)]
pub struct Subspace {
    pub basis: Vec<Vec<f64>>,
    pub dual: Vec<Vec<f64>>,
}

impl Subspace {
    /// The whole space: unit vectors, their own dual.
    pub fn full(n: usize) -> Self {
        let unit: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                let mut e = vec![0.0; n];
                e[i] = 1.0;
                e
            })
            .collect();
        Self {
            basis: unit.clone(),
            dual: unit,
        }
    }

    /// The number of directions r.
    pub fn rank(&self) -> usize {
        self.basis.len()
    }
}

/// Settings of Newton's method on the period map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShootingSettings {
    /// Converged when the weighted RMS norm of the correction is below `tolerance` times the
    /// orbit's size. Default 1e-10 in at most 12 iterations.
    pub termination: Termination,
    /// Finite-difference increment, relative to the orbit's size. Default 1e-6.
    pub difference_step: f64,
    /// Size (weighted norm) below which the orbit counts as zero for the relative tests
    /// and the increments. Default 1e-9.
    pub size_floor: f64,
    /// A first correction larger than this fraction of the orbit's size means the start was
    /// not near the orbit Newton would find: the attempt is abandoned. Default 0.5.
    pub max_first_correction: f64,
    /// Once a correction is below this fraction of the orbit's size, the monodromy columns
    /// of that iteration are kept for the next ones (a chord method: one period map per
    /// iteration instead of 1 + r) for as long as they contract well
    /// ([`REUSE_CONTRACTION`]); a chord step that does not shrink the correction is
    /// discarded and the columns are evaluated afresh. Up to [`CHORD_ITERATION_FACTOR`] ×
    /// `max_iterations` iterations, at most `max_iterations` evaluating the columns. The
    /// multipliers are then those of the last monodromy evaluated, at an iterate within this
    /// distance of the orbit. Default 0: evaluated at every iteration (Newton's method).
    pub reuse_monodromy_below: f64,
}

impl Default for ShootingSettings {
    fn default() -> Self {
        Self {
            termination: Termination {
                tolerance: 1e-10,
                max_iterations: 12,
            },
            difference_step: 1e-6,
            size_floor: 1e-9,
            max_first_correction: 0.5,
            reuse_monodromy_below: 0.0,
        }
    }
}

/// The contraction per iteration for which kept monodromy columns are kept
/// ([`ShootingSettings::reuse_monodromy_below`]): after a chord step that shrinks the
/// correction by less than this factor (and less than half as well as the last fresh
/// columns did), the next iteration evaluates the columns afresh. 0.1: a chord iteration
/// costs one period map, a fresh one 1 + r, so one digit per period is the break-even for
/// r ≥ 2 directions.
pub const REUSE_CONTRACTION: f64 = 0.1;

/// With kept columns, iterations allowed per [`Termination::max_iterations`] (a chord
/// iteration costs one period map; at most `max_iterations` of them evaluate the columns).
pub const CHORD_ITERATION_FACTOR: usize = 3;

/// A periodic orbit found by Newton shooting.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicOrbit {
    /// The state at the cycle boundary (t = 0 mod T).
    pub state: Vec<f64>,
    /// Iterations, period maps evaluated by Newton (the residuals and the monodromy
    /// columns, or the variational periods), and the last and first relative corrections.
    pub report: SolveReport,
    /// Eigenvalues of the monodromy in the Newton subspace (the leading Floquet
    /// multipliers), descending modulus.
    pub multipliers: Vec<Complex>,
}

impl PeriodicOrbit {
    /// Asymptotically stable: every computed multiplier inside the unit circle (the
    /// complement of a low-rank subspace is assumed contracting; see [`Subspace`]).
    pub fn is_stable(&self) -> bool {
        self.multipliers.iter().all(|m| m.norm() < 1.0)
    }

    /// The largest multiplier modulus.
    pub fn spectral_radius(&self) -> f64 {
        self.multipliers.first().map_or(0.0, |m| m.norm())
    }
}

fn weighted_norm(w: &[f64], x: &[f64]) -> f64 {
    let n = x.len().max(1) as f64;
    (x.iter().zip(w).map(|(a, b)| (a * b).powi(2)).sum::<f64>() / n).sqrt()
}

// ANCHOR: newton_shooting
/// Newton's method on F(y) = P(y) − y from `start`. The monodromy is the map's own where it
/// integrates its variational equations ([`PeriodMap::period_map_and_monodromy`]), the step
/// then (I − J) Δ = F solved densely; otherwise J ≈ (J B) Cᵀ, built by forward differences
/// along the subspace of `map` (see the module documentation). With a model L of the
/// complement ([`PeriodMap::complement_monodromy`]) the Jacobian is
/// J ≈ (J B) Cᵀ + L (I − B Cᵀ) instead, solved densely: Newton then converges at the rate
/// of L's error, not of the complement's multipliers (whose weighted norm may grow from one
/// iteration to the next when a stiff mode's rotation is far from normal in the weights).
/// An error if the first correction exceeds `max_first_correction`, if a correction does not
/// shrink, if an iterate cannot be integrated, or if it does not converge in
/// `max_iterations`.
pub fn newton_shooting(
    map: &impl PeriodMap,
    start: &[f64],
    settings: &ShootingSettings,
) -> Result<PeriodicOrbit> {
    let complement = checked_complement(map, start)?;
    let w = map.weights();
    let sub = map.newton_subspace();
    let termination = settings.termination;
    let mut y = start.to_vec();
    let mut report = SolveReport {
        first_correction: f64::INFINITY,
        correction: f64::INFINITY,
        ..SolveReport::default()
    };
    let mut monodromy = Monodromy::default();
    let mut keep_columns = false;
    // With kept columns (see `reuse_monodromy_below`): the contraction of the last iteration
    // that evaluated them, their evaluations, and P(y) of an iterate whose chord step was
    // discarded (the iterate is unchanged).
    let mut fresh_contraction = 0.0;
    let mut evaluations = 0;
    let mut p_unchanged: Option<Vec<f64>> = None;
    let iterations = if settings.reuse_monodromy_below > 0.0 {
        CHORD_ITERATION_FACTOR * termination.max_iterations
    } else {
        termination.max_iterations
    };
    for iteration in 0..iterations {
        if !keep_columns && evaluations == termination.max_iterations {
            break;
        }
        let chord = keep_columns;
        let p = if chord {
            report.evaluations += 1;
            map.period_map(&y)?
        } else {
            evaluations += 1;
            let (p, fresh, cost) = Monodromy::at(map, &sub, &w, &y, p_unchanged.take(), settings)?;
            report.evaluations += cost;
            monodromy = fresh;
            p
        };
        let f: Vec<f64> = p.iter().zip(&y).map(|(a, b)| a - b).collect();
        let size = orbit_size(&w, &p, &y, settings.size_floor);
        let h = reduced_monodromy(&sub, &monodromy.columns);
        let delta = match (&monodromy.exact, &complement) {
            (Some(j), _) => exact_correction(j, &f)?,
            (None, Some(l)) => modelled_complement_correction(l, &sub, &monodromy.columns, &f)?,
            (None, None) => woodbury_correction(&sub, &monodromy.columns, &h, &f)?,
        };
        let correction = weighted_norm(&w, &delta) / size;
        if !correction.is_finite() {
            return Err(Error::NonFinite {
                what: "Newton shooting correction".into(),
            });
        }
        let contraction = correction / report.correction;
        if chord && contraction >= 1.0 {
            // The kept monodromy does not contract here: this correction is discarded and the
            // columns are evaluated afresh at the same iterate.
            keep_columns = false;
            p_unchanged = Some(p);
            continue;
        }
        check_contracting(iteration, correction, report.correction, settings)?;
        // Keep the columns once near the orbit, for as long as they contract by
        // REUSE_CONTRACTION, or as well as fresh ones did (the contraction is then the
        // Picard complement's, which fresh columns do not improve).
        if !chord {
            fresh_contraction = if iteration > 0 { contraction } else { 0.0 };
        }
        keep_columns = correction < settings.reuse_monodromy_below
            && (!chord || contraction < REUSE_CONTRACTION.max(2.0 * fresh_contraction));
        report.correction = correction;
        if iteration == 0 {
            report.first_correction = correction;
        }
        for (yi, d) in y.iter_mut().zip(&delta) {
            *yi += d;
        }
        if correction < termination.tolerance {
            report.iterations = iteration + 1;
            return Ok(PeriodicOrbit {
                state: y,
                report,
                multipliers: eigenvalues(&h, sub.rank())?,
            });
        }
    }
    Err(Error::NotConverged {
        what: "Newton shooting",
        iterations: termination.max_iterations,
        detail: format!(
            "tolerance {:.1e}, last correction {:.3e} ({evaluations} monodromy evaluations)",
            termination.tolerance, report.correction
        ),
    })
}
// ANCHOR_END: newton_shooting

/// The start's dimension against the map's, and the map's model of the complement (n × n
/// entries), if it has one.
fn checked_complement(map: &impl PeriodMap, start: &[f64]) -> Result<Option<Vec<f64>>> {
    let n = map.dimension();
    if start.len() != n {
        return Err(Error::invalid(
            "shooting start",
            start.len(),
            format!("must have the map's dimension {n}"),
        ));
    }
    let complement = map.complement_monodromy();
    if let Some(l) = &complement {
        if l.len() != n * n {
            return Err(Error::invalid(
                "complement monodromy",
                l.len(),
                format!("must have n × n = {} entries", n * n),
            ));
        }
    }
    Ok(complement)
}

/// The size of the orbit for the relative tests: the larger weighted norm of y and P(y), at
/// least `floor`.
fn orbit_size(w: &[f64], p: &[f64], y: &[f64], floor: f64) -> f64 {
    weighted_norm(w, p).max(weighted_norm(w, y)).max(floor)
}

/// The monodromy at one iterate: its columns A = J B in the Newton subspace and, where the
/// map integrates its variational equations, J itself (n × n, row-major).
#[derive(Debug, Default)]
struct Monodromy {
    columns: Vec<Vec<f64>>,
    exact: Option<Vec<f64>>,
}

impl Monodromy {
    /// P(y) and the monodromy at y, with the period maps they cost: one variational period
    /// where the map gives J, else P(y) (unless `known`) and one period per column.
    fn at(
        map: &impl PeriodMap,
        sub: &Subspace,
        w: &[f64],
        y: &[f64],
        known: Option<Vec<f64>>,
        settings: &ShootingSettings,
    ) -> Result<(Vec<f64>, Self, usize)> {
        if let Some(exact) = map.period_map_and_monodromy(y) {
            let (p, j) = exact?;
            let n = y.len();
            let columns = sub
                .basis
                .iter()
                .map(|b| (0..n).map(|i| dot(&j[i * n..(i + 1) * n], b)).collect())
                .collect();
            let exact = Some(j);
            return Ok((p, Self { columns, exact }, 1));
        }
        let (p, mut cost) = match known {
            Some(p) => (p, 0),
            None => (map.period_map(y)?, 1),
        };
        let step = settings.difference_step * orbit_size(w, &p, y, settings.size_floor);
        let columns = monodromy_columns(map, sub, w, y, &p, step)?;
        cost += columns.len();
        let exact = None;
        Ok((p, Self { columns, exact }, cost))
    }
}

/// The Newton correction Δ of (I − J) Δ = F, F = P(y) − y, with the exact monodromy J (n × n,
/// row-major, solved densely): the step of [`newton_shooting`] for a map that gives J, and of
/// the two-state warm starts ([`crate::numerics::shooting::warm_start_within`]).
pub fn exact_correction(j: &[f64], f: &[f64]) -> Result<Vec<f64>> {
    let n = f.len();
    let i_minus_j: Vec<f64> = j
        .iter()
        .enumerate()
        .map(|(k, v)| if k / n == k % n { 1.0 - v } else { -v })
        .collect();
    newton_solve(&i_minus_j, n, f, "shooting Newton step (a multiplier is 1)")
}

/// The monodromy columns A_j = J b_j of the subspace's basis at y, by forward differences of
/// the period map (P(y) = `p`) with steps of weighted size `step`: one period map a column.
fn monodromy_columns(
    map: &impl PeriodMap,
    sub: &Subspace,
    w: &[f64],
    y: &[f64],
    p: &[f64],
    step: f64,
) -> Result<Vec<Vec<f64>>> {
    let mut columns = Vec::with_capacity(sub.rank());
    for b in &sub.basis {
        let eps = step / weighted_norm(w, b).max(1e-300);
        let shifted: Vec<f64> = y.iter().zip(b).map(|(yi, bi)| yi + eps * bi).collect();
        let pb = map.period_map(&shifted)?;
        columns.push(
            pb.iter()
                .zip(p)
                .map(|(a, b)| (a - b) / eps)
                .collect::<Vec<f64>>(),
        );
    }
    Ok(columns)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>()
}

/// The reduced monodromy H = Cᵀ A (r × r, row-major): the monodromy in the subspace, whose
/// eigenvalues are the leading Floquet multipliers.
fn reduced_monodromy(sub: &Subspace, columns: &[Vec<f64>]) -> Vec<f64> {
    let r = sub.rank();
    let mut h = vec![0.0; r * r];
    for i in 0..r {
        for j in 0..r {
            h[i * r + j] = dot(&sub.dual[i], &columns[j]);
        }
    }
    h
}

/// The Newton correction of the subspace with the complement's monodromy taken as zero:
/// Δ = F + A (I − H)⁻¹ Cᵀ F (the Woodbury identity).
fn woodbury_correction(
    sub: &Subspace,
    columns: &[Vec<f64>],
    h: &[f64],
    f: &[f64],
) -> Result<Vec<f64>> {
    let r = sub.rank();
    let i_minus_h: Vec<f64> = h
        .iter()
        .enumerate()
        .map(|(k, v)| if k / r == k % r { 1.0 } else { 0.0 } - v)
        .collect();
    let ctf: Vec<f64> = sub.dual.iter().map(|c| dot(c, f)).collect();
    let z = lu_solve(&i_minus_h, r, &ctf)?;
    let mut delta = f.to_vec();
    for (col, zj) in columns.iter().zip(&z) {
        for (d, a) in delta.iter_mut().zip(col) {
            *d += a * zj;
        }
    }
    Ok(delta)
}

/// Newton converges quadratically (or, in a low-rank subspace, linearly at the rate of the
/// neglected multipliers) once it is near the orbit: a correction that does not shrink means
/// it is not, and more iterations only cost periods; a first correction beyond
/// `max_first_correction` means the start is not near the orbit.
fn check_contracting(
    iteration: usize,
    correction: f64,
    previous_correction: f64,
    settings: &ShootingSettings,
) -> Result<()> {
    if iteration > 0 && correction >= previous_correction {
        return Err(Error::NotConverged {
            what: "Newton shooting",
            iterations: iteration + 1,
            detail: format!(
                "correction {correction:.3e} after {previous_correction:.3e}: not contracting"
            ),
        });
    }
    if iteration == 0 && correction > settings.max_first_correction {
        return Err(Error::NotConverged {
            what: "Newton shooting",
            iterations: 1,
            detail: format!(
                "first correction {correction:.3e} of the orbit's size: the start is not \
                 near the orbit"
            ),
        });
    }
    Ok(())
}

/// The Newton correction Δ of (I − J̃) Δ = F with J̃ = A Cᵀ + L (I − B Cᵀ): the columns
/// A = J B in the subspace, the model L (n × n) elsewhere; a dense solve of size n.
fn modelled_complement_correction(
    l: &[f64],
    sub: &Subspace,
    columns: &[Vec<f64>],
    f: &[f64],
) -> Result<Vec<f64>> {
    let n = f.len();
    let mut jacobian = l.to_vec();
    for ((b, c), a) in sub.basis.iter().zip(&sub.dual).zip(columns) {
        // (A_j − L b_j) c_jᵀ.
        for i in 0..n {
            let lb: f64 = (0..n).map(|k| l[i * n + k] * b[k]).sum();
            let u = a[i] - lb;
            for (entry, ck) in jacobian[i * n..(i + 1) * n].iter_mut().zip(c) {
                *entry += u * ck;
            }
        }
    }
    let i_minus_j: Vec<f64> = jacobian
        .iter()
        .enumerate()
        .map(|(k, v)| if k / n == k % n { 1.0 - v } else { -v })
        .collect();
    lu_solve(&i_minus_j, n, f)
}

/// The first Fourier coefficients of `samples` taken at N equal steps over one period
/// (without the repeated end point): x(t) ≈ x̄ + re cos(2πt/T) + im sin(2πt/T), so the
/// first-harmonic amplitude is the modulus. The periodic trapezoid rule: exact for every
/// harmonic below N/2 − 1.
pub fn first_harmonic(samples: &[f64]) -> Complex {
    let n = samples.len();
    let (mut c, mut s) = (0.0, 0.0);
    for (j, x) in samples.iter().enumerate() {
        let phase = 2.0 * std::f64::consts::PI * j as f64 / n as f64;
        let (sin, cos) = math::sin_cos(phase);
        c += x * cos;
        s += x * sin;
    }
    let scale = 2.0 / n.max(1) as f64;
    Complex {
        re: scale * c,
        im: scale * s,
    }
}

mod attractor;
mod sweep;
pub use attractor::{attractor, Attractor, SteadyStateSettings};
pub use sweep::{sweep, SweepStep};

#[cfg(test)]
mod tests;
