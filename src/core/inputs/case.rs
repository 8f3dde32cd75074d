//! A case file (`wing.toml`, `microcantilever.toml`): the structure of Tables 1–2, the drive,
//! the integration settings, the named configurations and the aerodynamics, read once and
//! validated once into the model's plain SI types.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use piezowing_model::error::{Error, Result};
use piezowing_model::numerics::periodic::IntegrationSettings;
use piezowing_model::structure::beam::Beam;
use piezowing_model::structure::model::DriveFrequency;
use piezowing_model::structure::options::StructuralOptions;

use crate::inputs::aero::{validate_aero, AeroFile, AeroInputs};
use crate::inputs::overrides::{parse_table_with, Overrides, EXCERPT_CHARS};
use crate::inputs::quantity::{envelope, Checker, Quantity, QuantityList};
use crate::inputs::source::{excerpt, SourceText};
use crate::inputs::structure::{quoted_masses, validate_structure};
pub use crate::inputs::structure::{ActuationFile, LayerFile, PiezoFile, StructureFile};
use crate::quantities::Quantity as Key;

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DriveFile {
    /// Drive frequency in Hz; or, instead, `frequency_ratio` to the model's first natural
    /// frequency (the microcantilever of Figs. 6–7, whose drive frequency the paper omits).
    #[serde(default)]
    pub frequency: Option<Quantity>,
    #[serde(default)]
    pub frequency_ratio: Option<Quantity>,
    /// Voltage amplitudes; the figures draw one curve each.
    pub voltages: QuantityList,
}

/// Damping of Eq. (11), μ = 2 ζ ω.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum DampingFile {
    /// A stated damping ratio.
    Fixed { ratio: Quantity },
    /// The one calibrated parameter: ζ fitted so that the model meets one paper target (a
    /// `tip_amplitude_<N>V` key of `paper_targets.toml`), reported with its residual.
    Calibrated {
        target: String,
        ratio_min: f64,
        ratio_max: f64,
    },
}

/// One configuration: its options and its damping.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct VariantFile {
    pub description: String,
    pub damping: DampingFile,
    pub options: StructuralOptions,
}

/// Numerical settings of the time integration (not physics; their effect is tested).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct IntegrationFile {
    pub relative_tolerance: f64,
    pub absolute_tolerance: f64,
    pub max_cycles: usize,
    pub steady_tolerance: f64,
    pub samples_per_cycle: usize,
}

/// A whole case file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    pub title: String,
    pub structure: StructureFile,
    pub drive: DriveFile,
    pub integration: IntegrationFile,
    pub variants: BTreeMap<String, VariantFile>,
    #[serde(default)]
    pub aero: Option<AeroFile>,
}

/// The validated damping of a configuration.
#[derive(Debug, Clone, PartialEq)]
pub enum DampingSpec {
    Fixed { ratio: f64 },
    Calibrated { target: Key, bracket: (f64, f64) },
}

/// A validated configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantSpec {
    pub description: String,
    pub options: StructuralOptions,
    pub damping: DampingSpec,
}

/// The drive: frequency and voltage amplitudes.
#[derive(Debug, Clone, PartialEq)]
pub struct Drive {
    pub frequency: DriveFrequency,
    pub voltages_v: Vec<f64>,
}

/// A validated case file.
#[derive(Debug, Clone)]
pub struct Case {
    /// The file as named to the user (a path, or `embedded:NAME`).
    pub file: String,
    pub title: String,
    pub beam: Beam,
    pub drive: Drive,
    pub integration: IntegrationSettings,
    pub variants: BTreeMap<String, VariantSpec>,
    /// The quoted masses of Table 2 (kg), where given: (substrate, piezo).
    pub quoted_masses_kg: (Option<f64>, Option<f64>),
    pub aero: Option<AeroInputs>,
    /// Values accepted but outside the plausibility envelope.
    pub warnings: Vec<String>,
}

/// Most voltages of one file (each is a curve of every figure).
pub const MAX_VOLTAGES: usize = 16;

impl Case {
    /// The configuration named `name`.
    pub fn variant(&self, name: &str) -> Result<&VariantSpec> {
        self.variants
            .get(name)
            .ok_or_else(|| Error::InvalidParameter {
                file: self.file.clone(),
                key: "variants".into(),
                value: name.into(),
                rule: format!(
                    "no such configuration; the file defines: {}",
                    self.variants.keys().cloned().collect::<Vec<_>>().join(", ")
                ),
            })
    }

