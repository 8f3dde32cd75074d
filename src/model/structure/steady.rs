//! The steady response at one voltage as a result that knows whether it can be trusted: the
//! amplitude from the configured method (or, with `auto`, from multiple scales where its
//! checks pass and from time integration from rest otherwise), both flapping-angle readings,
//! the other stable states where several coexist, and the validity checks.

use serde::Serialize;

use crate::choice;
use crate::error::{Error, Result};
use crate::numerics::dopri5::ModalState;
use crate::structure::mms::{self, Branch, Ordering};
use crate::structure::model::StructuralModel;
use crate::structure::options::AmplitudeSource;
use crate::structure::verdict::{structural_verdict, StructuralPoint};
use crate::validity::{
    Validity, COEXISTING, MMS_DETUNING, MMS_DETUNING_LIMIT, MMS_INTEGRATION_DISAGREEMENT_LIMIT,
    MMS_NONLINEAR_SHIFT, MMS_NONLINEAR_SHIFT_LIMIT, MMS_VS_INTEGRATION,
};

choice! {
    /// The method an amplitude came from.
    pub enum Method {
        MultipleScales = "multiple_scales" => "the largest stable multiple-scales branch, Eq. (13)",
        TimeIntegration = "time_integration" => "time integration of Eq. (11) from rest to its periodic steady state",
    }
}

/// The time-integrated steady state from rest, summarised.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IntegrationSummary {
    /// First-harmonic amplitude of q (m).
    pub first_harmonic_m: f64,
    pub half_peak_to_peak_m: f64,
    pub mean_m: f64,
    pub cycles: usize,
}

/// The steady response at one voltage.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SteadyResult {
    pub voltage_v: f64,
    pub drive_hz: f64,
    /// The steady tip amplitude (m).
    pub tip_amplitude_m: f64,
    /// Where it came from.
    pub method: Method,
    /// Every multiple-scales solution at the drive, ascending.
    pub mms_branches: Vec<Branch>,
    /// The largest stable multiple-scales amplitude (m).
    pub mms_amplitude_m: Option<f64>,
    /// The ordering indicators at that amplitude.
    pub mms_ordering: Option<Ordering>,
    /// Time integration from rest (None if it failed).
    pub integration: Option<IntegrationSummary>,
    /// Why time integration from rest failed, if it did.
    pub integration_error: Option<String>,
    /// Stable multiple-scales amplitudes other than the one reported (m): where several
    /// coexist, which one is reached depends on the history.
    pub other_stable_amplitudes_m: Vec<f64>,
    /// Largest slope of the wing, a · max|φ'| (1).
    pub tip_slope: f64,
    /// The paper's flapping angle, tan β = v(l)/l (deg).
    pub flapping_angle_tip_over_length_deg: f64,
    /// The root-to-tip chord angle of the inextensible wing (deg).
    pub flapping_angle_chord_deg: f64,
    /// The configured reading's flapping angle (deg).
    pub flapping_angle_deg: f64,
    pub validity: Validity,
}

