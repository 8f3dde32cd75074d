//! The design file (`design.toml`): the bounds of the searched parameters, the target (a key
//! of `paper_targets.toml`), the PZT's field limit, the mass budget and the search settings,
//! parsed with unknown keys refused and validated once into [`DesignBounds`].

use serde::{Deserialize, Serialize};

use piezowing_model::choice;
use piezowing_model::choice::Choice;
use piezowing_model::error::{Error, Result};

use crate::inputs::overrides::{parse_table, EXCERPT_CHARS};
use crate::inputs::quantity::{envelope, show, Checker, Quantity, Rule};
use crate::inputs::source::{excerpt, SourceText};
use crate::inputs::targets::PaperTargets;
use crate::quantities::Quantity as Key;

choice! {
    /// A parameter of the design search.
    pub enum Variable {
        PatchLength = "patch_length" => "length l2 - l1 of the PZT patch at the root (m)",
        PiezoThickness = "piezo_thickness" => "thickness t_p of the PZT layer (m)",
        SubstrateThickness = "substrate_thickness" => "thickness t_s of the Mylar wing (m)",
        WingLength = "wing_length" => "span l of the wing (m)",
        Width = "width" => "chord b of the wing and of its PZT (m)",
        Voltage = "voltage" => "drive voltage amplitude V (V)",
    }
}

impl Variable {
    /// The unit of its bound.
    pub fn unit(self) -> &'static str {
        match self {
            Variable::Voltage => "V",
            _ => "m",
        }
    }

    /// The envelope rule its bounds must satisfy.
    fn rule(self) -> &'static Rule {
        match self {
            Variable::PatchLength | Variable::WingLength | Variable::Width => &envelope::LENGTH,
            Variable::PiezoThickness | Variable::SubstrateThickness => &envelope::THICKNESS,
            Variable::Voltage => &envelope::VOLTAGE,
        }
    }

    /// Its position in [`Variable::ALL`] (and in a parameter vector).
    pub fn index(self) -> usize {
        Variable::ALL.iter().position(|v| *v == self).unwrap_or(0)
    }
}

/// One bound as written: `{ min, max, unit, source }`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BoundFile {
    pub min: f64,
    pub max: f64,
    pub unit: String,
    pub source: String,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct BoundsFile {
    patch_length: BoundFile,
    piezo_thickness: BoundFile,
    substrate_thickness: BoundFile,
    wing_length: BoundFile,
    width: BoundFile,
    voltage: BoundFile,
}

