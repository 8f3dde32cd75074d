//! The frequency response of Eq. (11) by numerical continuation of its periodic orbits in the
//! drive frequency: every orbit, stable or not, through the jump region where multiple scales
//! (Eq. 13) finds three branches, with its Floquet multipliers, and the folds (saddle-nodes)
//! where branches meet, each located to Newton accuracy.
//!
//! The unknowns are the orbit's state at forcing phase zero and the drive, (q0, q̇0, Ω),
//! measured in the model's own units: q in the linear resonance amplitude |k4|V/(μω), q̇ in
//! that times ω, Ω in ω. The generic pieces are [`crate::numerics::shooting`] (shooting,
//! variational monodromy, Floquet multipliers, fold solve) and
//! [`crate::numerics::arclength`] (pseudo-arclength continuation).

use serde::Serialize;
use std::f64::consts::PI;

use crate::error::{Error, Result};
use crate::numerics::arclength::{trace, ArclengthSettings, CurvePoint};
use crate::numerics::dopri5::{ModalState, Tolerances};
use crate::numerics::newton::Termination;
use crate::numerics::periodic::{cycle_measures, tolerances};
use crate::numerics::shooting::{
    floquet_multipliers, is_stable, locate_fold, period_map, shoot, Derivatives, DriveFamily,
    Multiplier, OrbitFamily, Scaling, VariationalPeriod,
};
use crate::structure::model::StructuralModel;
use crate::structure::reduced::ReducedModel;

/// Settings of [`frequency_response`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ContinuationSettings {
    /// Where the continuation starts (Hz): a frequency where the orbit is unique, so that
    /// Newton shooting from the linear forced response finds it.
    pub start_hz: f64,
    /// Where it ends (Hz).
    pub end_hz: f64,
    /// Step control, in the scaled unknowns (see the module documentation).
    pub arclength: ArclengthSettings,
    /// The fold solve.
    pub fold_newton: Termination,
}

impl Default for ContinuationSettings {
    /// 20–80 Hz: around the paper's drive of 41 Hz and both configurations' resonances
    /// (38.6 Hz `paper`, 66.5 Hz `consistent`); the default step control and Newton settings.
    fn default() -> Self {
        Self {
            start_hz: 20.0,
            end_hz: 80.0,
            arclength: ArclengthSettings::default(),
            fold_newton: Termination::default(),
        }
    }
}

/// The measures of one periodic orbit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OrbitPoint {
    /// Drive frequency Ω/2π (Hz).
    pub drive_hz: f64,
    /// Amplitude of the first harmonic of q (m); q is the tip deflection since φ(l) = 1.
    pub first_harmonic_m: f64,
    /// Half the peak-to-peak excursion of q (m).
    pub half_peak_to_peak_m: f64,
    /// Mean of q over the period (m).
    pub mean_m: f64,
    /// q at forcing phase zero (m).
    pub start_q_m: f64,
    /// q̇ at forcing phase zero (m/s).
    pub start_q_dot_m_s: f64,
    /// The Floquet multipliers (eigenvalues of the monodromy matrix).
    pub multipliers: [Multiplier; 2],
    /// Both multipliers inside the unit circle.
    pub stable: bool,
}

/// Which way the drive frequency turns at a fold, along the direction of continuation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FoldTurn {
    /// The frequency rises before the fold and falls after it (the upper end of a jump
    /// region for the branch that arrives from below).
    RisingToFalling,
    /// The frequency falls before the fold and rises after it.
    FallingToRising,
}

/// A fold (saddle-node) of the orbit family: one Floquet multiplier is +1 there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fold {
    /// The orbit at the fold. One multiplier is 1 to the accuracy of the solve there, so
    /// its `stable` flag says nothing; `stable_before` and `stable_after` do.
    pub orbit: OrbitPoint,
    pub turn: FoldTurn,
    /// Index of the continuation point just before the fold.
    pub after_point: usize,
    /// Stability of the branch before and after the fold (along the continuation).
    pub stable_before: bool,
    pub stable_after: bool,
    /// Newton iterations of the fold solve.
    pub iterations: usize,
}

