//! The assembly of the N-mode equations of [`super`]: the mass, stiffness, cubic, inertia and
//! piezo coefficients by quadrature over the piecewise-uniform beam.

use crate::numerics::quadrature::Quadrature;
use crate::structure::galerkin::{GalerkinCoefficients, ShorteningIntegrals};
use crate::structure::multimode::basis::BasisFunction;
use crate::structure::options::PiezoQuadratic;
use crate::structure::section::SectionModel;

/// The coefficients of the N-mode equations (SI; tensors row-major in their indices).
#[derive(Debug, Clone, PartialEq)]
pub struct MultiModeCoefficients {
    pub mode_count: usize,
    /// The companion functions φₙ (φₙ(l) = 1).
    pub modes: Vec<BasisFunction>,
    /// Mₙₘ = ∫m φₙφₘ ds (kg), N × N.
    pub mass_kg: Vec<f64>,
    /// Kₙₘ = ∫EI φₙ''φₘ'' ds (N/m), N × N.
    pub stiffness_n_m: Vec<f64>,
    /// Cₙⱼₖₗ (N/m³), N⁴: the cubic stiffness force Gₙ = Σ Cₙⱼₖₗ qⱼqₖqₗ.
    pub cubic_stiffness_n_m3: Vec<f64>,
    /// Rₙₗⱼₖ (kg/m²), N⁴: the inertia force Σ Rₙₗⱼₖ qₗ (qⱼq̈ₖ + q̇ⱼq̇ₖ) (zero when the
    /// configuration drops the inertia nonlinearity).
    pub inertia_kg_m2: Vec<f64>,
    /// Pₙ = M_p Δφₙ' (N/V): the generalised piezo force per volt.
    pub piezo_force_n_v: Vec<f64>,
    /// Qₙⱼₖ = c M_p Δ(φₙ'φⱼ'φₖ') (N/(V·m²)), N³.
    pub piezo_quadratic_n_v_m2: Vec<f64>,
    /// Sⱼₖ = ∫₀ˡ φⱼ'φₖ' ds (1/m), N × N: the tip moves in by ½ Σ Sⱼₖ qⱼqₖ (Eq. 3).
    pub tip_shortening_per_m: Vec<f64>,
}

impl MultiModeCoefficients {
    pub(crate) fn i2(&self, a: usize, b: usize) -> usize {
        a * self.mode_count + b
    }
    pub(crate) fn i3(&self, a: usize, b: usize, c: usize) -> usize {
        self.i2(a, b) * self.mode_count + c
    }
    pub(crate) fn i4(&self, a: usize, b: usize, c: usize, d: usize) -> usize {
        self.i3(a, b, c) * self.mode_count + d
    }

    /// ωₙ = √(Kₙₙ/Mₙₙ) (rad/s), the Rayleigh quotient of mode n (0-based).
    pub fn omega_rad_s(&self, n: usize) -> f64 {
        (self.stiffness_n_m[self.i2(n, n)] / self.mass_kg[self.i2(n, n)]).sqrt()
    }

    /// Mode n alone (0-based), as the single-mode coefficients of Eq. (11): the diagonal
    /// terms divided by the modal mass. For n = 0 this is
    /// [`galerkin_coefficients`](crate::structure::galerkin::galerkin_coefficients) bit for bit.
    pub fn single_mode(&self, n: usize) -> GalerkinCoefficients {
        let mass = self.mass_kg[self.i2(n, n)];
        let stiffness = self.stiffness_n_m[self.i2(n, n)];
        GalerkinCoefficients {
            modal_mass_kg: mass,
            modal_stiffness_n_m: stiffness,
            omega_rad_s: (stiffness / mass).sqrt(),
            k1: -self.piezo_quadratic_n_v_m2[self.i3(n, n, n)] / mass,
            k2: self.cubic_stiffness_n_m3[self.i4(n, n, n, n)] / mass,
            k3: self.inertia_kg_m2[self.i4(n, n, n, n)] / mass,
            k4: -self.piezo_force_n_v[n] / mass,
        }
    }
}

/// The quadrature over the beam of [`galerkin_coefficients`]: 6 panels of 12 Gauss points
/// per uniform segment (the same rule, so the single-mode sums are the same numbers).
///
/// [`galerkin_coefficients`]: crate::structure::galerkin::galerkin_coefficients
fn beam_rule(sections: &SectionModel) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for g in &sections.segments {
        let q = Quadrature::composite(g.start_m, g.end_m, 6, 12);
        out.extend(q.nodes.into_iter().zip(q.weights));
    }
    out
}

