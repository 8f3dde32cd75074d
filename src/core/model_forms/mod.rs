//! Every model form of a configuration on the command line (issue 17, item 1): beside the
//! single mode of Eq. (11), the N-mode Galerkin model and the geometrically exact wing at the
//! drive and each voltage, each answer with its verdict — the N-mode model's convergence in
//! the number of modes (N against N − 1), the exact wing's in the number of links (Richardson
//! limit of links/4, links/2, links at the highest voltage). A form that cannot answer (no
//! steady state) is an error naming the form and the voltage, never a number.
//!
//! Each better form implements [`StructuralForm`]: its steady states at the drive and its
//! frequency response, every tip carrying the form's own convergence check (`modes`: N
//! against N − 1; `exact`: its convergence in links). The answers below are built from that
//! trait alone, so a new form is one implementation.

use serde::{Deserialize, Serialize};

use piezowing_model::error::{Error, Result};
use piezowing_model::motion::tip_over_length_angle_rad;
use piezowing_model::structure::exact::ExactSettings;
use piezowing_model::structure::model::StructuralModel;
use piezowing_model::structure::multimode::MAX_MODES;
use piezowing_model::structure::verdict::{structural_verdict, StructuralPoint};
use piezowing_model::validity::{Check, Validity};

use crate::map::EXACT_LINKS;

mod exact;
mod modes;

/// The model form a question is answered with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ModelForm {
    /// The configuration's single mode, Eq. (11), by its amplitude source (multiple scales,
    /// time integration, or auto).
    #[default]
    Single,
    /// N Galerkin functions (N − 1 stepped modes and the static correction), N ≥ 2.
    Modes { n: usize },
    /// The geometrically exact wing, a chain of `links` rigid links.
    Exact { links: usize },
}

impl ModelForm {
    /// Parse `single`, `modes:N` or `exact[:LINKS]`, checked by the rules of each (`flag`
    /// names where it came from in the error: exit 2).
    pub fn parse(flag: &str, spelling: &str) -> Result<Self> {
        let bad = |rule: String| Error::InvalidInput {
            key: flag.to_string(),
            value: spelling.to_string(),
            rule,
        };
        let whole = |s: &str, what: &str| {
            s.parse::<usize>()
                .map_err(|_| bad(format!("{what} must be a whole number")))
        };
        let form = match spelling.split_once(':') {
            None if spelling == "single" => ModelForm::Single,
            None if spelling == "exact" => ModelForm::Exact {
                links: ExactSettings::default().links,
            },
            Some(("modes", n)) => ModelForm::Modes {
                n: whole(n, "N of modes:N")?,
            },
            Some(("exact", n)) => ModelForm::Exact {
                links: whole(n, "LINKS of exact:LINKS")?,
            },
            _ => {
                return Err(bad(
                    "must be single, modes:N (2 ≤ N ≤ 8) or exact[:LINKS] (8 ≤ LINKS ≤ 512)".into(),
                ))
            }
        };
        match form {
            ModelForm::Modes { n } if !(2..=MAX_MODES).contains(&n) => Err(bad(format!(
                "N of modes:N must be in [2, {MAX_MODES}] (N = 1 is the single mode: `single`; its convergence check needs N − 1)"
            ))),
            ModelForm::Exact { links } if !(EXACT_LINKS.0..=EXACT_LINKS.1).contains(&links) => {
                Err(bad(format!(
                    "LINKS of exact:LINKS must be in [{}, {}]",
                    EXACT_LINKS.0, EXACT_LINKS.1
                )))
            }
            f => Ok(f),
        }
    }

    /// The configuration's single mode (the default form).
    pub fn is_single(&self) -> bool {
        *self == ModelForm::Single
    }

    /// The spelling `parse` reads.
    pub fn spelling(&self) -> String {
        match self {
            ModelForm::Single => "single".into(),
            ModelForm::Modes { n } => format!("modes:{n}"),
            ModelForm::Exact { links } => format!("exact:{links}"),
        }
    }
}

