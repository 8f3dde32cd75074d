//! The book's explorer as a question of the core: what it starts from ([`schema`], written by
//! the pipeline into the book), what the page sends ([`request`]), and one redraw
//! ([`explore`]). A redraw asks the questions the command lines it prints ask, through the same
//! functions — [`structure`](crate::api::structure::structure),
//! [`aero`](crate::api::aero::aero), [`response`](crate::api::response::response),
//! [`aero_curve`] — with the same inputs, so its numbers are theirs to the last bit: the
//! explorer itself builds no model and flies no wing.

pub mod command;
pub mod request;
pub mod schema;

use std::f64::consts::PI;

use serde::Serialize;

use piezowing_model::choice::Choice;
use piezowing_model::error::Result;
use piezowing_model::structure::frequency_point::BranchPoint;
use piezowing_model::structure::galerkin::GalerkinCoefficients;
use piezowing_model::structure::mms;
use piezowing_model::structure::model::StructuralModel;
use piezowing_model::structure::steady::SteadyResult;
use piezowing_model::validity::{check_descriptions, CheckDescription, MMS_DETUNING_LIMIT};

use crate::api::aero::{
    aero_curve, fly, motions_of, prepare, AeroAnswer, AeroCurve, AeroRequest, CurveAxis, Flight,
    Kinematics, Motion,
};
use crate::api::document::ErrorBody;
use crate::api::response::{response_settled, ResponseAnswer, ResponseRequest};
use crate::api::structure::{structure_settled, StructureRequest};
use crate::model_forms::FormAnswer;
use crate::resolve::DampingOrigin;

pub use command::Commands;
pub use request::{settle, ExploreRequest, Settled, Subcommand};
pub use schema::{ExplorerData, ResponseFraming, Slider};

/// A panel's result, or why there is none: `{"ok": …}`, or `{"error": {"kind", "message",
/// "key"}}` as the command line's error document has it.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Panel<T> {
    Ok(T),
    Error(ErrorBody),
}

impl<T> Panel<T> {
    fn of(r: Result<T>) -> Self {
        match r {
            Ok(t) => Panel::Ok(t),
            Err(e) => Panel::Error(ErrorBody::of(&e)),
        }
    }
}

/// The model the inputs define.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelSummary {
    /// First natural frequency of the Galerkin model (Hz).
    pub first_natural_frequency_hz: f64,
    pub drive_frequency_hz: f64,
    pub damping_ratio: f64,
    /// Where ζ comes from (`damping.kind` of the command line's JSON): `calibrated`,
    /// `kept_from_calibration`, `assumed` or `given`.
    pub damping_kind: String,
    pub coefficients: GalerkinCoefficients,
    /// Wing length l (m).
    pub length_m: f64,
    /// The weight of a pair of wings with their PZT layers (g): the layers as they are.
    pub pair_weight_g: f64,
}

/// Lift and thrust at the operating point: the `aero` subcommand's row, and the pair.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AeroResult {
    /// The `[aero.variants.NAME]` flown, and its description.
    pub aero_variant: String,
    pub description: String,
    /// What the reported lift of one wing is: the meaning of the span-integral option.
    pub span_integral: String,
    pub speed_m_s: f64,
    pub theta_a_deg: f64,
    /// The pair: twice one wing (N, g).
    pub pair_lift_n: f64,
    pub pair_lift_g: f64,
    pub pair_thrust_n: f64,
    /// The model form whose tip the wing flies on, where it is not the single mode.
    pub model_form: Option<String>,
    /// The `aero` subcommand's row: lift, thrust, payload and their verdict.
    #[serde(flatten)]
    pub point: piezowing_model::aero::point::AeroPoint,
}

/// The frequency response drawn: every branch at each frequency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Response {
    pub voltage_v: f64,
    pub from_hz: f64,
    pub to_hz: f64,
    pub points: usize,
    pub frequencies_hz: Vec<f64>,
    /// Per frequency, every solution ascending, as `piezowing frequency-response` gives it.
    pub branches: Vec<Vec<BranchPoint>>,
    /// The detuning limit of the first-order expansion, |Ω − ω|/ω (1).
    pub detuning_limit: f64,
    /// Where the detuning check passes (Hz).
    pub expansion_range_hz: (f64, f64),
}

impl AeroResult {
    /// The first row of an `aero` answer, with the pair's values and the configuration's
    /// description.
    fn of(mut a: AeroAnswer, description: &str) -> Self {
        let point = a.results.remove(0);
        AeroResult {
            description: description.to_string(),
            span_integral: a.options.span_integral.meaning().to_string(),
            speed_m_s: a.speed_m_s,
            theta_a_deg: a.theta_a_deg,
            pair_lift_n: 2.0 * point.lift_n,
            pair_lift_g: 2.0 * point.lift_g,
            pair_thrust_n: 2.0 * point.thrust_n,
            model_form: a.model_form,
            aero_variant: a.aero_variant,
            point,
        }
    }
}

