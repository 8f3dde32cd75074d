//! The paper's quoted numbers (`paper_targets.toml`): comparison targets, never model inputs,
//! except the one named calibration. Every key is a typed [`Quantity`] with its unit.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use piezowing_model::choice;
use piezowing_model::error::{Error, Result};

use crate::inputs::overrides::{parse_table, EXCERPT_CHARS};
use crate::inputs::source::{excerpt, SourceText};
use crate::quantities::Quantity;

choice! {
    /// How a target's tolerance applies.
    pub enum ToleranceKind {
        Relative = "relative" => "a fraction of the quoted value",
        Absolute = "absolute" => "in the quantity's unit",
        Sign = "sign" => "only the sign is quoted (the value is -1 or +1)",
    }
}

/// One number the paper quotes, with where it says it.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Target {
    pub value: f64,
    pub unit: String,
    pub source: String,
    /// Within this tolerance the replication counts as reproduced.
    pub tolerance: f64,
    pub tolerance_kind: ToleranceKind,
}

impl Target {
    /// Whether `model` (in the target's unit) reproduces the target.
    pub fn reproduced_by(&self, model: f64) -> bool {
        if !model.is_finite() {
            return false;
        }
        match self.tolerance_kind {
            ToleranceKind::Absolute => (model - self.value).abs() <= self.tolerance,
            ToleranceKind::Sign => model.signum() == self.value.signum(),
            ToleranceKind::Relative => ((model - self.value) / self.value).abs() <= self.tolerance,
        }
    }

    /// The value in SI (mm → m, deg → rad; g, N, Hz, m/s as they are).
    pub fn si_value(&self) -> f64 {
        match self.unit.as_str() {
            "mm" => self.value * 1e-3,
            "deg" => self.value.to_radians(),
            _ => self.value,
        }
    }
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct TargetsFile {
    targets: BTreeMap<String, Target>,
}

/// All targets, by quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperTargets {
    pub file: String,
    pub targets: BTreeMap<Quantity, Target>,
}

impl PaperTargets {
    /// Parse and validate: every key a known quantity, its unit that quantity's unit, a
    /// source, a finite non-negative tolerance.
    pub fn load(source: &SourceText) -> Result<Self> {
        let (text, _) = parse_table(source, &[])?;
        let raw: TargetsFile = toml::from_str(&text).map_err(|e| Error::Unreadable {
            file: source.name.clone(),
            message: excerpt(&e.to_string(), EXCERPT_CHARS),
        })?;
        let fail = |key: &str, value: String, rule: String| Error::InvalidParameter {
            file: source.name.clone(),
            key: format!("targets.{key}"),
            value,
            rule,
        };
        let mut targets = BTreeMap::new();
        for (key, t) in raw.targets {
            let q = Quantity::parse(&key)
                .ok_or_else(|| fail(&key, String::new(), "not a known quantity key".into()))?;
            if t.unit != q.unit() {
                return Err(fail(
                    &format!("{key}.unit"),
                    format!("{:?}", t.unit),
                    format!("must be \"{}\"", q.unit()),
                ));
            }
            if !t.value.is_finite() || (t.tolerance_kind != ToleranceKind::Sign && t.value == 0.0) {
                return Err(fail(
                    &format!("{key}.value"),
                    t.value.to_string(),
                    "must be finite and non-zero".into(),
                ));
            }
            if !(t.tolerance.is_finite() && t.tolerance >= 0.0) {
                return Err(fail(
                    &format!("{key}.tolerance"),
                    t.tolerance.to_string(),
                    "must be finite and >= 0".into(),
                ));
            }
            if t.source.trim().is_empty() {
                return Err(fail(
                    &format!("{key}.source"),
                    "\"\"".into(),
                    "needs the figure or section it comes from".into(),
                ));
            }
            targets.insert(q, t);
        }
        Ok(Self {
            file: source.name.clone(),
            targets,
        })
    }

    pub fn get(&self, q: Quantity) -> Option<&Target> {
        self.targets.get(&q)
    }
}
