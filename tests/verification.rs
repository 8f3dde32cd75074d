//! Verification: closed forms, literature values, method against method, convergence.

mod common;

use piezowing_core::resolve::resolve_variant;
use piezowing_model::numerics::dopri5::ModalState;
use piezowing_model::numerics::periodic::{cycle_measures, time_history, tolerances};
use piezowing_model::structure::galerkin::galerkin_coefficients;
use piezowing_model::structure::mms;
use piezowing_model::structure::modes::{
    finite_element_first_frequency, stepped_exact_mode, uniform_mode, uniform_natural_frequency,
};
use piezowing_model::structure::options::{MomentArm, PiezoQuadratic, Stiffness};
use piezowing_model::structure::section::section_model;
use piezowing_model::validity::{MMS_DETUNING_LIMIT, MMS_NONLINEAR_SHIFT_LIMIT};
use piezowing_replication::report::verification::{
    uniform_alphas, unit_beam, LITERATURE_ALPHA1, LITERATURE_ALPHA2,
};

/// Uniform cantilever, first mode, mass-normalised (∫φ² = 1, l = EI = m = 1): the cubic
/// curvature coefficient α1 = 2∫φ'²φ''² ≈ 40.44 and the inertia coefficient
/// α2 = ∫(∫₀ˣφ'²)² ≈ 4.597 (Nayfeh & Pai, Linear and Nonlinear Structural Mechanics, 2004,
/// Ch. 5; Malatkar 2003). With φ(l) = 1 and M = ∫φ², α1 = k2/M and α2 = k3/M.
#[test]
fn uniform_cantilever_coefficients_match_literature() {
    let beam = unit_beam();
    let sections = section_model(
        &beam,
        Stiffness::SubstrateOnly,
        MomentArm::SubstrateMidplane,
    );
    let mode = uniform_mode(1.0, 1.0);
    let c = galerkin_coefficients(&sections, &mode, true, PiezoQuadratic::Derived);
    let (alpha1, alpha2) = uniform_alphas();
    assert_eq!(alpha1, c.k2 / c.modal_mass_kg);
    assert!(
        (alpha1 - LITERATURE_ALPHA1).abs() < 0.01,
        "alpha1 = {alpha1}"
    );
    assert!(
        (alpha2 - LITERATURE_ALPHA2).abs() < 0.001,
        "alpha2 = {alpha2}"
    );
    // ω² = (β1 l)⁴ = 12.362 for the exact mode; φ(l) = 1 means M = 1/4.
    assert!((c.omega_rad_s.powi(2) - 1.875_104_07f64.powi(4)).abs() < 1e-6);
    assert!((c.modal_mass_kg - 0.25).abs() < 1e-10);
}

/// The exact stepped-beam frequency (characteristic equation) against Euler–Bernoulli finite
/// elements: FE converges from above, to within 1e-5 relative at 80 elements.
#[test]
fn stepped_beam_frequency_agrees_with_finite_elements() {
    let case = common::wing(&[]);
    let sections = section_model(
        &case.beam,
        Stiffness::Composite,
        MomentArm::CompositeNeutralAxis,
    );
    let exact = stepped_exact_mode(&sections)
        .unwrap()
        .characteristic_omega_rad_s;
    let fe20 = finite_element_first_frequency(&sections, 20).unwrap();
    let fe80 = finite_element_first_frequency(&sections, 80).unwrap();
    assert!(fe20 >= exact * (1.0 - 1e-9) && fe80 >= exact * (1.0 - 1e-9));
    assert!(
        (fe80 - exact).abs() / exact < 1e-5,
        "exact {exact} fe80 {fe80}"
    );
    assert!((fe80 - exact).abs() < (fe20 - exact).abs() + 1e-12);
    // The Rayleigh quotient of the exact mode is the exact frequency.
    let mode = stepped_exact_mode(&sections).unwrap();
    let c = galerkin_coefficients(&sections, &mode, false, PiezoQuadratic::Off);
    assert!((c.omega_rad_s - exact).abs() / exact < 1e-8);
}

/// With a vanishing patch the stepped solver must reproduce the uniform closed form.
#[test]
fn stepped_mode_reduces_to_uniform() {
    let sections = section_model(
        &unit_beam(),
        Stiffness::SubstrateOnly,
        MomentArm::SubstrateMidplane,
    );
    let exact = stepped_exact_mode(&sections).unwrap();
    assert!(
        (exact.characteristic_omega_rad_s - uniform_natural_frequency(1.0, 1.0, 1.0)).abs() < 1e-9
    );
    let closed = uniform_mode(1.0, 1.0);
    for i in 0..=10 {
        let s = i as f64 / 10.0;
        assert!((exact.phi(s) - closed.phi(s)).abs() < 1e-9);
    }
}

