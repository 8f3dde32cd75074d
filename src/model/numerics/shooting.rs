//! Periodic orbits of a harmonically forced two-state system y' = f(t, y; Ω) by shooting on
//! the forcing period T = 2π/Ω: the one-period map φ_T, its monodromy matrix M = ∂φ_T/∂y0 and
//! its derivatives, all from the variational equations integrated alongside the state (never
//! by finite differences), the Floquet multipliers, and the fold (saddle-node) of a family of
//! orbits located by Newton's method on a bordered system.
//!
//! # References
//! R. Seydel, Practical Bifurcation and Stability Analysis, 3rd ed., Springer 2010, §7.1–7.3
//! (shooting for periodic orbits, monodromy matrix, Floquet multipliers);
//! H. G. Bock, "Numerical treatment of inverse problems in chemical reaction kinetics", in
//! Modelling of Chemical Reaction Systems, Springer 1981 (internal numerical differentiation:
//! the variational equations take the steps of the nominal trajectory);
//! W. Govaerts, Numerical Methods for Bifurcations of Dynamical Equilibria, SIAM 2000, §3.3
//! (the bordered test function of a fold and its derivative).

use serde::Serialize;

use crate::error::{Error, Result};
use crate::numerics::arclength::Curve;
use crate::numerics::dopri5::{
    combine_values, Integrator, ModalState, OdeState, Stats, System, Tolerances,
};
use crate::numerics::forced::Forced;
use crate::numerics::math;
use crate::numerics::newton::{SolveReport, Termination};

/// A real 2×2 matrix, row-major: `m[i][j]`.
pub type Matrix2 = [[f64; 2]; 2];

/// First derivatives of y' = f(t, y; Ω) at one (t, y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstDerivatives {
    /// ∂f_i/∂y_j; for y = (q, q̇) in units (1/s, 1) in the first row, (1/s², 1/s) in the second.
    pub f_y: Matrix2,
    /// ∂f_i/∂Ω at fixed t and y (m and m/s).
    pub f_drive: [f64; 2],
}

/// Second derivatives of y' = f(t, y; Ω) at one (t, y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SecondDerivatives {
    /// ∂²f_i/∂y_j∂y_l = `f_yy[i][j][l]`.
    pub f_yy: [Matrix2; 2],
    /// ∂²f_i/∂y_j∂Ω = `f_y_drive[i][j]`.
    pub f_y_drive: Matrix2,
}

/// A forced two-state system as one member of the family parametrised by its drive frequency
/// Ω, with the derivatives that the variational equations need.
pub trait DriveFamily: Forced + Sized {
    /// The same system driven at Ω (rad/s).
    fn at_drive_rad_s(&self, drive_rad_s: f64) -> Self;
    /// ∂f/∂y and ∂f/∂Ω at (t, y).
    fn first_derivatives(&self, t: f64, y: &ModalState) -> FirstDerivatives;
    /// f(t, y) with ∂f/∂y and ∂f/∂Ω at (t, y), for a system that computes them from shared
    /// pieces at once; the same numbers as `rhs_into` and `first_derivatives`, bit for bit.
    fn rhs_and_first_derivatives(&self, t: f64, y: &ModalState) -> (ModalState, FirstDerivatives) {
        let mut dy = ModalState::default();
        self.rhs_into(t, y, &mut dy);
        (dy, self.first_derivatives(t, y))
    }
    /// f(t, y) and ∂f/∂y alone (Newton's method at a fixed drive), the same numbers as
    /// [`Self::rhs_and_first_derivatives`].
    fn rhs_and_jacobian(&self, t: f64, y: &ModalState) -> (ModalState, Matrix2) {
        let (dy, first) = self.rhs_and_first_derivatives(t, y);
        (dy, first.f_y)
    }
    /// ∂²f/∂y² and ∂²f/∂y∂Ω at (t, y).
    fn second_derivatives(&self, t: f64, y: &ModalState) -> SecondDerivatives;
}

