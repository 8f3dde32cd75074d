//! The N-mode Galerkin model as a [`StructuralForm`], judged at every tip by N against N − 1
//! (the modal convergence check of `piezowing_model::structure::multimode`).

use piezowing_model::error::Result;
use piezowing_model::structure::model::StructuralModel;
use piezowing_model::structure::multimode::{modal_convergence_check, MultiModeModel};

use super::{JudgedTip, StructuralForm, SweptTip, UpAndDown};
use crate::beyond::{modal_convergence_at_drive, modes_at_drive};

/// N Galerkin functions of a configuration (N − 1 stepped modes and the static correction),
/// N ≥ 2. Each question builds the models it needs (the steady states N = 1..=N, the response
/// N and N − 1).
pub struct ModesForm<'a> {
    model: &'a StructuralModel,
    n: usize,
}

impl<'a> ModesForm<'a> {
    pub fn new(model: &'a StructuralModel, n: usize) -> Self {
        Self { model, n }
    }

    /// The response of the N-mode model `modes` at `voltage_v` over `grid`, judged against
    /// the (N − 1)-mode `fewer`'s on the same sweep.
    fn swept(
        modes: &MultiModeModel,
        fewer: &MultiModeModel,
        voltage_v: f64,
        grid: &[f64],
    ) -> Result<Vec<SweptTip>> {
        let now = modes.frequency_response(voltage_v, grid)?;
        let before = fewer.frequency_response(voltage_v, grid)?;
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
        let modes = MultiModeModel::from_structural(self.model, self.n)?;
        let fewer = MultiModeModel::from_structural(self.model, self.n - 1)?;
        let down_hz: Vec<f64> = frequencies_hz.iter().rev().copied().collect();
        Ok(UpAndDown {
            up: Self::swept(&modes, &fewer, voltage_v, frequencies_hz)?,
            down: Self::swept(&modes, &fewer, voltage_v, &down_hz)?,
        })
    }
}
