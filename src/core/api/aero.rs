//! The question `piezowing aero` asks: the cycle-averaged lift and thrust of one wing, and
//! the payload of a pair, at one operating point — on the structural solution at each voltage
//! or on explicit kinematics — with the validity of the structure and of the aerodynamics.

use serde::Serialize;

use piezowing_model::aero::options::AeroOptions;
use piezowing_model::aero::point::{aero_point, AeroPoint, OperatingPoint};
use piezowing_model::error::{Error, Result};
use piezowing_model::structure::steady::steady_result;
use piezowing_model::structure::verdict::amplitude_checks;
use piezowing_model::validity::{Check, Validity};

use crate::api::structure::StructureAnswer;
use crate::api::{enforce, load, Configuration, Damping, Inputs, Loaded, Provenance, Settled};
use crate::context::wing_aerodynamics;
use crate::inputs::aero::AeroVariantSpec;
use crate::inputs::flags;
use crate::model_forms::{form_answer, ModelForm};

/// How the wing moves.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Kinematics {
    /// The configuration's steady response at each voltage of the file (or `--voltage`).
    #[default]
    Structural,
    /// The mode-shape motion q = a cos Ωt with this tip amplitude a (m) at the file's drive
    /// frequency (or `--frequency-hz`), checked by the rule of a tip amplitude.
    Explicit { tip_amplitude_m: f64 },
}

/// The question. The speed, pitch, voltage and frequency are the file's, or what the flags
/// set in `inputs`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AeroRequest {
    pub inputs: Inputs,
    pub configuration: Configuration,
    /// A `[aero.variants.NAME]`; default: the one named like the structural configuration.
    pub aero_variant: Option<String>,
    pub kinematics: Kinematics,
    /// The model form whose tip amplitude the wing flies with (`--model`).
    pub form: ModelForm,
}

/// The answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AeroAnswer {
    #[serde(flatten)]
    pub provenance: Provenance,
    /// The structural configuration flown on.
    pub variant: String,
    pub options: AeroOptions,
    pub aero_variant: String,
    pub structure_variant: String,
    pub speed_m_s: f64,
    pub theta_a_deg: f64,
    /// Where the tip amplitude comes from when it is not the single mode's: the model form,
    /// and that the motion keeps the single mode's shape scaled to that tip.
    pub model_form: Option<String>,
    pub results: Vec<AeroPoint>,
}

/// A question's inputs loaded, its aerodynamic configuration chosen and its structural one
/// settled: what [`aero`] and [`aero_curve`] fly on, and what a caller asking several
/// questions of one request (the explorer) settles once.
pub struct Flight {
    pub loaded: Loaded,
    /// The `[aero.variants.NAME]` flown.
    pub name: String,
    pub spec: AeroVariantSpec,
    /// The structural configuration it flies on, its damping settled.
    pub settled: Settled,
    explicit_tip: Option<f64>,
}

/// One motion flown: the voltage of its structural solution (none for explicit kinematics),
/// its tip amplitude (m) and the checks the aerodynamics inherit from it.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    pub voltage_v: Option<f64>,
    pub tip_amplitude_m: f64,
    pub checks: Vec<Check>,
}

/// Check the request, load its inputs, choose its aerodynamic configuration (named like the
/// structural one unless `--aero-variant` names it) and settle the structure it flies on.
pub fn prepare(request: &AeroRequest) -> Result<Flight> {
    let explicit_tip = match request.kinematics {
        Kinematics::Explicit { tip_amplitude_m } => {
            Some(flags::checked("--tip-amplitude", tip_amplitude_m)?.0)
        }
        Kinematics::Structural => None,
    };
    if explicit_tip.is_some() && request.form != ModelForm::Single {
        return Err(Error::invalid(
            "--model",
            request.form.spelling(),
            "applies to the structural kinematics, not to --tip-amplitude (which gives the tip itself)",
        ));
    }
    let loaded = load(&request.inputs)?;
    let case = &loaded.case;
    let aero = case.aero()?;
    let named = request.configuration.variant.is_some();
    let name = request
        .aero_variant
        .clone()
        .unwrap_or_else(|| request.configuration.name().to_string());
    let spec = aero
        .variant(&name, &case.file)
        .map_err(|e| {
            if request.aero_variant.is_some() {
                e
            } else {
                e.context(format!(
                    "--variant {name} names no [aero.variants.{name}]; choose one with --aero-variant"
                ))
            }
        })?
        .clone();
    if named && request.aero_variant.is_some() && request.configuration.name() != spec.structure {
        return Err(Error::invalid(
            "--variant",
            request.configuration.name(),
            format!(
                "conflicts with --aero-variant {name}, which flies on the structural configuration `{}`",
                spec.structure
            ),
        ));
    }
    // Explicit kinematics do not depend on the damping: the one of the unchanged file serves.
    let mut configuration = request.configuration.clone();
    if explicit_tip.is_some() && configuration.damping == Damping::AsConfigured {
        configuration.damping = Damping::KeepUnchanged;
    }
    let settled = loaded.resolve(&configuration, &spec.structure)?;
    Ok(Flight {
        loaded,
        name,
        spec,
        settled,
        explicit_tip,
    })
}

