//! A property test over random wings and drives inside the plausibility envelope: each ends
//! in an error of a stated kind or in a steady result whose verdict is right — every check's
//! `ok` is its value against its limit, the result holds only if every check does, a tip
//! beyond the truncation's limit (let alone the wing) never holds, and a result that holds
//! by multiple scales agrees with time integration of Eq. (11) from rest.

mod common;

use piezowing_core::resolve::resolve_with_damping;
use piezowing_replication::model::numerics::dopri5::ModalState;
use piezowing_replication::model::structure::steady::{steady_result, Method};
use piezowing_replication::model::validity::TIP_OVER_LENGTH_LIMIT;
use piezowing_replication::model::ErrorKind;
use proptest::prelude::*;
use proptest::test_runner::{TestCaseError, TestRunner};

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: std::env::var("PROPTEST_CASES")
            .ok()
            .and_then(|c| c.parse().ok())
            .unwrap_or(48),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

#[derive(Debug, Default)]
struct Outcomes {
    input_errors: usize,
    model_errors: usize,
    holding: usize,
    failing: usize,
}

/// One random wing and drive; the outcome is counted.
#[allow(clippy::too_many_arguments)]
fn one_wing(
    substrate_mm: f64,
    piezo_fraction: f64,
    thickness_um: f64,
    log_voltage: f64,
    log_frequency: f64,
    log_damping: f64,
    variant: &str,
    outcomes: &mut Outcomes,
) -> Result<(), TestCaseError> {
    let length = substrate_mm * 1e-3;
    let overrides = vec![
        format!("structure.substrate.length={length}"),
        format!("structure.piezo.length={}", length * piezo_fraction),
        format!("structure.substrate.thickness={}", thickness_um * 1e-6),
        format!("drive.frequency={}", 10f64.powf(log_frequency)),
    ];
    let case = common::wing(&overrides);
    let voltage = 10f64.powf(log_voltage);
    let resolved = match resolve_with_damping(&case, variant, 10f64.powf(log_damping)) {
        Ok(r) => r,
        Err(e) => {
            prop_assert!(e.kind() != ErrorKind::Output, "{e}");
            outcomes.input_errors += 1;
            return Ok(());
        }
    };
    let model = &resolved.model;
    let r = match steady_result(model, voltage) {
        Ok(r) => r,
        Err(e) => {
            prop_assert_eq!(e.kind(), ErrorKind::Model, "{}", e);
            prop_assert!(!e.to_string().is_empty());
            outcomes.model_errors += 1;
            return Ok(());
        }
    };
    prop_assert!(r.tip_amplitude_m.is_finite() && r.tip_amplitude_m >= 0.0);
    for c in &r.validity.checks {
        prop_assert_eq!(c.ok, c.value <= c.limit, "{:?}", c);
    }
    prop_assert_eq!(r.validity.ok, r.validity.checks.iter().all(|c| c.ok));
    if r.tip_amplitude_m > TIP_OVER_LENGTH_LIMIT * model.length_m {
        prop_assert!(
            !r.validity.ok,
            "tip {} m on a {} m wing holds",
            r.tip_amplitude_m,
            model.length_m
        );
    }
    if r.validity.ok && r.method == Method::MultipleScales {
        let integrated = model
            .integrate_from(voltage, ModalState::default())
            .unwrap();
        let (a, b) = (r.tip_amplitude_m, integrated.first_harmonic_m);
        prop_assert!(
            (a - b).abs() <= 0.05 * b,
            "holds, but {} m against {} m",
            a,
            b
        );
    }
    if r.validity.ok {
        outcomes.holding += 1;
    } else {
        outcomes.failing += 1;
    }
    Ok(())
}

#[test]
fn random_wings_end_in_an_error_or_a_right_verdict() {
    let strategy = (
        15.0f64..100.0,
        0.1f64..1.0,
        50.0f64..2000.0,
        -3.0f64..3.5,
        -0.3f64..3.0,
        -3.0f64..-0.5,
        prop::sample::select(vec!["paper", "consistent"]),
    );
    let outcomes = std::cell::RefCell::new(Outcomes::default());
    TestRunner::new(config())
        .run(&strategy, |(l, p, t, v, f, z, variant)| {
            one_wing(l, p, t, v, f, z, variant, &mut outcomes.borrow_mut())
        })
        .unwrap();
    let o = outcomes.into_inner();
    println!("{o:?}");
    // The generator reaches every kind of answer, so the assertions above were exercised.
    assert!(o.holding > 0 && o.failing > 0, "{o:?}");
}
