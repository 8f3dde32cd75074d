//! Every model form of a configuration on the command line (issue 17, item 1): beside the
//! single mode of Eq. (11), the N-mode Galerkin model and the geometrically exact wing at the
//! drive and each voltage, each answer with its verdict — the N-mode model's convergence in
//! the number of modes (N against N − 1), the exact wing's in the number of links (Richardson
//! limit of links/4, links/2, links at the highest voltage). A form that cannot answer (no
//! steady state) is an error naming the form and the voltage, never a number.

use serde::{Deserialize, Serialize};

use piezowing_model::error::{Error, Result};
use piezowing_model::motion::tip_over_length_angle_rad;
use piezowing_model::structure::exact::ExactSettings;
use piezowing_model::structure::model::StructuralModel;
use piezowing_model::structure::multimode::{modal_convergence_check, MultiModeModel, MAX_MODES};
use piezowing_model::structure::verdict::{structural_verdict, StructuralPoint};
use piezowing_model::validity::{Check, Validity, EXACT_DISCRETISATION};

use crate::beyond::{
    exact_at_drive, exact_convergence, exact_wing, modal_convergence_at_drive, modes_at_drive,
};
use crate::map::EXACT_LINKS;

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

impl FormResult {
    /// The result of `model` in a better form at `voltage_v` (V), its tip (m) and, for the
    /// exact wing, its largest chord angle (rad): its verdict is the point's physical checks
    /// (`verdict::structural_verdict`) and `own`, the form's convergence.
    fn new(
        model: &StructuralModel,
        voltage_v: f64,
        tip_m: f64,
        chord_angle_rad: Option<f64>,
        own: Vec<Check>,
    ) -> Self {
        let point = match chord_angle_rad {
            Some(chord_angle_rad) => StructuralPoint::Exact { chord_angle_rad },
            None => StructuralPoint::Modes { tip_m },
        };
        Self {
            voltage_v,
            drive_hz: model.drive_hz(),
            tip_amplitude_m: tip_m,
            flapping_angle_tip_over_length_deg: tip_over_length_angle_rad(
                tip_m,
                model.sections.length_m,
            )
            .to_degrees(),
            flapping_angle_chord_deg: chord_angle_rad.map(f64::to_degrees),
            validity: structural_verdict(model, voltage_v, point, own),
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
/// elsewhere: `None`). The N-mode tips are swept over the voltages (each orbit from the
/// previous one's), N = 1..=n, judged by N against N − 1 at each voltage; the exact wing is
/// swept likewise and judged by its convergence in links at the highest voltage.
pub fn form_answer(
    model: &StructuralModel,
    form: ModelForm,
    voltages_v: &[f64],
) -> Result<Option<FormAnswer>> {
    let drive_hz = model.drive_hz();
    let answer = match form {
        ModelForm::Single => return Ok(None),
        ModelForm::Modes { n } => {
            let modes = modes_at_drive(model, drive_hz, voltages_v, n)
                .map_err(|e| e.context(format!("--model {}", form.spelling())))?;
            let converged = modal_convergence_at_drive(&modes, drive_hz, voltages_v)?;
            FormAnswer {
                form,
                description: format!(
                    "{n} Galerkin functions ({} stepped modes and the static correction), judged by N = {n} against N = {}",
                    n - 1,
                    n - 1
                ),
                results: converged
                    .iter()
                    .map(|c| {
                        let tip = c.tips_m.last().map_or(f64::NAN, |t| t.1);
                        FormResult::new(model, c.voltage_v, tip, None, vec![c.check.clone()])
                    })
                    .collect(),
            }
        }
        ModelForm::Exact { links } => {
            let wing = exact_wing(model, links)?;
            let at = exact_at_drive(&wing, drive_hz, voltages_v)
                .map_err(|e| e.context(format!("--model {}", form.spelling())))?;
            let top = voltages_v.iter().copied().fold(f64::NAN, f64::max);
            let convergence = exact_convergence(model, links, top, drive_hz).map_err(|e| {
                e.context(format!(
                    "--model {}: its convergence in links",
                    form.spelling()
                ))
            })?;
            let discretisation = EXACT_DISCRETISATION.check(convergence.relative_error());
            FormAnswer {
                form,
                description: format!(
                    "the geometrically exact wing, {links} rigid links, judged by its tip at {links} links against the Richardson limit of {}, {} and {links} links at {top} V",
                    (links / 4).max(4),
                    (links / 2).max(4)
                ),
                results: at
                    .iter()
                    .map(|r| {
                        FormResult::new(
                            model,
                            r.voltage_v,
                            r.tip_first_harmonic_m,
                            Some(r.chord_angle_rad.max_abs()),
                            vec![discretisation.clone()],
                        )
                    })
                    .collect(),
            }
        }
    };
    Ok(Some(answer))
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
/// up from rest and back down (so that a jump region shows); `None` for the single mode. The
/// N-mode model is judged at every point by N against N − 1 on the same sweep; the exact wing
/// at each voltage by its convergence in links at the up sweep's peak, a verdict its points
/// share.
pub fn form_response(
    model: &StructuralModel,
    form: ModelForm,
    voltages_v: &[f64],
    frequencies_hz: &[f64],
) -> Result<Option<FormResponse>> {
    let down_hz: Vec<f64> = frequencies_hz.iter().rev().copied().collect();
    let context = |e: Error, v: f64| e.context(format!("--model {} at {v} V", form.spelling()));
    let mut points = vec![];
    let description = match form {
        ModelForm::Single => return Ok(None),
        ModelForm::Modes { n } => {
            let (mm, previous) = (
                MultiModeModel::from_structural(model, n)?,
                MultiModeModel::from_structural(model, n - 1)?,
            );
            for &v in voltages_v {
                for (direction, grid) in [("up", frequencies_hz), ("down", &down_hz[..])] {
                    let now = mm.frequency_response(v, grid).map_err(|e| context(e, v))?;
                    let before = previous
                        .frequency_response(v, grid)
                        .map_err(|e| context(e, v))?;
                    for (p, q) in now.iter().zip(&before) {
                        let tip_m = p.tip_first_harmonic_m;
                        let own = modal_convergence_check(q.tip_first_harmonic_m, tip_m)?;
                        points.push(FormPoint {
                            voltage_v: v,
                            drive_hz: p.drive_hz,
                            direction,
                            tip_amplitude_m: tip_m,
                            spectral_radius: p.spectral_radius,
                            validity: structural_verdict(
                                model,
                                v,
                                StructuralPoint::Modes { tip_m },
                                vec![own],
                            ),
                        });
                    }
                }
            }
            format!("{n} Galerkin functions, each point judged by N = {n} against N = {} on the same sweep", n - 1)
        }
        ModelForm::Exact { links } => {
            let wing = exact_wing(model, links)?;
            for &v in voltages_v {
                let up = wing
                    .frequency_response(v, frequencies_hz)
                    .map_err(|e| context(e, v))?;
                let down = wing
                    .frequency_response(v, &down_hz)
                    .map_err(|e| context(e, v))?;
                let peak = up
                    .iter()
                    .max_by(|a, b| a.tip_first_harmonic_m.total_cmp(&b.tip_first_harmonic_m))
                    .map_or(model.drive_hz(), |p| p.drive_hz);
                let convergence =
                    exact_convergence(model, links, v, peak).map_err(|e| context(e, v))?;
                let own = EXACT_DISCRETISATION.check(convergence.relative_error());
                for (direction, sweep) in [("up", &up), ("down", &down)] {
                    points.extend(sweep.iter().map(|p| FormPoint {
                        voltage_v: v,
                        drive_hz: p.drive_hz,
                        direction,
                        tip_amplitude_m: p.tip_first_harmonic_m,
                        spectral_radius: p.spectral_radius,
                        validity: structural_verdict(
                            model,
                            v,
                            StructuralPoint::Exact {
                                chord_angle_rad: p.chord_angle_rad.max_abs(),
                            },
                            vec![own.clone()],
                        ),
                    }));
                }
            }
            format!("the geometrically exact wing, {links} rigid links, judged at each voltage by its convergence in links at the up sweep's peak")
        }
    };
    Ok(Some(FormResponse {
        form,
        description,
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
