//! The derivatives of Eq. (11) that the variational equations of the shooting method need
//! ([`crate::numerics::shooting`]): with y = (q, q̇), f(t) = V cos Ωt, D = 1 + k3 q² and
//!
//!   N = μ q̇ + ω² q + k1 f q² + k2 q³ + k3 q q̇² + k4 f,
//!
//! Eq. (11) reads y' = (q̇, a) with the acceleration a = −N/D. Differentiating a D = −N
//! (rather than the quotient) gives every derivative of a in terms of those of N and D.

use crate::numerics::dopri5::ModalState;
use crate::numerics::math;
use crate::numerics::shooting::{DriveFamily, FirstDerivatives, Matrix2, SecondDerivatives};
use crate::structure::reduced::ReducedModel;

/// The pieces of Eq. (11) at one (t, y) that its derivatives share.
struct Pieces {
    /// f(t) = V cos Ωt (V).
    voltage_v: f64,
    /// ∂f/∂Ω = −V t sin Ωt (V·s).
    voltage_drive: f64,
    /// D = 1 + k3 q².
    d: f64,
    /// a = −N/D (m/s²).
    acc: f64,
    /// ∂a/∂q, ∂a/∂q̇, ∂a/∂Ω.
    acc_q: f64,
    acc_v: f64,
    acc_drive: f64,
}

/// The pieces without ∂f/∂Ω: f, D, a, ∂a/∂q, ∂a/∂q̇ and N_f = ∂N/∂f.
struct JacobianPieces {
    voltage_v: f64,
    d: f64,
    acc: f64,
    acc_q: f64,
    acc_v: f64,
    n_f: f64,
}

impl ReducedModel {
    // ANCHOR: eq11_linearised
    /// Eq. (11) and its first derivatives: ∂a/∂q = −(N_q + a D_q)/D, ∂a/∂q̇ = −N_q̇/D,
    /// ∂a/∂Ω = −N_f (∂f/∂Ω)/D, with N_q = ω² + 2k1 f q + 3k2 q² + k3 q̇², N_q̇ = μ + 2k3 q q̇,
    /// N_f = k1 q² + k4, D_q = 2k3 q.
    fn pieces(&self, t: f64, y: &ModalState) -> Pieces {
        // One sincos: the same bits as sin and cos apart (the `libm` kernels are shared).
        let (sin, cos) = math::sin_cos(self.drive_rad_s * t);
        let j = self.jacobian_pieces_at(cos, y);
        let f_drive = -self.voltage_v * t * sin;
        Pieces {
            voltage_v: j.voltage_v,
            voltage_drive: f_drive,
            d: j.d,
            acc: j.acc,
            acc_q: j.acc_q,
            acc_v: j.acc_v,
            acc_drive: -j.n_f * f_drive / j.d,
        }
    }

    /// The pieces of [`Self::pieces`] that do not involve ∂f/∂Ω.
    fn jacobian_pieces(&self, t: f64, y: &ModalState) -> JacobianPieces {
        self.jacobian_pieces_at(math::cos(self.drive_rad_s * t), y)
    }

    /// [`Self::jacobian_pieces`] with cos Ωt given.
    fn jacobian_pieces_at(&self, cos_phase: f64, y: &ModalState) -> JacobianPieces {
        let c = &self.coefficients;
        let (q, v) = (y.q, y.q_dot);
        let w2 = c.omega_rad_s * c.omega_rad_s;
        let f = self.voltage_v * cos_phase;
        let d = 1.0 + c.k3 * q * q;
        let n = self.mu_per_s * v
            + w2 * q
            + c.k1 * f * q * q
            + c.k2 * q * q * q
            + c.k3 * q * v * v
            + c.k4 * f;
        let acc = -n / d;
        let n_q = w2 + 2.0 * c.k1 * f * q + 3.0 * c.k2 * q * q + c.k3 * v * v;
        let n_v = self.mu_per_s + 2.0 * c.k3 * q * v;
        let n_f = c.k1 * q * q + c.k4;
        let d_q = 2.0 * c.k3 * q;
        JacobianPieces {
            voltage_v: f,
            d,
            acc,
            acc_q: -(n_q + acc * d_q) / d,
            acc_v: -n_v / d,
            n_f,
        }
    }
    // ANCHOR_END: eq11_linearised
}

