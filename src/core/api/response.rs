//! The question `piezowing frequency-response` asks: every multiple-scales branch (Eq. 13)
//! with its stability and checks over a range of drive frequencies, at each voltage.

use serde::Serialize;

use piezowing_model::error::{Error, Result};
use piezowing_model::structure::frequency_point::{frequency_point, FrequencyPoint};
use piezowing_model::structure::options::StructuralOptions;
use piezowing_model::structure::verdict::form_disagreement;

use crate::api::{enforce, load, Configuration, Inputs, Loaded, Provenance, Settled};
use crate::inputs::figures::MAX_FREQUENCY_POINTS;
use crate::inputs::flags;
use crate::inputs::quantity::Checker;
use crate::model_forms::{form_response, FormResponse, ModelForm};
use crate::resolve::DampingOrigin;

/// The question: the inputs, the configuration and the frequency grid (Hz).
#[derive(Debug, Clone, PartialEq)]
pub struct ResponseRequest {
    pub inputs: Inputs,
    pub configuration: Configuration,
    pub from_hz: f64,
    pub to_hz: f64,
    pub points: usize,
    /// A better model form to sweep beside the multiple-scales branches (`--model`).
    pub form: ModelForm,
}

/// The model behind the response.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResponseModel {
    pub first_natural_frequency_hz: f64,
    pub damping_ratio: f64,
    pub damping: DampingOrigin,
}

/// The answer: one row per voltage and frequency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResponseAnswer {
    #[serde(flatten)]
    pub provenance: Provenance,
    pub variant: String,
    pub options: StructuralOptions,
    pub model: ResponseModel,
    pub results: Vec<FrequencyPoint>,
    /// The same grid in the better model form asked for, swept up and down, with verdicts.
    pub model_form: Option<FormResponse>,
}

/// The grid's frequencies (Hz), checked by the rule of a drive frequency and the count rule of
/// a figure's frequencies.
pub fn grid(from_hz: f64, to_hz: f64, points: usize) -> Result<Vec<f64>> {
    let (from, _) = flags::checked("--from", from_hz)?;
    let (to, _) = flags::checked("--to", to_hz)?;
    if to <= from {
        return Err(Error::invalid(
            "--to",
            to,
            format!("must be above --from = {from} Hz"),
        ));
    }
    let given = format!("--points {points}");
    Checker::new(&given).count(
        "frequency_response.points",
        points,
        2,
        MAX_FREQUENCY_POINTS,
        "frequencies of a response",
    )?;
    Ok((0..points)
        .map(|i| from + (to - from) * i as f64 / (points - 1) as f64)
        .collect())
}

/// Two forms at the same points: each stable multiple-scales branch carries its disagreement
/// with the better form's nearest state at its voltage and frequency (swept up or down).
fn add_disagreement(results: &mut [FrequencyPoint], form: &FormResponse) {
    for p in results.iter_mut() {
        let tips: Vec<f64> = form
            .points
            .iter()
            .filter(|q| q.voltage_v == p.voltage_v && q.drive_hz == p.frequency_hz)
            .map(|q| q.tip_amplitude_m)
            .collect();
        for b in p.branches.iter_mut().filter(|b| b.stable) {
            let nearest = tips
                .iter()
                .map(|&t| form_disagreement(b.amplitude_m, t))
                .min_by(|x, y| x.value.total_cmp(&y.value));
            if let Some(check) = nearest {
                b.validity = b.validity.with([check]);
            }
        }
    }
}

/// Answer the question; `progress(total)` is called once per point, `total` the number of
/// points of the run.
pub fn response(request: &ResponseRequest, progress: &dyn Fn(usize)) -> Result<ResponseAnswer> {
    grid(request.from_hz, request.to_hz, request.points)?;
    let loaded = load(&request.inputs)?;
    let settled = loaded.resolve(&request.configuration, request.configuration.name())?;
    response_settled(&loaded, &settled, request, progress)
}

/// The same on inputs already loaded and a configuration already settled (`settled` is the
/// request's configuration resolved from `loaded`).
pub fn response_settled(
    loaded: &Loaded,
    settled: &Settled,
    request: &ResponseRequest,
    progress: &dyn Fn(usize),
) -> Result<ResponseAnswer> {
    let frequencies = grid(request.from_hz, request.to_hz, request.points)?;
    let name = request.configuration.name();
    let m = &settled.variant.model;
    m.check_damping()?;
    let mut results = vec![];
    let total = loaded.case.drive.voltages_v.len() * frequencies.len();
    for &volt in &loaded.case.drive.voltages_v {
        for &f in &frequencies {
            progress(total);
            results.push(frequency_point(m, volt, f)?);
        }
    }
    let model_form = form_response(m, request.form, &loaded.case.drive.voltages_v, &frequencies)
        .map_err(|e| e.context(format!("configuration `{name}`")))?;
    if let Some(f) = &model_form {
        add_disagreement(&mut results, f);
    }
    let strict = request.configuration.strict;
    for p in &results {
        for b in p.branches.iter().filter(|b| b.stable) {
            let what = format!(
                "branch {:.4} mm at {} Hz, {} V",
                b.amplitude_m * 1e3,
                p.frequency_hz,
                p.voltage_v
            );
            enforce(strict, &what, &b.validity)?;
        }
    }
    if let Some(f) = &model_form {
        for p in &f.points {
            let what = format!(
                "{} at {} Hz, {} V",
                f.form.spelling(),
                p.drive_hz,
                p.voltage_v
            );
            enforce(strict, &what, &p.validity)?;
        }
    }
    Ok(ResponseAnswer {
        model_form,
        provenance: loaded.provenance(settled),
        variant: name.to_string(),
        options: m.options,
        model: ResponseModel {
            first_natural_frequency_hz: m.coefficients.frequency_hz(),
            damping_ratio: m.damping_ratio,
            damping: settled.variant.damping.clone(),
        },
        results,
    })
}
