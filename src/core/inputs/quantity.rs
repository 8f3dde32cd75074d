//! A physical input as written in the parameter files, `{ value, unit, source }`, and the
//! checker that validates it once: the unit (the files are SI), a source, a hard range (an
//! error outside it) and a plausibility envelope (a warning outside it), each a named rule
//! with the reason for its bounds.

use std::cell::RefCell;

use serde::{Deserialize, Serialize};

use piezowing_model::error::{Error, Result};

/// A number with its unit and its provenance.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Quantity {
    pub value: f64,
    pub unit: String,
    pub source: String,
    /// `false` for values the paper gives that this model records but does not use (e.g.
    /// Poisson's ratio in an Euler–Bernoulli beam). The reason belongs in `source`.
    #[serde(default = "yes")]
    pub used: bool,
}

fn yes() -> bool {
    true
}

/// A list of numbers sharing one unit and source (the drive voltages).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct QuantityList {
    pub values: Vec<f64>,
    pub unit: String,
    pub source: String,
}

/// A named rule for one kind of input: unit, hard range, plausible range, and why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rule {
    pub unit: &'static str,
    /// Outside [min, max] (with `min_exclusive`, min itself too) the value is an error.
    pub min: f64,
    pub min_exclusive: bool,
    pub max: f64,
    /// Outside this range the value is accepted with a warning.
    pub plausible: (f64, f64),
    /// Where the bounds come from.
    pub reason: &'static str,
}

impl Rule {
    fn hard_text(&self) -> String {
        format!(
            "must be finite and in {}{}, {}] {} ({})",
            if self.min_exclusive { "(" } else { "[" },
            show(self.min),
            show(self.max),
            self.unit,
            self.reason
        )
    }
}

