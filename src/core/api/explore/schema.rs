//! What the explorer starts from: the configurations of `data/params/wing.toml` as the pipeline
//! resolved them (the validated SI values, the options, the settled damping, the aerodynamic
//! configuration flown on each), the aerodynamic options a reader may change, and the
//! presentation settings of `data/params/explorer.toml`. The pipeline writes this as JSON into
//! `book/src/explorer/configurations.js` (registry entry `explorer`); the WebAssembly module
//! reads it back with the same types, so no value is typed twice.

use serde::{Deserialize, Serialize};

use piezowing_model::aero::delaurier::AeroConstants;
use piezowing_model::aero::options::{AeroOptions, SpanSampling};
use piezowing_model::numerics::periodic::IntegrationSettings;
use piezowing_model::structure::beam::Beam;
use piezowing_model::structure::options::StructuralOptions;

/// The version of this schema; the module refuses data of another version.
pub const SCHEMA_VERSION: u32 = 2;

/// Everything the explorer starts from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExplorerData {
    pub schema_version: u32,
    /// The parameter files the values come from, as the repository names them.
    pub sources: Vec<String>,
    /// The title of the wing file.
    pub title: String,
    /// The structural configurations, `paper` first.
    pub configurations: Vec<Configuration>,
    /// The aerodynamic options a reader may change, each with its values and their meanings
    /// (`--set aero.variants.NAME.options.KEY=VALUE`).
    pub aero_options: Vec<OptionChoices>,
    pub presentation: Presentation,
}

/// One structural configuration with the aerodynamic configuration named like it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Configuration {
    /// `paper` or `consistent` (the `--variant` of the command line).
    pub name: String,
    pub description: String,
    /// The validated structure (SI).
    pub beam: Beam,
    /// The quoted masses of Table 2 (kg): (substrate, piezo), where given.
    pub quoted_masses_kg: (Option<f64>, Option<f64>),
    pub options: StructuralOptions,
    /// The drive frequency of the file (Hz).
    pub drive_hz: f64,
    /// The voltage amplitudes of the file (V).
    pub voltages_v: Vec<f64>,
    pub integration: IntegrationSettings,
    pub damping: Damping,
    pub aero: AeroConfiguration,
}

/// The damping ratio a configuration resolves to, and where it comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Damping {
    /// ζ of Eq. (11), μ = 2ζω (1).
    pub ratio: f64,
    /// `calibrated` (fitted to a paper number) or `assumed` (stated in the file).
    pub origin: String,
    /// For a calibrated ζ: what it was fitted to.
    pub calibration: Option<DampingCalibration>,
}

/// The fit behind a calibrated damping ratio.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DampingCalibration {
    /// The key of the paper's number in `paper_targets.toml` (`tip_amplitude_90V`).
    pub target: String,
    pub voltage_v: f64,
    /// The paper's tip amplitude (m).
    pub target_m: f64,
    pub relative_residual: f64,
}

/// The aerodynamic configuration flown on a structural configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AeroConfiguration {
    /// The `[aero.variants.NAME]` (named like the structural configuration).
    pub name: String,
    pub description: String,
    pub constants: AeroConstants,
    pub options: AeroOptions,
    pub sampling: SpanSampling,
    pub phase_points: usize,
    /// The operating point of the headline numbers: flight speed (m/s) and θ_a (rad).
    pub flight_speed_m_s: f64,
    pub theta_a_rad: f64,
    /// θ_a in degrees as the reader sees it, `theta_a_rad.to_degrees()`: the page starts its
    /// box at this value, and the module reads it back as "unchanged".
    pub theta_a_deg: f64,
}

/// One option of a configuration's aerodynamics and the values it takes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptionChoices {
    /// The option's key under `options` (`span_model`).
    pub key: String,
    pub values: Vec<ChoiceText>,
}

/// One value of an option: its spelling in the files and a sentence of meaning.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChoiceText {
    pub spelling: String,
    pub meaning: String,
}

/// The range and step of one slider, in the unit its key names.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Slider {
    pub from: f64,
    pub to: f64,
    pub step: f64,
}

/// The sliders, each in the unit the reader sees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sliders {
    pub voltage_v: Slider,
    pub drive_frequency_hz: Slider,
    pub piezo_length_mm: Slider,
    pub piezo_thickness_um: Slider,
    pub d31_pm_v: Slider,
    pub substrate_thickness_um: Slider,
    pub wing_length_mm: Slider,
    pub chord_mm: Slider,
    pub damping_ratio: Slider,
    pub theta_a_deg: Slider,
    pub flight_speed_m_s: Slider,
}

/// How the frequency response is sampled and framed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResponseFraming {
    /// Frequencies of the chart.
    pub points: usize,
    /// The range covers the drive, the natural frequency and the resonant peak, widened on
    /// each side by this fraction.
    pub margin: f64,
    /// The resonant peak is framed up to at most this multiple of the natural frequency.
    pub max_over_natural: f64,
}

/// The presentation settings (`data/params/explorer.toml`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Presentation {
    /// The voltage the explorer starts at (V).
    pub start_voltage_v: f64,
    pub sliders: Sliders,
    pub frequency_response: ResponseFraming,
    /// Points of the lift curves against the flight speed and against θ_a, each over its
    /// slider's range.
    pub curve_points: usize,
}

impl ExplorerData {
    /// The configuration named `name`, or a message naming the ones there are.
    pub fn configuration(&self, name: &str) -> Result<&Configuration, String> {
        self.configurations
            .iter()
            .find(|c| c.name == name)
            .ok_or_else(|| {
                format!(
                    "configuration = {name:?}: no such configuration; there are {}",
                    self.configurations
                        .iter()
                        .map(|c| c.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })
    }
}