impl Response {
    /// The chart of a `frequency-response` answer at one voltage over `range` (Hz), with the
    /// band where the detuning check passes around the natural frequency (Hz).
    fn of(a: ResponseAnswer, voltage_v: f64, range: (f64, f64), natural_hz: f64) -> Self {
        Response {
            voltage_v,
            from_hz: range.0,
            to_hz: range.1,
            points: a.results.len(),
            frequencies_hz: a.results.iter().map(|p| p.frequency_hz).collect(),
            branches: a.results.into_iter().map(|p| p.branches).collect(),
            detuning_limit: MMS_DETUNING_LIMIT,
            expansion_range_hz: (
                natural_hz * (1.0 - MMS_DETUNING_LIMIT),
                natural_hz * (1.0 + MMS_DETUNING_LIMIT),
            ),
        }
    }
}

/// The lift curves at the operating tip: against the flight speed and against θ_a.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Curves {
    pub speed: AeroCurve,
    pub theta_a: AeroCurve,
}

/// Everything one redraw shows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Explored {
    pub configuration: String,
    /// The request as read (the export's and the permalink's inputs).
    pub request: ExploreRequest,
    pub voltage_v: f64,
    pub model: ModelSummary,
    /// The `structure` subcommand's result at the voltage.
    pub structure: Panel<SteadyResult>,
    /// The better model form asked for, at the voltage (`--model`), with its verdict.
    pub model_form: Option<Panel<FormAnswer>>,
    pub aero: Panel<AeroResult>,
    /// The lift curves, where asked for with the point ([`explore`]); the page draws them just
    /// after the point ([`explore_point`], [`CurveSource::curves`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub curves: Option<Panel<Curves>>,
    pub response: Panel<Response>,
    pub commands: Commands,
    /// Inputs outside the plausibility envelope, and what settling did.
    pub warnings: Vec<String>,
    /// What each named check means (each check of a result carries only its name).
    pub checks: Vec<CheckDescription>,
}

/// The chart's frequency range (Hz): the drive, the first natural frequency and the peak of
/// the resonant branch — the backbone Ω(a) of Eq. (13) at the largest amplitude of the
/// response equation, a_max = c4/c1 (where the detuning term vanishes) — the peak kept within
/// `max_over_natural` of the natural frequency; widened by `margin` on each side and rounded
/// outward to two significant digits.
pub fn response_range(
    model: &StructuralModel,
    voltage_v: f64,
    framing: &ResponseFraming,
) -> (f64, f64) {
    let natural_hz = model.coefficients.frequency_hz();
    let drive_hz = model.drive_hz();
    let (eq, _) = model.mms_at(voltage_v, model.drive_rad_s);
    let mut lo = natural_hz.min(drive_hz);
    let mut hi = natural_hz.max(drive_hz);
    if eq.c1 > 0.0 {
        let peak_amplitude_m = eq.c4 / eq.c1;
        let peak_hz = mms::backbone_rad_s(
            &model.coefficients,
            peak_amplitude_m,
            model.options.mms_equation,
        ) / (2.0 * PI);
        if peak_hz.is_finite() {
            let peak_hz = peak_hz.clamp(
                natural_hz / framing.max_over_natural,
                natural_hz * framing.max_over_natural,
            );
            lo = lo.min(peak_hz);
            hi = hi.max(peak_hz);
        }
    }
    (
        round_outward(lo * (1.0 - framing.margin), f64::floor),
        round_outward(hi * (1.0 + framing.margin), f64::ceil),
    )
}

/// `x` > 0 rounded by `direction` (floor or ceil) to two significant digits, as the double
/// nearest to that decimal (so it prints short).
fn round_outward(x: f64, direction: fn(f64) -> f64) -> f64 {
    let exponent = x.log10().floor() as i32 - 1;
    if exponent >= 0 {
        let step = 10f64.powi(exponent);
        direction(x / step) * step
    } else {
        let scale = 10f64.powi(-exponent);
        direction(x * scale) / scale
    }
}

/// `points` values evenly over a slider's range.
fn over(slider: &Slider, points: usize) -> Vec<f64> {
    (0..points)
        .map(|i| slider.from + (slider.to - slider.from) * i as f64 / (points - 1) as f64)
        .collect()
}

/// The damping's kind as the command line's JSON names it.
fn damping_kind(origin: &DampingOrigin) -> &'static str {
    match origin {
        DampingOrigin::Assumed => "assumed",
        DampingOrigin::Calibrated(_) => "calibrated",
        DampingOrigin::KeptFromCalibration(_) => "kept_from_calibration",
        DampingOrigin::Given => "given",
    }
}