/// The units in which the unknowns (q0, q̇0, Ω) of the shooting problems are measured, so
/// that one tolerance and one arclength serve all three.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Scaling {
    /// Unit of q (m).
    pub coordinate: f64,
    /// Unit of q̇ (m/s).
    pub rate: f64,
    /// Unit of Ω (rad/s).
    pub drive_rad_s: f64,
}

impl Scaling {
    /// (q0, q̇0, Ω) in these units.
    pub fn to_scaled(&self, y0: ModalState, drive_rad_s: f64) -> [f64; 3] {
        [
            y0.q / self.coordinate,
            y0.q_dot / self.rate,
            drive_rad_s / self.drive_rad_s,
        ]
    }
    /// (q0, q̇0) and Ω (rad/s) from scaled unknowns.
    pub fn from_scaled(&self, u: [f64; 3]) -> (ModalState, f64) {
        (
            ModalState {
                q: u[0] * self.coordinate,
                q_dot: u[1] * self.rate,
            },
            u[2] * self.drive_rad_s,
        )
    }
    /// The unit of unknown `k` (0: q, 1: q̇, 2: Ω).
    fn unit(&self, k: usize) -> f64 {
        [self.coordinate, self.rate, self.drive_rad_s][k]
    }
}

/// The state and its sensitivities along one period: y, Φ = ∂y/∂y0, s = ∂y/∂Ω and (second
/// order) Ψ_k = ∂Φ/∂x_k for x = (q0, q̇0, Ω), all at fixed time t.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FlowSensitivities {
    /// [q, q̇, Φ00, Φ01, Φ10, Φ11, s0, s1, Ψ_0 (4), Ψ_1 (4), Ψ_2 (4)], matrices row-major.
    values: [f64; 20],
    /// How many of `values` are integrated: [`PSI`] to first order (the Ψ_k stay zero and
    /// are skipped, which leaves the others' arithmetic unchanged), all 20 to second.
    active: usize,
}

const PHI: usize = 2;
const DRIVE: usize = 6;
const PSI: usize = 8;

impl FlowSensitivities {
    /// At t = 0: y = y0, Φ = I, everything else zero; the Ψ_k integrated only to
    /// `Derivatives::Second`.
    pub fn initial(y0: ModalState, derivatives: Derivatives) -> Self {
        let mut values = [0.0; 20];
        values[0] = y0.q;
        values[1] = y0.q_dot;
        values[PHI] = 1.0;
        values[PHI + 3] = 1.0;
        let active = match derivatives {
            Derivatives::First => PSI,
            Derivatives::Second => values.len(),
        };
        Self { values, active }
    }
    /// The state y(t).
    pub fn state(&self) -> ModalState {
        ModalState {
            q: self.values[0],
            q_dot: self.values[1],
        }
    }
    /// Φ(t) = ∂y(t)/∂y0.
    pub fn phi(&self) -> Matrix2 {
        self.matrix(PHI)
    }
    /// s(t) = ∂y(t)/∂Ω at fixed t.
    pub fn drive_sensitivity(&self) -> [f64; 2] {
        [self.values[DRIVE], self.values[DRIVE + 1]]
    }
    /// Ψ_k(t) = ∂Φ(t)/∂x_k at fixed t, x = (q0, q̇0, Ω).
    pub fn phi_derivative(&self, k: usize) -> Matrix2 {
        self.matrix(PSI + 4 * k)
    }
    fn matrix(&self, at: usize) -> Matrix2 {
        let v = &self.values;
        [[v[at], v[at + 1]], [v[at + 2], v[at + 3]]]
    }
    fn set_matrix(&mut self, at: usize, m: &Matrix2) {
        self.values[at] = m[0][0];
        self.values[at + 1] = m[0][1];
        self.values[at + 2] = m[1][0];
        self.values[at + 3] = m[1][1];
    }
}

impl OdeState for FlowSensitivities {
    fn combine_into(out: &mut Self, base: Option<&Self>, h: f64, terms: &[(f64, &Self)]) {
        let n = out.active;
        combine_values(
            &mut out.values[..n],
            base.map(|b| &b.values[..n]),
            h,
            terms,
            |k| &k.values[..n],
        );
    }

