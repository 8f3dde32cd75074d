//! The N-mode Galerkin model as a [`StructuralForm`], judged at every tip by N against N − 1
//! (the modal convergence check of `piezowing_model::structure::multimode`).

use piezowing_model::error::Result;
use piezowing_model::structure::model::StructuralModel;
use piezowing_model::structure::multimode::{modal_convergence_check, MultiModeModel};

use super::{JudgedTip, StructuralForm, SweptTip, UpAndDown};
use crate::beyond::{modal_convergence_at_drive, modes_at_drive};

/// N Galerkin functions of a configuration (N − 1 stepped modes and the static correction).
pub struct ModesForm<'a> {
    model: &'a StructuralModel,
    n: usize,
    modes: MultiModeModel,
    fewer: MultiModeModel,
}

impl<'a> ModesForm<'a> {
    /// The N- and (N − 1)-mode models of `model` (N ≥ 2).
    pub fn new(model: &'a StructuralModel, n: usize) -> Result<Self> {
        Ok(Self {
            model,
            n,
            modes: MultiModeModel::from_structural(model, n)?,
            fewer: MultiModeModel::from_structural(model, n - 1)?,
        })
    }

    /// The response of `modes` at `voltage_v` over `grid`, judged against `fewer`'s on the
    /// same sweep.
    fn swept(&self, voltage_v: f64, grid: &[f64]) -> Result<Vec<SweptTip>> {
        let now = self.modes.frequency_response(voltage_v, grid)?;
        let before = self.fewer.frequency_response(voltage_v, grid)?;
        now.iter()
            .zip(&before)
            .map(|(p, q)| {
                Ok(SweptTip {
                    tip: JudgedTip {
                        voltage_v,
                        drive_hz: p.drive_hz,
                        tip_m: p.tip_first_harmonic_m,
                        chord_angle_rad: None,
                        convergence: modal_convergence_check(
                            q.tip_first_harmonic_m,
                            p.tip_first_harmonic_m,
                        )?,
                    },
                    spectral_radius: p.spectral_radius,
                })
            })
            .collect()
    }
}

impl StructuralForm for ModesForm<'_> {
    fn describe_steady_states(&self, _voltages_v: &[f64]) -> String {
        let n = self.n;
        format!(
            "{n} Galerkin functions ({} stepped modes and the static correction), judged by N = {n} against N = {}",
            n - 1,
            n - 1
        )
    }

    fn describe_response(&self) -> String {
        let n = self.n;
        format!(
            "{n} Galerkin functions, each point judged by N = {n} against N = {} on the same sweep",
            n - 1
        )
    }

    /// The tips of N = 1..=n swept over the voltages (each orbit from the previous one's),
    /// judged by N against N − 1 at each voltage.
    fn steady_states(&self, voltages_v: &[f64]) -> Result<Vec<JudgedTip>> {
        let drive_hz = self.model.drive_hz();
        let modes = modes_at_drive(self.model, drive_hz, voltages_v, self.n)
            .map_err(|e| e.context(format!("--model modes:{}", self.n)))?;
        let converged = modal_convergence_at_drive(&modes, drive_hz, voltages_v)?;
        Ok(converged
            .into_iter()
            .map(|c| JudgedTip {
                voltage_v: c.voltage_v,
                drive_hz,
                tip_m: c.tips_m.last().map_or(f64::NAN, |t| t.1),
                chord_angle_rad: None,
                convergence: c.check,
            })
            .collect())
    }

    fn frequency_response(&self, voltage_v: f64, frequencies_hz: &[f64]) -> Result<UpAndDown> {
        let down_hz: Vec<f64> = frequencies_hz.iter().rev().copied().collect();
        Ok(UpAndDown {
            up: self.swept(voltage_v, frequencies_hz)?,
            down: self.swept(voltage_v, &down_hz)?,
        })
    }
}