/// Everything one redraw shows, for the request, with its lift curves ([`Curves`]). A refused
/// input (a value outside its key's rule, an unknown configuration) or a configuration that
/// cannot be settled is the error; a panel without a result says why, with the error's kind.
pub fn explore(data: &ExplorerData, request: &ExploreRequest) -> Result<Explored> {
    let (mut explored, source) = explore_point(data, request)?;
    explored.curves = Some(source.curves());
    Ok(explored)
}

/// The point of a redraw without its lift curves, and what they are flown from: the page
/// draws the point first and the curves (two sweeps of cycle averages, most of a redraw's
/// work in a strip-integrated configuration) just after, from the same flight and motion.
pub fn explore_point(
    data: &ExplorerData,
    request: &ExploreRequest,
) -> Result<(Explored, CurveSource)> {
    let s = settle(data, request)?;
    let name = &s.configuration.name;
    let settling = s.settling();
    let aero_request = AeroRequest {
        inputs: s.inputs(Subcommand::Aero),
        configuration: settling.clone(),
        aero_variant: s.aero_variant.clone(),
        kinematics: Kinematics::Structural,
        form: s.form,
    };
    // Every value checked and the configuration settled once, with the aerodynamic flags too,
    // before any panel computes; every panel asks its question on them.
    let flight = prepare(&aero_request)?;
    let (loaded, settled) = (&flight.loaded, &flight.settled);
    let model = &settled.variant.model;
    let framing = &data.presentation.frequency_response;
    let structure = structure_settled(
        loaded,
        settled,
        &StructureRequest {
            inputs: s.inputs(Subcommand::Structure),
            configuration: settling.clone(),
            form: s.form,
        },
    );
    let motions = structure
        .as_ref()
        .map(motions_of)
        .map_err(|e| e.clone().context("no structural solution to fly on"));
    let (steady, model_form) = match structure {
        Ok(mut a) => (Panel::Ok(a.results.remove(0)), a.model_form.map(Panel::Ok)),
        Err(e) => (
            Panel::of(Err(e.clone())),
            (!s.form.is_single()).then(|| Panel::of(Err(e))),
        ),
    };
    let aero_panel = Panel::of(
        motions
            .clone()
            .and_then(|m| fly(&aero_request, &flight, &m))
            .map(|a| AeroResult::of(a, &flight.spec.description)),
    );
    let (from_hz, to_hz) = response_range(model, s.voltage_v, framing);
    let natural_hz = model.coefficients.frequency_hz();
    let response = Panel::of(
        response_settled(
            loaded,
            settled,
            &ResponseRequest {
                inputs: s.inputs(Subcommand::FrequencyResponse),
                configuration: settling,
                from_hz,
                to_hz,
                points: framing.points,
                form: Default::default(),
            },
            &|_| {},
        )
        .map(|a| Response::of(a, s.voltage_v, (from_hz, to_hz), natural_hz)),
    );
    let provenance = loaded.provenance(settled);
    let mut warnings = provenance.warnings;
    warnings.extend(provenance.notes);
    let explored = Explored {
        configuration: name.clone(),
        request: request.clone(),
        voltage_v: s.voltage_v,
        model: ModelSummary {
            first_natural_frequency_hz: natural_hz,
            drive_frequency_hz: model.drive_hz(),
            damping_ratio: model.damping_ratio,
            damping_kind: damping_kind(&settled.variant.damping).into(),
            coefficients: model.coefficients,
            length_m: model.length_m,
            pair_weight_g: loaded.case.pair_weight_g(),
        },
        commands: command::commands(&s, from_hz, to_hz, framing.points),
        structure: steady,
        model_form,
        aero: aero_panel,
        curves: None,
        response,
        warnings,
        checks: check_descriptions(),
    };
    let sliders = &data.presentation.sliders;
    let points = data.presentation.curve_points;
    let source = CurveSource {
        motion: motions.map(|m| m[0].clone()),
        speeds_m_s: over(&sliders.flight_speed_m_s, points),
        thetas_a_deg: over(&sliders.theta_a_deg, points),
        flight,
    };
    Ok((explored, source))
}

/// What a redraw's lift curves are flown from: its prepared flight, the motion of its
/// structure (or why there is none), and the speeds (m/s) and pitches θa (deg) of the curves.
pub struct CurveSource {
    flight: Flight,
    motion: Result<Motion>,
    speeds_m_s: Vec<f64>,
    thetas_a_deg: Vec<f64>,
}

impl CurveSource {
    /// The lift curves against the flight speed and against θa, each point the `aero` row of
    /// its operating point ([`aero_curve`]).
    pub fn curves(&self) -> Panel<Curves> {
        Panel::of(self.motion.clone().and_then(|m| {
            Ok(Curves {
                speed: aero_curve(&self.flight, &m, CurveAxis::SpeedMS, &self.speeds_m_s)?,
                theta_a: aero_curve(&self.flight, &m, CurveAxis::ThetaADeg, &self.thetas_a_deg)?,
            })
        }))
    }
}