    /// The error of the state alone: the sensitivities take the steps of the nominal
    /// trajectory (Bock's internal numerical differentiation), so they are the derivatives
    /// of the discrete one-period map with its step sequence, and the state takes the same
    /// steps as a plain integration.
    fn error_norm(err: &Self, y0: &Self, y1: &Self, tol: &Tolerances, rate_scale: f64) -> f64 {
        ModalState::error_norm(&err.state(), &y0.state(), &y1.state(), tol, rate_scale)
    }

    fn max_abs_coordinate(&self) -> f64 {
        if self.values[..self.active].iter().all(|v| v.is_finite()) {
            self.values[0].abs()
        } else {
            f64::NAN
        }
    }
}

fn mat_mul(a: &Matrix2, b: &Matrix2) -> Matrix2 {
    [
        [
            a[0][0] * b[0][0] + a[0][1] * b[1][0],
            a[0][0] * b[0][1] + a[0][1] * b[1][1],
        ],
        [
            a[1][0] * b[0][0] + a[1][1] * b[1][0],
            a[1][0] * b[0][1] + a[1][1] * b[1][1],
        ],
    ]
}

fn mat_vec(a: &Matrix2, x: [f64; 2]) -> [f64; 2] {
    [
        a[0][0] * x[0] + a[0][1] * x[1],
        a[1][0] * x[0] + a[1][1] * x[1],
    ]
}

fn mat_add(a: &Matrix2, b: &Matrix2) -> Matrix2 {
    [
        [a[0][0] + b[0][0], a[0][1] + b[0][1]],
        [a[1][0] + b[1][0], a[1][1] + b[1][1]],
    ]
}

fn mat_scale(a: &Matrix2, c: f64) -> Matrix2 {
    [[c * a[0][0], c * a[0][1]], [c * a[1][0], c * a[1][1]]]
}

/// The system y' = f together with its variational equations.
struct Variational<'a, M> {
    model: &'a M,
    second_order: bool,
}

impl<M: DriveFamily> System<FlowSensitivities> for Variational<'_, M> {
    // ANCHOR: variational
    /// y' = f, Φ' = f_y Φ, s' = f_y s + f_Ω and, to second order,
    /// Ψ_k' = f_y Ψ_k + (f_yy · d_k) Φ + δ_kΩ f_yΩ Φ with d_k = ∂y/∂x_k (a column of Φ, or s).
    fn rhs_into(&self, t: f64, x: &FlowSensitivities, dx: &mut FlowSensitivities) {
        let y = x.state();
        let (dy, first) = self.model.rhs_and_first_derivatives(t, &y);
        dx.values[0] = dy.q;
        dx.values[1] = dy.q_dot;
        let phi = x.phi();
        dx.set_matrix(PHI, &mat_mul(&first.f_y, &phi));
        let s = x.drive_sensitivity();
        let js = mat_vec(&first.f_y, s);
        dx.values[DRIVE] = js[0] + first.f_drive[0];
        dx.values[DRIVE + 1] = js[1] + first.f_drive[1];
        if self.second_order {
            let second = self.model.second_derivatives(t, &y);
            for k in 0..3 {
                let d = if k < 2 { [phi[0][k], phi[1][k]] } else { s };
                let mut hd: Matrix2 = [[0.0; 2]; 2];
                for (i, row) in hd.iter_mut().enumerate() {
                    for (j, entry) in row.iter_mut().enumerate() {
                        *entry = second.f_yy[i][j][0] * d[0] + second.f_yy[i][j][1] * d[1];
                    }
                }
                if k == 2 {
                    hd = mat_add(&hd, &second.f_y_drive);
                }
                let psi = x.phi_derivative(k);
                let rate = mat_add(&mat_mul(&first.f_y, &psi), &mat_mul(&hd, &phi));
                dx.set_matrix(PSI + 4 * k, &rate);
            }
        }
    }
    // ANCHOR_END: variational
}

/// Which derivatives of the one-period map to compute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Derivatives {
    /// M and ∂φ_T/∂Ω (Newton's method, continuation).
    First,
    /// Also ∂M/∂(q0, q̇0, Ω) (the fold solve).
    Second,
}