/// The motions a request flies: the explicit tip; else at each voltage the better form's tip
/// with its verdict (`--model`), or the single mode's steady tip with its checks.
pub fn motions(request: &AeroRequest, flight: &Flight) -> Result<Vec<Motion>> {
    let model = &flight.settled.variant.model;
    if let Some(tip) = flight.explicit_tip {
        return Ok(vec![Motion {
            voltage_v: None,
            tip_amplitude_m: tip,
            checks: amplitude_checks(model, tip),
        }]);
    }
    let voltages = &flight.loaded.case.drive.voltages_v;
    if let Some(f) = form_answer(model, request.form, voltages)? {
        return Ok(f
            .results
            .iter()
            .map(|r| Motion::structural(r.voltage_v, r.tip_amplitude_m, &r.validity))
            .collect());
    }
    voltages
        .iter()
        .map(|&v| {
            let r = steady_result(model, v).map_err(|e| {
                e.context(format!(
                    "structure `{}` at {v} V",
                    flight.settled.variant.name
                ))
            })?;
            Ok(Motion::structural(v, r.tip_amplitude_m, &r.validity))
        })
        .collect()
}

/// The motions of a structure answer, as [`motions`] finds them for the same request: the
/// better form's results where it has them, else the single mode's.
pub fn motions_of(answer: &StructureAnswer) -> Vec<Motion> {
    match &answer.model_form {
        Some(f) => f
            .results
            .iter()
            .map(|r| Motion::structural(r.voltage_v, r.tip_amplitude_m, &r.validity))
            .collect(),
        None => answer
            .results
            .iter()
            .map(|r| Motion::structural(r.voltage_v, r.tip_amplitude_m, &r.validity))
            .collect(),
    }
}

impl Motion {
    /// The motion of a structural solution at `voltage_v` (V) with its tip (m) and verdict.
    fn structural(voltage_v: f64, tip_amplitude_m: f64, validity: &Validity) -> Self {
        Motion {
            voltage_v: Some(voltage_v),
            tip_amplitude_m,
            checks: validity.checks.clone(),
        }
    }
}

/// Answer the question (Eqs. 24–28 on Eq. 14's motion).
pub fn aero(request: &AeroRequest) -> Result<AeroAnswer> {
    let flight = prepare(request)?;
    let motions = motions(request, &flight)?;
    fly(request, &flight, &motions)
}

/// Lift, thrust and payload of `flight` on each of `motions` at the file's operating point.
pub fn fly(request: &AeroRequest, flight: &Flight, motions: &[Motion]) -> Result<AeroAnswer> {
    let case = &flight.loaded.case;
    let aero = case.aero()?;
    let wing = wing_aerodynamics(case, &flight.settled.variant, flight.spec.options)?;
    let operating = |tip: f64| OperatingPoint {
        speed_m_s: aero.operating.flight_speed_m_s,
        theta_a_rad: aero.operating.theta_a_rad,
        tip_amplitude_m: tip,
    };
    let mut results = vec![];
    for m in motions {
        let p = aero_point(
            &wing,
            &operating(m.tip_amplitude_m),
            m.voltage_v,
            &m.checks,
            case.length_m(),
            case.pair_weight_g(),
        )?;
        enforce(
            request.configuration.strict,
            &format!("aerodynamics `{}`", flight.name),
            &p.validity,
        )?;
        results.push(p);
    }
    let model_form = (request.form != ModelForm::Single).then(|| {
        format!(
            "the tip amplitude of --model {}, the motion in the single mode's shape scaled to it",
            request.form.spelling()
        )
    });
    Ok(AeroAnswer {
        provenance: flight.loaded.provenance(&flight.settled),
        variant: flight.settled.variant.name.clone(),
        options: flight.spec.options,
        aero_variant: flight.name.clone(),
        structure_variant: flight.spec.structure.clone(),
        speed_m_s: aero.operating.flight_speed_m_s,
        theta_a_deg: aero.operating.theta_a_rad.to_degrees(),
        model_form,
        results,
    })
}

/// What an [`AeroCurve`] varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CurveAxis {
    /// The flight speed U (m/s), at the file's θ_a (Figs. 13–15).
    SpeedMS,
    /// The flapping-axis pitch θ_a (deg), at the file's flight speed (Figs. 11–12).
    ThetaADeg,
}

/// Lift, thrust and payload along one axis at the first voltage's steady tip (or the explicit
/// tip), each point the `aero` subcommand's row with its verdict at that speed or pitch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AeroCurve {
    pub axis: CurveAxis,
    pub aero_variant: String,
    /// The other operating value, held: θ_a (deg) along the speed, U (m/s) along θ_a.
    pub held: f64,
    pub values: Vec<f64>,
    pub points: Vec<AeroPoint>,
}

/// The curve along `axis` at `values` (m/s or deg) on one motion: the same flight as
/// [`aero`] (Eqs. 24–28), one operating value changed per point.
pub fn aero_curve(
    flight: &Flight,
    motion: &Motion,
    axis: CurveAxis,
    values: &[f64],
) -> Result<AeroCurve> {
    let case = &flight.loaded.case;
    let aero = case.aero()?;
    let wing = wing_aerodynamics(case, &flight.settled.variant, flight.spec.options)?;
    let (speed, theta) = (aero.operating.flight_speed_m_s, aero.operating.theta_a_rad);
    let points = values
        .iter()
        .map(|&x| {
            let (speed_m_s, theta_a_rad) = match axis {
                CurveAxis::SpeedMS => (x, theta),
                CurveAxis::ThetaADeg => (speed, x.to_radians()),
            };
            aero_point(
                &wing,
                &OperatingPoint {
                    speed_m_s,
                    theta_a_rad,
                    tip_amplitude_m: motion.tip_amplitude_m,
                },
                motion.voltage_v,
                &motion.checks,
                case.length_m(),
                case.pair_weight_g(),
            )
        })
        .collect::<Result<_>>()?;
    Ok(AeroCurve {
        axis,
        aero_variant: flight.name.clone(),
        held: match axis {
            CurveAxis::SpeedMS => theta.to_degrees(),
            CurveAxis::ThetaADeg => speed,
        },
        values: values.to_vec(),
        points,
    })
}