/// A number for a message: plain where readable, scientific when very large or small.
pub fn show(x: f64) -> String {
    // To 12 significant digits, so that 0.0049999999999999975 (a sum of SI values) reads 0.005.
    let x = if x.is_finite() {
        format!("{x:.11e}").parse().unwrap_or(x)
    } else {
        x
    };
    let a = x.abs();
    if x != 0.0 && a.is_finite() && !(1e-3..1e6).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// The plausibility envelope of the inputs.
pub mod envelope {
    use super::Rule;

    pub const YOUNGS_MODULUS: Rule = Rule {
        unit: "Pa",
        min: 0.0,
        min_exclusive: true,
        max: 1e13,
        plausible: (1e7, 1.2e12),
        reason: "soft elastomers (~1e7 Pa) to diamond (1.2e12 Pa)",
    };
    pub const DENSITY: Rule = Rule {
        unit: "kg/m^3",
        min: 0.0,
        min_exclusive: true,
        max: 1e5,
        plausible: (10.0, 23_000.0),
        reason: "foams (10 kg/m^3) to osmium (22 600 kg/m^3)",
    };
    pub const LENGTH: Rule = Rule {
        unit: "m",
        min: 0.0,
        min_exclusive: true,
        max: 10.0,
        plausible: (1e-6, 1.0),
        reason: "MEMS cantilevers (um) to bird wings (1 m)",
    };
    pub const THICKNESS: Rule = Rule {
        unit: "m",
        min: 0.0,
        min_exclusive: true,
        max: 1.0,
        plausible: (1e-7, 0.01),
        reason: "sputtered films (100 nm) to 1 cm plates",
    };
    pub const START: Rule = Rule {
        unit: "m",
        min: 0.0,
        min_exclusive: false,
        max: 10.0,
        plausible: (0.0, 1.0),
        reason: "a position along the beam",
    };
    pub const POISSON: Rule = Rule {
        unit: "1",
        min: -1.0,
        min_exclusive: false,
        max: 0.5,
        plausible: (0.0, 0.5),
        reason: "the thermodynamic bounds of an isotropic solid",
    };
    pub const MASS: Rule = Rule {
        unit: "kg",
        min: 0.0,
        min_exclusive: true,
        max: 1e3,
        plausible: (1e-12, 10.0),
        reason: "a quoted mass of a layer",
    };
    pub const D31: Rule = Rule {
        unit: "m/V",
        min: 0.0,
        min_exclusive: true,
        max: 1e-6,
        plausible: (1e-13, 2e-9),
        reason: "|d31| of piezo films (~1e-12 m/V) to relaxor single crystals (~2e-9 m/V)",
    };
    pub const H31: Rule = Rule {
        unit: "V/m",
        min: 0.0,
        min_exclusive: true,
        max: 1e12,
        plausible: (1e7, 1e10),
        reason: "|h31| of piezoelectric ceramics and films",
    };
    pub const PERMITTIVITY: Rule = Rule {
        unit: "F/m",
        min: 0.0,
        min_exclusive: true,
        max: 1e-5,
        plausible: (8.8e-12, 1e-7),
        reason: "vacuum (8.85e-12 F/m) to relaxor ceramics",
    };
    pub const FREQUENCY: Rule = Rule {
        unit: "Hz",
        min: 0.0,
        min_exclusive: true,
        max: 1e7,
        plausible: (0.1, 1e6),
        reason: "flapping wings (Hz) to MEMS resonators (MHz)",
    };
    pub const FREQUENCY_RATIO: Rule = Rule {
        unit: "1",
        min: 0.0,
        min_exclusive: true,
        max: 1e3,
        plausible: (0.01, 10.0),
        reason: "a drive near the first natural frequency",
    };
    pub const VOLTAGE: Rule = Rule {
        unit: "V",
        min: 1e-9,
        min_exclusive: false,
        max: 1e6,
        plausible: (1e-3, 1e3),
        reason: "nV (below any amplifier's noise) to MV (beyond the breakdown of any piezo layer); above ~1 kV a 200 um PZT layer depoles",
    };
    pub const DAMPING_RATIO: Rule = Rule {
        unit: "1",
        min: 0.0,
        min_exclusive: false,
        max: 0.999,
        plausible: (1e-4, 0.3),
        reason: "a damping ratio below critical",
    };
    pub const FLIGHT_SPEED: Rule = Rule {
        unit: "m/s",
        min: 0.0,
        min_exclusive: true,
        max: 340.0,
        plausible: (0.1, 50.0),
        reason: "hover-like flight to the speed of sound (the model is incompressible)",
    };
    pub const COERCIVE_FIELD: Rule = Rule {
        unit: "V/m",
        min: 0.0,
        min_exclusive: true,
        max: 1e10,
        plausible: (1e5, 1e8),
        reason: "soft PZT ceramics (~0.5 V/um) to hard films (tens of V/um)",
    };
    pub const AIR_DENSITY: Rule = Rule {
        unit: "kg/m^3",
        min: 0.0,
        min_exclusive: true,
        max: 50.0,
        plausible: (0.01, 2.0),
        reason: "a gas at flight pressures: the stratosphere (~0.01 kg/m^3) to cold sea-level air (~1.4 kg/m^3); DeLaurier's model is the aerodynamics of air",
    };
    pub const KINEMATIC_VISCOSITY: Rule = Rule {
        unit: "m^2/s",
        min: 0.0,
        min_exclusive: true,
        max: 1.0,
        plausible: (5e-6, 1e-3),
        reason: "air from cold sea level (~1.3e-5 m^2/s) to high altitude (~1e-3 m^2/s)",
    };
    pub const TIP_AMPLITUDE: Rule = Rule {
        unit: "m",
        min: 0.0,
        min_exclusive: false,
        max: 10.0,
        plausible: (0.0, 1.0),
        reason: "an amplitude is not negative; the validity checks compare it with the span",
    };
    pub const ANGLE: Rule = Rule {
        unit: "rad",
        min: -1.0,
        min_exclusive: false,
        max: 1.0,
        plausible: (-0.5, 0.5),
        reason: "pitch angles within 57 deg",
    };
}

/// Validates the values of one file, collecting the warnings of the plausibility envelope.
pub struct Checker<'a> {
    pub file: &'a str,
    /// Keys whose value came from elsewhere than the file (a `--set`, a flag), with that
    /// origin: a message about such a key names it instead of the file.
    origins: Vec<(String, String)>,
    warnings: RefCell<Vec<String>>,
}

/// Whether `key` is `prefix` or lies under it (`prefix.x`, `prefix[i]`, `prefix.values[i]`).
pub fn key_under(key: &str, prefix: &str) -> bool {
    key.strip_prefix(prefix)
        .is_some_and(|rest| rest.is_empty() || rest.starts_with('.') || rest.starts_with('['))
}

impl<'a> Checker<'a> {
    pub fn new(file: &'a str) -> Self {
        Self {
            file,
            origins: vec![],
            warnings: RefCell::new(vec![]),
        }
    }

    /// The same, with the keys that came from elsewhere and their origins (the last origin
    /// of a key wins, as the last override does).
    pub fn with_origins(file: &'a str, origins: Vec<(String, String)>) -> Self {
        Self {
            origins,
            ..Self::new(file)
        }
    }

    /// Where the value of `key` came from: its override or flag, else the file.
    pub fn origin(&self, key: &str) -> String {
        self.origins
            .iter()
            .rev()
            .find(|(prefix, _)| key_under(key, prefix))
            .map(|(_, origin)| origin.clone())
            .unwrap_or_else(|| self.file.to_string())
    }

