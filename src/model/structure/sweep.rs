//! Hysteresis as an experiment sees it: a stepped-sine sweep of the drive frequency up and
//! then down, each step integrated to its periodic steady state from the state the previous
//! step ended in (so the wing stays on the branch it is on until that branch ends), and the
//! jumps where it leaves a branch.
//!
//! A jump is read from the sweeps alone, as an experimenter would: where the up and down
//! sweeps disagree the wing is in a hysteresis region; the up sweep leaves it (jumps) at the
//! region's upper end, the down sweep at its lower end.

use serde::Serialize;

use crate::error::{Error, Result};
use crate::numerics::dopri5::ModalState;
use crate::structure::continuation;
use crate::structure::model::StructuralModel;

/// Settings of [`frequency_sweep`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SweepSettings {
    /// Lower end of the sweep (Hz).
    pub start_hz: f64,
    /// Upper end of the sweep (Hz).
    pub end_hz: f64,
    /// Largest frequency step (Hz): the range is split into equal steps no longer than this.
    pub max_step_hz: f64,
    /// Up and down sweeps disagree at a frequency when their first-harmonic amplitudes differ
    /// by more than this fraction of the larger one.
    pub hysteresis_gap: f64,
}

impl Default for SweepSettings {
    /// 20–80 Hz (the continuation's default range) in steps of at most 0.1 Hz; a gap of
    /// 1e-3, far above the agreement of two integrations that reach the same orbit (the
    /// steady-state tolerance of the parameter files is 1e-7) and far below the separation of
    /// coexisting branches (tens of per cent in the jump regions of the configurations).
    fn default() -> Self {
        Self {
            start_hz: 20.0,
            end_hz: 80.0,
            max_step_hz: 0.1,
            hysteresis_gap: 1e-3,
        }
    }
}

/// The steady state of one step of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SweepStep {
    /// Drive frequency (Hz).
    pub drive_hz: f64,
    /// Amplitude of the first harmonic of q (m).
    pub first_harmonic_m: f64,
    /// Half the peak-to-peak excursion of q (m).
    pub half_peak_to_peak_m: f64,
    /// Mean of q (m).
    pub mean_m: f64,
    /// Forcing cycles integrated at this step until the steady state.
    pub cycles: usize,
    /// The orbit's state at forcing phase zero (where a fold solve can start from it).
    #[serde(skip)]
    pub start: ModalState,
}

/// A jump of a sweep: the amplitude between two successive steps where the wing left the
/// branch it was on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Jump {
    /// The last step on the branch (Hz).
    pub from_hz: f64,
    /// The first step after the jump (Hz).
    pub to_hz: f64,
    /// First-harmonic amplitudes before and after (m).
    pub amplitude_before_m: f64,
    pub amplitude_after_m: f64,
}

/// An up and a down sweep at one voltage, with their jumps.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sweep {
    pub voltage_v: f64,
    /// The step used (Hz).
    pub step_hz: f64,
    /// Ascending in frequency, starting from rest.
    pub up: Vec<SweepStep>,
    /// Descending in frequency, starting from the up sweep's last state.
    pub down: Vec<SweepStep>,
    /// Jumps of the up sweep, ascending in frequency.
    pub up_jumps: Vec<Jump>,
    /// Jumps of the down sweep, descending in frequency.
    pub down_jumps: Vec<Jump>,
}

fn check(voltage_v: f64, s: &SweepSettings) -> Result<()> {
    if !(voltage_v.is_finite() && voltage_v > 0.0) {
        return Err(Error::invalid(
            "voltage_v",
            voltage_v,
            "must be finite and > 0",
        ));
    }
    if !(s.start_hz.is_finite()
        && s.end_hz.is_finite()
        && s.start_hz > 0.0
        && s.end_hz > s.start_hz)
    {
        return Err(Error::invalid(
            "start_hz, end_hz",
            format!("{}, {}", s.start_hz, s.end_hz),
            "must be finite with 0 < start_hz < end_hz",
        ));
    }
    if !(s.max_step_hz.is_finite() && s.max_step_hz > 0.0) {
        return Err(Error::invalid(
            "max_step_hz",
            s.max_step_hz,
            "must be finite and > 0",
        ));
    }
    if !(s.hysteresis_gap.is_finite() && s.hysteresis_gap > 0.0 && s.hysteresis_gap < 1.0) {
        return Err(Error::invalid(
            "hysteresis_gap",
            s.hysteresis_gap,
            "must be in (0, 1)",
        ));
    }
    Ok(())
}

