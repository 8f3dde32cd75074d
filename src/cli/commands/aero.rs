//! `piezowing aero`: cycle-averaged lift and thrust at one operating point, on the structural
//! solution (each voltage, or one) or on explicit kinematics, with the validity of the
//! structure and of the aerodynamics.

use piezowing_core::api::aero::{aero, AeroAnswer, AeroRequest, Kinematics};
use piezowing_core::model_forms::ModelForm;
use piezowing_replication::model::error::Result;

use super::answer::{answer, validity_lines};
use super::request::{configuration, inputs};
use crate::{AmplitudeArgs, ConfigArgs, InputArgs};

/// The operating point as given on the command line.
pub struct Point {
    pub speed: Option<f64>,
    pub theta_a_deg: Option<f64>,
    pub voltage: Option<f64>,
    pub aero_variant: Option<String>,
    pub tip_amplitude: Option<f64>,
    pub frequency_hz: Option<f64>,
    /// `--model`: the model form whose tip amplitude the wing flies with.
    pub model: String,
}

pub fn run(
    json: bool,
    input: &InputArgs,
    config: &ConfigArgs,
    amplitude: &AmplitudeArgs,
    p: Point,
) -> Result<()> {
    let request = AeroRequest {
        inputs: inputs(
            input,
            &[
                ("--speed", p.speed),
                ("--theta-a-deg", p.theta_a_deg),
                ("--voltage", p.voltage),
                ("--frequency-hz", p.frequency_hz),
            ],
        ),
        configuration: configuration(config, Some(amplitude)),
        aero_variant: p.aero_variant,
        kinematics: match p.tip_amplitude {
            Some(tip_amplitude_m) => Kinematics::Explicit { tip_amplitude_m },
            None => Kinematics::Structural,
        },
        form: ModelForm::parse("--model", &p.model)?,
    };
    let a = aero(&request)?;
    answer("aero", json, &a, Some(&a.provenance), || text(&a))
}

fn text(a: &AeroAnswer) -> String {
    let mut text = format!(
        "aerodynamics `{}` on structure `{}` ({}), U = {} m/s, theta_a = {:.3} deg\n",
        a.aero_variant,
        a.structure_variant,
        a.options.describe(),
        a.speed_m_s,
        a.theta_a_deg
    );
    if let Some(f) = &a.model_form {
        text += &format!("  tip amplitude: {f}\n");
    }
    for r in &a.results {
        text += &format!(
            "  {}: tip {:.4} mm at {:.2} Hz -> lift {:.5e} N ({:.4} g), thrust {:.5e} N\n",
            r.voltage_v
                .map(|v| format!("{v} V"))
                .unwrap_or_else(|| "explicit kinematics".into()),
            r.tip_amplitude_m * 1e3,
            r.frequency_hz,
            r.lift_n,
            r.lift_g,
            r.thrust_n,
        );
        text += &validity_lines(&r.validity);
    }
    text
}
