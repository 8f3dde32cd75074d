//! Single-mode Galerkin reduction of Eq. (8) to Eq. (11):
//!
//! q̈ + μ q̇ + ω² q + k1 f(t) q² + k2 q³ + k3 (q² q̈ + q q̇²) + k4 f(t) = 0   (ε = 1)
//!
//! with v(s,t) = φ(s) q(t), φ(l) = 1 (so q is the tip deflection, m) and f(t) the voltage (V).
//! Every coefficient is a quadrature over the piecewise-uniform beam; nothing is typed in.
//!
//! The reduction follows from the energies of the inextensible Euler–Bernoulli beam
//! (assumptions 1–5; rotary inertia J neglected, as assumption 2 says):
//! - curvature of the inextensible beam κ = ψ' with ψ = asin v', so κ² ≈ v''² (1 + v'²) and
//!   V = ½∫EI κ² gives the cubic stiffness k2;
//! - the inextensibility condition Eq. (3), u = −½∫₀ˢ v'², makes the axial kinetic energy
//!   ½∫m u̇² quartic, giving the inertia nonlinearity k3 (the double integral in Eq. 8);
//! - the piezo moment M_p(t) on [l1, l2] does work M_p [ψ(l2) − ψ(l1)], giving k4 (linear)
//!   and k1 (quadratic, from ψ ≈ v' + v'³/6).

use crate::numerics::quadrature::{Quadrature, RunningIntegral};
use crate::structure::modes::ModeShape;
use crate::structure::options::PiezoQuadratic;
use crate::structure::section::SectionModel;
use serde::Serialize;

/// Coefficients of Eq. (11) for the first mode, SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GalerkinCoefficients {
    /// Modal mass ∫ m φ² ds (kg).
    pub modal_mass_kg: f64,
    /// Modal stiffness ∫ EI φ''² ds (N/m).
    pub modal_stiffness_n_m: f64,
    /// ω_n = √(K/M), rad/s (the Rayleigh quotient of φ).
    pub omega_rad_s: f64,
    /// k1: quadratic piezo term, 1/(V·m·s²).
    pub k1: f64,
    /// k2: cubic geometric stiffness, 1/(m²·s²).
    pub k2: f64,
    /// k3: inertia nonlinearity, 1/m².
    pub k3: f64,
    /// k4: forcing per volt, m/(V·s²) (negative when the moment pushes q positive).
    pub k4: f64,
}

impl GalerkinCoefficients {
    /// First natural frequency in Hz.
    pub fn frequency_hz(&self) -> f64 {
        self.omega_rad_s / (2.0 * std::f64::consts::PI)
    }
}

/// Quadrature rule over the beam that respects the segment breaks.
fn rule(sections: &SectionModel) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for g in &sections.segments {
        let q = Quadrature::composite(g.start_m, g.end_m, 6, 12);
        out.extend(q.nodes.into_iter().zip(q.weights));
    }
    out
}

/// Iⱼₖ(s) = ∫₀ˢ φⱼ'φₖ' ds' (1/m) for every pair of N functions at any s, the shortening
/// integrals of Eq. (3) (for one mode, ∫₀ˢ φ'²): over each segment the running integral of
/// the product's Chebyshev interpolant ([`RunningIntegral`], [`SHORTENING_POINTS`] values per
/// segment, converged to rounding: `the_shortening_integral_is_converged`), the whole
/// segments below s added. The single mode and the N-mode assembly share it, so one mode
/// gives the single-mode numbers bit for bit.
pub(crate) struct ShorteningIntegrals {
    /// Per segment: its start and end (m), the N × N running integrals and their values over
    /// the whole segment.
    segments: Vec<(f64, f64, Vec<RunningIntegral>, Vec<f64>)>,
    n: usize,
}

/// Chebyshev points per segment of the shortening integral: φ' is a sum of circular and
/// hyperbolic functions of βs with βl below 2 on the first mode, whose interpolant converges
/// to rounding well before 32 points.
const SHORTENING_POINTS: usize = 32;

