//! Beyond the cubic single mode (issue "How far the model holds"): the computations behind
//! the chapter's figures and headline rows, for one configuration. Periodic-orbit
//! continuation and slow sweeps of Eq. (11), the N-mode Galerkin model and the geometrically
//! exact wing at the drive and over frequency. Each part is computed once per run, on first
//! use, by [`crate::context::Context`].

use std::f64::consts::PI;

use piezowing_model::error::{Error, Result};
use piezowing_model::numerics::dopri5::ModalState;
use piezowing_model::numerics::periodic_orbit::sweep;
use piezowing_model::structure::calibrate::CalibrationTarget;
use piezowing_model::structure::continuation::{
    frequency_response, ContinuationSettings, FrequencyResponse,
};
use piezowing_model::structure::exact::{
    calibrate_exact_damping, link_rung, ExactCalibration, ExactFrequencyPoint, ExactResponse,
    ExactSettings, ExactWing, LinkConvergence,
};
use piezowing_model::structure::model::StructuralModel;
use piezowing_model::structure::multimode::{
    FrequencyPoint, ModalConvergence, MultiModeModel, SingleModeTruncation, DEFAULT_BASIS,
};
use piezowing_model::structure::section::SectionModel;
use piezowing_model::structure::sweep::{frequency_sweep, Sweep, SweepSettings};

use crate::inputs::figures::BeyondSettings;
use crate::resolve::ResolvedVariant;

/// The continuation of Eq. (11) at each voltage over the settings' range.
pub fn continuation(
    model: &StructuralModel,
    voltages_v: &[f64],
    s: &BeyondSettings,
) -> Result<Vec<FrequencyResponse>> {
    let settings = ContinuationSettings {
        start_hz: s.continuation.from_hz,
        end_hz: s.continuation.to_hz,
        ..ContinuationSettings::default()
    };
    voltages_v
        .iter()
        .map(|&v| {
            frequency_response(model, v, &settings)
                .map_err(|e| e.context(format!("continuation at {v} V")))
        })
        .collect()
}

/// Slow sweeps up and down of Eq. (11) at one voltage over the configuration's sweep window.
pub fn slow_sweep(
    model: &StructuralModel,
    voltage_v: f64,
    index: usize,
    s: &BeyondSettings,
) -> Result<Sweep> {
    let w = s.sweep[index];
    frequency_sweep(
        model,
        voltage_v,
        &SweepSettings {
            start_hz: w.from_hz,
            end_hz: w.to_hz,
            max_step_hz: s.sweep_step_hz,
            ..SweepSettings::default()
        },
    )
    .map_err(|e| e.context(format!("slow sweep at {voltage_v} V")))
}

/// The cubic single-mode model at the drive over a voltage grid: (MMS, time integration from
/// rest) tip amplitudes (m), each absent where that method has no answer.
pub fn cubic_at_drive(
    model: &StructuralModel,
    voltages_v: &[f64],
) -> Vec<(Option<f64>, Option<f64>)> {
    voltages_v
        .iter()
        .map(|&v| {
            (
                model.mms_amplitude(v).ok(),
                model
                    .integrate_from(v, ModalState::default())
                    .ok()
                    .map(|s| s.first_harmonic_m),
            )
        })
        .collect()
}

/// The exact wing of a configuration with `links` links.
pub fn exact_wing(model: &StructuralModel, links: usize) -> Result<ExactWing> {
    ExactWing::from_structural(
        model,
        ExactSettings {
            links,
            ..ExactSettings::default()
        },
    )
}

/// The exact wing at the drive over a voltage grid, each orbit continued from the previous
/// voltage's (the first from rest).
pub fn exact_at_drive(
    wing: &ExactWing,
    drive_hz: f64,
    voltages_v: &[f64],
) -> Result<Vec<ExactResponse>> {
    let start = vec![0.0; 2 * wing.chain.links()];
    let steps = sweep(
        |v| wing.forced(v, 2.0 * PI * drive_hz),
        voltages_v,
        &start,
        &wing.settings.steady,
    )
    .map_err(|e| e.context("the exact wing over the voltage grid"))?;
    steps
        .into_iter()
        .map(|step| {
            wing.response(
                &wing.forced(step.drive_rad_s, 2.0 * PI * drive_hz),
                step.attractor,
            )
        })
        .collect()
}

/// The exact wing with its own damping fitted as the configuration's cubic model's is (the
/// same target, the same bracket: a second named calibration), and its steady states from
/// rest at the drive and each voltage.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactCalibrated {
    pub calibration: ExactCalibration,
    /// (voltage V, the steady state from rest at the fitted ζ), in the order given.
    pub at_voltages: Vec<(f64, ExactResponse)>,
    /// The convergence in links at the fitted ζ, the highest voltage and the drive.
    pub convergence: Convergence,
}