    /// Whether the value of `key` came from elsewhere than the file (a `--set`, a flag).
    pub fn changed(&self, key: &str) -> bool {
        self.origins
            .iter()
            .any(|(prefix, _)| key_under(key, prefix))
    }

    /// An [`Error::InvalidParameter`] in this file (or naming the override or flag the value
    /// of `key` came from).
    pub fn fail(&self, key: &str, value: impl std::fmt::Display, rule: impl Into<String>) -> Error {
        Error::InvalidParameter {
            file: self.origin(key),
            key: key.to_string(),
            value: value.to_string(),
            rule: rule.into(),
        }
    }

    /// Record a warning.
    pub fn warn(&self, text: String) {
        self.warnings.borrow_mut().push(text);
    }

    /// The warnings collected.
    pub fn into_warnings(self) -> Vec<String> {
        self.warnings.into_inner()
    }

    /// The warnings collected so far (the checker keeps none).
    pub fn take_warnings(&self) -> Vec<String> {
        self.warnings.take()
    }

    /// The unit must be `unit` and the source non-empty.
    pub fn unit(&self, key: &str, q: &Quantity, unit: &str) -> Result<()> {
        if q.unit != unit {
            return Err(self.fail(
                &format!("{key}.unit"),
                format!("{:?}", q.unit),
                format!("must be \"{unit}\" (the files are SI)"),
            ));
        }
        if q.source.trim().is_empty() {
            return Err(self.fail(
                &format!("{key}.source"),
                "\"\"",
                "every value needs a source (table, reference, or `assumed: reason`)",
            ));
        }
        Ok(())
    }

    /// A value against a rule: an error outside the hard range, a warning outside the
    /// plausible one.
    pub fn value(&self, key: &str, value: f64, rule: &Rule) -> Result<f64> {
        let below = if rule.min_exclusive {
            value <= rule.min
        } else {
            value < rule.min
        };
        if !value.is_finite() || below || value > rule.max {
            return Err(self.fail(key, show(value), rule.hard_text()));
        }
        let (lo, hi) = rule.plausible;
        if value < lo || value > hi {
            self.warn(format!(
                "{}: {key} = {} {} is outside the plausible range [{}, {}] ({}); the results may not mean much",
                self.origin(key),
                show(value),
                rule.unit,
                show(lo),
                show(hi),
                rule.reason
            ));
        }
        Ok(value)
    }

    /// A quantity against a rule (unit, source, ranges).
    pub fn quantity(&self, key: &str, q: &Quantity, rule: &Rule) -> Result<f64> {
        self.unit(key, q, rule.unit)?;
        self.value(key, q.value, rule)
    }

    /// A count in [min, max].
    pub fn count(
        &self,
        key: &str,
        value: usize,
        min: usize,
        max: usize,
        why: &str,
    ) -> Result<usize> {
        if value < min || value > max {
            return Err(self.fail(key, value, format!("must be in [{min}, {max}] ({why})")));
        }
        Ok(value)
    }

    /// A number in the open interval (lo, hi).
    pub fn open(&self, key: &str, value: f64, lo: f64, hi: f64) -> Result<f64> {
        if !value.is_finite() || value <= lo || value >= hi {
            return Err(self.fail(
                key,
                show(value),
                format!("must be in ({}, {})", show(lo), show(hi)),
            ));
        }
        Ok(value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(value: f64, unit: &str) -> Quantity {
        Quantity {
            value,
            unit: unit.into(),
            source: "test".into(),
            used: true,
        }
    }

    #[test]
    fn hard_range_is_an_error_and_the_envelope_a_warning() {
        let c = Checker::new("f.toml");
        let e = c
            .quantity(
                "structure.substrate.youngs_modulus",
                &q(1e300, "Pa"),
                &envelope::YOUNGS_MODULUS,
            )
            .unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains("f.toml") && text.contains("youngs_modulus") && text.contains("diamond"),
            "{text}"
        );
        assert!(c
            .quantity("k", &q(2e6, "Pa"), &envelope::YOUNGS_MODULUS)
            .is_ok());
        assert!(c
            .quantity("k", &q(0.0, "Pa"), &envelope::YOUNGS_MODULUS)
            .is_err());
        assert!(c
            .quantity("k", &q(f64::NAN, "Pa"), &envelope::YOUNGS_MODULUS)
            .is_err());
        assert!(c
            .quantity("k", &q(1.0, "GPa"), &envelope::YOUNGS_MODULUS)
            .is_err());
        let w = c.into_warnings();
        assert_eq!(w.len(), 1);
        assert!(w[0].contains("plausible"), "{w:?}");
    }
}