/// Iⱼₖ(s) = ∫₀ˢ φⱼ'φₖ' ds (1/m) for every pair, N × N, with `panels` panels of 12 points per
/// segment (the tip's, as the single-mode model's `tip_shortening_per_m2` is computed).
fn shortening_integrals(
    modes: &[BasisFunction],
    sections: &SectionModel,
    s: f64,
    panels: usize,
) -> Vec<f64> {
    let n = modes.len();
    let mut total = vec![0.0; n * n];
    for g in &sections.segments {
        if g.start_m >= s {
            break;
        }
        let q = Quadrature::composite(g.start_m, g.end_m.min(s), panels, 12);
        let slopes: Vec<Vec<f64>> = modes
            .iter()
            .map(|m| q.nodes.iter().map(|&x| m.slope(x)).collect())
            .collect();
        for j in 0..n {
            for k in 0..n {
                total[j * n + k] += q
                    .weights
                    .iter()
                    .zip(slopes[j].iter().zip(&slopes[k]))
                    .map(|(w, (a, b))| w * (a * b))
                    .sum::<f64>();
            }
        }
    }
    total
}

// ANCHOR: multimode_coefficients
/// The N-mode coefficients of the equations in the module documentation, by quadrature over
/// the piecewise-uniform beam, for the given companion functions (exact modes or a
/// [`BasisFunction`] of [`super::basis`], normalised φₙ(l) = 1).
pub fn multimode_coefficients<F: Clone + Into<BasisFunction>>(
    sections: &SectionModel,
    functions: &[F],
    inertia_nonlinearity: bool,
    piezo_quadratic: PiezoQuadratic,
) -> MultiModeCoefficients {
    let modes: Vec<BasisFunction> = functions.iter().cloned().map(Into::into).collect();
    let modes = modes.as_slice();
    let n = modes.len();
    let (n2, n3, n4) = (n * n, n * n * n, n * n * n * n);
    let mut mass = vec![0.0; n2];
    let mut stiffness = vec![0.0; n2];
    let mut cubic = vec![0.0; n4];
    let mut inertia = vec![0.0; n4];
    let running = inertia_nonlinearity
        .then(|| ShorteningIntegrals::new(sections, n, |j, x| modes[j].slope(x)));
    for (s, w) in beam_rule(sections) {
        let v: Vec<_> = modes.iter().map(|m| m.at(s)).collect();
        let m = sections.mass_per_length(s);
        let ei = sections.bending_stiffness(s);
        for i in 0..n {
            for j in 0..n {
                mass[i * n + j] += w * m * v[i].phi * v[j].phi;
                stiffness[i * n + j] += w * ei * v[i].phi_ss * v[j].phi_ss;
            }
        }
        // δ of ½∫EI v''²v'²: both products pair a slope with a curvature, so that for one
        // mode each is (φ'φ'')² and the sum is the single-mode 2(φ'φ'')² exactly.
        for a in 0..n {
            for b in 0..n {
                for c in 0..n {
                    for d in 0..n {
                        let t1 = (v[a].phi_ss * v[c].phi_s) * (v[b].phi_ss * v[d].phi_s);
                        let t2 = (v[a].phi_s * v[c].phi_ss) * (v[b].phi_s * v[d].phi_ss);
                        cubic[((a * n + b) * n + c) * n + d] += w * 2.0 * ei * (0.5 * (t1 + t2));
                    }
                }
            }
        }
        // ∫m ü ∂u/∂qₙ with u = −½ Σ Iⱼₖ qⱼqₖ.
        if let Some(running) = &running {
            let i_s = running.at(s);
            for a in 0..n2 {
                for b in 0..n2 {
                    inertia[a * n2 + b] += w * m * (i_s[a] * i_s[b]);
                }
            }
        }
    }
    let slope1: Vec<f64> = modes
        .iter()
        .map(|m| m.slope(sections.patch_start_m))
        .collect();
    let slope2: Vec<f64> = modes
        .iter()
        .map(|m| m.slope(sections.patch_end_m))
        .collect();
    let mp = sections.piezo_moment_per_volt;
    let quadratic_factor = match piezo_quadratic {
        PiezoQuadratic::Derived => 0.5,
        PiezoQuadratic::AsPrintedEq8 => -1.0 / 6.0,
        PiezoQuadratic::Off => 0.0,
    };
    let force = (0..n).map(|a| mp * (slope2[a] - slope1[a])).collect();
    let mut quadratic = vec![0.0; n3];
    for a in 0..n {
        for b in 0..n {
            for c in 0..n {
                let cube2 = slope2[a] * slope2[b] * slope2[c];
                let cube1 = slope1[a] * slope1[b] * slope1[c];
                quadratic[(a * n + b) * n + c] = mp * quadratic_factor * (cube2 - cube1);
            }
        }
    }
    MultiModeCoefficients {
        mode_count: n,
        modes: modes.to_vec(),
        mass_kg: mass,
        stiffness_n_m: stiffness,
        cubic_stiffness_n_m3: cubic,
        inertia_kg_m2: inertia,
        piezo_force_n_v: force,
        piezo_quadratic_n_v_m2: quadratic,
        tip_shortening_per_m: shortening_integrals(modes, sections, sections.length_m, 4),
    }
}
// ANCHOR_END: multimode_coefficients
