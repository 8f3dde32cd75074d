//! One section of DeLaurier 1993: its geometry and motion, the flow at the section and the
//! forces, paper Eqs. (15)-(23).

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::numerics::math;

use super::constants::*;
use super::keys::*;
use super::theodorsen::*;

/// Fraction of the attached-flow apparent-mass force kept in separated flow
/// (DeLaurier 1993, separated-flow normal force: "half the apparent mass").
pub const SEPARATED_APPARENT_MASS_FRACTION: f64 = 0.5;

/// Geometry of a section for the finite-wing corrections.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SectionGeometry {
    /// Chord c, m.
    pub chord_m: f64,
    /// Aspect ratio AR used by the Jones/Scherer finite-wing corrections
    /// (dimensionless). DeLaurier uses the whole wing's AR = b²/S; the caller
    /// decides which to pass.
    pub aspect_ratio: f64,
}

/// Instantaneous motion of a section (DeLaurier's plunge + pitch kinematics).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SectionMotion {
    /// Plunge velocity ḣ normal to the flapping axis, m/s.
    pub h_dot_m_s: f64,
    /// Plunge acceleration ḧ, m/s².
    pub h_ddot_m_s2: f64,
    /// Chord pitch angle θ relative to U (including θ̄ = θ̄_a + θ̄_w), rad.
    pub theta_rad: f64,
    /// Pitch rate θ̇, rad/s.
    pub theta_dot_rad_s: f64,
    /// Pitch acceleration θ̈, rad/s².
    pub theta_ddot_rad_s2: f64,
    /// Pitch of the flapping axis relative to U, θ̄_a, rad.
    pub theta_a_rad: f64,
}

impl SectionMotion {
    /// A section that does not move: θ = θ̄_a + θ̄_w held fixed, no plunge.
    pub fn steady(theta_a_rad: f64, chord_pitch_rad: f64) -> Self {
        Self {
            h_dot_m_s: 0.0,
            h_ddot_m_s2: 0.0,
            theta_rad: theta_a_rad + chord_pitch_rad,
            theta_dot_rad_s: 0.0,
            theta_ddot_rad_s2: 0.0,
            theta_a_rad,
        }
    }

    fn check_finite(&self) -> Result<()> {
        let fields = [
            ("h_dot_m_s", self.h_dot_m_s),
            ("h_ddot_m_s2", self.h_ddot_m_s2),
            ("theta_rad", self.theta_rad),
            ("theta_dot_rad_s", self.theta_dot_rad_s),
            ("theta_ddot_rad_s2", self.theta_ddot_rad_s2),
            ("theta_a_rad", self.theta_a_rad),
        ];
        for (field, value) in fields {
            if !value.is_finite() {
                return Err(Error::NonFinite {
                    what: format!("section motion {field} = {value}"),
                });
            }
        }
        Ok(())
    }
}

/// Everything DeLaurier's section model produces at one instant. Forces are
/// per unit span, N/m. In separated flow the chordwise components are zero.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SectionForces {
    /// Reduced frequency k = cω/(2U), dimensionless.
    pub reduced_frequency: f64,
    /// Modified Theodorsen F′(k), dimensionless.
    pub theodorsen_f_prime: f64,
    /// Modified Theodorsen G′(k), dimensionless.
    pub theodorsen_g_prime: f64,
    /// Relative angle of attack at the ¾-chord due to the motion, α, rad
    /// (DeLaurier 1993): α = [ḣ cos(θ − θ̄_a) + ¾cθ̇ + U(θ − θ̄)]/U.
    pub alpha_rad: f64,
    /// Its rate α̇, rad/s (exact time derivative of the α expression).
    pub alpha_dot_rad_s: f64,
    /// Mean downwash ratio w0/U = 2(α0 + θ̄)/(2 + AR), dimensionless.
    pub downwash_ratio: f64,
    /// Flow's relative angle at ¾-chord α′, rad (DeLaurier 1993):
    /// α′ = AR/(2+AR) [F′α + (c/2U)(G′/k) α̇] − w0/U.
    pub alpha_prime_rad: f64,
    /// Attached-flow normal force coefficient C_n = 2π(α′ + α0 + θ̄).
    pub normal_force_coefficient: f64,
    /// Relative flow speed at the ¼-chord V, m/s.
    pub quarter_chord_speed_m_s: f64,
    /// Chordwise (tangential) flow speed V_x = U cos θ − ḣ sin(θ − θ̄_a), m/s.
    pub tangential_speed_m_s: f64,
    /// Mid-chord normal-velocity rate v̇₂ = U α̇ − ¼ c θ̈, m/s².
    pub midchord_normal_accel_m_s2: f64,
    /// DeLaurier's stall-criterion angle α′ + θ̄ − ¾ c θ̇/U, rad.
    pub stall_criterion_rad: f64,
    /// The criterion lies outside [(α_stall)_min, (α_stall)_max].
    pub stall_criterion_exceeded: bool,
    /// The separated-flow formulas were used (criterion exceeded *and*
    /// [`AeroConstants::separated_flow`] on).
    pub separated: bool,
    /// Circulatory normal force dN_c, N/m (paper Eq. 15; separated: cross-flow).
    pub dn_c_n_per_m: f64,
    /// Apparent-mass normal force dN_a, N/m (paper Eq. 16; halved if separated).
    pub dn_a_n_per_m: f64,
    /// Total normal force dN = dN_c + dN_a, N/m (paper Eq. 17).
    pub dn_n_per_m: f64,
    /// Leading-edge suction dT_s, N/m (paper Eq. 18).
    pub dt_s_n_per_m: f64,
    /// Camber drag dD_camber, N/m (paper Eq. 19).
    pub dd_camber_n_per_m: f64,
    /// Friction drag dD_f, N/m (paper Eq. 20).
    pub dd_f_n_per_m: f64,
    /// Chordwise force dF_X = dT_s − dD_camber − dD_f, N/m (paper Eq. 21).
    pub df_x_n_per_m: f64,
    /// Section lift dL = dN cos θ + dF_X sin θ, N/m (paper Eq. 22).
    pub dl_n_per_m: f64,
    /// Section thrust dT = dF_X cos θ − dN sin θ, N/m (paper Eq. 23).
    pub dt_n_per_m: f64,
}