/// MMS and time integration agree within 2% where the detuning is small (paper configuration
/// at 41 Hz: 6% detuning) and disagree by more where the ordering fails (consistent
/// configuration, driven far below its resonance).
#[test]
fn mms_agrees_with_time_integration_where_valid() {
    let case = common::wing(&[]);
    let targets = common::targets();
    let paper = resolve_variant(&case, "paper", &targets).unwrap();
    for v in [60.0, 90.0, 120.0] {
        let s = paper.model.steady_response(v);
        let mms = s.mms.unwrap().amplitude_m;
        let ti = s.integration.unwrap().first_harmonic_m;
        assert!((mms - ti).abs() / ti < 0.02, "{v} V: mms {mms} ti {ti}");
    }
    let consistent = resolve_variant(&case, "consistent", &targets).unwrap();
    let s = consistent.model.steady_response(90.0);
    let mms = s.mms.unwrap().amplitude_m;
    let ti = s.integration.unwrap().first_harmonic_m;
    let o = mms::ordering(&s.equation, mms);
    assert!(
        o.detuning_ratio > MMS_DETUNING_LIMIT
            || o.nonlinear_shift_ratio > MMS_NONLINEAR_SHIFT_LIMIT
    );
    assert!((mms - ti).abs() / ti > 0.1, "mms {mms} ti {ti}");
}

/// The steady amplitude converges in the integrator tolerance: 1e-7 vs 1e-10 differ by less
/// than 1e-6 relative.
#[test]
fn integration_converges_in_tolerance() {
    let targets = common::targets();
    let amp = |rtol: f64| {
        let case = common::wing(&[format!("integration.relative_tolerance={rtol}")]);
        let v = resolve_variant(&case, "paper", &targets).unwrap();
        v.model
            .integrate_from(90.0, ModalState::default())
            .unwrap()
            .first_harmonic_m
    };
    let (a, b) = (amp(1e-7), amp(1e-10));
    assert!((a - b).abs() / b < 1e-6, "{a} vs {b}");
}

/// The paper's flapping-angle reading: 24 mm ↔ 31°, 27 mm ↔ 34° (Fig. 9, 40 mm wing); the
/// chord reading is larger (the inextensible tip moves inward).
#[test]
fn flapping_angle_readings() {
    let case = common::wing(&[]);
    let v = resolve_variant(&case, "paper", &common::targets()).unwrap();
    let f = |tip: f64| v.model.tip_over_length_angle_rad(tip).to_degrees();
    assert!((f(0.024) - 31.0).abs() < 0.05);
    assert!((f(0.027) - 34.0).abs() < 0.05);
    assert!(v.model.chord_angle_rad(0.024).to_degrees() > 36.0);
    assert!(
        (v.model.chord_angle_rad(1e-6) - v.model.tip_over_length_angle_rad(1e-6)).abs() < 1e-12
    );
}

/// The Newton-accelerated steady state is the orbit that plain integration from rest reaches:
/// checked at 41 Hz and at 44 Hz, where three multiple-scales branches coexist at 90 V and the
/// trajectory from rest must stay on its own (not jump to the resonant one).
#[test]
fn accelerated_steady_state_matches_long_plain_integration() {
    let case = common::wing(&[]);
    let paper = resolve_variant(&case, "paper", &common::targets()).unwrap();
    for drive_hz in [41.0, 44.0] {
        // The damping calibrated at 41 Hz, kept at 44 Hz (24 mm lies in the jump there).
        let m = paper.model.with_drive_hz(drive_hz);
        let fast = m.integrate_from(90.0, ModalState::default()).unwrap();
        let model = m.reduced(90.0);
        let tol = tolerances(&case.integration, m.static_deflection_m(90.0));
        let (cycles, n) = (400, 128);
        let history = time_history(&model, ModalState::default(), cycles, n, tol).unwrap();
        let last = &history[history.len() - n - 1..];
        let period = 2.0 * std::f64::consts::PI / model.drive_rad_s;
        let (_, slow, _) = cycle_measures(last, period);
        assert!(
            (fast.first_harmonic_m - slow).abs() / slow < 1e-6,
            "{drive_hz} Hz: accelerated {} vs plain {slow} ({} cycles)",
            fast.first_harmonic_m,
            fast.cycles
        );
        assert!(fast.cycles < 100, "{drive_hz} Hz: {} cycles", fast.cycles);
    }
}

/// The model's fixtures (the model crate's own test data) are the files' values.
#[test]
fn model_fixtures_equal_the_parameter_files() {
    use piezowing_model::structure::fixtures;
    let case = common::wing(&[]);
    assert_eq!(case.beam, fixtures::table2_wing());
    assert_eq!(case.integration, fixtures::INTEGRATION);
    assert_eq!(case.drive.voltages_v, fixtures::VOLTAGES_V.to_vec());
    assert_eq!(case.variant("paper").unwrap().options, fixtures::PAPER);
    assert_eq!(
        case.variant("consistent").unwrap().options,
        fixtures::CONSISTENT
    );
}