/// A change of stability between two points that is not a fold.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StabilityChange {
    /// Index of the point just before the change.
    pub after_point: usize,
    /// The frequencies of the two points (Hz).
    pub between_hz: [f64; 2],
    /// The multipliers of the unstable one of the two.
    pub unstable_multipliers: [Multiplier; 2],
}

/// The periodic orbits of Eq. (11) at one voltage over a frequency range.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrequencyResponse {
    pub voltage_v: f64,
    /// The units of the continuation's unknowns.
    pub scaling: Scaling,
    /// Along the curve, from the start frequency to the end frequency.
    pub points: Vec<OrbitPoint>,
    /// In the order met.
    pub folds: Vec<Fold>,
    /// Stability changes not at a fold (a multiplier through −1, or through +1 at a branch
    /// point): listed between points, not located.
    pub other_stability_changes: Vec<StabilityChange>,
    /// Continuation steps rejected and retried shorter.
    pub rejected_steps: usize,
    /// One-period integrations in all.
    pub period_integrations: usize,
}

/// The units of the unknowns: the linear resonance amplitude |k4|V/(μω) (m), that times ω
/// (m/s), and ω (rad/s).
pub fn scaling(model: &StructuralModel, voltage_v: f64) -> Scaling {
    let c = &model.coefficients;
    let amplitude = c.k4.abs() * voltage_v / (model.mu_per_s() * c.omega_rad_s);
    Scaling {
        coordinate: amplitude,
        rate: amplitude * c.omega_rad_s,
        drive_rad_s: c.omega_rad_s,
    }
}

/// The steady forced response of the linear part of Eq. (11), q = A cos Ωt + B sin Ωt with
/// (ω² − Ω²) A + μΩ B = −k4 V and (ω² − Ω²) B − μΩ A = 0, as the state (A, ΩB) at t = 0.
pub fn linear_response(model: &ReducedModel) -> ModalState {
    let c = &model.coefficients;
    let stiffness = c.omega_rad_s * c.omega_rad_s - model.drive_rad_s * model.drive_rad_s;
    let damping = model.mu_per_s * model.drive_rad_s;
    let det = stiffness * stiffness + damping * damping;
    let force = -c.k4 * model.voltage_v;
    let a = stiffness * force / det;
    let b = damping * force / det;
    ModalState {
        q: a,
        q_dot: model.drive_rad_s * b,
    }
}

fn check(model: &StructuralModel, voltage_v: f64, settings: &ContinuationSettings) -> Result<()> {
    if !(voltage_v.is_finite() && voltage_v > 0.0) {
        return Err(Error::invalid(
            "voltage_v",
            voltage_v,
            "must be finite and > 0",
        ));
    }
    if !(model.mu_per_s().is_finite() && model.mu_per_s() > 0.0) {
        return Err(Error::invalid(
            "damping_ratio",
            model.damping_ratio,
            "must be > 0 for a continuation of forced orbits (the scaling uses the resonance amplitude)",
        ));
    }
    if !(model.coefficients.k4.is_finite() && model.coefficients.k4 != 0.0) {
        return Err(Error::invalid(
            "k4",
            model.coefficients.k4,
            "must be finite and non-zero: without forcing there is no forced orbit to continue",
        ));
    }
    let (a, b) = (settings.start_hz, settings.end_hz);
    if !(a.is_finite() && b.is_finite() && a > 0.0 && b > a) {
        return Err(Error::invalid(
            "start_hz, end_hz",
            format!("{a}, {b}"),
            "must be finite with 0 < start_hz < end_hz",
        ));
    }
    Ok(())
}