/// Check the constants, U, ω, chord and AR of a section model.
fn validate_flow(
    constants: &AeroConstants,
    section: &SectionGeometry,
    free_stream_m_s: f64,
    omega_rad_s: f64,
) -> Result<()> {
    constants.validate()?;
    if !(free_stream_m_s.is_finite() && free_stream_m_s > 0.0) {
        return Err(Error::invalid(
            KEY_FREE_STREAM,
            free_stream_m_s,
            "must be finite and > 0",
        ));
    }
    if !(omega_rad_s.is_finite() && omega_rad_s >= 0.0) {
        return Err(Error::invalid(
            KEY_FREQUENCY,
            omega_rad_s,
            "must be finite and >= 0",
        ));
    }
    if !(section.chord_m.is_finite() && section.chord_m > 0.0) {
        return Err(Error::invalid(
            KEY_CHORD,
            section.chord_m,
            "must be finite and > 0",
        ));
    }
    if !(section.aspect_ratio.is_finite() && section.aspect_ratio > 0.0) {
        return Err(Error::invalid(
            KEY_ASPECT_RATIO,
            section.aspect_ratio,
            "must be finite and > 0",
        ));
    }
    Ok(())
}

/// DeLaurier (1993) instantaneous section forces per unit span.
///
/// Attached flow (criterion inside the stall limits, or
/// `separated_flow == false`), with q = θ − θ̄_a, θ̄ = θ̄_a + θ̄_w,
/// ρ air density, all per unit span:
///
/// * α = [ḣ cos q + ¾cθ̇ + U(θ − θ̄)]/U, α̇ its exact derivative
///   [ḧ cos q − ḣ θ̇ sin q + ¾cθ̈ + Uθ̇]/U;
/// * k = cω/(2U); F′, G′ from [`modified_theodorsen`];
/// * w0/U = 2(α0 + θ̄)/(2 + AR);
/// * α′ = AR/(2+AR)·[F′α + (c/2U)(G′/k)α̇] − w0/U;
/// * C_n = 2π(α′ + α0 + θ̄);
/// * V = √{(U cos θ − ḣ sin q)² + (U(α′ + θ̄) − ½cθ̇)²}   (¼-chord speed);
/// * dN_c = ½ρUV·C_n·c                                    (paper Eq. 15);
/// * v̇₂ = Uα̇ − ¼cθ̈,  dN_a = ρπc²/4·v̇₂                  (paper Eq. 16);
/// * dT_s = η_s·2π(α′ + θ̄ − cθ̇/(4U))²·½ρUV·c            (paper Eq. 18);
/// * dD_camber = −2πα0(α′ + θ̄)·½ρUV·c                    (paper Eq. 19);
/// * V_x = U cos θ − ḣ sin q,  dD_f = (C_d)_f·½ρV_x²·c   (paper Eq. 20);
/// * dF_X = dT_s − dD_camber − dD_f                      (paper Eq. 21).
///
/// Paper Eq. (18) writes θ̄_a where DeLaurier (and every restatement) has
/// θ̄ = θ̄_a + θ̄_w; they coincide for the paper's θ̄_w = 0. We follow
/// DeLaurier.
///
/// Stall criterion (DeLaurier 1993): the flow is attached while
/// (α_stall)_min ≤ α′ + θ̄ − ¾cθ̇/U ≤ (α_stall)_max (pointwise in time, no
/// hysteresis or dynamic-stall delay). Some restatements test only the upper
/// limit; we test both (set a very negative minimum to disable the lower one).
///
/// Separated flow (criterion violated and `separated_flow == true`):
/// V_n = ḣ cos q + ½cθ̇ + U sin θ, V̂ = √(V_x² + V_n²),
/// dN_c = (C_d)_cf·½ρV̂V_n·c, dN_a = ½ × attached dN_a, dF_X = 0.
///
/// Finally dN = dN_c + dN_a (paper Eq. 17), dL = dN cos θ + dF_X sin θ and
/// dT = dF_X cos θ − dN sin θ (paper Eqs. 22–23).
pub fn section_forces(
    constants: &AeroConstants,
    section: &SectionGeometry,
    free_stream_m_s: f64,
    omega_rad_s: f64,
    motion: &SectionMotion,
) -> Result<SectionForces> {
    SectionFlow::new(constants, section, free_stream_m_s, omega_rad_s)?.forces(motion)
}
// ANCHOR: section_forces