impl BoundsFile {
    fn get(&self, v: Variable) -> &BoundFile {
        match v {
            Variable::PatchLength => &self.patch_length,
            Variable::PiezoThickness => &self.piezo_thickness,
            Variable::SubstrateThickness => &self.substrate_thickness,
            Variable::WingLength => &self.wing_length,
            Variable::Width => &self.width,
            Variable::Voltage => &self.voltage,
        }
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct TargetFile {
    key: String,
    source: String,
    tolerance: Quantity,
    peak_tolerance: Quantity,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct FieldLimitFile {
    coercive_field: Quantity,
    fraction: Quantity,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum MassBudgetFile {
    CaseWing { source: String },
    Fixed { mass: Quantity },
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct SearchFile {
    grid_points: usize,
    starts: usize,
    max_evaluations: usize,
    agreement: Quantity,
    /// The field limits of the trade-off, as fractions of the coercive field (none: no
    /// trade-off).
    #[serde(default)]
    tradeoff_fractions: Vec<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct DesignFile {
    configuration: String,
    target: TargetFile,
    bounds: BoundsFile,
    field_limit: FieldLimitFile,
    mass_budget: MassBudgetFile,
    search: SearchFile,
}

/// A validated bound (SI) with its source.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bound {
    pub min: f64,
    pub max: f64,
    pub source: String,
}

impl Bound {
    /// A fixed parameter (min = max) is not searched.
    pub fn is_fixed(&self) -> bool {
        self.min == self.max
    }
}

/// The target of the search: a flapping angle of the paper, with its tolerances.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignTarget {
    /// The key of `paper_targets.toml` it comes from.
    pub key: String,
    /// The target flapping angle (deg), the paper's value.
    pub flap_angle_deg: f64,
    pub source: String,
    /// Relative tolerance on the angle (1).
    pub tolerance: f64,
    /// Largest |f_peak / f_drive − 1| of the design's frequency response (1).
    pub peak_tolerance: f64,
}

/// The field limit of the PZT: a fraction of its coercive field.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FieldLimit {
    pub coercive_field_v_m: f64,
    pub fraction: f64,
    pub source: String,
}

impl FieldLimit {
    /// The largest drive field E_max = fraction · E_c (V/m).
    pub fn limit_v_m(&self) -> f64 {
        self.fraction * self.coercive_field_v_m
    }
}

/// The mass budget of one wing with its actuator.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum MassBudget {
    /// The case file's wing and PZT, density × volume.
    CaseWing { source: String },
    /// A stated mass (kg).
    Fixed { mass_kg: f64, source: String },
}

/// Numerical settings of the search.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SearchSettings {
    pub grid_points: usize,
    pub starts: usize,
    pub max_evaluations: usize,
    /// Relative distance within which two starts' designs agree (1).
    pub agreement: f64,
    /// The field limits of the trade-off ([`super::tradeoff`]), as fractions of the coercive
    /// field, ascending in (0, 1].
    pub tradeoff_fractions: Vec<f64>,
}

/// Most points of the trade-off (each is a multi-start search).
pub const MAX_TRADEOFF_POINTS: usize = 16;

/// A validated design file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignBounds {
    pub file: String,
    /// The configuration of the case file the design is searched under.
    pub configuration: String,
    pub target: DesignTarget,
    /// By [`Variable::ALL`].
    pub bounds: Vec<Bound>,
    pub field_limit: FieldLimit,
    pub mass_budget: MassBudget,
    pub search: SearchSettings,
}

impl DesignBounds {
    /// The bound of `v`.
    pub fn bound(&self, v: Variable) -> &Bound {
        &self.bounds[v.index()]
    }

    /// The searched (not fixed) parameters, in [`Variable::ALL`] order.
    pub fn free(&self) -> Vec<Variable> {
        Variable::ALL
            .iter()
            .copied()
            .filter(|v| !self.bound(*v).is_fixed())
            .collect()
    }
}

/// Largest grid points per parameter (the grid has grid_points^free cells).
pub const MAX_GRID_POINTS: usize = 12;
/// Most starts of the multi-start search.
pub const MAX_STARTS: usize = 64;
/// Most evaluations of one local search.
pub const MAX_EVALUATIONS: usize = 20_000;

/// The trade-off's fractions of the coercive field: at most [`MAX_TRADEOFF_POINTS`], strictly
/// ascending, each in (0, 1] (a drive field above the coercive field depoles the PZT).
fn tradeoff_fractions(c: &Checker, fractions: &[f64]) -> Result<Vec<f64>> {
    let key = "search.tradeoff_fractions";
    if fractions.len() > MAX_TRADEOFF_POINTS {
        return Err(c.fail(
            key,
            format!("{} values", fractions.len()),
            format!("at most {MAX_TRADEOFF_POINTS} (each is a multi-start search)"),
        ));
    }
    for (i, &f) in fractions.iter().enumerate() {
        if !(f > 0.0 && f <= 1.0) {
            return Err(c.fail(
                key,
                f,
                "each must be a fraction of the coercive field in (0, 1]",
            ));
        }
        if i > 0 && f <= fractions[i - 1] {
            return Err(c.fail(key, f, "must be strictly ascending"));
        }
    }
    Ok(fractions.to_vec())
}