/// The measures of the orbit through y0 at drive Ω from one sampled period.
fn orbit_point(map: &VariationalPeriod) -> OrbitPoint {
    let period = 2.0 * PI / map.drive_rad_s;
    let (half_ptp, first, mean) = cycle_measures(&map.samples, period);
    let multipliers = floquet_multipliers(&map.monodromy);
    OrbitPoint {
        drive_hz: map.drive_rad_s / (2.0 * PI),
        first_harmonic_m: first,
        half_peak_to_peak_m: half_ptp,
        mean_m: mean,
        start_q_m: map.start.q,
        start_q_dot_m_s: map.start.q_dot,
        multipliers,
        stable: is_stable(&multipliers),
    }
}

fn sampled_orbit(
    model: &ReducedModel,
    y0: ModalState,
    drive_rad_s: f64,
    samples: usize,
    tol: Tolerances,
) -> Result<OrbitPoint> {
    let member = model.at_drive_rad_s(drive_rad_s);
    let map = period_map(&member, y0, Derivatives::First, samples.max(2), tol)?;
    Ok(orbit_point(&map))
}

// ANCHOR: continuation
/// The periodic orbits of Eq. (11) at voltage V from `start_hz` to `end_hz`: Newton shooting
/// at the start from the linear forced response, then Keller's pseudo-arclength continuation
/// in (q0, q̇0, Ω) with the variational monodromy; per point the Floquet multipliers and the
/// measures of one sampled period (`samples_per_cycle` of the model's integration settings);
/// each turning point of Ω located as a fold by the bordered Newton solve.
pub fn frequency_response(
    model: &StructuralModel,
    voltage_v: f64,
    settings: &ContinuationSettings,
) -> Result<FrequencyResponse> {
    let traced = trace_orbits(model, voltage_v, settings)?;
    let mut points = Vec::with_capacity(traced.curve.points.len());
    for p in &traced.curve.points {
        points.push(traced.orbit_at(p)?);
    }
    let (folds, fold_integrations) = traced.folds(settings, |i| Ok(points[i]))?;
    let turning = &traced.curve.turning_points;
    let other_stability_changes = points
        .windows(2)
        .enumerate()
        .filter(|(i, w)| w[0].stable != w[1].stable && !turning.contains(i))
        .map(|(i, w)| StabilityChange {
            after_point: i,
            between_hz: [w[0].drive_hz, w[1].drive_hz],
            unstable_multipliers: if w[0].stable {
                w[1].multipliers
            } else {
                w[0].multipliers
            },
        })
        .collect();
    Ok(FrequencyResponse {
        voltage_v,
        scaling: traced.scale,
        points,
        folds,
        other_stability_changes,
        rejected_steps: traced.curve.rejected_steps,
        period_integrations: traced.first_periods
            + traced.curve.evaluations
            + traced.curve.points.len()
            + fold_integrations
            + turning.len(),
    })
}
// ANCHOR_END: continuation

/// The folds of [`frequency_response`] alone, the same numbers bit for bit: the same
/// continuation, but the orbits measured only at the folds and the two points around each
/// (for the stability before and after), not at every point of the curve (most of the cost
/// of a continuation that is asked only where its branches end).
pub fn folds_of_frequency_response(
    model: &StructuralModel,
    voltage_v: f64,
    settings: &ContinuationSettings,
) -> Result<Vec<Fold>> {
    let traced = trace_orbits(model, voltage_v, settings)?;
    let (folds, _) = traced.folds(settings, |i| traced.orbit_at(&traced.curve.points[i]))?;
    Ok(folds)
}