/// One section in one flow: the constants, the geometry, U and ω validated, and everything
/// that does not depend on the motion computed once (reduced frequency, Theodorsen function,
/// the skin-friction coefficient), so that a cycle average evaluates only the motion.
#[derive(Debug, Clone)]
pub struct SectionFlow {
    constants: AeroConstants,
    chord_m: f64,
    aspect_ratio: f64,
    u: f64,
    reduced_frequency: f64,
    theodorsen: ModifiedTheodorsen,
    friction_coefficient: f64,
    /// (θ, θ̄_a) → (sin q, cos q, sin θ, cos θ) for a pitch that does not change over the
    /// cycle (the paper's wing does not pitch), so the cycle average skips the trigonometry.
    fixed_pitch: Option<((f64, f64), [f64; 4])>,
}

impl SectionFlow {
    /// Validate and precompute.
    pub fn new(
        constants: &AeroConstants,
        section: &SectionGeometry,
        free_stream_m_s: f64,
        omega_rad_s: f64,
    ) -> Result<Self> {
        validate_flow(constants, section, free_stream_m_s, omega_rad_s)?;
        let (c, u) = (section.chord_m, free_stream_m_s);
        let k = c * omega_rad_s / (2.0 * u);
        let reynolds = u * c / constants.air_kinematic_viscosity_m2_s;
        let friction = constants.skin_friction.coefficient(reynolds)?;
        Ok(Self {
            constants: constants.clone(),
            chord_m: c,
            aspect_ratio: section.aspect_ratio,
            u,
            reduced_frequency: k,
            theodorsen: modified_theodorsen(k, section.aspect_ratio)?,
            friction_coefficient: friction,
            fixed_pitch: None,
        })
    }

    /// The same flow for motions whose pitch is always θ with flapping-axis pitch θ̄_a.
    pub fn with_fixed_pitch(mut self, theta_rad: f64, theta_a_rad: f64) -> Self {
        let (sin_q, cos_q) = math::sin_cos(theta_rad - theta_a_rad);
        let (sin_t, cos_t) = math::sin_cos(theta_rad);
        self.fixed_pitch = Some(((theta_rad, theta_a_rad), [sin_q, cos_q, sin_t, cos_t]));
        self
    }