/// Parse and validate a design file; the target's value is read from `targets`.
pub fn load_bounds(source: &SourceText, targets: &PaperTargets) -> Result<DesignBounds> {
    let (text, _) = parse_table(source, &[])?;
    let raw: DesignFile = toml::from_str(&text).map_err(|e| Error::Unreadable {
        file: source.name.clone(),
        message: excerpt(&e.to_string(), EXCERPT_CHARS),
    })?;
    let c = Checker::new(&source.name);
    if raw.configuration.trim().is_empty() {
        return Err(c.fail(
            "configuration",
            "\"\"",
            "must name a configuration of the case file (e.g. \"consistent\")",
        ));
    }

    let target = design_target(&c, &raw.target, targets)?;
    let bounds = variable_bounds(&c, &raw.bounds)?;
    let field_limit = field_limit(&c, &raw.field_limit)?;
    let mass_budget = mass_budget(&c, &raw.mass_budget)?;
    let search = search_settings(&c, &raw.search)?;
    let bounds = DesignBounds {
        file: source.name.clone(),
        configuration: raw.configuration.clone(),
        target,
        bounds,
        field_limit,
        mass_budget,
        search,
    };
    check_field_reachable(&bounds)?;
    Ok(bounds)
}

/// The design's target: a quoted flapping angle of `paper_targets.toml`, with its source and
/// the tolerances of the angle and of the peak.
fn design_target(c: &Checker, t: &TargetFile, targets: &PaperTargets) -> Result<DesignTarget> {
    let key = match Key::parse(&t.key) {
        Some(k @ Key::FlapAngle(_)) => k,
        _ => {
            return Err(c.fail(
                "target.key",
                format!("{:?}", t.key),
                "must be a flap_angle_<N>V key of paper_targets.toml",
            ))
        }
    };
    let quoted = targets.get(key).ok_or_else(|| {
        c.fail(
            "target.key",
            format!("{:?}", t.key),
            format!("is not in {}", targets.file),
        )
    })?;
    if t.source.trim().is_empty() {
        return Err(c.fail("target.source", "\"\"", "the target needs a source"));
    }
    let tolerance = c.quantity("target.tolerance", &t.tolerance, &FRACTION)?;
    let peak_tolerance = c.quantity("target.peak_tolerance", &t.peak_tolerance, &FRACTION)?;
    Ok(DesignTarget {
        key: t.key.clone(),
        flap_angle_deg: quoted.value,
        source: format!("{} ({}: {})", t.source, targets.file, quoted.source),
        tolerance,
        peak_tolerance,
    })
}

/// Every variable's bound, in [`Variable::ALL`]'s order; the patch must fit on every wing
/// searched.
fn variable_bounds(c: &Checker, raw: &BoundsFile) -> Result<Vec<Bound>> {
    let mut bounds = vec![];
    for v in Variable::ALL.iter().copied() {
        bounds.push(bound(c, v, raw.get(v))?);
    }
    let get = |v: Variable| &bounds[v.index()];
    if get(Variable::PatchLength).max > get(Variable::WingLength).min {
        return Err(c.fail(
            "bounds.patch_length.max",
            show(get(Variable::PatchLength).max),
            format!(
                "must be <= bounds.wing_length.min = {} m (the patch must fit on every wing searched)",
                show(get(Variable::WingLength).min)
            ),
        ));
    }
    Ok(bounds)
}

/// The field limit: the PZT's coercive field and the derating fraction, with their sources.
fn field_limit(c: &Checker, f: &FieldLimitFile) -> Result<FieldLimit> {
    Ok(FieldLimit {
        coercive_field_v_m: c.quantity(
            "field_limit.coercive_field",
            &f.coercive_field,
            &COERCIVE_FIELD,
        )?,
        fraction: c.quantity("field_limit.fraction", &f.fraction, &DERATING)?,
        source: format!("{}; {}", f.coercive_field.source, f.fraction.source),
    })
}

/// The mass budget: the case file's wing, or a fixed mass, each with a source.
fn mass_budget(c: &Checker, m: &MassBudgetFile) -> Result<MassBudget> {
    Ok(match m {
        MassBudgetFile::CaseWing { source } => {
            if source.trim().is_empty() {
                return Err(c.fail("mass_budget.source", "\"\"", "the budget needs a source"));
            }
            MassBudget::CaseWing {
                source: source.clone(),
            }
        }
        MassBudgetFile::Fixed { mass } => MassBudget::Fixed {
            mass_kg: c.quantity("mass_budget.mass", mass, &envelope::MASS)?,
            source: mass.source.clone(),
        },
    })
}