    /// The `[aero]` inputs, required.
    pub fn aero(&self) -> Result<&AeroInputs> {
        self.aero.as_ref().ok_or_else(|| Error::InvalidParameter {
            file: self.file.clone(),
            key: "aero".into(),
            value: "(absent)".into(),
            rule: "an [aero] table is needed for the aerodynamics".into(),
        })
    }

    /// Wing length l (m).
    pub fn length_m(&self) -> f64 {
        self.beam.substrate.length_m
    }

    /// The weight of a pair of wings with their PZT layers (g), from the quoted masses of
    /// Table 2 where given, else from density × volume.
    pub fn pair_weight_g(&self) -> f64 {
        piezowing_model::aero::flight::pair_weight_g(&self.beam, self.quoted_masses_kg)
    }
}

/// Load and validate a case from its text, with `--set` overrides.
pub fn load_case(source: &SourceText, overrides: &[String]) -> Result<Case> {
    load_case_with(source, &Overrides::sets(overrides))
}

/// Load and validate a case from its text, with `--set` assignments and dedicated flags: every
/// value passes the rule of its key, and a message about a changed key names its option.
pub fn load_case_with(source: &SourceText, overrides: &Overrides) -> Result<Case> {
    let raw = load_case_file_with(source, overrides)?;
    validate_checked(
        &Checker::with_origins(&source.name, overrides.origins(&source.name)),
        &raw,
    )
}

/// Parse a case file with `--set` overrides, not yet validated (see [`validate_case`]).
pub fn load_case_file(source: &SourceText, overrides: &[String]) -> Result<CaseFile> {
    load_case_file_with(source, &Overrides::sets(overrides))
}

/// [`load_case_file`] with `--set` assignments and dedicated flags.
pub fn load_case_file_with(source: &SourceText, overrides: &Overrides) -> Result<CaseFile> {
    let (text, _) = parse_table_with(source, overrides)?;
    let raw: CaseFile = toml::from_str(&text).map_err(|e| Error::Unreadable {
        file: if overrides.is_empty() {
            source.name.clone()
        } else {
            format!("{} (after {})", source.name, overrides.describe())
        },
        message: excerpt(
            &if overrides.is_empty() {
                e.to_string()
            } else {
                // Line numbers would point into the re-serialised table: the message only.
                e.message().to_string()
            },
            EXCERPT_CHARS,
        ),
    })?;
    Ok(raw)
}

/// The open interval of `integration.relative_tolerance`.
pub const RELATIVE_TOLERANCE: (f64, f64) = (1e-14, 0.1);
/// The open interval of `integration.absolute_tolerance` (times the static deflection).
pub const ABSOLUTE_TOLERANCE: (f64, f64) = (0.0, 1.0);
/// The open interval of `integration.steady_tolerance`.
pub const STEADY_TOLERANCE: (f64, f64) = (1e-14, 0.1);
/// The range of `integration.max_cycles`, and why.
pub const MAX_CYCLES: (usize, usize, &str) = (10, 100_000, "bounds the run time");
/// The range of `integration.samples_per_cycle`, and why.
pub const SAMPLES_PER_CYCLE: (usize, usize, &str) =
    (16, 4096, "bounds the memory of a recorded cycle");

/// Validate a parsed case file (`file` names it in messages): every rule of the file.
pub fn validate_case(file: &str, raw: &CaseFile) -> Result<Case> {
    validate_checked(&Checker::new(file), raw)
}

/// [`validate_case`] with a checker that knows where each changed key's value came from.
fn validate_checked(c: &Checker, raw: &CaseFile) -> Result<Case> {
    let beam = validate_structure(c, &raw.structure)?;
    let drive = validate_drive(c, &raw.drive)?;
    let integration = validate_integration(c, &raw.integration)?;
    let variants = validate_variants(c, &raw.variants)?;
    let aero = match &raw.aero {
        Some(a) => Some(validate_aero(
            c,
            a,
            &variants.keys().map(String::as_str).collect::<Vec<_>>(),
        )?),
        None => None,
    };
    let quoted_masses_kg = quoted_masses(c, &raw.structure, &beam);
    Ok(Case {
        file: c.file.to_string(),
        title: raw.title.clone(),
        beam,
        drive,
        integration,
        variants,
        quoted_masses_kg,
        aero,
        warnings: c.take_warnings(),
    })
}