/// The one-period map at one initial state, with its derivatives.
#[derive(Debug, Clone, PartialEq)]
pub struct VariationalPeriod {
    /// Drive Ω (rad/s).
    pub drive_rad_s: f64,
    /// y0 (m, m/s).
    pub start: ModalState,
    /// φ_T(y0) (m, m/s).
    pub end: ModalState,
    /// The monodromy matrix M = ∂φ_T/∂y0.
    pub monodromy: Matrix2,
    /// dφ_T(y0)/dΩ, including the change of the period T = 2π/Ω (m·s, m).
    pub end_drive_derivative: [f64; 2],
    /// ∂M/∂q0, ∂M/∂q̇0 and dM/dΩ (the last including the change of T), when asked for.
    pub monodromy_derivatives: Option<[Matrix2; 3]>,
    /// (t, y) at equal steps over [0, T] with both ends, when more than one was asked for.
    pub samples: Vec<(f64, ModalState)>,
    pub stats: Stats,
}

impl VariationalPeriod {
    /// The shooting residual φ_T(y0) − y0 (m, m/s).
    pub fn residual(&self) -> [f64; 2] {
        [self.end.q - self.start.q, self.end.q_dot - self.start.q_dot]
    }
}

// ANCHOR: period_map
/// The one-period map φ_T(y0) of a forced two-state system with T = 2π/Ω, with the monodromy
/// matrix M = Φ(T) and dφ_T/dΩ = s(T) + f(T, y(T)) dT/dΩ from the variational equations
/// (Seydel 2010, §7.1), and optionally dM/dx (dM/dΩ = Ψ_Ω(T) + f_y(T) Φ(T) dT/dΩ). With
/// `samples` > 1 the state is recorded at `samples` equal steps of the period (the steps then
/// end on the sample times).
pub fn period_map<M: DriveFamily>(
    model: &M,
    start: ModalState,
    derivatives: Derivatives,
    samples: usize,
    tolerances: Tolerances,
) -> Result<VariationalPeriod> {
    let drive = model.drive_rad_s();
    let period = crate::numerics::forced::drive_period_s(drive)?;
    let system = Variational {
        model,
        second_order: derivatives == Derivatives::Second,
    };
    let mut x = FlowSensitivities::initial(start, derivatives);
    let mut integrator = Integrator::new(tolerances, period / 50.0, drive, &x);
    let pieces = samples.max(1);
    let mut recorded = Vec::with_capacity(if samples > 1 { samples + 1 } else { 0 });
    if samples > 1 {
        recorded.push((0.0, start));
    }
    for i in 1..=pieces {
        let t0 = period * (i - 1) as f64 / pieces as f64;
        let t1 = period * i as f64 / pieces as f64;
        integrator.advance(&system, t0, &mut x, t1)?;
        if samples > 1 {
            recorded.push((t1, x.state()));
        }
    }
    let end = x.state();
    let phi = x.phi();
    let first_end = model.first_derivatives(period, &end);
    let mut f_end = ModalState::default();
    model.rhs_into(period, &end, &mut f_end);
    let period_drive_derivative = -period / drive;
    let s = x.drive_sensitivity();
    let end_drive_derivative = [
        s[0] + f_end.q * period_drive_derivative,
        s[1] + f_end.q_dot * period_drive_derivative,
    ];
    let monodromy_derivatives = (derivatives == Derivatives::Second).then(|| {
        let end_shift = mat_scale(&mat_mul(&first_end.f_y, &phi), period_drive_derivative);
        [
            x.phi_derivative(0),
            x.phi_derivative(1),
            mat_add(&x.phi_derivative(2), &end_shift),
        ]
    });
    Ok(VariationalPeriod {
        drive_rad_s: drive,
        start,
        end,
        monodromy: phi,
        end_drive_derivative,
        monodromy_derivatives,
        samples: recorded,
        stats: integrator.stats,
    })
}
// ANCHOR_END: period_map

/// A Floquet multiplier, an eigenvalue of the monodromy matrix.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Multiplier {
    pub re: f64,
    pub im: f64,
}

impl Multiplier {
    /// |λ|.
    pub fn modulus(&self) -> f64 {
        math::hypot(self.re, self.im)
    }
}