    /// The section forces for one instant of the motion (see [`section_forces`]). Always
    /// inlined: a cycle average reads five of its fields, and the rest are then not computed.
    #[inline(always)]
    pub fn forces(&self, m: &SectionMotion) -> Result<SectionForces> {
        m.check_finite()?;
        let constants = &self.constants;
        let rho = constants.air_density_kg_m3;
        let c = self.chord_m;
        let ar = self.aspect_ratio;
        let u = self.u;
        let alpha0 = constants.camber_zero_lift_angle_rad;
        let theta_bar = m.theta_a_rad + constants.chord_pitch_rad;
        let theta = m.theta_rad;
        let [sin_q, cos_q, sin_t, cos_t] = match self.fixed_pitch {
            Some((pitch, trig)) if pitch == (theta, m.theta_a_rad) => trig,
            _ => {
                let (sin_q, cos_q) = math::sin_cos(theta - m.theta_a_rad);
                let (sin_t, cos_t) = math::sin_cos(theta);
                [sin_q, cos_q, sin_t, cos_t]
            }
        };

        let k = self.reduced_frequency;
        let th = self.theodorsen;
        let alpha =
            (m.h_dot_m_s * cos_q + 0.75 * c * m.theta_dot_rad_s + u * (theta - theta_bar)) / u;
        let alpha_dot = (m.h_ddot_m_s2 * cos_q - m.h_dot_m_s * m.theta_dot_rad_s * sin_q
            + 0.75 * c * m.theta_ddot_rad_s2
            + u * m.theta_dot_rad_s)
            / u;
        let jones = ar / (2.0 + ar);
        let downwash = 2.0 * (alpha0 + theta_bar) / (2.0 + ar);
        let alpha_prime =
            jones * (th.f_prime * alpha + c / (2.0 * u) * th.g_prime_over_k * alpha_dot) - downwash;
        let cn = 2.0 * PI * (alpha_prime + alpha0 + theta_bar);

        let v_x = u * cos_t - m.h_dot_m_s * sin_q;
        let v_y = u * (alpha_prime + theta_bar) - 0.5 * c * m.theta_dot_rad_s;
        let v = (v_x * v_x + v_y * v_y).sqrt();
        let v2_dot = u * alpha_dot - 0.25 * c * m.theta_ddot_rad_s2;
        let dn_a_attached = rho * PI * c * c / 4.0 * v2_dot;

        let criterion = alpha_prime + theta_bar - 0.75 * c * m.theta_dot_rad_s / u;
        let exceeded =
            criterion < constants.stall_angle_min_rad || criterion > constants.stall_angle_max_rad;
        let separated = exceeded && constants.separated_flow;

        let (dn_c, dn_a, dt_s, dd_camber, dd_f) = if separated {
            let v_n = m.h_dot_m_s * cos_q + 0.5 * c * m.theta_dot_rad_s + u * sin_t;
            let v_hat = (v_x * v_x + v_n * v_n).sqrt();
            let dn_c = constants.crossflow_drag_coefficient * 0.5 * rho * v_hat * v_n * c;
            (
                dn_c,
                SEPARATED_APPARENT_MASS_FRACTION * dn_a_attached,
                0.0,
                0.0,
                0.0,
            )
        } else {
            let q_uv = 0.5 * rho * u * v;
            let dn_c = q_uv * cn * c;
            let suction_angle = alpha_prime + theta_bar - c * m.theta_dot_rad_s / (4.0 * u);
            let dt_s = constants.leading_edge_suction_efficiency
                * 2.0
                * PI
                * suction_angle.powi(2)
                * q_uv
                * c;
            let dd_camber = -2.0 * PI * alpha0 * (alpha_prime + theta_bar) * q_uv * c;
            let cdf = self.friction_coefficient;
            let dd_f = cdf * 0.5 * rho * v_x * v_x * c;
            (dn_c, dn_a_attached, dt_s, dd_camber, dd_f)
        };
        let dn = dn_c + dn_a;
        let df_x = dt_s - dd_camber - dd_f;
        let dl = dn * cos_t + df_x * sin_t;
        let dt = df_x * cos_t - dn * sin_t;

        let out = SectionForces {
            reduced_frequency: k,
            theodorsen_f_prime: th.f_prime,
            theodorsen_g_prime: th.g_prime,
            alpha_rad: alpha,
            alpha_dot_rad_s: alpha_dot,
            downwash_ratio: downwash,
            alpha_prime_rad: alpha_prime,
            normal_force_coefficient: cn,
            quarter_chord_speed_m_s: v,
            tangential_speed_m_s: v_x,
            midchord_normal_accel_m_s2: v2_dot,
            stall_criterion_rad: criterion,
            stall_criterion_exceeded: exceeded,
            separated,
            dn_c_n_per_m: dn_c,
            dn_a_n_per_m: dn_a,
            dn_n_per_m: dn,
            dt_s_n_per_m: dt_s,
            dd_camber_n_per_m: dd_camber,
            dd_f_n_per_m: dd_f,
            df_x_n_per_m: df_x,
            dl_n_per_m: dl,
            dt_n_per_m: dt,
        };
        if !(dl.is_finite() && dt.is_finite() && dn.is_finite() && df_x.is_finite()) {
            return Err(Error::NonFinite {
                what: format!("section forces (dL = {dl}, dT = {dt})"),
            });
        }
        Ok(out)
    }
}
// ANCHOR_END: section_forces
