//! What the page sends, and what it changes: each value is compared with its configuration's
//! own, and a changed one becomes the option of the command line that sets it (`--set KEY=V`,
//! `--voltage`, `--speed`, `--theta-a-deg`, `--damping-ratio`). The rules those options pass
//! are the core's own, applied when the inputs are loaded: the explorer checks nothing itself.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use piezowing_model::error::{Error, Result};
use piezowing_model::structure::beam::Actuation;

use crate::api::{Configuration as Settling, Damping, Inputs};
use crate::inputs::flags::file_override;
use crate::inputs::overrides::Overrides;
use crate::model_forms::ModelForm;

use super::schema::{Configuration, ExplorerData};

/// The page's inputs: the configuration and one value per control, in SI units (θ_a in
/// degrees, as `--theta-a-deg` takes it). `None` is a field whose text is not a number.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExploreRequest {
    pub configuration: String,
    pub voltage_v: Option<f64>,
    pub drive_hz: Option<f64>,
    pub piezo_length_m: Option<f64>,
    pub piezo_thickness_m: Option<f64>,
    /// d31 of the patch (m/V), negative for PZT.
    pub d31_m_v: Option<f64>,
    pub substrate_thickness_m: Option<f64>,
    /// The wing's (substrate's) length l (m).
    pub wing_length_m: Option<f64>,
    /// The wing's chord, the substrate's width (m).
    pub chord_m: Option<f64>,
    pub damping_ratio: Option<f64>,
    pub theta_a_deg: Option<f64>,
    pub flight_speed_m_s: Option<f64>,
    /// An `[aero.variants.NAME]` flown instead of the configuration's own (`--aero-variant`).
    #[serde(default)]
    pub aero_variant: Option<String>,
    /// The model form answering beside the single mode: `single`, `modes` or `exact`
    /// (`--model`); the lift flies on its tip.
    #[serde(default)]
    pub form: Option<String>,
    /// Aerodynamic options (key under `options` → spelling) of the configuration flown; one
    /// that differs from the file's is `--set aero.variants.NAME.options.KEY=VALUE`.
    #[serde(default)]
    pub aero_options: BTreeMap<String, String>,
}

/// A value of the wing file the page changes: the request's value, the configuration's own,
/// and the key `--set` writes it to.
struct FileValue {
    key: &'static str,
    value: f64,
    start: f64,
}

/// The request read against its configuration: its values, and the command line's options for
/// those that differ from the configuration's own.
#[derive(Debug, Clone)]
pub struct Settled<'a> {
    pub configuration: &'a Configuration,
    pub voltage_v: f64,
    pub theta_a_deg: f64,
    pub flight_speed_m_s: f64,
    pub damping_ratio: f64,
    /// `--set KEY=VALUE` of each changed file value, in the controls' order.
    pub sets: Vec<String>,
    pub damping_changed: bool,
    pub theta_a_changed: bool,
    pub speed_changed: bool,
    pub aero_variant: Option<String>,
    pub form: ModelForm,
}

/// A number, or the message that it is not one.
fn number(key: &str, value: Option<f64>, unit: &str) -> Result<f64> {
    match value {
        Some(v) if v.is_finite() => Ok(v),
        Some(v) => Err(Error::invalid(
            key,
            v,
            format!("must be a finite number ({unit})"),
        )),
        None => Err(Error::invalid(
            key,
            "(not a number)",
            format!("must be a finite number ({unit})"),
        )),
    }
}