/// Calibrate the exact wing's ζ to `target` at `drive_hz` (Hz) in `bracket`, then its steady
/// states from rest at `voltages_v` (V) with that ζ (the calibration's own at its voltage),
/// and its convergence in links at the highest of them (`model`: the structure `wing` was
/// built from).
pub fn exact_calibrated(
    model: &StructuralModel,
    wing: &ExactWing,
    target: &CalibrationTarget,
    bracket: (f64, f64),
    drive_hz: f64,
    voltages_v: &[f64],
) -> Result<ExactCalibrated> {
    let calibration = calibrate_exact_damping(wing, target, drive_hz, bracket)?;
    let zeta = calibration.damping_ratio;
    let fitted = wing.with_damping(zeta)?;
    let top = voltages_v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let ladder = link_ladder(wing.chain.links());
    // The finest rung is the fitted wing itself when it has the ladder's settings: its steady
    // state from rest at the top voltage is then the `at_voltages` entry at that index, not
    // computed twice.
    let finest = ladder[ladder.len() - 1];
    let ladder_wing = ExactSettings {
        links: finest,
        ..ExactSettings::default()
    };
    let known_finest = (fitted.settings == ladder_wing)
        .then(|| voltages_v.iter().position(|&v| v == top))
        .flatten();
    // In order, on this thread: a cell's computation never waits on the thread pool (see
    // `crate::schedule`); the run computes the cells themselves in parallel.
    let at_voltages = voltages_v
        .iter()
        .map(|&v| {
            let response = if v == target.voltage_v {
                calibration.response.clone()
            } else {
                fitted.steady_state(v, drive_hz).map_err(|e| {
                    e.context(format!(
                        "the exact wing at its calibrated damping, {v} V, {drive_hz} Hz"
                    ))
                })?
            };
            Ok((v, response))
        })
        .collect::<Result<Vec<_>>>()?;
    let rungs = match known_finest {
        Some(_) => &ladder[..ladder.len() - 1],
        None => &ladder[..],
    };
    let mut rungs = ladder_rungs(&model.sections, zeta, rungs, top, drive_hz)?;
    if let Some(i) = known_finest {
        let r = &at_voltages[i].1;
        rungs.push((
            fitted.chain.links(),
            r.tip_first_harmonic_m,
            r.attractor.total_periods(),
        ));
    }
    let convergence = LinkConvergence::from_rungs(&rungs)
        .map_err(|e| e.context("the convergence of the calibrated exact wing"))?;
    Ok(ExactCalibrated {
        calibration,
        at_voltages,
        convergence,
    })
}

/// The exact wing's tip amplitude at one point for several link counts, and its Richardson
/// limit from the two finest (the error falls as M⁻²): the model's [`LinkConvergence`].
pub type Convergence = LinkConvergence;

/// The ladder of the convergence checks: links/4, links/2, links (at least 4 links each), so
/// that the `exact_discretisation` verdict is that of the configured chain.
fn link_ladder(links: usize) -> Vec<usize> {
    let mut ladder = vec![(links / 4).max(4), (links / 2).max(4), links.max(4)];
    ladder.dedup();
    ladder
}

/// The rungs of a ladder ([`link_rung`]: each chain's steady state from rest at one voltage
/// and drive, the exact wing's default settings but the links), in the ladder's order.
fn ladder_rungs(
    sections: &SectionModel,
    damping_ratio: f64,
    ladder: &[usize],
    voltage_v: f64,
    drive_hz: f64,
) -> Result<Vec<(usize, f64, usize)>> {
    ladder
        .iter()
        .map(|&links| {
            link_rung(
                sections,
                damping_ratio,
                ExactSettings::default(),
                links,
                voltage_v,
                drive_hz,
            )
        })
        .collect()
}

/// The exact wing's convergence in the number of links at one voltage and drive, on the
/// ladder links/4, links/2, links ([`link_ladder`]).
pub fn exact_convergence(
    model: &StructuralModel,
    links: usize,
    voltage_v: f64,
    drive_hz: f64,
) -> Result<Convergence> {
    let rungs = ladder_rungs(
        &model.sections,
        model.damping_ratio,
        &link_ladder(links),
        voltage_v,
        drive_hz,
    )?;
    LinkConvergence::from_rungs(&rungs)
}

/// A frequency response swept up and down over a window.
#[derive(Debug, Clone, PartialEq)]
pub struct UpDown<P> {
    pub up: Vec<P>,
    pub down: Vec<P>,
}

/// The exact wing's response at one voltage over the configuration's window, up and down.
pub fn exact_response(
    wing: &ExactWing,
    voltage_v: f64,
    index: usize,
    s: &BeyondSettings,
) -> Result<UpDown<ExactFrequencyPoint>> {
    let up_hz = s.window[index].grid(s.response_step_hz);
    let down_hz: Vec<f64> = up_hz.iter().rev().copied().collect();
    Ok(UpDown {
        up: wing.frequency_response(voltage_v, &up_hz)?,
        down: wing.frequency_response(voltage_v, &down_hz)?,
    })
}