// ANCHOR: sweep_step
/// Bring Eq. (11) at each frequency in turn to the periodic steady state it settles on
/// ([`StructuralModel::settle_near`]), each from the state the previous step ended in
/// (at a cycle boundary, forcing phase zero, so the voltage is continuous at the switch),
/// the shooting started from the polynomial through the last [`PREDICTOR_POINTS`] steps'
/// orbits (through as many as there are); `on_step` is told of each step as it is done.
fn sweep_through(
    model: &StructuralModel,
    voltage_v: f64,
    frequencies_hz: impl Iterator<Item = f64>,
    mut state: ModalState,
    on_step: &mut dyn FnMut(&SweepStep),
) -> Result<(Vec<SweepStep>, ModalState)> {
    let mut steps = Vec::new();
    // The last PREDICTOR_POINTS steps' (frequency, orbit state), oldest first.
    let mut history: Vec<(f64, ModalState)> = Vec::with_capacity(PREDICTOR_POINTS + 1);
    for f in frequencies_hz {
        let guess = if history.is_empty() {
            state
        } else {
            extrapolate(&history, f)
        };
        let steady = model
            .with_drive_hz(f)
            .settle_near(voltage_v, state, guess)
            .map_err(|e| e.context(format!("sweep step at {f} Hz, {voltage_v} V")))?;
        state = steady.last_cycle[steady.last_cycle.len() - 1].1;
        history.push((f, state));
        if history.len() > PREDICTOR_POINTS {
            history.remove(0);
        }
        let step = SweepStep {
            drive_hz: f,
            first_harmonic_m: steady.first_harmonic_m,
            half_peak_to_peak_m: steady.half_peak_to_peak_m,
            mean_m: steady.mean_m,
            cycles: steady.cycles,
            start: state,
        };
        on_step(&step);
        steps.push(step);
    }
    Ok((steps, state))
}

/// Steps of a sweep through which its predictor of the next orbit is drawn.
const PREDICTOR_POINTS: usize = 3;

/// The state at frequency f of the polynomial through the (frequency, state) points (Lagrange;
/// distinct frequencies), the last point's state where two frequencies coincide.
fn extrapolate(points: &[(f64, ModalState)], f: f64) -> ModalState {
    let mut y = ModalState::default();
    for (i, &(fi, yi)) in points.iter().enumerate() {
        let mut weight = 1.0;
        for (j, &(fj, _)) in points.iter().enumerate() {
            if i != j {
                if fi == fj {
                    return points[points.len() - 1].1;
                }
                weight *= (f - fj) / (fi - fj);
            }
        }
        y.q += weight * yi.q;
        y.q_dot += weight * yi.q_dot;
    }
    y
}
// ANCHOR_END: sweep_step

/// The up and down sweeps of a stepped-sine sweep at voltage V over `grid_hz` (ascending,
/// each > 0 Hz): up from rest at the first frequency to the last, then down again from the
/// state the up sweep ended in, each step integrated to its periodic steady state from the
/// previous one's (Eq. 11). Both are returned in ascending frequency, step i of each at
/// `grid_hz[i]`; `on_step` is told of each of the 2 × len steps as it is done (for progress).
pub fn sweep_up_down(
    model: &StructuralModel,
    voltage_v: f64,
    grid_hz: &[f64],
    on_step: &mut dyn FnMut(&SweepStep),
) -> Result<(Vec<SweepStep>, Vec<SweepStep>)> {
    if !(voltage_v.is_finite() && voltage_v > 0.0) {
        return Err(Error::invalid(
            "voltage_v",
            voltage_v,
            "must be finite and > 0",
        ));
    }
    if grid_hz.is_empty()
        || grid_hz.iter().any(|f| !(f.is_finite() && *f > 0.0))
        || grid_hz.windows(2).any(|w| w[1] <= w[0])
    {
        return Err(Error::invalid(
            "grid_hz",
            format!("{} frequencies", grid_hz.len()),
            "must be finite, > 0 and strictly ascending, at least one",
        ));
    }
    let (up, end_state) = sweep_through(
        model,
        voltage_v,
        grid_hz.iter().copied(),
        ModalState::default(),
        on_step,
    )?;
    let (mut down, _) = sweep_through(
        model,
        voltage_v,
        grid_hz.iter().rev().copied(),
        end_state,
        on_step,
    )?;
    down.reverse();
    Ok((up, down))
}

