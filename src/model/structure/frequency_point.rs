//! One point of the multiple-scales frequency response (Eq. 13): every branch at one drive
//! frequency with its stability and its checks. The command line's `frequency-response`, the
//! explorer's chart and the response maps compute a point with this one function.

use std::f64::consts::PI;

use serde::Serialize;

use crate::error::{Error, Result};
use crate::structure::mms;
use crate::structure::model::StructuralModel;
use crate::structure::verdict::{structural_verdict, StructuralPoint};
use crate::validity::{Validity, COEXISTING, MMS_DETUNING, MMS_NONLINEAR_SHIFT};

/// One multiple-scales solution at one frequency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BranchPoint {
    /// Amplitude a of q (m): the tip amplitude.
    pub amplitude_m: f64,
    pub stable: bool,
    /// Phase γ of the response relative to the forcing (rad).
    pub phase_rad: f64,
    /// Which curve it lies on ([`mms::branch_slots`]): 0 non-resonant, 1 the middle
    /// (unstable) one, 2 resonant; so the curves stay continuous where solutions appear.
    pub curve: usize,
    pub validity: Validity,
}

/// Every multiple-scales solution at one drive frequency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrequencyPoint {
    pub voltage_v: f64,
    pub frequency_hz: f64,
    /// Every solution, ascending.
    pub branches: Vec<BranchPoint>,
}

/// Eq. (13) of `model` at `voltage_v` (V) and `frequency_hz` (Hz): every branch with its
/// stability, curve and checks. No solution at all is an error naming the point.
pub fn frequency_point(
    model: &StructuralModel,
    voltage_v: f64,
    frequency_hz: f64,
) -> Result<FrequencyPoint> {
    let (eq, branches) = model.mms_at(voltage_v, 2.0 * PI * frequency_hz);
    if branches.is_empty() {
        return Err(Error::NoSolution {
            what: format!(
                "the multiple-scales response equation (Eq. 13) has no real positive amplitude at {frequency_hz} Hz, {voltage_v} V"
            ),
        });
    }
    let stable = branches.iter().filter(|b| b.stable).count();
    let slots = mms::branch_slots(&eq, &branches);
    let points = branches
        .iter()
        .map(|b| {
            let o = mms::ordering(&eq, b.amplitude_m);
            let checks = vec![
                MMS_DETUNING.check(o.detuning_ratio),
                MMS_NONLINEAR_SHIFT.check(o.nonlinear_shift_ratio),
                COEXISTING.check(stable as f64),
            ];
            let point = StructuralPoint::Single {
                tip_m: b.amplitude_m,
            };
            BranchPoint {
                amplitude_m: b.amplitude_m,
                stable: b.stable,
                phase_rad: b.phase_rad,
                curve: slots.iter().position(|s| s == &Some(*b)).unwrap_or(0),
                validity: structural_verdict(model, voltage_v, point, checks),
            }
        })
        .collect();
    Ok(FrequencyPoint {
        voltage_v,
        frequency_hz,
        branches: points,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::fixtures;

    #[test]
    fn a_point_has_its_branches_and_verdicts() {
        let m = fixtures::paper_model();
        let p = frequency_point(&m, 120.0, 47.0).unwrap();
        assert_eq!(p.branches.len(), 3, "the jump region of the paper's wing");
        assert_eq!(p.branches.iter().filter(|b| b.stable).count(), 2);
        assert!(
            p.branches.iter().all(|b| !b.validity.ok),
            "coexisting states"
        );
        let q = frequency_point(&m, 60.0, 30.0).unwrap();
        assert_eq!(q.branches.len(), 1);
    }
}
