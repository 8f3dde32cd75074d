//! A configuration resolved: its structural model assembled and its damping settled (stated,
//! calibrated to the paper's number, or kept from the calibration of the unchanged file while
//! the user changes the wing).

use std::sync::{Arc, Mutex};

use serde::Serialize;

use piezowing_model::error::{Error, Result};
use piezowing_model::structure::calibrate::{calibrate_damping, Calibration, CalibrationTarget};
use piezowing_model::structure::model::StructuralModel;
use piezowing_model::structure::options::AmplitudeSource;
use piezowing_model::structure::steady::{steady_result, SteadyResult};

use crate::inputs::case::{Case, DampingSpec};
use crate::inputs::targets::PaperTargets;
use crate::quantities::Quantity;

/// Where a configuration's damping ratio comes from.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum DampingOrigin {
    /// Stated in the file (an assumption with its source).
    Assumed,
    /// Fitted to a paper target, with its residual.
    Calibrated(Calibration),
    /// The calibration of the unchanged file, kept while the wing was changed (`--keep-damping`).
    KeptFromCalibration(Calibration),
    /// Given on the command line (`--damping-ratio`).
    Given,
}

/// A configuration with its model and damping.
#[derive(Debug, Clone)]
pub struct ResolvedVariant {
    pub name: String,
    pub description: String,
    pub model: StructuralModel,
    pub damping: DampingOrigin,
    /// The steady results and amplitudes computed so far, by voltage (a time integration to
    /// the steady state takes a tenth of a second, and a run asks for the same ones often).
    memo: Memo,
}

/// Results by voltage (its bits).
type ByVoltage<T> = Mutex<Vec<(u64, Result<T>)>>;

/// Results of a variant's model by voltage, shared by the clones of the variant.
#[derive(Debug, Clone, Default)]
struct Memo {
    steady: Arc<ByVoltage<SteadyResult>>,
    amplitude: Arc<ByVoltage<f64>>,
}

/// The value under `key` of `cache`, computed by `make` on first use. The lock is not held
/// while computing, so two threads may both compute a value the first time (the same value:
/// the model is deterministic); the first stored stays.
fn memoised<T: Clone>(
    cache: &ByVoltage<T>,
    key: f64,
    make: impl FnOnce() -> Result<T>,
) -> Result<T> {
    let bits = key.to_bits();
    let lookup = |c: &ByVoltage<T>| {
        c.lock()
            .ok()
            .and_then(|c| c.iter().find(|(k, _)| *k == bits).map(|(_, v)| v.clone()))
    };
    if let Some(v) = lookup(cache) {
        return v;
    }
    let value = make();
    if let Ok(mut c) = cache.lock() {
        if !c.iter().any(|(k, _)| *k == bits) {
            c.push((bits, value.clone()));
        }
    }
    value
}

impl ResolvedVariant {
    /// A variant of `model` with its damping's origin.
    pub fn new(
        name: &str,
        description: &str,
        model: StructuralModel,
        damping: DampingOrigin,
    ) -> Self {
        Self {
            name: name.to_string(),
            description: description.to_string(),
            model,
            damping,
            memo: Memo::default(),
        }
    }

    /// [`steady_result`] of the model at `voltage_v` (V), computed once per voltage.
    pub fn steady(&self, voltage_v: f64) -> Result<SteadyResult> {
        memoised(&self.memo.steady, voltage_v, || {
            steady_result(&self.model, voltage_v)
        })
    }

    /// [`StructuralModel::amplitude`] at `voltage_v` (V, result in m), computed once per
    /// voltage: a time-integrated (or `auto`) amplitude is the steady result's, whose
    /// integration from rest is the same.
    pub fn amplitude(&self, voltage_v: f64) -> Result<f64> {
        memoised(&self.memo.amplitude, voltage_v, || {
            match self.model.options.amplitude_source {
                AmplitudeSource::Mms => self.model.amplitude(voltage_v),
                AmplitudeSource::TimeIntegration | AmplitudeSource::Auto => {
                    self.steady(voltage_v).map(|r| r.tip_amplitude_m)
                }
            }
        })
    }

    /// The calibration behind the damping, if any.
    pub fn calibration(&self) -> Option<&Calibration> {
        match &self.damping {
            DampingOrigin::Calibrated(c) | DampingOrigin::KeptFromCalibration(c) => Some(c),
            DampingOrigin::Assumed | DampingOrigin::Given => None,
        }
    }
}