/// The Floquet multipliers of a two-state orbit, the eigenvalues of its 2×2 monodromy matrix
/// (Seydel 2010, §7.3): λ = ½ tr M ± √(¼ tr² M − det M); a real pair is ordered descending,
/// a complex pair with the positive imaginary part first.
pub fn floquet_multipliers(m: &Matrix2) -> [Multiplier; 2] {
    let half_trace = 0.5 * (m[0][0] + m[1][1]);
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let discriminant = half_trace * half_trace - det;
    if discriminant >= 0.0 {
        let root = discriminant.sqrt();
        // The larger root without cancellation, the smaller from the product det M.
        let big = if half_trace >= 0.0 {
            half_trace + root
        } else {
            half_trace - root
        };
        let small = if big != 0.0 { det / big } else { 0.0 };
        let (a, b) = if big >= small {
            (big, small)
        } else {
            (small, big)
        };
        [Multiplier { re: a, im: 0.0 }, Multiplier { re: b, im: 0.0 }]
    } else {
        let root = (-discriminant).sqrt();
        [
            Multiplier {
                re: half_trace,
                im: root,
            },
            Multiplier {
                re: half_trace,
                im: -root,
            },
        ]
    }
}

/// Asymptotically stable iff every multiplier lies strictly inside the unit circle.
pub fn is_stable(multipliers: &[Multiplier; 2]) -> bool {
    multipliers.iter().all(|m| m.modulus() < 1.0)
}

/// A periodic orbit found by shooting.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicOrbit {
    /// The fixed point y0 = φ_T(y0) of the one-period map at t = 0 (m, m/s).
    pub start: ModalState,
    /// The period map at the converged y0.
    pub map: VariationalPeriod,
    /// The Newton iteration's iterations, periods and corrections.
    pub report: SolveReport,
}

fn identity_minus(m: &Matrix2) -> Matrix2 {
    [[m[0][0] - 1.0, m[0][1]], [m[1][0], m[1][1] - 1.0]]
}

// ANCHOR: shooting_residual
/// The shooting residual and its Jacobian in scaled unknowns u = (q0, q̇0, Ω)/units:
/// H(u) = (φ_T(y0) − y0)/units, ∂H/∂u = [M − I | dφ_T/dΩ] rescaled.
pub fn scaled_residual(map: &VariationalPeriod, scaling: &Scaling) -> ([f64; 2], [[f64; 3]; 2]) {
    let r = map.residual();
    let a = identity_minus(&map.monodromy);
    let mut jac = [[0.0; 3]; 2];
    for (i, row) in jac.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            let raw = if j < 2 {
                a[i][j]
            } else {
                map.end_drive_derivative[i]
            };
            *entry = raw * scaling.unit(j) / scaling.unit(i);
        }
    }
    ([r[0] / scaling.coordinate, r[1] / scaling.rate], jac)
}

// ANCHOR_END: shooting_residual

/// A periodic-orbit family R(y0, Ω) = φ_T(y0; Ω) − y0 = 0 as a curve in scaled unknowns.
#[derive(Debug, Clone, Copy)]
pub struct OrbitFamily<'a, M> {
    pub model: &'a M,
    pub scaling: Scaling,
    pub tolerances: Tolerances,
}

impl<M: DriveFamily> Curve for OrbitFamily<'_, M> {
    fn evaluate(&self, u: [f64; 3]) -> Result<([f64; 2], [[f64; 3]; 2])> {
        let (y0, drive) = self.scaling.from_scaled(u);
        let member = self.model.at_drive_rad_s(drive);
        let map = period_map(&member, y0, Derivatives::First, 1, self.tolerances)?;
        Ok(scaled_residual(&map, &self.scaling))
    }
}

mod fixed_drive;
mod fold;
mod warm;
pub use fixed_drive::shoot;
pub use fold::{bordered_test_function, fold_borders, locate_fold, FoldPoint};
pub use warm::{
    follows_the_linearisation, warm_start_orbit, warm_start_within, Reach, WarmOrbit, WarmStart,
    LINEAR_NEIGHBOURHOOD, WARM_START_REACH,
};

#[cfg(test)]
mod tests;