impl DriveFamily for ReducedModel {
    fn at_drive_rad_s(&self, drive_rad_s: f64) -> Self {
        Self {
            drive_rad_s,
            ..*self
        }
    }

    fn first_derivatives(&self, t: f64, y: &ModalState) -> FirstDerivatives {
        let p = self.pieces(t, y);
        FirstDerivatives {
            f_y: [[0.0, 1.0], [p.acc_q, p.acc_v]],
            f_drive: [0.0, p.acc_drive],
        }
    }

    /// Eq. (11) and its first derivatives from one evaluation of their pieces (one cosine
    /// and one sine per call instead of two cosines and a sine).
    fn rhs_and_first_derivatives(&self, t: f64, y: &ModalState) -> (ModalState, FirstDerivatives) {
        let p = self.pieces(t, y);
        let rates = ModalState {
            q: y.q_dot,
            q_dot: p.acc,
        };
        let first = FirstDerivatives {
            f_y: [[0.0, 1.0], [p.acc_q, p.acc_v]],
            f_drive: [0.0, p.acc_drive],
        };
        (rates, first)
    }

    /// Eq. (11) and ∂f/∂y without the sine that ∂f/∂Ω needs.
    fn rhs_and_jacobian(&self, t: f64, y: &ModalState) -> (ModalState, Matrix2) {
        let p = self.jacobian_pieces(t, y);
        let rates = ModalState {
            q: y.q_dot,
            q_dot: p.acc,
        };
        (rates, [[0.0, 1.0], [p.acc_q, p.acc_v]])
    }