/// One tip of a better form with the form's own convergence check at it.
#[derive(Debug, Clone, PartialEq)]
pub struct JudgedTip {
    pub voltage_v: f64,
    pub drive_hz: f64,
    /// First-harmonic tip amplitude (m).
    pub tip_m: f64,
    /// The largest root-to-tip chord angle over the cycle (rad); the exact wing only.
    pub chord_angle_rad: Option<f64>,
    /// The form's convergence check at this tip.
    pub convergence: Check,
}

/// A tip of a frequency response, with the stability of its orbit.
#[derive(Debug, Clone, PartialEq)]
pub struct SweptTip {
    pub tip: JudgedTip,
    /// Largest Floquet multiplier modulus of the orbit (< 1: stable).
    pub spectral_radius: f64,
}

/// A frequency response of a better form at one voltage, swept up from rest and back down.
#[derive(Debug, Clone, PartialEq)]
pub struct UpAndDown {
    pub up: Vec<SweptTip>,
    pub down: Vec<SweptTip>,
}

/// A structural model form better than the single mode: what it answers (its steady states at
/// the drive, its frequency response) and its own convergence verdict on every tip.
pub trait StructuralForm {
    /// How the steady states at the drive and `voltages_v` are computed and judged.
    fn describe_steady_states(&self, voltages_v: &[f64]) -> String;
    /// How the frequency response is computed and judged.
    fn describe_response(&self) -> String;
    /// The steady states at the configuration's drive and each of `voltages_v` (V).
    fn steady_states(&self, voltages_v: &[f64]) -> Result<Vec<JudgedTip>>;
    /// The response at `voltage_v` (V) over `frequencies_hz` (ascending, Hz), up and down.
    fn frequency_response(&self, voltage_v: f64, frequencies_hz: &[f64]) -> Result<UpAndDown>;
}

impl ModelForm {
    /// This form of `model` as a [`StructuralForm`]; `None` for the single mode, which the
    /// configuration's own answers give.
    pub fn structural_form<'a>(
        &self,
        model: &'a StructuralModel,
    ) -> Result<Option<Box<dyn StructuralForm + 'a>>> {
        Ok(match *self {
            ModelForm::Single => None,
            ModelForm::Modes { n } => Some(Box::new(modes::ModesForm::new(model, n))),
            ModelForm::Exact { links } => Some(Box::new(exact::ExactForm::new(model, links)?)),
        })
    }
}

/// One voltage's steady state at the drive in a better model form.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FormResult {
    pub voltage_v: f64,
    pub drive_hz: f64,
    /// First-harmonic tip amplitude (m).
    pub tip_amplitude_m: f64,
    /// The paper's flapping angle, tan β = v(l)/l (deg).
    pub flapping_angle_tip_over_length_deg: f64,
    /// The largest root-to-tip chord angle over the cycle (deg); the exact wing only.
    pub flapping_angle_chord_deg: Option<f64>,
    /// The point's physical checks (the drive field; the tip and slope of a cubic form, the
    /// chord angle of the exact wing) and the form's convergence check.
    pub validity: Validity,
}

/// The verdict of a better form's tip: the point's physical checks
/// (`verdict::structural_verdict`) and the form's convergence.
fn judged_validity(model: &StructuralModel, tip: &JudgedTip) -> Validity {
    let point = match tip.chord_angle_rad {
        Some(chord_angle_rad) => StructuralPoint::Exact { chord_angle_rad },
        None => StructuralPoint::Modes { tip_m: tip.tip_m },
    };
    structural_verdict(model, tip.voltage_v, point, vec![tip.convergence.clone()])
}

impl FormResult {
    /// The result of a better form's `tip`: its flapping angles (tan β = v(l)/l and, for the
    /// exact wing, the chord's) and its verdict ([`judged_validity`]).
    fn new(model: &StructuralModel, tip: &JudgedTip) -> Self {
        Self {
            voltage_v: tip.voltage_v,
            drive_hz: tip.drive_hz,
            tip_amplitude_m: tip.tip_m,
            flapping_angle_tip_over_length_deg: tip_over_length_angle_rad(
                tip.tip_m,
                model.sections.length_m,
            )
            .to_degrees(),
            flapping_angle_chord_deg: tip.chord_angle_rad.map(f64::to_degrees),
            validity: judged_validity(model, tip),
        }
    }
}

