//! The structural option search: every distinct combination of stiffness, mode shape, moment
//! arm, inertia nonlinearity, Eq. (13) form and flapping-angle reading, with the damping
//! calibrated to the paper's 24 mm at 90 V, scored by the independent structural claims (the
//! 120 V tip amplitude and the two flapping angles).

use rayon::prelude::*;
use serde::Serialize;

use piezowing_model::error::Result;
use piezowing_model::structure::calibrate::calibrate_damping;
use piezowing_model::structure::model::StructuralModel;
use piezowing_model::structure::options::{AmplitudeSource, MmsEquation, StructuralOptions};

use crate::headline::{residual, HeadlineValue, ValueKind};
use crate::inputs::case::Case;
use crate::inputs::targets::PaperTargets;
use crate::quantities::{Quantity, Volts};
use crate::resolve::calibration_target;

/// One combination, evaluated.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StructuralTrial {
    pub options: StructuralOptions,
    pub f1_hz: f64,
    /// The fitted ζ, or why no ζ in the bracket meets the target.
    pub damping_ratio: std::result::Result<f64, String>,
    /// (claim, model value, residual) of each scored claim, where the fit succeeded.
    pub residuals: Vec<(Quantity, f64, f64)>,
    /// Σ residual², where the fit succeeded.
    pub score: Option<f64>,
}

/// Options that give the same model: with Eq. (13) as printed and the multiple-scales
/// amplitude, k3 does not act.
fn canonical(o: StructuralOptions) -> StructuralOptions {
    if o.mms_equation == MmsEquation::AsPrinted && o.amplitude_source == AmplitudeSource::Mms {
        StructuralOptions {
            inertia_nonlinearity: false,
            ..o
        }
    } else {
        o
    }
}

/// The distinct combinations searched: the template's piezo quadratic term, the multiple-
/// scales amplitude (the paper's method), every value of the other options.
pub fn search_space(template: &StructuralOptions) -> Vec<StructuralOptions> {
    let mut out: Vec<StructuralOptions> = StructuralOptions::space()
        .into_iter()
        .filter(|o| {
            o.piezo_quadratic == template.piezo_quadratic
                && o.amplitude_source == AmplitudeSource::Mms
        })
        .map(canonical)
        .collect();
    let mut seen = std::collections::HashSet::new();
    out.retain(|o| seen.insert(*o));
    out
}

// ANCHOR: option_search
/// Evaluate one combination: calibrate ζ to `fit`, then score the claims `claims`.
pub fn evaluate(
    case: &Case,
    options: &StructuralOptions,
    fit: Quantity,
    bracket: (f64, f64),
    claims: &[Quantity],
    targets: &PaperTargets,
) -> Result<StructuralTrial> {
    let model =
        StructuralModel::build(&case.beam, options, case.drive.frequency, case.integration)?;
    let mut trial = StructuralTrial {
        options: *options,
        f1_hz: model.coefficients.frequency_hz(),
        damping_ratio: Err(String::new()),
        residuals: vec![],
        score: None,
    };
    let target = calibration_target(fit, targets)?;
    let cal = match calibrate_damping(&model, &target, bracket) {
        Ok(c) => c,
        Err(e) => {
            trial.damping_ratio = Err(e.to_string());
            return Ok(trial);
        }
    };
    let model = model.with_damping(cal.damping_ratio);
    trial.damping_ratio = Ok(cal.damping_ratio);
    for &q in claims {
        let (value, volts) = match q {
            Quantity::TipAmplitude(v) => (model.amplitude(v.value()).map(|a| a * 1e3), v),
            Quantity::FlapAngle(v) => (
                model
                    .amplitude(v.value())
                    .map(|a| model.flapping_angle_rad(a).to_degrees()),
                v,
            ),
            _ => continue,
        };
        let Some(t) = targets.get(q) else { continue };
        let _ = volts;
        match value {
            Ok(x) => {
                let hv = HeadlineValue {
                    quantity: q,
                    config: String::new(),
                    value: Some(x),
                    kind: ValueKind::Prediction,
                    validity: None,
                };
                trial.residuals.push((q, x, residual(&hv, t)));
            }
            // A claim the model cannot produce is a miss.
            Err(_) => trial.residuals.push((q, f64::NAN, 1.0)),
        }
    }
    trial.score = Some(trial.residuals.iter().map(|r| r.2 * r.2).sum());
    Ok(trial)
}
// ANCHOR_END: option_search

/// The claims of the structural search: the 120 V tip amplitude and both flapping angles (the
/// 90 V amplitude is the calibration target).
pub fn claims(fit: Quantity, voltages_v: &[f64], targets: &PaperTargets) -> Vec<Quantity> {
    let mut out = vec![];
    for &v in voltages_v {
        let v = Volts::of(v);
        for q in [Quantity::TipAmplitude(v), Quantity::FlapAngle(v)] {
            if q != fit && targets.get(q).is_some() {
                out.push(q);
            }
        }
    }
    out
}

/// Every distinct combination, in parallel.
pub fn search(
    case: &Case,
    template: &StructuralOptions,
    fit: Quantity,
    bracket: (f64, f64),
    targets: &PaperTargets,
) -> Result<Vec<StructuralTrial>> {
    let claims = claims(fit, &case.drive.voltages_v, targets);
    search_space(template)
        .par_iter()
        .map(|o| evaluate(case, o, fit, bracket, &claims, targets))
        .collect()
}

/// The trial with the smallest score.
pub fn best(trials: &[StructuralTrial]) -> Option<&StructuralTrial> {
    trials.iter().filter(|t| t.score.is_some()).min_by(|a, b| {
        a.score
            .unwrap_or(f64::INFINITY)
            .total_cmp(&b.score.unwrap_or(f64::INFINITY))
    })
}