/// Whether the up and down sweeps disagree at a step: their first-harmonic amplitudes differ
/// by more than `gap` times the larger one (the wing is then on different branches).
pub fn disagree(up: &SweepStep, down: &SweepStep, gap: f64) -> bool {
    let larger = up.first_harmonic_m.max(down.first_harmonic_m);
    (up.first_harmonic_m - down.first_harmonic_m).abs() > gap * larger
}

/// The jumps of an up and a down sweep on one ascending grid (both in ascending frequency, as
/// [`sweep_up_down`] returns them): where they disagree ([`disagree`] with `gap`) the wing is
/// in a hysteresis region; the up sweep leaves it at the region's upper end, the down sweep
/// at its lower end. A region that reaches an end of the grid gives no jump there. Returns
/// (up jumps ascending, down jumps descending in frequency).
pub fn sweep_jumps(up: &[SweepStep], down: &[SweepStep], gap: f64) -> (Vec<Jump>, Vec<Jump>) {
    let n = up.len().min(down.len());
    let mut up_jumps = Vec::new();
    let mut down_jumps = Vec::new();
    for (first, last) in hysteresis_regions(up, down, gap) {
        if last + 1 < n {
            up_jumps.push(Jump {
                from_hz: up[last].drive_hz,
                to_hz: up[last + 1].drive_hz,
                amplitude_before_m: up[last].first_harmonic_m,
                amplitude_after_m: up[last + 1].first_harmonic_m,
            });
        }
        if first > 0 {
            down_jumps.push(Jump {
                from_hz: down[first].drive_hz,
                to_hz: down[first - 1].drive_hz,
                amplitude_before_m: down[first].first_harmonic_m,
                amplitude_after_m: down[first - 1].first_harmonic_m,
            });
        }
    }
    down_jumps.reverse();
    (up_jumps, down_jumps)
}

/// The runs of steps (first, last index, ascending) where an up and a down sweep on one
/// ascending grid disagree ([`disagree`] with `gap`).
fn hysteresis_regions(up: &[SweepStep], down: &[SweepStep], gap: f64) -> Vec<(usize, usize)> {
    let n = up.len().min(down.len());
    let mut regions = Vec::new();
    let mut i = 0;
    while i < n {
        if !disagree(&up[i], &down[i], gap) {
            i += 1;
            continue;
        }
        let first = i;
        while i + 1 < n && disagree(&up[i + 1], &down[i + 1], gap) {
            i += 1;
        }
        regions.push((first, i));
        i += 1;
    }
    regions
}