/// The answer of a better model form at the drive and each voltage.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FormAnswer {
    pub form: ModelForm,
    pub description: String,
    pub results: Vec<FormResult>,
}

/// `model` at its drive and each of `voltages_v` (V) in `form` (the single mode is answered
/// elsewhere: `None`), each tip judged by the form's convergence.
pub fn form_answer(
    model: &StructuralModel,
    form: ModelForm,
    voltages_v: &[f64],
) -> Result<Option<FormAnswer>> {
    let Some(solver) = form.structural_form(model)? else {
        return Ok(None);
    };
    let tips = solver.steady_states(voltages_v)?;
    Ok(Some(FormAnswer {
        form,
        description: solver.describe_steady_states(voltages_v),
        results: tips.iter().map(|t| FormResult::new(model, t)).collect(),
    }))
}

/// One point of a frequency response in a better model form, on one sweep direction.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FormPoint {
    pub voltage_v: f64,
    pub drive_hz: f64,
    /// `up` (from rest at the lowest frequency) or `down` (from the up sweep's end).
    pub direction: &'static str,
    /// First-harmonic tip amplitude (m).
    pub tip_amplitude_m: f64,
    /// Largest Floquet multiplier modulus of the orbit (< 1: stable).
    pub spectral_radius: f64,
    /// The point's physical checks and the form's convergence check at this point (the
    /// N-mode model: N against N − 1 on the same sweep; the exact wing: at the voltage's
    /// peak, see [`FormResponse`]).
    pub validity: Validity,
}

/// A frequency response in a better model form, swept up and down at each voltage.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FormResponse {
    pub form: ModelForm,
    pub description: String,
    pub points: Vec<FormPoint>,
}

/// `model` over `frequencies_hz` (ascending, Hz) at each of `voltages_v` (V) in `form`, swept
/// up from rest and back down (so that a jump region shows); `None` for the single mode.
pub fn form_response(
    model: &StructuralModel,
    form: ModelForm,
    voltages_v: &[f64],
    frequencies_hz: &[f64],
) -> Result<Option<FormResponse>> {
    let Some(solver) = form.structural_form(model)? else {
        return Ok(None);
    };
    let mut points = vec![];
    for &v in voltages_v {
        let swept = solver
            .frequency_response(v, frequencies_hz)
            .map_err(|e| e.context(format!("--model {} at {v} V", form.spelling())))?;
        for (direction, tips) in [("up", &swept.up), ("down", &swept.down)] {
            points.extend(tips.iter().map(|t| FormPoint {
                voltage_v: v,
                drive_hz: t.tip.drive_hz,
                direction,
                tip_amplitude_m: t.tip.tip_m,
                spectral_radius: t.spectral_radius,
                validity: judged_validity(model, &t.tip),
            }));
        }
    }
    Ok(Some(FormResponse {
        form,
        description: solver.describe_response(),
        points,
    }))
}

#[cfg(test)]
mod tests {
    use super::ModelForm;

    #[test]
    fn spellings_round_trip_and_bad_ones_name_the_rule() {
        for s in ["single", "modes:2", "modes:8", "exact:8", "exact:512"] {
            assert_eq!(ModelForm::parse("--model", s).unwrap().spelling(), s);
        }
        assert!(matches!(
            ModelForm::parse("--model", "exact").unwrap(),
            ModelForm::Exact { .. }
        ));
        for (s, rule) in [
            ("modes:1", "[2, 8]"),
            ("modes:9", "[2, 8]"),
            ("modes:x", "whole number"),
            ("exact:4", "[8, 512]"),
            ("exact:-1", "whole number"),
            ("cubic", "single, modes:N"),
            ("", "single, modes:N"),
        ] {
            let e = ModelForm::parse("--model", s).unwrap_err().to_string();
            assert!(e.contains("--model") && e.contains(rule), "{s}: {e}");
        }
    }
}
