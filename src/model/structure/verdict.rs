//! The verdict of a structural answer in any model form, assembled in one place: the physical
//! checks of its inputs and its point (the drive field against the coercive field; the tip
//! against the length and the small-rotation limits of a cubic form, the chord angle of the
//! exact wing), the form's own checks (convergence, the expansion's ordering, coexisting
//! states), and where two forms are computed at the same point, their disagreement against
//! [`MODEL_FORM_TOLERANCE`](crate::validity::MODEL_FORM_TOLERANCE). A number built from such
//! an answer (an angle, a lift) inherits it with [`Validity::inherit`].

use crate::structure::model::StructuralModel;
use crate::validity::{
    Check, Validity, CHORD_ANGLE, DRIVE_FIELD, FORM_DISAGREEMENT, NEGLECTED_INERTIA,
    TIP_OVER_LENGTH, TIP_SLOPE,
};

/// A structural answer's point in its model form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StructuralPoint {
    /// The single mode of Eq. (11) at its tip amplitude (m): the cubic truncation's checks,
    /// and the dropped inertia term where the options drop it.
    Single { tip_m: f64 },
    /// N Galerkin functions of the same cubic Eq. (10) at the tip amplitude (m): the cubic
    /// truncation's tip and slope limits (the slope estimated with the single mode's shape,
    /// the shape the aerodynamics fly).
    Modes { tip_m: f64 },
    /// The geometrically exact wing: no small-rotation limit, but its largest chord angle
    /// (rad) against the folded wing's.
    Exact { chord_angle_rad: f64 },
}

/// The checks of the cubic single-mode truncation at a tip amplitude (m), whatever produced
/// it: the dropped inertia term (if the options drop it), the tip over the length and the
/// slope.
pub fn amplitude_checks(model: &StructuralModel, amplitude_m: f64) -> Vec<Check> {
    let mut checks = vec![];
    if !model.options.inertia_nonlinearity {
        checks.push(
            NEGLECTED_INERTIA.check(0.25 * model.neglected_k3_per_m2 * amplitude_m * amplitude_m),
        );
    }
    checks.push(TIP_OVER_LENGTH.check(amplitude_m.abs() / model.length_m));
    checks.push(TIP_SLOPE.check(amplitude_m.abs() * model.max_abs_slope_per_m));
    checks
}

/// The checks of the drive itself: the field |V|/t_p in the piezoelectric layer against its
/// coercive field, where the file gives one.
pub fn drive_checks(model: &StructuralModel, voltage_v: f64) -> Vec<Check> {
    let piezo = &model.beam.piezo;
    piezo
        .coercive_field_v_m
        .map(|ec| DRIVE_FIELD.check(piezo.drive_field_v_m(voltage_v) / ec))
        .into_iter()
        .collect()
}

/// The physical checks of `point` driven at `voltage_v` (V): the drive field and the form's
/// geometric limits.
pub fn point_checks(model: &StructuralModel, voltage_v: f64, point: StructuralPoint) -> Vec<Check> {
    let mut checks = match point {
        StructuralPoint::Single { tip_m } => amplitude_checks(model, tip_m),
        StructuralPoint::Modes { tip_m } => vec![
            TIP_OVER_LENGTH.check(tip_m.abs() / model.length_m),
            TIP_SLOPE.check(tip_m.abs() * model.max_abs_slope_per_m),
        ],
        StructuralPoint::Exact { chord_angle_rad } => {
            vec![CHORD_ANGLE.check(chord_angle_rad.abs())]
        }
    };
    checks.extend(drive_checks(model, voltage_v));
    checks
}

/// The verdict of a structural answer: its point's physical checks and `own`, the form's own
/// checks (convergence, ordering, coexisting states, a disagreement with another form), in
/// the canonical order.
pub fn structural_verdict(
    model: &StructuralModel,
    voltage_v: f64,
    point: StructuralPoint,
    own: Vec<Check>,
) -> Validity {
    let mut checks = own;
    checks.extend(point_checks(model, voltage_v, point));
    Validity::canonical(checks)
}

/// The disagreement of a simpler form's tip (m) with a better form's at the same point,
/// |simpler − better|/|better| against the model-form tolerance.
pub fn form_disagreement(simpler_tip_m: f64, better_tip_m: f64) -> Check {
    FORM_DISAGREEMENT.check((simpler_tip_m - better_tip_m).abs() / better_tip_m.abs())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::fixtures;

    fn failed(v: &Validity) -> Vec<&'static str> {
        v.failures().map(|c| c.name).collect()
    }

    /// Every form is judged by the drive field; each by its own geometric limit.
    #[test]
    fn every_form_names_its_failed_physical_check() {
        let m = fixtures::paper_model();
        let over_field = 1000.0;
        for point in [
            StructuralPoint::Single { tip_m: 1e-4 },
            StructuralPoint::Modes { tip_m: 1e-4 },
            StructuralPoint::Exact {
                chord_angle_rad: 0.1,
            },
        ] {
            let v = structural_verdict(&m, over_field, point, vec![]);
            assert_eq!(failed(&v), ["drive_field_over_coercive"], "{point:?}");
            assert!(structural_verdict(&m, 10.0, point, vec![]).ok, "{point:?}");
        }
        let long = 1.5 * m.length_m;
        let v = structural_verdict(&m, 10.0, StructuralPoint::Modes { tip_m: long }, vec![]);
        assert_eq!(failed(&v), ["tip_over_length", "tip_slope"]);
        let folded = StructuralPoint::Exact {
            chord_angle_rad: 122f64.to_radians(),
        };
        assert_eq!(
            failed(&structural_verdict(&m, 10.0, folded, vec![])),
            ["chord_angle"]
        );
        assert!(!form_disagreement(21.2, 13.37).ok);
        assert!(form_disagreement(11.65, 11.37).ok);
    }

    /// The truncation's checks flag a tip longer than the wing, whatever produced it.
    #[test]
    fn a_tip_beyond_the_wing_fails_the_truncation_checks() {
        let m = fixtures::paper_model();
        let checks = amplitude_checks(&m, 1.5 * m.length_m);
        let failed: Vec<&str> = checks.iter().filter(|c| !c.ok).map(|c| c.name).collect();
        assert_eq!(
            failed,
            ["neglected_inertia_shift", "tip_over_length", "tip_slope"]
        );
        assert!(amplitude_checks(&m, 1e-6).iter().all(|c| c.ok));
    }
}