/// The folds of the orbit family through a known orbit, as (turn, drive frequency in Hz):
/// the continuation of [`folds_of_frequency_response`] over a short window, from the orbit
/// through `start` at forcing phase zero at `from_hz` (shot onto the family first) towards
/// `to_hz`, above or below it, each turning point located by the same bordered fold solve and
/// classified the same way (only the orbits' measures and stabilities are not computed). A
/// stepped-sine sweep's last orbit before its jump is such a start: its branch ends at a fold
/// within a grid step, which a window of a few steps brackets at a small fraction of the cost
/// of tracing the whole range. A window that brackets no fold gives none.
pub fn folds_from_orbit(
    model: &StructuralModel,
    voltage_v: f64,
    start: ModalState,
    from_hz: f64,
    to_hz: f64,
    settings: &ContinuationSettings,
) -> Result<Vec<(FoldTurn, f64)>> {
    let window = ContinuationSettings {
        start_hz: from_hz.min(to_hz),
        end_hz: from_hz.max(to_hz),
        ..*settings
    };
    check(model, voltage_v, &window)?;
    let traced = trace_orbits_from(model, voltage_v, Some(start), from_hz, to_hz, settings)?;
    let points = &traced.curve.points;
    traced
        .curve
        .turning_points
        .iter()
        .map(|&i| {
            let (fold, _) = traced.fold_after(i, settings)?;
            Ok((turn_after(&points[i]), fold.drive_rad_s / (2.0 * PI)))
        })
        .collect()
}

/// The upper and lower fold frequencies (Hz) of folds given as (turn, frequency): the highest
/// where a branch turns back in frequency (`RisingToFalling`, where an up sweep jumps) and the
/// lowest where it turns forward (`FallingToRising`, where a down sweep jumps); absent where
/// there is none of that kind.
pub fn upper_and_lower_folds(
    folds: impl IntoIterator<Item = (FoldTurn, f64)>,
) -> (Option<f64>, Option<f64>) {
    let (mut upper, mut lower): (Option<f64>, Option<f64>) = (None, None);
    for (turn, f) in folds {
        match turn {
            FoldTurn::RisingToFalling => upper = Some(upper.map_or(f, |u| u.max(f))),
            FoldTurn::FallingToRising => lower = Some(lower.map_or(f, |l| l.min(f))),
        }
    }
    (upper, lower)
}

/// The kind of the fold after a point of the curve, from the direction of its tangent.
fn turn_after(p: &CurvePoint) -> FoldTurn {
    if p.tangent[2] > 0.0 {
        FoldTurn::RisingToFalling
    } else {
        FoldTurn::FallingToRising
    }
}

/// A traced curve of periodic orbits, with what its points are measured with.
struct TracedOrbits {
    reduced: ReducedModel,
    scale: Scaling,
    tol: Tolerances,
    samples: usize,
    curve: crate::numerics::arclength::TracedCurve,
    /// Periods integrated by the shooting at the start (its Newton iterations' and the
    /// converged orbit's).
    first_periods: usize,
}

/// Shooting at the start and the pseudo-arclength trace of [`frequency_response`].
fn trace_orbits(
    model: &StructuralModel,
    voltage_v: f64,
    settings: &ContinuationSettings,
) -> Result<TracedOrbits> {
    check(model, voltage_v, settings)?;
    trace_orbits_from(
        model,
        voltage_v,
        None,
        settings.start_hz,
        settings.end_hz,
        settings,
    )
}

/// Shooting at `from_hz` from `guess` (default: the linear forced response) and the
/// pseudo-arclength trace from there towards `to_hz`.
fn trace_orbits_from(
    model: &StructuralModel,
    voltage_v: f64,
    guess: Option<ModalState>,
    from_hz: f64,
    to_hz: f64,
    settings: &ContinuationSettings,
) -> Result<TracedOrbits> {
    let scale = scaling(model, voltage_v);
    let tol = tolerances(&model.integration, model.length_m);
    let start_rad_s = 2.0 * PI * from_hz;
    let end_rad_s = 2.0 * PI * to_hz;
    let reduced = model.reduced(voltage_v).at_drive_rad_s(start_rad_s);
    let first = shoot(
        &reduced,
        guess.unwrap_or_else(|| linear_response(&reduced)),
        &scale,
        &settings.arclength.newton,
        tol,
    )?;
    let family = OrbitFamily {
        model: &reduced,
        scaling: scale,
        tolerances: tol,
    };
    let curve = trace(
        &family,
        scale.to_scaled(first.start, start_rad_s),
        end_rad_s / scale.drive_rad_s,
        &settings.arclength,
    )?;
    Ok(TracedOrbits {
        reduced,
        scale,
        tol,
        samples: model.integration.samples_per_cycle,
        curve,
        first_periods: first.report.evaluations + 1,
    })
}