/// Read the request against the configuration it names.
pub fn settle<'a>(data: &'a ExplorerData, r: &ExploreRequest) -> Result<Settled<'a>> {
    let c = data
        .configuration(&r.configuration)
        .map_err(|e| Error::invalid("configuration", &r.configuration, e))?;
    let b = &c.beam;
    let d31_start = match b.piezo.actuation {
        Actuation::D31 { d31_m_v } => Some(d31_m_v),
        Actuation::H31 { .. } => None,
    };
    let d31 = number("d31", r.d31_m_v, "m/V")?;
    if d31_start.is_none() {
        return Err(Error::invalid(
            "d31",
            d31,
            format!("configuration `{}` is actuated by h31, not d31", c.name),
        ));
    }
    let values = [
        FileValue {
            key: "drive.frequency",
            value: number("drive frequency", r.drive_hz, "Hz")?,
            start: c.drive_hz,
        },
        FileValue {
            key: "structure.piezo.length",
            value: number("piezo length", r.piezo_length_m, "m")?,
            start: b.piezo.layer.length_m,
        },
        FileValue {
            key: "structure.piezo.thickness",
            value: number("piezo thickness", r.piezo_thickness_m, "m")?,
            start: b.piezo.layer.thickness_m,
        },
        FileValue {
            key: "structure.piezo.actuation.d31",
            value: d31,
            start: d31_start.unwrap_or(d31),
        },
        FileValue {
            key: "structure.substrate.thickness",
            value: number("substrate thickness", r.substrate_thickness_m, "m")?,
            start: b.substrate.thickness_m,
        },
        FileValue {
            key: "structure.substrate.length",
            value: number("wing length", r.wing_length_m, "m")?,
            start: b.substrate.length_m,
        },
        FileValue {
            key: "structure.substrate.width",
            value: number("chord", r.chord_m, "m")?,
            start: b.substrate.width_m,
        },
    ];
    let mut sets: Vec<String> = values
        .iter()
        .filter(|v| v.value != v.start)
        .map(|v| format!("{}={}", v.key, v.value))
        .collect();
    // The aerodynamic configuration flown: the one named, else the configuration's own.
    let flown = r.aero_variant.as_deref().unwrap_or(&c.aero.name);
    let own = c.aero.options.spellings();
    for (key, value) in &r.aero_options {
        let unchanged = flown == c.aero.name && own.iter().any(|(k, v)| k == key && v == value);
        if !unchanged {
            sets.push(format!("aero.variants.{flown}.options.{key}={value}"));
        }
    }
    let damping_ratio = number("damping ratio", r.damping_ratio, "1")?;
    let theta_a_deg = number("theta_a", r.theta_a_deg, "deg")?;
    let flight_speed_m_s = number("flight speed", r.flight_speed_m_s, "m/s")?;
    let form = match r.form.as_deref() {
        None => ModelForm::Single,
        Some(text) => ModelForm::parse("--model", text)?,
    };
    Ok(Settled {
        configuration: c,
        voltage_v: number("voltage", r.voltage_v, "V")?,
        sets,
        damping_changed: damping_ratio != c.damping.ratio,
        theta_a_changed: theta_a_deg != c.aero.theta_a_deg,
        speed_changed: flight_speed_m_s != c.aero.flight_speed_m_s,
        theta_a_deg,
        flight_speed_m_s,
        damping_ratio,
        aero_variant: r.aero_variant.clone().filter(|a| *a != c.aero.name),
        form,
    })
}

/// Which subcommand's options: the aerodynamic ones only for `aero`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Subcommand {
    Structure,
    Aero,
    FrequencyResponse,
}

impl Settled<'_> {
    /// The inputs the subcommand reads: the wing file found at run time (in the browser, the
    /// embedded copy) with the changed values, `--voltage`, and for `aero` its flags.
    pub fn inputs(&self, command: Subcommand) -> Inputs {
        let mut flags = vec![];
        let mut flag = |name: &'static str, value: f64| {
            flags.extend(file_override(name, value));
        };
        flag("--voltage", self.voltage_v);
        if command == Subcommand::Aero {
            if self.speed_changed {
                flag("--speed", self.flight_speed_m_s);
            }
            if self.theta_a_changed {
                flag("--theta-a-deg", self.theta_a_deg);
            }
        }
        Inputs {
            config: None,
            overrides: Overrides {
                sets: self.sets.clone(),
                flags,
            },
        }
    }

    /// How the damping is settled, as the command line's three ways: a changed ζ is given
    /// (`--damping-ratio`); an unchanged ζ of a changed wing is kept (`--keep-damping`:
    /// without it the `paper` configuration would re-fit its damping to the paper's 24 mm for
    /// the changed wing); an unchanged ζ of an unchanged wing is the file's.
    pub fn settling(&self) -> Settling {
        Settling {
            variant: Some(self.configuration.name.clone()),
            damping: if self.damping_changed {
                Damping::Given(self.damping_ratio)
            } else if self.sets.is_empty() {
                Damping::AsConfigured
            } else {
                Damping::KeepUnchanged
            },
            amplitude_source: None,
            strict: false,
        }
    }
}
