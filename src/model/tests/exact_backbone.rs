//! The geometrically exact wing against the cubic single-mode model of Eq. (11) at moderate
//! amplitude: the chain's backbone agrees with the cubic model's where the cubic truncation
//! holds.

use std::time::Instant;

use piezowing_model::structure::exact::{ExactSettings, ExactWing};
use piezowing_model::structure::fixtures::{consistent_model, paper_model};
use piezowing_model::structure::galerkin::galerkin_coefficients;
use piezowing_model::structure::mms;
use piezowing_model::structure::model::StructuralModel;
use piezowing_model::structure::options::MmsEquation;

fn configurations() -> [(&'static str, StructuralModel); 2] {
    [("paper", paper_model()), ("consistent", consistent_model())]
}

/// At moderate amplitude (tip 2 and 4 mm, 5 and 10 % of l, slopes below 0.15) the exact
/// wing's backbone — phase resonance of the first mode under a light damping ζ = 0.0025,
/// which is the undamped free oscillation up to O(ζ) — shifts the frequency as the cubic
/// single-mode model does, Ω/ω₁ − 1 = κa²/ω² (`mms::backbone_rad_s`, derived form, k3
/// kept), to 1 % of the shift. Both shifts are small differences (κ = ⅜k2 − ¼k3ω² cancels
/// 94 % of ⅜k2), so this checks the curvature and the inertia nonlinearity together. At the
/// default resolution (M = 32, 128 steps) the ratio is 1.003–1.005; the excess is the
/// chain's discretisation (at 2 mm: 1.0027, 1.0010, 1.0006 for M = 32, 64, 128 with
/// `paper`; 1.0029, 1.0013, 1.0009 with `consistent`) plus the a² growth of the next order.
#[test]
fn moderate_amplitude_backbone_agrees_with_the_cubic_single_mode_model() {
    let zeta = 0.0025;
    for (name, model) in configurations() {
        let cubic = galerkin_coefficients(
            &model.sections,
            &model.mode,
            true,
            model.options.piezo_quadratic,
        );
        let w = ExactWing::new(
            &model.sections,
            zeta,
            ExactSettings {
                links: 32,
                ..Default::default()
            },
        )
        .unwrap();
        let w1 = w.natural_frequencies_rad_s()[0];
        // The resonant amplitude per volt of the linear single mode, |k4|/(2ζω²).
        let per_volt = cubic.k4.abs() / (2.0 * zeta * cubic.omega_rad_s.powi(2));
        for target_m in [2e-3, 4e-3] {
            let t = Instant::now();
            let pr = w
                .phase_resonance(target_m / per_volt, (0.99 * w1, 1.01 * w1))
                .unwrap();
            let predicted =
                mms::backbone_rad_s(&cubic, pr.tip_first_harmonic_m, MmsEquation::Derived)
                    / cubic.omega_rad_s
                    - 1.0;
            let ratio = pr.relative_shift / predicted;
            println!(
                "{name}: a = {:.4} mm, exact shift {:.5e}, cubic κa²/ω² {:.5e}, ratio {ratio:.5} ({} orbits, {:.2} s)",
                pr.tip_first_harmonic_m * 1e3,
                pr.relative_shift,
                predicted,
                pr.evaluations,
                t.elapsed().as_secs_f64()
            );
            assert!((ratio - 1.0).abs() < 0.01, "{name} a = {target_m}: {ratio}");
        }
    }
}