    /// ∂²a/∂q² = −(N_qq + 2 a_q D_q + a D_qq)/D, ∂²a/∂q∂q̇ = −(N_qq̇ + a_q̇ D_q)/D,
    /// ∂²a/∂q̇² = −N_q̇q̇/D, ∂²a/∂q∂Ω = −(N_qf ∂f/∂Ω + a_Ω D_q)/D, ∂²a/∂q̇∂Ω = 0, with
    /// N_qq = 2k1 f + 6k2 q, N_qq̇ = 2k3 q̇, N_q̇q̇ = 2k3 q, N_qf = 2k1 q, D_qq = 2k3.
    fn second_derivatives(&self, t: f64, y: &ModalState) -> SecondDerivatives {
        let c = &self.coefficients;
        let (q, v) = (y.q, y.q_dot);
        let p = self.pieces(t, y);
        let d_q = 2.0 * c.k3 * q;
        let acc_qq =
            -(2.0 * c.k1 * p.voltage_v + 6.0 * c.k2 * q + 2.0 * p.acc_q * d_q + p.acc * 2.0 * c.k3)
                / p.d;
        let acc_qv = -(2.0 * c.k3 * v + p.acc_v * d_q) / p.d;
        let acc_vv = -(2.0 * c.k3 * q) / p.d;
        let acc_q_drive = -(2.0 * c.k1 * q * p.voltage_drive + p.acc_drive * d_q) / p.d;
        SecondDerivatives {
            f_yy: [[[0.0; 2]; 2], [[acc_qq, acc_qv], [acc_qv, acc_vv]]],
            f_y_drive: [[0.0, 0.0], [acc_q_drive, 0.0]],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::dopri5::System;
    use crate::structure::galerkin::GalerkinCoefficients;

    /// A model with every term of Eq. (11) of the size it has in the consistent
    /// configuration, and a large k1 so that its terms show.
    fn model() -> ReducedModel {
        ReducedModel {
            coefficients: GalerkinCoefficients {
                modal_mass_kg: 1.9e-5,
                modal_stiffness_n_m: 3.3,
                omega_rad_s: 418.0,
                k1: 4.0e3,
                k2: 1.5e8,
                k3: 1.2e3,
                k4: 0.25,
            },
            mu_per_s: 16.7,
            voltage_v: 120.0,
            drive_rad_s: 400.0,
        }
    }

    fn rhs(m: &ReducedModel, t: f64, y: ModalState) -> [f64; 2] {
        let mut dy = ModalState::default();
        m.rhs_into(t, &y, &mut dy);
        [dy.q, dy.q_dot]
    }

    /// The shared evaluation is Eq. (11)'s right-hand side and the first derivatives, bit for
    /// bit (the variational equations then take the steps of a plain integration).
    #[test]
    fn the_shared_evaluation_is_the_separate_ones() {
        let m = model();
        for (t, q, v) in [
            (0.0, 0.0, 0.0),
            (1.3e-3, 2.4e-2, -31.0),
            (7.7e-3, -1.1e-2, 5.5),
        ] {
            let y = ModalState { q, q_dot: v };
            let (dy, first) = m.rhs_and_first_derivatives(t, &y);
            assert_eq!([dy.q, dy.q_dot], rhs(&m, t, y));
            assert_eq!(first, m.first_derivatives(t, &y));
            assert_eq!(m.rhs_and_jacobian(t, &y), (dy, first.f_y));
        }
    }

    /// Central differences of the right-hand side and of the first derivatives agree with the
    /// analytic ones to the difference error (relative 1e-6 of each entry's scale).
    #[test]
    fn derivatives_match_central_differences() {
        let m = model();
        let (t, y) = (
            3.1e-3,
            ModalState {
                q: 2e-3,
                q_dot: -0.7,
            },
        );
        let first = m.first_derivatives(t, &y);
        let second = m.second_derivatives(t, &y);
        let steps = [1e-7, 1e-4];
        for (j, &h) in steps.iter().enumerate() {
            let shift = |s: f64| {
                let mut z = y;
                if j == 0 {
                    z.q += s;
                } else {
                    z.q_dot += s;
                }
                z
            };
            let (plus, minus) = (rhs(&m, t, shift(h)), rhs(&m, t, shift(-h)));
            let fd = (plus[1] - minus[1]) / (2.0 * h);
            let want = first.f_y[1][j];
            assert!(
                (fd - want).abs() <= 1e-6 * want.abs().max(1.0),
                "a_y{j}: {fd} vs {want}"
            );
            let (jp, jm) = (
                m.first_derivatives(t, &shift(h)),
                m.first_derivatives(t, &shift(-h)),
            );
            for l in 0..2 {
                let fd2 = (jp.f_y[1][l] - jm.f_y[1][l]) / (2.0 * h);
                let want2 = second.f_yy[1][l][j];
                assert!(
                    (fd2 - want2).abs() <= 1e-5 * want2.abs().max(1.0),
                    "a_y{l}y{j}: {fd2} vs {want2}"
                );
            }
        }
        let hw = 1e-4;
        let (mp, mm) = (m.at_drive_rad_s(400.0 + hw), m.at_drive_rad_s(400.0 - hw));
        let fd = (rhs(&mp, t, y)[1] - rhs(&mm, t, y)[1]) / (2.0 * hw);
        assert!((fd - first.f_drive[1]).abs() <= 1e-6 * first.f_drive[1].abs());
        let fd_q = (mp.first_derivatives(t, &y).f_y[1][0] - mm.first_derivatives(t, &y).f_y[1][0])
            / (2.0 * hw);
        assert!((fd_q - second.f_y_drive[1][0]).abs() <= 1e-5 * second.f_y_drive[1][0].abs());
        let fd_v = (mp.first_derivatives(t, &y).f_y[1][1] - mm.first_derivatives(t, &y).f_y[1][1])
            / (2.0 * hw);
        assert!(fd_v.abs() < 1e-9 && second.f_y_drive[1][1] == 0.0);
    }

    /// The acceleration of the linearisation is that of Eq. (11) itself, bit for bit.
    #[test]
    fn pieces_reproduce_eq11() {
        let m = model();
        let y = ModalState {
            q: 2e-3,
            q_dot: -0.7,
        };
        assert_eq!(m.pieces(1e-3, &y).acc, m.rhs(1e-3, y).q_dot);
    }
}
