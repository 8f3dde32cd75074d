//! The design's rows of `data/beyond.csv` (issue 17's acceptance): the design's numbers, or,
//! where no design exists within the bounds, `design_none` (its `failed_checks` naming what
//! binds) and `design_best_flap_angle_deg`.

use piezowing_model::validity::{Check, Validity, ALL_CHECKS};

use super::candidate::{BOUND_NAMES, CONSTRAINTS};
use super::result::DesignResult;
use super::DesignOutcome;
use crate::headline::{HeadlineValue, ValueKind};
use crate::quantities::{DesignQuantity as D, Quantity, Tenths};

/// Names of the design's own checks (beside the constraints and the model's checks).
const DESIGN_CHECKS: [&str; 2] = ["within_bounds", "exact_wing_confirms"];

/// The check of the angle at half and twice the damping: the single mode's checks hold there.
const SINGLE_MODE_HOLDS: &str = "single_mode_model_holds";

/// The static name of a binding constraint, bound or check; `None` for a name the program
/// does not know.
pub(crate) fn static_name(token: &str) -> Option<&'static str> {
    CONSTRAINTS
        .iter()
        .copied()
        .chain(BOUND_NAMES.iter().flatten().copied())
        .chain(DESIGN_CHECKS)
        .chain(ALL_CHECKS.iter().map(|c| c.name))
        .chain([SINGLE_MODE_HOLDS, "design_constraint"])
        .find(|n| *n == token)
}

/// The rows of the design search's outcome for configuration `config`: a design's numbers;
/// or `design_none` (its failed checks naming what binds), `design_best_flap_angle_deg` and
/// the limits the search worked within.
pub fn design_rows(outcome: &DesignOutcome, config: &str) -> Vec<HeadlineValue> {
    let row = |q: Quantity, value: Option<f64>, validity: &Validity| HeadlineValue {
        quantity: q,
        config: config.to_string(),
        value,
        kind: ValueKind::Beyond,
        validity: Some(validity.clone()),
    };
    let per_um = 1e-6;
    let limits = |r: &DesignResult, v: &Validity| {
        vec![
            row(
                Quantity::Design(D::FieldLimit),
                Some(r.field_limit_v_m * per_um),
                v,
            ),
            row(
                Quantity::Design(D::CaseDriveField),
                Some(r.case_field_v_m * per_um),
                v,
            ),
            row(Quantity::Design(D::DriveFrequency), Some(r.drive_hz), v),
            row(
                Quantity::Design(D::MassBudget),
                Some(r.mass_budget_kg * 1e3),
                v,
            ),
        ]
    };
    // The design's (or the best reachable design's) parameters and numbers.
    let numbers = |r: &DesignResult| {
        let v = &r.validity;
        let p = &r.params;
        let speed = Tenths::of(r.aero.flight_speed_m_s);
        let with_aero = Validity::new(
            v.checks
                .iter()
                .chain(&r.aero.validity.checks)
                .cloned()
                .collect(),
        );
        let design = |q: D, x: f64| row(Quantity::Design(q), Some(x), v);
        let mut rows = vec![
            design(D::PatchLength, p.patch_length_m * 1e3),
            design(D::PiezoThickness, p.piezo_thickness_m * 1e6),
            design(D::SubstrateThickness, p.substrate_thickness_m * 1e6),
            design(D::WingLength, p.wing_length_m * 1e3),
            design(D::Width, p.width_m * 1e3),
            design(D::Voltage, p.voltage_v),
            design(D::DriveField, r.drive_field_v_m * per_um),
            design(D::FirstNatural, r.f1_hz),
            design(D::ResponsePeak, r.response_peak_hz),
            design(D::Mass, r.mass_kg * 1e3),
            row(Quantity::DesignLift(speed), Some(r.aero.lift_g), &with_aero),
            row(
                Quantity::DesignPayload(speed),
                Some(r.aero.payload_g),
                &with_aero,
            ),
        ];
        rows.extend(limits(r, v));
        if let Some(e) = &r.exact {
            rows.push(design(D::FlapAngleExact, e.flap_angle_deg));
        }
        rows.extend(damping_rows(r, &row));
        if let Some(s) = &r.search {
            rows.push(design(D::StartsAgreeing, s.starts_agreeing as f64));
        }
        rows
    };
    match outcome {
        DesignOutcome::Found(r) => {
            let mut rows = vec![row(
                Quantity::Design(D::FlapAngle),
                Some(r.flap_angle_deg),
                &r.validity,
            )];
            rows.extend(numbers(r));
            rows
        }
        DesignOutcome::Unreachable { best, binding } => {
            let verdict = Validity::new(
                binding
                    .iter()
                    .map(|b| {
                        Check::at_most(
                            // The search names only its own constraints and checks.
                            static_name(b).unwrap_or("design_constraint"),
                            f64::NAN,
                            0.0,
                            "binds the design: no design within the bounds meets the target",
                        )
                    })
                    .collect(),
            );
            let mut rows = vec![
                row(Quantity::Design(D::NoDesign), None, &verdict),
                row(
                    Quantity::Design(D::BestFlapAngle),
                    Some(best.flap_angle_deg),
                    &best.validity,
                ),
            ];
            // The numbers of the best reachable design.
            rows.extend(numbers(best));
            rows
        }
    }
}

/// The angle at half and at twice the damping ratio, each with the single-mode verdict there.
fn damping_rows(
    r: &DesignResult,
    row: &dyn Fn(Quantity, Option<f64>, &Validity) -> HeadlineValue,
) -> Vec<HeadlineValue> {
    [
        (D::FlapAngleHalfDamping, &r.at_half_damping),
        (D::FlapAngleDoubleDamping, &r.at_double_damping),
    ]
    .into_iter()
    .map(|(q, at)| {
        let verdict = Validity::new(vec![Check::at_most(
            SINGLE_MODE_HOLDS,
            if at.model_holds == Some(true) {
                0.0
            } else {
                1.0
            },
            0.0,
            "the single-mode model's checks fail at this damping",
        )]);
        row(Quantity::Design(q), at.flap_angle_deg, &verdict)
    })
    .collect()
}