impl TracedOrbits {
    /// The fold between curve points i and i + 1 ([`fold_between`]).
    fn fold_after(
        &self,
        i: usize,
        settings: &ContinuationSettings,
    ) -> Result<(crate::numerics::shooting::FoldPoint, usize)> {
        let points = &self.curve.points;
        fold_between(
            &self.reduced,
            &self.scale,
            &points[i],
            &points[i + 1],
            settings,
            self.tol,
        )
    }

    /// The orbit measured at a point of the curve.
    fn orbit_at(&self, p: &CurvePoint) -> Result<OrbitPoint> {
        let (y0, drive) = self.scale.from_scaled(p.u);
        sampled_orbit(&self.reduced, y0, drive, self.samples, self.tol)
    }

    /// Each turning point located as a fold, with the stability of the points around it
    /// (`point(i)`: the orbit at curve point i), and the period integrations of the solves.
    fn folds(
        &self,
        settings: &ContinuationSettings,
        point: impl Fn(usize) -> Result<OrbitPoint>,
    ) -> Result<(Vec<Fold>, usize)> {
        let points = &self.curve.points;
        let mut folds = Vec::with_capacity(self.curve.turning_points.len());
        let mut integrations = 0;
        for &i in &self.curve.turning_points {
            let (fold, used) = self.fold_after(i, settings)?;
            integrations += used;
            let orbit = sampled_orbit(
                &self.reduced,
                fold.start,
                fold.drive_rad_s,
                self.samples,
                self.tol,
            )?;
            folds.push(Fold {
                orbit,
                turn: turn_after(&points[i]),
                after_point: i,
                stable_before: point(i)?.stable,
                stable_after: point(i + 1)?.stable,
                iterations: fold.iterations,
            });
        }
        Ok((folds, integrations))
    }
}

/// Locate the fold between two continuation points whose tangents' Ω-components differ in
/// sign, from the point where that component, interpolated linearly, is zero. The fold must
/// lie within one step of the guess, else it is not the fold of this bracket (an error).
fn fold_between(
    reduced: &ReducedModel,
    scale: &Scaling,
    before: &CurvePoint,
    after: &CurvePoint,
    settings: &ContinuationSettings,
    tol: Tolerances,
) -> Result<(crate::numerics::shooting::FoldPoint, usize)> {
    let f = before.tangent[2] / (before.tangent[2] - after.tangent[2]);
    let guess: [f64; 3] = std::array::from_fn(|k| before.u[k] + f * (after.u[k] - before.u[k]));
    let (y0, drive) = scale.from_scaled(guess);
    let fold = locate_fold(reduced, y0, drive, scale, &settings.fold_newton, tol)?;
    let found = scale.to_scaled(fold.start, fold.drive_rad_s);
    let distance = |a: &[f64; 3], b: &[f64; 3]| {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    };
    let step = distance(&before.u, &after.u);
    if distance(&found, &guess) > step {
        return Err(Error::NotConverged {
            what: "fold location",
            iterations: fold.iterations,
            detail: format!(
                "the solve left the bracket {:.6}–{:.6} Hz for {:.6} Hz",
                before.u[2] * scale.drive_rad_s / (2.0 * PI),
                after.u[2] * scale.drive_rad_s / (2.0 * PI),
                fold.drive_rad_s / (2.0 * PI)
            ),
        });
    }
    let integrations = fold.iterations + 1;
    Ok((fold, integrations))
}
