//! The geometrically exact wing as a [`StructuralForm`], judged by its convergence in links
//! (the Richardson limit of links/4, links/2 and links).

use piezowing_model::error::Result;
use piezowing_model::structure::exact::{ExactFrequencyPoint, ExactWing};
use piezowing_model::structure::model::StructuralModel;
use piezowing_model::validity::{Check, EXACT_DISCRETISATION};

use super::{JudgedTip, StructuralForm, SweptTip, UpAndDown};
use crate::beyond::{exact_at_drive, exact_convergence, exact_wing};

/// A configuration's wing as a chain of rigid links.
pub struct ExactForm<'a> {
    model: &'a StructuralModel,
    links: usize,
    wing: ExactWing,
}

impl<'a> ExactForm<'a> {
    pub fn new(model: &'a StructuralModel, links: usize) -> Result<Self> {
        Ok(Self {
            model,
            links,
            wing: exact_wing(model, links)?,
        })
    }

    /// The discretisation check of the chain at `voltage_v` (V) and `drive_hz` (Hz).
    fn convergence(&self, voltage_v: f64, drive_hz: f64) -> Result<Check> {
        let convergence = exact_convergence(self.model, self.links, voltage_v, drive_hz)?;
        Ok(EXACT_DISCRETISATION.check(convergence.relative_error()))
    }
}

impl StructuralForm for ExactForm<'_> {
    fn describe_steady_states(&self, voltages_v: &[f64]) -> String {
        let links = self.links;
        let top = voltages_v.iter().copied().fold(f64::NAN, f64::max);
        format!(
            "the geometrically exact wing, {links} rigid links, judged by its tip at {links} links against the Richardson limit of {}, {} and {links} links at {top} V",
            (links / 4).max(4),
            (links / 2).max(4)
        )
    }

    fn describe_response(&self) -> String {
        format!(
            "the geometrically exact wing, {} rigid links, judged at each voltage by its convergence in links at the up sweep's peak",
            self.links
        )
    }

    /// The chain swept over the voltages (each orbit from the previous one's), judged by its
    /// convergence in links at the highest voltage.
    fn steady_states(&self, voltages_v: &[f64]) -> Result<Vec<JudgedTip>> {
        let drive_hz = self.model.drive_hz();
        let spelling = format!("--model exact:{}", self.links);
        let at = exact_at_drive(&self.wing, drive_hz, voltages_v)
            .map_err(|e| e.context(spelling.clone()))?;
        let top = voltages_v.iter().copied().fold(f64::NAN, f64::max);
        let convergence = self
            .convergence(top, drive_hz)
            .map_err(|e| e.context(format!("{spelling}: its convergence in links")))?;
        Ok(at
            .iter()
            .map(|r| JudgedTip {
                voltage_v: r.voltage_v,
                drive_hz,
                tip_m: r.tip_first_harmonic_m,
                chord_angle_rad: Some(r.chord_angle_rad.max_abs()),
                convergence: convergence.clone(),
            })
            .collect())
    }

    /// Up and down, judged by the chain's convergence in links at the up sweep's peak.
    fn frequency_response(&self, voltage_v: f64, frequencies_hz: &[f64]) -> Result<UpAndDown> {
        let down_hz: Vec<f64> = frequencies_hz.iter().rev().copied().collect();
        let up = self.wing.frequency_response(voltage_v, frequencies_hz)?;
        let down = self.wing.frequency_response(voltage_v, &down_hz)?;
        let peak = up
            .iter()
            .max_by(|a, b| a.tip_first_harmonic_m.total_cmp(&b.tip_first_harmonic_m))
            .map_or(self.model.drive_hz(), |p| p.drive_hz);
        let convergence = self.convergence(voltage_v, peak)?;
        let judged = |sweep: &[ExactFrequencyPoint]| -> Vec<SweptTip> {
            sweep
                .iter()
                .map(|p: &ExactFrequencyPoint| SweptTip {
                    tip: JudgedTip {
                        voltage_v,
                        drive_hz: p.drive_hz,
                        tip_m: p.tip_first_harmonic_m,
                        chord_angle_rad: Some(p.chord_angle_rad.max_abs()),
                        convergence: convergence.clone(),
                    },
                    spectral_radius: p.spectral_radius,
                })
                .collect()
        };
        Ok(UpAndDown {
            up: judged(&up),
            down: judged(&down),
        })
    }
}
