//! The linear forced response of the exact wing in closed form: the chain's equations
//! linearised about the straight wing, solved for the harmonic forcing (the small-amplitude
//! reference of the tests and the start of the calibration's predictions).

use crate::error::Result;
use crate::numerics::linalg::lu_solve;
use crate::numerics::math;
use crate::structure::exact::dynamics::ForcedChain;
use crate::structure::exact::response::ExactWing;

/// The linear forced response of the chain in closed form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearTipResponse {
    /// Complex amplitude of y_tip: y_tip(t) = re cos Ωt − im sin Ωt (m).
    pub re_m: f64,
    pub im_m: f64,
}

impl LinearTipResponse {
    pub fn amplitude_m(&self) -> f64 {
        math::hypot(self.re_m, self.im_m)
    }
}

impl ExactWing {
    // ANCHOR: chain_linear
    /// The linear forced response of the link angles in closed form:
    /// (K − Ω²G + iΩαK) X = Γ V (w_k − w_{k+1}), θ(t) = Re(X e^{iΩt}); returns (Re X, Im X).
    pub fn linear_angles(&self, voltage_v: f64, drive_rad_s: f64) -> Result<(Vec<f64>, Vec<f64>)> {
        self.forced(voltage_v, drive_rad_s).linear_angles()
    }

    /// The linear forced response of the tip in closed form, y_tip = Σ hᵢ Xᵢ (the small-angle
    /// tip of [`Self::linear_angles`]), as y_tip(t) = Re(Y e^{iΩt}).
    pub fn linear_tip_response(
        &self,
        voltage_v: f64,
        drive_rad_s: f64,
    ) -> Result<LinearTipResponse> {
        let (re, im) = self.linear_angles(voltage_v, drive_rad_s)?;
        let h = &self.chain.link_length_m;
        Ok(LinearTipResponse {
            re_m: h.iter().zip(&re).map(|(a, b)| a * b).sum(),
            im_m: h.iter().zip(&im).map(|(a, b)| a * b).sum(),
        })
    }

    /// The state (θ, θ̇) at a cycle boundary of the linear forced response: θ(0) = Re X,
    /// θ̇(0) = −Ω Im X. A start for Newton shooting near the linear regime.
    pub fn linear_orbit_state(&self, voltage_v: f64, drive_rad_s: f64) -> Result<Vec<f64>> {
        self.forced(voltage_v, drive_rad_s).linear_orbit_state()
    }
}

impl ForcedChain<'_> {
    /// [`ExactWing::linear_angles`] of this chain, voltage and drive: the real form
    /// [[A, −B], [B, A]] [Re X; Im X] = [b; 0] with A = K − Ω²G, B = ΩαK, b = Γ V (w_k − w_{k+1}),
    /// solved densely (2M unknowns).
    pub fn linear_angles(&self) -> Result<(Vec<f64>, Vec<f64>)> {
        let m = self.chain.links();
        let k = self.chain.stiffness_matrix();
        let g = self.chain.coupling_matrix();
        let (w, n) = (self.drive_rad_s, 2 * m);
        let mut a = vec![0.0; n * n];
        for i in 0..m {
            for j in 0..m {
                let re = k[i * m + j] - w * w * g[i * m + j];
                let im = w * self.stiffness_damping_s * k[i * m + j];
                a[i * n + j] = re;
                a[i * n + m + j] = -im;
                a[(m + i) * n + j] = im;
                a[(m + i) * n + m + j] = re;
            }
        }
        let mut b = vec![0.0; n];
        for (bi, tau) in b.iter_mut().zip(&self.chain.piezo_torque_per_volt) {
            *bi = self.voltage_v * tau;
        }
        let mut x = lu_solve(&a, n, &b)?;
        let imaginary = x.split_off(m);
        Ok((x, imaginary))
    }

    /// [`ExactWing::linear_orbit_state`] of this chain, voltage and drive: θ(0) = Re X,
    /// θ̇(0) = −Ω Im X.
    pub fn linear_orbit_state(&self) -> Result<Vec<f64>> {
        let (re, im) = self.linear_angles()?;
        let rates = im.into_iter().map(|x| -self.drive_rad_s * x);
        Ok(re.into_iter().chain(rates).collect())
    }
}
// ANCHOR_END: chain_linear