/// The `[drive]` table: exactly one of the frequency (Hz) and the ratio to the first natural
/// frequency, and the voltages (V), each within the envelope.
fn validate_drive(c: &Checker, d: &DriveFile) -> Result<Drive> {
    let frequency = match (&d.frequency, &d.frequency_ratio) {
        (Some(f), None) => {
            DriveFrequency::Hz(c.quantity("drive.frequency", f, &envelope::FREQUENCY)?)
        }
        (None, Some(r)) => DriveFrequency::RatioToFirstNatural(c.quantity(
            "drive.frequency_ratio",
            r,
            &envelope::FREQUENCY_RATIO,
        )?),
        _ => {
            return Err(c.fail(
                "drive",
                "frequency and frequency_ratio",
                "exactly one of drive.frequency (Hz) and drive.frequency_ratio must be given",
            ))
        }
    };
    if d.voltages.unit != "V" {
        return Err(c.fail(
            "drive.voltages.unit",
            format!("{:?}", d.voltages.unit),
            "must be \"V\"",
        ));
    }
    c.count(
        "drive.voltages.values (count)",
        d.voltages.values.len(),
        1,
        MAX_VOLTAGES,
        "each voltage is a curve of every figure",
    )?;
    for (i, &v) in d.voltages.values.iter().enumerate() {
        c.value(
            &format!("drive.voltages.values[{i}]"),
            v,
            &envelope::VOLTAGE,
        )?;
    }
    Ok(Drive {
        frequency,
        voltages_v: d.voltages.values.clone(),
    })
}

/// The `[integration]` table: the tolerances within their open intervals, the counts within
/// their ranges.
fn validate_integration(c: &Checker, i: &IntegrationFile) -> Result<IntegrationSettings> {
    let open = |key: &str, x: f64, (lo, hi): (f64, f64)| c.open(key, x, lo, hi);
    let count =
        |key: &str, n: usize, (lo, hi, why): (usize, usize, &str)| c.count(key, n, lo, hi, why);
    Ok(IntegrationSettings {
        relative_tolerance: open(
            "integration.relative_tolerance",
            i.relative_tolerance,
            RELATIVE_TOLERANCE,
        )?,
        absolute_tolerance: open(
            "integration.absolute_tolerance",
            i.absolute_tolerance,
            ABSOLUTE_TOLERANCE,
        )?,
        max_cycles: count("integration.max_cycles", i.max_cycles, MAX_CYCLES)?,
        steady_tolerance: open(
            "integration.steady_tolerance",
            i.steady_tolerance,
            STEADY_TOLERANCE,
        )?,
        samples_per_cycle: count(
            "integration.samples_per_cycle",
            i.samples_per_cycle,
            SAMPLES_PER_CYCLE,
        )?,
    })
}

/// The named configurations: at least one, each with its damping.
fn validate_variants(
    c: &Checker,
    raw: &BTreeMap<String, VariantFile>,
) -> Result<BTreeMap<String, VariantSpec>> {
    if raw.is_empty() {
        return Err(c.fail("variants", "{}", "at least one configuration is needed"));
    }
    let mut variants = BTreeMap::new();
    for (name, v) in raw {
        let key = format!("variants.{name}.damping");
        let damping = validate_damping(c, &key, &v.damping)?;
        variants.insert(
            name.clone(),
            VariantSpec {
                description: v.description.clone(),
                options: v.options,
                damping,
            },
        );
    }
    Ok(variants)
}

/// A configuration's damping (`key` names it): a fixed ratio, or a calibration to a quoted tip
/// within a bracket 0 < ratio_min < ratio_max < 1.
fn validate_damping(c: &Checker, key: &str, damping: &DampingFile) -> Result<DampingSpec> {
    Ok(match damping {
        DampingFile::Fixed { ratio } => DampingSpec::Fixed {
            ratio: c.quantity(&format!("{key}.ratio"), ratio, &envelope::DAMPING_RATIO)?,
        },
        DampingFile::Calibrated {
            target,
            ratio_min,
            ratio_max,
        } => {
            if !(ratio_min.is_finite()
                && ratio_max.is_finite()
                && *ratio_min > 0.0
                && ratio_min < ratio_max
                && *ratio_max < 1.0)
            {
                return Err(c.fail(
                    &format!("{key}.ratio_min/ratio_max"),
                    format!("{ratio_min}/{ratio_max}"),
                    "need 0 < ratio_min < ratio_max < 1",
                ));
            }
            let target = match Key::parse(target) {
                Some(k @ Key::TipAmplitude(_)) => k,
                _ => {
                    return Err(c.fail(
                        &format!("{key}.target"),
                        format!("{target:?}"),
                        "must be a tip_amplitude_<N>V key of paper_targets.toml",
                    ))
                }
            };
            DampingSpec::Calibrated {
                target,
                bracket: (*ratio_min, *ratio_max),
            }
        }
    })
}