/// The search's settings: the grid, the starts, the evaluations of one local search, the
/// agreement of the starts and the trade-off's fractions.
fn search_settings(c: &Checker, s: &SearchFile) -> Result<SearchSettings> {
    Ok(SearchSettings {
        grid_points: c.count(
            "search.grid_points",
            s.grid_points,
            2,
            MAX_GRID_POINTS,
            "the grid has grid_points^(free parameters) cells",
        )?,
        starts: c.count(
            "search.starts",
            s.starts,
            1,
            MAX_STARTS,
            "each start is a local search",
        )?,
        max_evaluations: c.count(
            "search.max_evaluations",
            s.max_evaluations,
            10,
            MAX_EVALUATIONS,
            "bounds the run time of one local search",
        )?,
        agreement: c.quantity("search.agreement", &s.agreement, &FRACTION)?,
        tradeoff_fractions: tradeoff_fractions(c, &s.tradeoff_fractions)?,
    })
}

/// The bounds must admit the field limit: the lowest voltage across the thickest PZT,
/// V_min / t_p,max, at most E_max (else no design can be within both).
pub fn check_field_reachable(bounds: &DesignBounds) -> Result<()> {
    let v_min = bounds.bound(Variable::Voltage).min;
    let t_max = bounds.bound(Variable::PiezoThickness).max;
    let limit = bounds.field_limit.limit_v_m();
    if drive_field_v_m(v_min, t_max) > limit {
        return Err(Error::InvalidParameter {
            file: bounds.file.clone(),
            key: "bounds.voltage.min".into(),
            value: format!("{v_min}"),
            rule: format!(
                "over bounds.piezo_thickness.max = {t_max} m it makes a field of {:.4} V/um, above the field limit {:.4} V/um: no design lies within both",
                drive_field_v_m(v_min, t_max) * 1e-6,
                limit * 1e-6
            ),
        });
    }
    Ok(())
}

/// The drive field across the PZT layer, E = V / t_p (V in V, t_p in m, result in V/m).
pub fn drive_field_v_m(voltage_v: f64, piezo_thickness_m: f64) -> f64 {
    voltage_v / piezo_thickness_m
}

/// One bound: its unit, source, min ≤ max, and both ends within the envelope of its kind.
fn bound(c: &Checker, v: Variable, b: &BoundFile) -> Result<Bound> {
    let key = format!("bounds.{}", v.spelling());
    if b.unit != v.unit() {
        return Err(c.fail(
            &format!("{key}.unit"),
            format!("{:?}", b.unit),
            format!("must be \"{}\" (the files are SI)", v.unit()),
        ));
    }
    if b.source.trim().is_empty() {
        return Err(c.fail(
            &format!("{key}.source"),
            "\"\"",
            "every bound needs a source (a reference, or `assumed: reason`)",
        ));
    }
    let min = c.value(&format!("{key}.min"), b.min, v.rule())?;
    let max = c.value(&format!("{key}.max"), b.max, v.rule())?;
    if min > max {
        return Err(c.fail(
            &format!("{key}.max"),
            show(max),
            format!("must be >= {key}.min = {}", show(min)),
        ));
    }
    Ok(Bound {
        min,
        max,
        source: b.source.clone(),
    })
}

/// A fraction in (0, 1].
const FRACTION: Rule = Rule {
    unit: "1",
    min: 0.0,
    min_exclusive: true,
    max: 1.0,
    plausible: (1e-4, 0.2),
    reason: "a relative tolerance",
};

/// The derating of the coercive field.
const DERATING: Rule = Rule {
    unit: "1",
    min: 0.0,
    min_exclusive: true,
    max: 1.0,
    plausible: (0.1, 1.0),
    reason: "a fraction of the coercive field: above it the PZT depoles",
};

/// A coercive field.
const COERCIVE_FIELD: Rule = Rule {
    unit: "V/m",
    min: 0.0,
    min_exclusive: true,
    max: 1e9,
    plausible: (1e5, 1e8),
    reason: "soft PZT (~0.8 V/um) to hard ferroelectric films (~100 V/um)",
};
