//! The command line's dedicated flags and the rules they pass. A flag that stands for a key of
//! the parameter file (`--voltage` for `drive.voltages`) becomes an override of that key, so
//! the file's checker validates it with the key's rule and its message names the flag; a flag
//! with no key of its own (`--from`, `--tip-amplitude`) is checked here against the named rule
//! of the quantity it gives. [`FLAGS`] lists every one, for `--help`, the tests and the
//! explorer.

use piezowing_model::error::Result;

use crate::inputs::overrides::FlagValue;
use crate::inputs::quantity::{envelope, show, Checker, Rule};

/// How a flag's value reaches the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FlagTarget {
    /// It sets this key of the wing file (a list key takes the value as a one-element list);
    /// the value is multiplied by `to_file_units` first (degrees to the file's radians).
    FileKey {
        key: &'static str,
        list: bool,
        to_file_units: f64,
    },
    /// It has no key in the file: it is checked against `rule`, named as `quantity`.
    Rule {
        quantity: &'static str,
        rule: &'static Rule,
    },
}

/// One dedicated flag of the command line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlagSpec {
    pub flag: &'static str,
    /// The subcommands that take it.
    pub commands: &'static [&'static str],
    pub target: FlagTarget,
}

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Every numeric flag of the command line and where it goes.
pub const FLAGS: [FlagSpec; 8] = [
    FlagSpec {
        flag: "--voltage",
        commands: &["structure", "frequency-response", "aero"],
        target: FlagTarget::FileKey {
            key: "drive.voltages",
            list: true,
            to_file_units: 1.0,
        },
    },
    FlagSpec {
        flag: "--speed",
        commands: &["aero"],
        target: FlagTarget::FileKey {
            key: "aero.operating.flight_speed",
            list: false,
            to_file_units: 1.0,
        },
    },
    FlagSpec {
        flag: "--theta-a-deg",
        commands: &["aero"],
        target: FlagTarget::FileKey {
            key: "aero.operating.theta_a",
            list: false,
            to_file_units: DEG,
        },
    },
    FlagSpec {
        flag: "--frequency-hz",
        commands: &["aero"],
        target: FlagTarget::FileKey {
            key: "drive.frequency",
            list: false,
            to_file_units: 1.0,
        },
    },
    FlagSpec {
        flag: "--tip-amplitude",
        commands: &["aero"],
        target: FlagTarget::Rule {
            quantity: "tip amplitude",
            rule: &envelope::TIP_AMPLITUDE,
        },
    },
    FlagSpec {
        flag: "--from",
        commands: &["frequency-response"],
        target: FlagTarget::Rule {
            quantity: "drive.frequency",
            rule: &envelope::FREQUENCY,
        },
    },
    FlagSpec {
        flag: "--to",
        commands: &["frequency-response"],
        target: FlagTarget::Rule {
            quantity: "drive.frequency",
            rule: &envelope::FREQUENCY,
        },
    },
    FlagSpec {
        flag: "--damping-ratio",
        commands: &["structure", "frequency-response", "aero"],
        target: FlagTarget::Rule {
            quantity: "damping ratio",
            rule: &envelope::DAMPING_RATIO,
        },
    },
];

/// The spec of `flag`.
pub fn spec(flag: &str) -> Option<&'static FlagSpec> {
    FLAGS.iter().find(|s| s.flag == flag)
}

/// A number as TOML (always a float, so it matches a float key).
fn toml_float(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        let s = format!("{x:?}");
        if s.contains(['.', 'e', 'E']) {
            s
        } else {
            format!("{s}.0")
        }
    }
}

/// The override a file-key flag makes, to be validated with the file.
pub fn file_override(flag: &'static str, value: f64) -> Option<FlagValue> {
    let FlagTarget::FileKey {
        key,
        list,
        to_file_units,
    } = spec(flag)?.target
    else {
        return None;
    };
    let v = toml_float(value * to_file_units);
    Some(FlagValue {
        given: format!("{flag} {}", show(value)),
        key: key.to_string(),
        toml: if list { format!("[{v}]") } else { v },
    })
}

/// A flag with no key of its own, against the rule of its quantity (an error names the flag,
/// the quantity, the value and the rule; a value outside the plausible range is a warning
/// returned beside it).
pub fn checked(flag: &'static str, value: f64) -> Result<(f64, Vec<String>)> {
    let (quantity, rule) = match spec(flag).map(|s| s.target) {
        Some(FlagTarget::Rule { quantity, rule }) => (quantity, rule),
        _ => panic!("{flag} is not a rule flag of FLAGS"),
    };
    let given = format!("{flag} {}", show(value));
    let c = Checker::new(&given);
    let v = c.value(quantity, value, rule)?;
    Ok((v, c.into_warnings()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_flag_has_one_target_and_names_its_commands() {
        for s in &FLAGS {
            assert!(s.flag.starts_with("--") && !s.commands.is_empty(), "{s:?}");
            assert_eq!(FLAGS.iter().filter(|t| t.flag == s.flag).count(), 1);
        }
        let o = file_override("--voltage", 120.0).unwrap();
        assert_eq!(
            (o.key.as_str(), o.toml.as_str()),
            ("drive.voltages", "[120.0]")
        );
        let t = file_override("--theta-a-deg", 180.0).unwrap();
        assert_eq!(t.toml, toml_float(std::f64::consts::PI));
        assert!(file_override("--from", 1.0).is_none());
    }

    #[test]
    fn a_rule_flag_fails_with_its_rule() {
        let e = checked("--from", 1e300).unwrap_err().to_string();
        assert!(
            e.starts_with("--from 1e300: drive.frequency = 1e300: must be"),
            "{e}"
        );
        assert!(checked("--tip-amplitude", -0.005).is_err());
        assert_eq!(checked("--tip-amplitude", 0.0).unwrap().0, 0.0);
        let (_, w) = checked("--damping-ratio", 0.5).unwrap();
        assert_eq!(w.len(), 1, "{w:?}");
        assert_eq!(toml_float(f64::INFINITY), "inf");
        assert_eq!(toml_float(3.0), "3.0");
    }
}