/// The calibration target named by a key, from the paper's targets.
pub fn calibration_target(key: Quantity, targets: &PaperTargets) -> Result<CalibrationTarget> {
    let Quantity::TipAmplitude(v) = key else {
        return Err(Error::invalid(
            "damping.target",
            key,
            "a calibration target must be a tip amplitude",
        ));
    };
    let t = targets.get(key).ok_or_else(|| Error::InvalidParameter {
        file: targets.file.clone(),
        key: format!("targets.{key}"),
        value: "(absent)".into(),
        rule: "the calibration target of a configuration must be in the targets file".into(),
    })?;
    Ok(CalibrationTarget {
        key: key.key(),
        voltage_v: v.value(),
        amplitude_m: t.si_value(),
    })
}

/// Resolve the configuration `name` of `case`.
pub fn resolve_variant(case: &Case, name: &str, targets: &PaperTargets) -> Result<ResolvedVariant> {
    let spec = case.variant(name)?;
    let context = || format!("configuration `{name}` of {}", case.file);
    let model = StructuralModel::build(
        &case.beam,
        &spec.options,
        case.drive.frequency,
        case.integration,
    )
    .map_err(|e| e.context(context()))?;
    let (model, damping) = match &spec.damping {
        DampingSpec::Fixed { ratio } => (model.with_damping(*ratio), DampingOrigin::Assumed),
        DampingSpec::Calibrated { target, bracket } => {
            let target = calibration_target(*target, targets)?;
            let cal = calibrate_damping(&model, &target, *bracket).map_err(|e| {
                e.context(format!(
                    "{}; to keep the damping of the unchanged file while changing the wing, use --keep-damping",
                    context()
                ))
            })?;
            (
                model.with_damping(cal.damping_ratio),
                DampingOrigin::Calibrated(cal),
            )
        }
    };
    Ok(ResolvedVariant::new(
        name,
        &spec.description,
        model,
        damping,
    ))
}

/// Resolve `name` of the changed `case` with the damping that `base` (the unchanged file)
/// resolves to: a calibrated damping is calibrated on `base` and kept.
pub fn resolve_keeping_damping(
    case: &Case,
    base: &Case,
    name: &str,
    targets: &PaperTargets,
) -> Result<ResolvedVariant> {
    let reference = resolve_variant(base, name, targets)
        .map_err(|e| e.context(format!("the unchanged {} (for --keep-damping)", base.file)))?;
    let spec = case.variant(name)?;
    let model = StructuralModel::build(
        &case.beam,
        &spec.options,
        case.drive.frequency,
        case.integration,
    )
    .map_err(|e| e.context(format!("configuration `{name}` of {}", case.file)))?
    .with_damping(reference.model.damping_ratio);
    let damping = match reference.damping {
        DampingOrigin::Calibrated(c) | DampingOrigin::KeptFromCalibration(c) => {
            DampingOrigin::KeptFromCalibration(c)
        }
        DampingOrigin::Assumed | DampingOrigin::Given => match &spec.damping {
            // A stated damping of the changed file wins (it may be the user's change).
            DampingSpec::Fixed { ratio } => {
                return Ok(ResolvedVariant::new(
                    name,
                    &spec.description,
                    model.with_damping(*ratio),
                    DampingOrigin::Assumed,
                ))
            }
            DampingSpec::Calibrated { .. } => DampingOrigin::Assumed,
        },
    };
    Ok(ResolvedVariant::new(
        name,
        &spec.description,
        model,
        damping,
    ))
}

/// Resolve `name` of `case` with a given damping ratio instead of its own.
pub fn resolve_with_damping(
    case: &Case,
    name: &str,
    damping_ratio: f64,
) -> Result<ResolvedVariant> {
    if !(damping_ratio.is_finite() && (0.0..1.0).contains(&damping_ratio)) {
        return Err(Error::invalid(
            "--damping-ratio",
            damping_ratio,
            "must be in [0, 1)",
        ));
    }
    let spec = case.variant(name)?;
    let model = StructuralModel::build(
        &case.beam,
        &spec.options,
        case.drive.frequency,
        case.integration,
    )
    .map_err(|e| e.context(format!("configuration `{name}` of {}", case.file)))?
    .with_damping(damping_ratio);
    Ok(ResolvedVariant::new(
        name,
        &spec.description,
        model,
        DampingOrigin::Given,
    ))
}