/// The folds (upper, lower) (Hz) at the jumps of an up and a down sweep on one ascending grid
/// (as [`sweep_jumps`] finds them with `gap`), each by [`continuation::folds_from_orbit`] over
/// a window of [`FOLD_WINDOW_STEPS`] grid steps from the last orbit of the sweep on its
/// branch, in the sweep's direction: the up sweep leaves its branch where the branch turns
/// back in frequency (the continuation's upper fold, `FoldTurn::RisingToFalling`), the down
/// sweep where it turns forward (the lower fold, `FallingToRising`). Of several, the upper
/// fold is the highest and the lower the lowest, as a continuation's are read. `None` when a
/// window's continuation fails or brackets no fold of its kind, so that the caller continues
/// the whole row instead.
pub fn sweep_folds(
    model: &StructuralModel,
    voltage_v: f64,
    up: &[SweepStep],
    down: &[SweepStep],
    gap: f64,
    settings: &continuation::ContinuationSettings,
) -> Option<(Option<f64>, Option<f64>)> {
    use continuation::FoldTurn;
    let n = up.len().min(down.len());
    // The fold of kind `turn` from the last step on the branch, `on`, which the sweep left
    // for `next`.
    let fold_at = |on: &SweepStep, next: &SweepStep, turn: FoldTurn| {
        let to_hz = on.drive_hz + FOLD_WINDOW_STEPS * (next.drive_hz - on.drive_hz);
        let folds = continuation::folds_from_orbit(
            model,
            voltage_v,
            on.start,
            on.drive_hz,
            to_hz,
            settings,
        )
        .ok()?;
        folds.iter().find(|f| f.0 == turn).map(|f| f.1)
    };
    let mut found = vec![];
    for (first, last) in hysteresis_regions(up, down, gap) {
        if last + 1 < n {
            let turn = FoldTurn::RisingToFalling;
            found.push((turn, fold_at(&up[last], &up[last + 1], turn)?));
        }
        if first > 0 {
            let turn = FoldTurn::FallingToRising;
            found.push((turn, fold_at(&down[first], &down[first - 1], turn)?));
        }
    }
    Some(continuation::upper_and_lower_folds(found))
}

/// The window of [`sweep_folds`], in grid steps: the fold lies within the step of the jump,
/// and one more keeps a fold just past it (the sweep's step can land a little beyond the
/// fold on a slowly decaying transient) inside.
pub const FOLD_WINDOW_STEPS: f64 = 2.0;

/// A stepped-sine sweep at voltage V: up from rest at `start_hz` to `end_hz`, then down
/// again from where the up sweep ended, on one grid of equal steps ([`sweep_up_down`]), and
/// the jumps of each ([`sweep_jumps`]). A hysteresis region that reaches an end of the range
/// has no jump inside it and gives none.
pub fn frequency_sweep(
    model: &StructuralModel,
    voltage_v: f64,
    settings: &SweepSettings,
) -> Result<Sweep> {
    check(voltage_v, settings)?;
    let span = settings.end_hz - settings.start_hz;
    let n = (span / settings.max_step_hz).ceil().max(1.0) as usize;
    let grid: Vec<f64> = (0..=n)
        .map(|i| settings.start_hz + span * i as f64 / n as f64)
        .collect();
    let (up, mut down) = sweep_up_down(model, voltage_v, &grid, &mut |_| {})?;
    let (up_jumps, down_jumps) = sweep_jumps(&up, &down, settings.hysteresis_gap);
    // The down sweep as it was run: descending.
    down.reverse();
    Ok(Sweep {
        voltage_v,
        step_hz: span / n as f64,
        up,
        down,
        up_jumps,
        down_jumps,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The predictor is exact on a quadratic in frequency through three points, and on a line
    /// through two; one point is a constant; coinciding frequencies give the last state.
    #[test]
    fn the_predictor_is_exact_on_polynomials_of_its_degree() {
        let y = |f: f64| ModalState {
            q: 1.0 + 2.0 * f - 0.5 * f * f,
            q_dot: -3.0 + f * f,
        };
        let points: Vec<_> = [40.0, 40.1, 40.2].iter().map(|&f| (f, y(f))).collect();
        let predicted = extrapolate(&points, 40.3);
        assert!((predicted.q - y(40.3).q).abs() < 1e-9 * y(40.3).q.abs());
        assert!((predicted.q_dot - y(40.3).q_dot).abs() < 1e-9 * y(40.3).q_dot.abs());
        let line = |f: f64| ModalState {
            q: 2.0 * f,
            q_dot: 1.0 - f,
        };
        let two = [(1.0, line(1.0)), (2.0, line(2.0))];
        assert_eq!(extrapolate(&two, 3.0), line(3.0));
        assert_eq!(extrapolate(&two[..1], 3.0), line(1.0));
        assert_eq!(
            extrapolate(&[(1.0, line(1.0)), (1.0, line(2.0))], 3.0),
            line(2.0)
        );
    }
}