impl ShorteningIntegrals {
    /// The integrals of the n functions whose slope φⱼ'(s) (1/m) is `slope(j, s)`.
    pub(crate) fn new(
        sections: &SectionModel,
        n: usize,
        slope: impl Fn(usize, f64) -> f64,
    ) -> Self {
        let segments = sections
            .segments
            .iter()
            .map(|g| {
                let nodes = RunningIntegral::nodes(g.start_m, g.end_m, SHORTENING_POINTS);
                let slopes: Vec<Vec<f64>> = (0..n)
                    .map(|j| nodes.iter().map(|&x| slope(j, x)).collect())
                    .collect();
                let running: Vec<RunningIntegral> = (0..n * n)
                    .map(|jk| {
                        let (a, b) = (&slopes[jk / n], &slopes[jk % n]);
                        let values: Vec<f64> = a.iter().zip(b).map(|(x, y)| x * y).collect();
                        RunningIntegral::from_values(g.start_m, g.end_m, &values)
                    })
                    .collect();
                let whole = running.iter().map(|r| r.at(g.end_m)).collect();
                (g.start_m, g.end_m, running, whole)
            })
            .collect();
        Self { segments, n }
    }

    /// Iⱼₖ(s), row-major N × N.
    pub(crate) fn at(&self, s: f64) -> Vec<f64> {
        let mut total = vec![0.0; self.n * self.n];
        for (start, end, running, whole) in &self.segments {
            if *start >= s {
                break;
            }
            for (t, (r, w)) in total.iter_mut().zip(running.iter().zip(whole)) {
                *t += if *end <= s { *w } else { r.at(s) };
            }
        }
        total
    }
}

// ANCHOR: galerkin
/// Eq. (11) coefficients by quadrature of the first-mode companion function.
/// `inertia_nonlinearity = false` drops k3 (Eq. 13 as printed has none).
pub fn galerkin_coefficients(
    sections: &SectionModel,
    mode: &ModeShape,
    inertia_nonlinearity: bool,
    piezo_quadratic: PiezoQuadratic,
) -> GalerkinCoefficients {
    let nodes = rule(sections);
    let shortening = ShorteningIntegrals::new(sections, 1, |_, x| mode.slope(x));
    let (mut mass, mut stiffness, mut cubic, mut inertia) = (0.0, 0.0, 0.0, 0.0);
    for &(s, w) in &nodes {
        let v = mode.at(s);
        let m = sections.mass_per_length(s);
        let ei = sections.bending_stiffness(s);
        mass += w * m * v.phi * v.phi;
        stiffness += w * ei * v.phi_ss * v.phi_ss;
        // δ of ½∫EI v''²(1 + v'²) → 2∫EI φ'² φ''² q³.
        cubic += w * 2.0 * ei * (v.phi_s * v.phi_ss).powi(2);
        // ½∫m u̇², u = −½ q² ∫₀ˢφ'² → ∫m (∫₀ˢφ'²)² (q²q̈ + qq̇²).
        if inertia_nonlinearity {
            inertia += w * m * shortening.at(s)[0].powi(2);
        }
    }
    let slope1 = mode.slope(sections.patch_start_m);
    let slope2 = mode.slope(sections.patch_end_m);
    let mp = sections.piezo_moment_per_volt;
    let quadratic_factor = match piezo_quadratic {
        PiezoQuadratic::Derived => 0.5,
        PiezoQuadratic::AsPrintedEq8 => -1.0 / 6.0,
        PiezoQuadratic::Off => 0.0,
    };
    GalerkinCoefficients {
        modal_mass_kg: mass,
        modal_stiffness_n_m: stiffness,
        omega_rad_s: (stiffness / mass).sqrt(),
        k1: -mp * quadratic_factor * (slope2.powi(3) - slope1.powi(3)) / mass,
        k2: cubic / mass,
        k3: inertia / mass,
        k4: -mp * (slope2 - slope1) / mass,
    }
}
// ANCHOR_END: galerkin

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::fixtures::consistent_model;

    /// The running integral of φ'² equals composite Gauss–Legendre on [start, s] (2 panels of
    /// 12 points, converged for these smooth integrands) to 1e-14 of the whole, at every node
    /// of the Galerkin rule, on the stepped beam of `consistent`.
    #[test]
    fn the_shortening_integral_is_converged() {
        let model = consistent_model();
        let (sections, mode) = (&model.sections, &model.mode);
        let running = ShorteningIntegrals::new(sections, 1, |_, x| mode.slope(x));
        let gauss = |a: f64, b: f64| {
            Quadrature::composite(a, b, 2, 12).integrate(|x| mode.slope(x).powi(2))
        };
        let total = gauss(0.0, model.length_m);
        for (s, _) in rule(sections) {
            let mut reference = 0.0;
            for g in &sections.segments {
                if g.start_m < s {
                    reference += gauss(g.start_m, g.end_m.min(s));
                }
            }
            let got = running.at(s)[0];
            assert!(
                (got - reference).abs() < 1e-14 * total,
                "{s}: {got} against {reference}"
            );
        }
    }
}