/// The N-mode model's tip amplitude (m) at the drive and each voltage, for N = 1..=max,
/// each orbit continued from the previous voltage's (the first from rest).
pub fn modes_at_drive(
    model: &StructuralModel,
    drive_hz: f64,
    voltages_v: &[f64],
    max_modes: usize,
) -> Result<Vec<(usize, Vec<f64>)>> {
    let w = 2.0 * PI * drive_hz;
    (1..=max_modes)
        .map(|n| {
            let mm = MultiModeModel::from_structural(model, n)?;
            let steps = sweep(
                |v| mm.system(v, w),
                voltages_v,
                &vec![0.0; 2 * n],
                &mm.steady,
            )
            .map_err(|e| e.context(format!("the {n}-mode model over the voltages")))?;
            let tips = steps
                .into_iter()
                .map(|step| {
                    Ok(mm
                        .response_of(step.drive_rad_s, w, step.attractor)?
                        .tip_first_harmonic_m)
                })
                .collect::<Result<Vec<_>>>()?;
            Ok((n, tips))
        })
        .collect()
}

/// The N-mode answer at the drive for each voltage of `voltages_v` (V): the tips of
/// N = 1..=max of `modes` (as [`modes_at_drive`] returns them, in the default basis) judged
/// by the convergence check of N = max against max − 1 ([`ModalConvergence::from_tips`]).
pub fn modal_convergence_at_drive(
    modes: &[(usize, Vec<f64>)],
    drive_hz: f64,
    voltages_v: &[f64],
) -> Result<Vec<ModalConvergence>> {
    voltages_v
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            let tips = modes
                .iter()
                .map(|(n, tips)| {
                    tips.get(i).map(|&a| (*n, a)).ok_or_else(|| {
                        Error::invalid("N-mode tips", format!("N = {n}"), "one per voltage")
                    })
                })
                .collect::<Result<Vec<_>>>()?;
            ModalConvergence::from_tips(DEFAULT_BASIS, v, drive_hz, tips)
                .map_err(|e| e.context(format!("the N-mode convergence at {v} V")))
        })
        .collect()
}

/// The single-mode truncation check at each voltage of `converged` (as
/// [`single_mode_truncation`][smt] makes it): the configuration's Eq. (11) integrated from
/// rest (the steady result's integration, computed once per voltage) against the converged
/// N-mode answer at the same voltage and drive. A failed integration is an error.
///
/// [smt]: piezowing_model::structure::multimode::single_mode_truncation
pub fn single_mode_truncations(
    variant: &ResolvedVariant,
    converged: &[ModalConvergence],
) -> Result<Vec<SingleModeTruncation>> {
    converged
        .iter()
        .map(|c| {
            let r = variant.steady(c.voltage_v)?;
            let single = match r.integration {
                Some(i) => i.first_harmonic_m,
                // The steady result keeps only the message: the integration again, for its error.
                None => {
                    variant
                        .model
                        .integrate_from(c.voltage_v, ModalState::default())?
                        .first_harmonic_m
                }
            };
            SingleModeTruncation::against(single, c.clone())
                .map_err(|e| e.context(format!("the truncation check at {} V", c.voltage_v)))
        })
        .collect()
}

/// The N-mode response at one voltage over the window, up and down.
pub fn modes_response(
    model: &StructuralModel,
    n: usize,
    voltage_v: f64,
    index: usize,
    s: &BeyondSettings,
) -> Result<UpDown<FrequencyPoint>> {
    let mm = MultiModeModel::from_structural(model, n)?;
    let up_hz = s.window[index].grid(s.response_step_hz);
    let down_hz: Vec<f64> = up_hz.iter().rev().copied().collect();
    Ok(UpDown {
        up: mm.frequency_response(voltage_v, &up_hz)?,
        down: mm.frequency_response(voltage_v, &down_hz)?,
    })
}

/// The fold frequencies of a continuation: (upper, lower) (Hz), each absent if none lies in
/// the range. The upper fold ends the resonant branch arriving from below (the frequency
/// turns from rising to falling), the lower one the branch arriving from above.
pub fn folds(response: &FrequencyResponse) -> (Option<f64>, Option<f64>) {
    fold_frequencies(&response.folds)
}

/// The (upper, lower) fold frequencies of a continuation's folds (Hz), as [`folds`].
pub fn fold_frequencies(
    folds: &[piezowing_model::structure::continuation::Fold],
) -> (Option<f64>, Option<f64>) {
    piezowing_model::structure::continuation::upper_and_lower_folds(
        folds.iter().map(|f| (f.turn, f.orbit.drive_hz)),
    )
}

/// The jump frequencies of a slow sweep: (up, down) (Hz), the midpoint of the step across
/// which the first jump of each direction happens, absent if there is none.
pub fn jumps(s: &Sweep) -> (Option<f64>, Option<f64>) {
    let mid = |j: &piezowing_model::structure::sweep::Jump| 0.5 * (j.from_hz + j.to_hz);
    (s.up_jumps.first().map(mid), s.down_jumps.first().map(mid))
}

/// The index of a configuration in the settings' per-configuration arrays.
pub fn config_index(name: &str) -> Result<usize> {
    match name {
        "paper" => Ok(0),
        "consistent" => Ok(1),
        other => Err(Error::invalid(
            "configuration",
            other,
            "must be paper or consistent",
        )),
    }
}
