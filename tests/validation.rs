//! Validation against the paper's quoted values (`data/params/paper_targets.toml`, which names
//! the figure or sentence of each and its tolerance).
//!
//! - The structural claims (Section 4 on Figs. 8 and 10: 24 mm / 27 mm tip deflection, 31° / 34°
//!   flapping angle at 90 V / 120 V, 41 Hz) must be reproduced by the `paper` configuration
//!   within the stored tolerances (5% for deflections, 1.5° for angles); 24 mm is the one
//!   calibration target and must be met to 1e-9.
//! - The aerodynamic claims are asserted as the replication reports them: which are reproduced
//!   and which are not (the book explains each miss). A change of outcome fails this test, so the
//!   report chapter cannot silently go stale.
//! - The counts of the opening page are what the headline values imply.

mod common;

use std::sync::OnceLock;

use piezowing_core::context::Context;
use piezowing_core::headline::ValueKind;
use piezowing_core::quantities::Quantity;
use piezowing_replication::report::{compute, Report};

/// The report, computed once for all tests of this file.
fn report() -> &'static (Context, Report) {
    static REPORT: OnceLock<(Context, Report)> = OnceLock::new();
    REPORT.get_or_init(|| {
        let ctx = common::context();
        let report = compute(&ctx).unwrap();
        (ctx, report)
    })
}

/// (quantity, reproduced, value, kind) of every value with a target.
fn outcome(config: &str) -> Vec<(Quantity, bool, f64, ValueKind)> {
    let (ctx, report) = report();
    report
        .values
        .iter()
        .filter(|v| v.config == config)
        .filter_map(|v| {
            let t = ctx.inputs.targets.get(v.quantity)?;
            Some((
                v.quantity,
                v.reproduces(t),
                v.value.unwrap_or(f64::NAN),
                v.kind,
            ))
        })
        .collect()
}

fn structural(q: &Quantity) -> bool {
    matches!(q, Quantity::TipAmplitude(_) | Quantity::FlapAngle(_))
}

#[test]
fn paper_configuration_reproduces_the_structural_claims() {
    let (ctx, _) = report();
    let cal = ctx
        .variant("paper")
        .unwrap()
        .calibration()
        .cloned()
        .expect("paper is calibrated");
    assert!(cal.relative_residual.abs() < 1e-9, "{cal:?}");
    for (q, ok, value, _) in outcome("paper") {
        if structural(&q) {
            assert!(ok, "{q} = {value} is outside the paper's tolerance");
        }
    }
}

#[test]
fn aerodynamic_outcome_is_as_reported() {
    let reproduced: Vec<Quantity> = outcome("paper")
        .into_iter()
        .filter(|(q, ok, _, _)| *ok && !structural(q))
        .map(|(q, _, _, _)| q)
        .collect();
    // The book (Aerodynamics, "What the search and the ablation show") reports that no
    // aerodynamic claim is reproduced within its tolerance by the `paper` configuration.
    assert!(
        reproduced.is_empty(),
        "aerodynamic claims now reproduced: {reproduced:?}; update the report chapter"
    );
}

#[test]
fn sweep_ends_are_flagged_and_never_reproduce() {
    for config in ["paper", "consistent"] {
        for (q, ok, value, kind) in outcome(config) {
            if q.is_location_of_maximum() && kind == ValueKind::SweepEnd {
                assert!(
                    !ok,
                    "{config}: {q} = {value} at a sweep end counted as reproduced"
                );
            }
        }
    }
    // θa of the lift maximum at 120 V: at the end of the 0–15° sweep for `paper`.
    assert!(outcome("paper")
        .iter()
        .any(|(q, _, _, k)| matches!(q, Quantity::ThetaAtMaxLift(_)) && *k == ValueKind::SweepEnd));
}

#[test]
fn consistent_configuration_reproduces_no_structural_claim() {
    // The physically consistent wing is driven far below resonance (The wing, "The two
    // configurations"): its tip deflection is orders of magnitude below the paper's.
    for (q, ok, value, _) in outcome("consistent") {
        if matches!(q, Quantity::TipAmplitude(_)) {
            assert!(!ok && value < 1.0, "{q} = {value} mm");
        }
    }
}

#[test]
fn counts_separate_predictions_selected_calibration_and_derived_numbers() {
    let (ctx, report) = report();
    let [predictions, calibrated, derived, selected] =
        piezowing_replication::report::fragments::counts(
            &report.values,
            "paper",
            &ctx.inputs.targets,
        );
    // 24 mm at 90 V is the one calibration target, and the 90 V angle is computed from it
    // (atan(24/40)): both matched by construction, counted apart from the predictions.
    assert_eq!(calibrated, (2, 2));
    // The payload (from the lift).
    assert_eq!(derived.1, 1, "{derived:?}");
    // The option searches scored the 120 V tip and angle and the aerodynamic claims: the tip
    // is reproduced, as selected; what is left as independent are the sweeps' maxima, which
    // lie at the sweeps' ends (misses).
    assert!(selected.0 >= 1, "{selected:?}");
    assert_eq!(predictions.0, 0, "{predictions:?}");
}
