//! The `[aero]` table of a case file: DeLaurier's constants with their sources, the operating
//! point and sweeps of Figs. 11–15, the span sampling, the settings of the option search, and
//! the aerodynamic configurations.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use piezowing_model::aero::delaurier::AeroConstants;
use piezowing_model::aero::flight::{Grid, Operating};
use piezowing_model::aero::options::{AeroOptions, SpanSampling, StripRule, MAX_STRIPS};
use piezowing_model::error::Result;

use crate::inputs::quantity::{envelope, Checker, Quantity};

/// The operating point and sweeps of Figs. 11–15 as written in the file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OperatingFile {
    pub flight_speed: Quantity,
    pub theta_a: Quantity,
    pub theta_a_thrust_check: Quantity,
    pub theta_a_sweep_from: Quantity,
    pub theta_a_sweep_to: Quantity,
    pub theta_a_sweep_points: usize,
    pub speed_sweep_from: Quantity,
    pub speed_sweep_to: Quantity,
    pub speed_sweep_points: usize,
    /// Uniform phase points of every cycle average.
    pub phase_points: usize,
}

/// How the span is sampled.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SpanFile {
    pub section_fraction: Quantity,
    pub strips: usize,
    pub strip_rule: StripRule,
}

/// Numerical settings of the aerodynamic option search (ranking only: the winner is
/// recomputed at full resolution).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SearchFile {
    pub strips: usize,
    pub sweep_coarsening: usize,
    pub phase_points: usize,
}

/// One aerodynamic configuration.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct AeroVariantFile {
    pub description: String,
    /// The structural configuration (a `[variants.NAME]`) whose kinematics it uses.
    pub structure: String,
    pub options: AeroOptions,
}

/// The `[aero]` table.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct AeroFile {
    pub constants: AeroConstants,
    /// Provenance of every key of `constants`.
    pub sources: BTreeMap<String, String>,
    pub operating: OperatingFile,
    pub span: SpanFile,
    pub search: SearchFile,
    pub variants: BTreeMap<String, AeroVariantFile>,
}

/// A validated aerodynamic configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct AeroVariantSpec {
    pub description: String,
    pub structure: String,
    pub options: AeroOptions,
}

/// The settings of the option search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchSettings {
    pub sampling: SpanSampling,
    pub sweep_coarsening: usize,
    pub phase_points: usize,
}

/// The validated `[aero]` table.
#[derive(Debug, Clone, PartialEq)]
pub struct AeroInputs {
    pub constants: AeroConstants,
    pub sources: BTreeMap<String, String>,
    pub operating: Operating,
    pub sampling: SpanSampling,
    pub phase_points: usize,
    pub search: SearchSettings,
    pub variants: BTreeMap<String, AeroVariantSpec>,
}

/// Most points of a sweep.
pub const MAX_SWEEP_POINTS: usize = 2001;
/// Most phase points of a cycle average.
pub const MAX_PHASE_POINTS: usize = 1 << 16;

impl AeroInputs {
    /// The configuration named `name`.
    pub fn variant(&self, name: &str, file: &str) -> Result<&AeroVariantSpec> {
        self.variants
            .get(name)
            .ok_or_else(|| piezowing_model::Error::InvalidParameter {
                file: file.to_string(),
                key: "aero.variants".into(),
                value: name.into(),
                rule: format!(
                    "no such aerodynamic configuration; the file defines: {}",
                    self.variants.keys().cloned().collect::<Vec<_>>().join(", ")
                ),
            })
    }
}

/// Validate the `[aero]` table against the names of the structural configurations of the
/// same file.
pub fn validate_aero(c: &Checker, a: &AeroFile, structures: &[&str]) -> Result<AeroInputs> {
    validate_constants(c, a)?;
    let operating = validate_operating(c, &a.operating)?;
    let phase_points = c.count(
        "aero.operating.phase_points",
        a.operating.phase_points,
        8,
        MAX_PHASE_POINTS,
        "phase points of a cycle average",
    )?;
    let sampling = validate_sampling(c, &a.span)?;
    let search = validate_search(c, &a.search, sampling)?;
    let variants = validate_aero_variants(c, &a.variants, structures)?;
    Ok(AeroInputs {
        constants: a.constants.clone(),
        sources: a.sources.clone(),
        operating,
        sampling,
        phase_points,
        search,
        variants,
    })
}

/// DeLaurier's constants within their rules and the air's within the envelope, every one
/// with a source and every source naming one.
fn validate_constants(c: &Checker, a: &AeroFile) -> Result<()> {
    if let Some(v) = a.constants.violations().into_iter().next() {
        return Err(v.in_file(c.file, "aero.constants"));
    }
    c.value(
        "aero.constants.air_density_kg_m3",
        a.constants.air_density_kg_m3,
        &envelope::AIR_DENSITY,
    )?;
    c.value(
        "aero.constants.air_kinematic_viscosity_m2_s",
        a.constants.air_kinematic_viscosity_m2_s,
        &envelope::KINEMATIC_VISCOSITY,
    )?;
    let constants_table = toml::Value::try_from(&a.constants)
        .map_err(|e| c.fail("aero.constants", "", format!("cannot be represented: {e}")))?;
    if let Some(t) = constants_table.as_table() {
        for key in t.keys() {
            if a.sources.get(key).is_none_or(|s| s.trim().is_empty()) {
                return Err(c.fail(
                    &format!("aero.sources.{key}"),
                    "(absent)",
                    "every aerodynamic constant needs a source",
                ));
            }
        }
    }
    for key in a.sources.keys() {
        if constants_table.get(key).is_none() {
            return Err(c.fail(
                &format!("aero.sources.{key}"),
                "(a source)",
                "names no key of [aero.constants]",
            ));
        }
    }
    Ok(())
}

