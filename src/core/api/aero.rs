//! The question `piezowing aero` asks: the cycle-averaged lift and thrust of one wing, and
//! the payload of a pair, at one operating point — on the structural solution at each voltage
//! or on explicit kinematics — with the validity of the structure and of the aerodynamics.

use serde::Serialize;

use piezowing_model::aero::options::AeroOptions;
use piezowing_model::aero::point::{aero_point, AeroPoint, OperatingPoint};
use piezowing_model::error::{Error, Result};
use piezowing_model::structure::steady::steady_result;
use piezowing_model::structure::verdict::amplitude_checks;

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
/// settled: what [`aero`] and [`aero_curve`] fly on.
struct Prepared {
    loaded: Loaded,
    name: String,
    spec: AeroVariantSpec,
    settled: Settled,
    explicit_tip: Option<f64>,
}

/// Check the request, load its inputs, choose its aerodynamic configuration (named like the
/// structural one unless `--aero-variant` names it) and settle the structure it flies on.
fn prepare(request: &AeroRequest) -> Result<Prepared> {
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
    Ok(Prepared {
        loaded,
        name,
        spec,
        settled,
        explicit_tip,
    })
}

/// Answer the question (Eqs. 24–28 on Eq. 14's motion).
pub fn aero(request: &AeroRequest) -> Result<AeroAnswer> {
    let Prepared {
        loaded,
        name,
        spec,
        settled,
        explicit_tip,
    } = prepare(request)?;
    let case = &loaded.case;
    let aero = case.aero()?;
    let model = &settled.variant.model;
    let wing = wing_aerodynamics(case, &settled.variant, spec.options)?;
    let operating = |tip: f64| OperatingPoint {
        speed_m_s: aero.operating.flight_speed_m_s,
        theta_a_rad: aero.operating.theta_a_rad,
        tip_amplitude_m: tip,
    };
    let mut results = vec![];
    let mut point = |voltage: Option<f64>, tip: f64, structural: &[_]| -> Result<()> {
        let p = aero_point(
            &wing,
            &operating(tip),
            voltage,
            structural,
            case.length_m(),
            case.pair_weight_g(),
        )?;
        enforce(
            request.configuration.strict,
            &format!("aerodynamics `{name}`"),
            &p.validity,
        )?;
        results.push(p);
        Ok(())
    };
    match explicit_tip {
        Some(tip) => point(None, tip, &amplitude_checks(model, tip))?,
        None => match form_answer(model, request.form, &case.drive.voltages_v)? {
            // The better form's tip, its verdict the form's convergence check.
            Some(f) => {
                for r in &f.results {
                    point(Some(r.voltage_v), r.tip_amplitude_m, &r.validity.checks)?;
                }
            }
            None => {
                for &v in &case.drive.voltages_v {
                    let r = steady_result(model, v).map_err(|e| {
                        e.context(format!("structure `{}` at {v} V", settled.variant.name))
                    })?;
                    point(Some(v), r.tip_amplitude_m, &r.validity.checks)?;
                }
            }
        },
    }
    let model_form = (request.form != ModelForm::Single).then(|| {
        format!(
            "the tip amplitude of --model {}, the motion in the single mode's shape scaled to it",
            request.form.spelling()
        )
    });
    Ok(AeroAnswer {
        provenance: loaded.provenance(&settled),
        variant: settled.variant.name.clone(),
        options: spec.options,
        aero_variant: name.clone(),
        structure_variant: spec.structure.clone(),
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

/// The curve of `request` along `axis` at `values` (m/s or deg): the same flight as [`aero`]
/// (Eqs. 24–28), one operating value changed per point.
pub fn aero_curve(request: &AeroRequest, axis: CurveAxis, values: &[f64]) -> Result<AeroCurve> {
    let p = prepare(request)?;
    let case = &p.loaded.case;
    let aero = case.aero()?;
    let model = &p.settled.variant.model;
    let wing = wing_aerodynamics(case, &p.settled.variant, p.spec.options)?;
    let voltage = case.drive.voltages_v[0];
    let (voltage, tip, structural) = match (p.explicit_tip, request.form) {
        (Some(tip), _) => (None, tip, amplitude_checks(model, tip)),
        (None, ModelForm::Single) => {
            let r = steady_result(model, voltage)?;
            (Some(voltage), r.tip_amplitude_m, r.validity.checks)
        }
        (None, form) => {
            let f = form_answer(model, form, &[voltage])?
                .ok_or_else(|| Error::invalid("--model", form.spelling(), "answers no voltage"))?;
            let r = &f.results[0];
            (Some(voltage), r.tip_amplitude_m, r.validity.checks.clone())
        }
    };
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
                    tip_amplitude_m: tip,
                },
                voltage,
                &structural,
                case.length_m(),
                case.pair_weight_g(),
            )
        })
        .collect::<Result<_>>()?;
    Ok(AeroCurve {
        axis,
        aero_variant: p.name,
        held: match axis {
            CurveAxis::SpeedMS => theta.to_degrees(),
            CurveAxis::ThetaADeg => speed,
        },
        values: values.to_vec(),
        points,
    })
}
