//! The question `piezowing structure` asks: the single-mode model of one configuration (its
//! natural frequency, Galerkin coefficients and damping) and its steady response at each
//! voltage, each with its method and validity.

use std::f64::consts::PI;

use serde::Serialize;

use piezowing_model::error::Result;
use piezowing_model::structure::galerkin::GalerkinCoefficients;
use piezowing_model::structure::options::StructuralOptions;
use piezowing_model::structure::steady::{steady_result, SteadyResult};
use piezowing_model::structure::verdict::form_disagreement;

use crate::api::{enforce, load, Configuration, Inputs, Loaded, Provenance, Settled};
use crate::model_forms::{form_answer, FormAnswer, ModelForm};
use crate::resolve::DampingOrigin;

/// The question: the inputs and the configuration. The voltages are the file's, or the one a
/// `--voltage` flag sets in `inputs`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StructureRequest {
    pub inputs: Inputs,
    pub configuration: Configuration,
    /// A better model form to answer with beside the single mode (`--model`).
    pub form: ModelForm,
}

/// The single-mode model a configuration assembles.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelSummary {
    pub title: String,
    /// First natural frequency of the Galerkin model (Hz).
    pub first_natural_frequency_hz: f64,
    /// The natural frequency of the mode shape's characteristic equation (Hz).
    pub characteristic_frequency_hz: f64,
    pub drive_frequency_hz: f64,
    pub damping_ratio: f64,
    pub damping: DampingOrigin,
    pub coefficients: GalerkinCoefficients,
}

/// The answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StructureAnswer {
    #[serde(flatten)]
    pub provenance: Provenance,
    /// The configuration's name.
    pub variant: String,
    pub options: StructuralOptions,
    pub model: ModelSummary,
    /// The steady response at each voltage.
    pub results: Vec<SteadyResult>,
    /// The same voltages in the better model form asked for, with its verdicts.
    pub model_form: Option<FormAnswer>,
}

/// The model summary of a settled configuration.
pub fn model_summary(title: &str, settled: &Settled) -> ModelSummary {
    let m = &settled.variant.model;
    ModelSummary {
        title: title.to_string(),
        first_natural_frequency_hz: m.coefficients.frequency_hz(),
        characteristic_frequency_hz: m.mode.characteristic_omega_rad_s / (2.0 * PI),
        drive_frequency_hz: m.drive_hz(),
        damping_ratio: m.damping_ratio,
        damping: settled.variant.damping.clone(),
        coefficients: m.coefficients,
    }
}

/// Answer the question (Eqs. 11, 13, 14 at each voltage).
pub fn structure(request: &StructureRequest) -> Result<StructureAnswer> {
    let loaded = load(&request.inputs)?;
    let settled = loaded.resolve(&request.configuration, request.configuration.name())?;
    structure_settled(&loaded, &settled, request)
}

/// The same on inputs already loaded and a configuration already settled (`settled` is the
/// request's configuration resolved from `loaded`).
pub fn structure_settled(
    loaded: &Loaded,
    settled: &Settled,
    request: &StructureRequest,
) -> Result<StructureAnswer> {
    let name = request.configuration.name();
    let model = &settled.variant.model;
    let voltages = &loaded.case.drive.voltages_v;
    let mut results = vec![];
    for &volt in voltages {
        let r = steady_result(model, volt)
            .map_err(|e| e.context(format!("configuration `{name}` at {volt} V")))?;
        results.push(r);
    }
    let model_form = form_answer(model, request.form, voltages)
        .map_err(|e| e.context(format!("configuration `{name}`")))?;
    // Two forms at the same voltages: the single mode carries their disagreement.
    if let Some(f) = &model_form {
        for (r, better) in results.iter_mut().zip(&f.results) {
            let d = form_disagreement(r.tip_amplitude_m, better.tip_amplitude_m);
            r.validity = r.validity.with([d]);
        }
    }
    let strict = request.configuration.strict;
    for r in &results {
        enforce(
            strict,
            &format!("`{name}` at {} V", r.voltage_v),
            &r.validity,
        )?;
    }
    if let Some(f) = &model_form {
        for r in &f.results {
            let what = format!("`{name}` at {} V, {}", r.voltage_v, f.form.spelling());
            enforce(strict, &what, &r.validity)?;
        }
    }
    Ok(StructureAnswer {
        model_form,
        provenance: loaded.provenance(settled),
        variant: name.to_string(),
        options: model.options,
        model: model_summary(&loaded.case.title, settled),
        results,
    })
}