/// The steady response of `model` at `voltage_v`, with its method and validity.
pub fn steady_result(model: &StructuralModel, voltage_v: f64) -> Result<SteadyResult> {
    model.check_damping()?;
    let (eq, branches) = model.mms_at(voltage_v, model.drive_rad_s);
    let best = mms::largest_stable(&branches);
    let integration = model.integrate_from(voltage_v, ModalState::default());
    let integrated = integration.as_ref().ok().map(|s| s.first_harmonic_m);
    let ordering = best.map(|b| mms::ordering(&eq, b.amplitude_m));
    let ordering_ok = ordering.is_some_and(|o| {
        o.detuning_ratio <= MMS_DETUNING_LIMIT
            && o.nonlinear_shift_ratio <= MMS_NONLINEAR_SHIFT_LIMIT
    });
    let disagreement = match (best, integrated) {
        (Some(b), Some(i)) if i > 0.0 => (b.amplitude_m - i).abs() / i,
        _ => f64::NAN,
    };
    let method = match model.options.amplitude_source {
        AmplitudeSource::Mms => Method::MultipleScales,
        AmplitudeSource::TimeIntegration => Method::TimeIntegration,
        AmplitudeSource::Auto => {
            if ordering_ok && disagreement <= MMS_INTEGRATION_DISAGREEMENT_LIMIT {
                Method::MultipleScales
            } else {
                Method::TimeIntegration
            }
        }
    };
    let amplitude = match method {
        Method::MultipleScales => best.map(|b| b.amplitude_m).ok_or(Error::NoStableBranch {
            voltage_v,
            drive_hz: model.drive_hz(),
        })?,
        Method::TimeIntegration => integration.as_ref().map_err(Clone::clone)?.first_harmonic_m,
    };
    let stable: Vec<f64> = branches
        .iter()
        .filter(|b| b.stable)
        .map(|b| b.amplitude_m)
        .collect();
    // The reported state is the stable branch nearest to the amplitude reported.
    let reached = stable
        .iter()
        .copied()
        .min_by(|a, b| (a - amplitude).abs().total_cmp(&(b - amplitude).abs()));
    let others: Vec<f64> = stable
        .iter()
        .copied()
        .filter(|a| Some(*a) != reached)
        .collect();
    let tip_slope = amplitude.abs() * model.max_abs_slope_per_m;
    let mut checks = vec![];
    if method == Method::MultipleScales {
        let o = ordering.unwrap_or(Ordering {
            detuning_ratio: f64::NAN,
            nonlinear_shift_ratio: f64::NAN,
        });
        checks.push(MMS_DETUNING.check(o.detuning_ratio));
        checks.push(MMS_NONLINEAR_SHIFT.check(o.nonlinear_shift_ratio));
        checks.push(MMS_VS_INTEGRATION.check(disagreement));
    }
    checks.push(COEXISTING.check(stable.len() as f64));
    Ok(SteadyResult {
        voltage_v,
        drive_hz: model.drive_hz(),
        tip_amplitude_m: amplitude,
        method,
        mms_branches: branches,
        mms_amplitude_m: best.map(|b| b.amplitude_m),
        mms_ordering: ordering,
        integration_error: integration.as_ref().err().map(|e| e.to_string()),
        integration: integration.ok().map(|s| IntegrationSummary {
            first_harmonic_m: s.first_harmonic_m,
            half_peak_to_peak_m: s.half_peak_to_peak_m,
            mean_m: s.mean_m,
            cycles: s.cycles,
        }),
        other_stable_amplitudes_m: others,
        tip_slope,
        flapping_angle_tip_over_length_deg: model.tip_over_length_angle_rad(amplitude).to_degrees(),
        flapping_angle_chord_deg: model.chord_angle_rad(amplitude).to_degrees(),
        flapping_angle_deg: model.flapping_angle_rad(amplitude).to_degrees(),
        validity: structural_verdict(
            model,
            voltage_v,
            StructuralPoint::Single { tip_m: amplitude },
            checks,
        ),
    })
}

impl StructuralModel {
    /// The steady amplitude (m) of the options' source at voltage V.
    pub fn amplitude(&self, voltage_v: f64) -> Result<f64> {
        match self.options.amplitude_source {
            AmplitudeSource::Mms => self.mms_amplitude(voltage_v),
            AmplitudeSource::TimeIntegration => Ok(self
                .integrate_from(voltage_v, ModalState::default())?
                .first_harmonic_m),
            AmplitudeSource::Auto => Ok(steady_result(self, voltage_v)?.tip_amplitude_m),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::fixtures;

    #[test]
    fn the_paper_point_fails_its_checks_and_consistent_passes() {
        let p = steady_result(&fixtures::paper_model(), 90.0).unwrap();
        assert_eq!(p.method, Method::MultipleScales);
        assert!(!p.validity.ok);
        let failed: Vec<&str> = p.validity.failures().map(|c| c.name).collect();
        assert_eq!(
            failed,
            ["mms_nonlinear_shift_ratio", "neglected_inertia_shift"],
            "the expansion's ordering and the dropped k3 fail; the tip is within the truncation"
        );
        let c = steady_result(&fixtures::consistent_model(), 90.0).unwrap();
        assert_eq!(c.method, Method::TimeIntegration);
        assert!(c.validity.ok, "{}", c.validity.summary());
    }

    #[test]
    fn zero_damping_has_no_steady_state() {
        let m = fixtures::consistent_model().with_damping(0.0);
        assert!(matches!(
            steady_result(&m, 90.0),
            Err(Error::NoStableOrbit { .. })
        ));
        assert!(matches!(
            m.amplitude(90.0),
            Err(Error::NoStableOrbit { .. })
        ));
    }
}