/// The operating point and the sweeps of Figs. 11–15 (θa and the flight speed), each from
/// below to above.
fn validate_operating(c: &Checker, o: &OperatingFile) -> Result<Operating> {
    let k = |name: &str| format!("aero.operating.{name}");
    let speed = |name: &str, q: &Quantity| c.quantity(&k(name), q, &envelope::FLIGHT_SPEED);
    let angle = |name: &str, q: &Quantity| c.quantity(&k(name), q, &envelope::ANGLE);
    let points =
        |name: &str, n: usize| c.count(&k(name), n, 3, MAX_SWEEP_POINTS, "points of a sweep");
    let grid = |from: f64, to: f64, n: usize, key: &str| -> Result<Grid> {
        if to <= from {
            return Err(c.fail(
                &k(key),
                format!("{from} .. {to}"),
                "a sweep needs from < to",
            ));
        }
        Ok(Grid {
            from,
            to,
            points: n,
        })
    };
    Ok(Operating {
        flight_speed_m_s: speed("flight_speed", &o.flight_speed)?,
        theta_a_rad: angle("theta_a", &o.theta_a)?,
        theta_a_check_rad: angle("theta_a_thrust_check", &o.theta_a_thrust_check)?,
        theta_a_sweep: grid(
            angle("theta_a_sweep_from", &o.theta_a_sweep_from)?,
            angle("theta_a_sweep_to", &o.theta_a_sweep_to)?,
            points("theta_a_sweep_points", o.theta_a_sweep_points)?,
            "theta_a_sweep_to",
        )?,
        speed_sweep: grid(
            speed("speed_sweep_from", &o.speed_sweep_from)?,
            speed("speed_sweep_to", &o.speed_sweep_to)?,
            points("speed_sweep_points", o.speed_sweep_points)?,
            "speed_sweep_to",
        )?,
    })
}

/// The strips of a span integral (`key` names them): 1 to [`MAX_STRIPS`].
fn strips(c: &Checker, key: &str, n: usize) -> Result<usize> {
    c.count(key, n, 1, MAX_STRIPS, "strips of the span integral")
}

/// The span sampling: the section's position along the span in (0, 1] and the strips.
fn validate_sampling(c: &Checker, span: &SpanFile) -> Result<SpanSampling> {
    let fraction = &span.section_fraction;
    c.unit("aero.span.section_fraction", fraction, "1")?;
    if !(fraction.value > 0.0 && fraction.value <= 1.0) {
        return Err(c.fail(
            "aero.span.section_fraction",
            fraction.value,
            "must be in (0, 1] (a position along the span over the length)",
        ));
    }
    Ok(SpanSampling {
        section_fraction: fraction.value,
        strips: strips(c, "aero.span.strips", span.strips)?,
        strip_rule: span.strip_rule,
    })
}

/// The option search's settings: its strips (else the span sampling's), the coarsening of
/// its sweeps and its phase points.
fn validate_search(
    c: &Checker,
    search: &SearchFile,
    sampling: SpanSampling,
) -> Result<SearchSettings> {
    Ok(SearchSettings {
        sampling: SpanSampling {
            strips: strips(c, "aero.search.strips", search.strips)?,
            ..sampling
        },
        sweep_coarsening: c.count(
            "aero.search.sweep_coarsening",
            search.sweep_coarsening,
            1,
            100,
            "the search's sweeps have 1/coarsening of the points",
        )?,
        phase_points: c.count(
            "aero.search.phase_points",
            search.phase_points,
            8,
            MAX_PHASE_POINTS,
            "phase points of the search's cycle averages",
        )?,
    })
}

/// The aerodynamic configurations, each on a structural configuration of the file.
fn validate_aero_variants(
    c: &Checker,
    raw: &BTreeMap<String, AeroVariantFile>,
    structures: &[&str],
) -> Result<BTreeMap<String, AeroVariantSpec>> {
    let mut variants = BTreeMap::new();
    for (name, v) in raw {
        if !structures.contains(&v.structure.as_str()) {
            return Err(c.fail(
                &format!("aero.variants.{name}.structure"),
                &v.structure,
                format!(
                    "must name a structural configuration [variants.*] of the file: {}",
                    structures.join(", ")
                ),
            ));
        }
        variants.insert(
            name.clone(),
            AeroVariantSpec {
                description: v.description.clone(),
                structure: v.structure.clone(),
                options: v.options,
            },
        );
    }
    Ok(variants)
}
