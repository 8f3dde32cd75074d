//! The stable periodic orbit that the motion from a nearby state settles on, by Newton
//! shooting from that state or from a prediction of the orbit (a warm start: the previous steps
//! of a stepped-sine sweep), with the variational monodromy instead of forcing cycles of
//! transient, and the sampled period of the answer as the check of its convergence.

use super::fixed_drive::monodromy_period;
use super::*;
use crate::numerics::periodic::sampled_period;
use crate::numerics::periodic_orbit::exact_correction;

/// Largest first Newton correction from a warm start, relative to the orbit it points to,
/// for which the start is taken to lie in that orbit's basin. A step of a sweep that ends on
/// another branch (a jump) starts farther away and is left to time integration. Chosen well
/// below the separation of coexisting branches (tens of per cent in the jump regions of the
/// configurations) and above the change of a resonant orbit over one step of a fine grid.
pub const WARM_START_REACH: f64 = 0.1;

/// Newton iterations from a warm start before it is given up (quadratic convergence reaches
/// 1e-7 from a correction of [`WARM_START_REACH`] in four).
const WARM_START_ITERATIONS: usize = 8;

/// Sampled periods of chord steps after one Newton step before another Newton step is taken.
const CHORD_CHECKS: usize = 3;

/// A check's correction, relative to the step before it, above which a Newton step (a fresh
/// monodromy) is taken instead of a chord step. The next chord correction is about this
/// ratio times the last (as measured along the transients from rest of both configurations),
/// so below it a chord step, at the cost of a sampled period, gains more than a digit.
const CHORD_RATIO: f64 = 0.05;

/// A Newton iterate whose predicted error K Δ² exceeds this many tolerances is not checked by
/// a sampled period (the check would not pass), but taken on by another Newton step.
const SKIP_CHECK: f64 = 100.0;

/// Which orbit a warm start takes to be the one that the motion from its start heads for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reach {
    /// The largest first Newton correction, and the largest distance of the orbit from the
    /// start, relative to the orbit (the iterates may stray to twice that).
    pub distance: f64,
    /// Where given, the trajectory's state one period before the start: the trajectory's last
    /// period must also follow the orbit's linearised period map ([`follows_the_linearisation`]),
    /// checked with the start's monodromy after the first Newton step and with the orbit's
    /// at the end.
    pub follows_from: Option<ModalState>,
}

impl Reach {
    /// Within `distance` of the start.
    pub fn within(distance: f64) -> Self {
        Self {
            distance,
            follows_from: None,
        }
    }
}

/// What a warm start came to: the orbit, or the periods it spent before giving up.
#[derive(Debug, Clone, PartialEq)]
pub enum WarmStart {
    Found(WarmOrbit),
    GaveUp {
        /// Periods integrated (the variational ones and the sampled ones).
        periods: usize,
        /// The integrations' counters, summed.
        stats: Stats,
    },
}

impl WarmStart {
    /// The orbit, if one was found.
    pub fn found(self) -> Option<WarmOrbit> {
        match self {
            WarmStart::Found(orbit) => Some(orbit),
            WarmStart::GaveUp { .. } => None,
        }
    }

    /// Periods integrated, found or not.
    pub fn periods(&self) -> usize {
        match self {
            WarmStart::Found(orbit) => orbit.periods,
            WarmStart::GaveUp { periods, .. } => *periods,
        }
    }

    /// The integrations' counters, found or not.
    pub fn stats(&self) -> Stats {
        match self {
            WarmStart::Found(orbit) => orbit.stats,
            WarmStart::GaveUp { stats, .. } => *stats,
        }
    }
}

/// A stable orbit reached from a warm start.
#[derive(Debug, Clone, PartialEq)]
pub struct WarmOrbit {
    /// The fixed point y0 = φ_T(y0) at forcing phase zero (m, m/s).
    pub start: ModalState,
    /// The estimated remaining error of `start`, relative to the orbit's size: the chord
    /// correction (M − I)⁻¹(φ_T(y0) − y0) that its own sampled period still asks for.
    pub correction: f64,
    /// Periods integrated (the variational ones and the sampled ones).
    pub periods: usize,
    /// The period from `start`, sampled like a time-integrated one ([`sampled_period`]).
    pub last_cycle: Vec<(f64, ModalState)>,
    /// The monodromy matrix of the orbit: that of the last Newton iterate, or of `start` where
    /// it was computed there (for the stability check).
    pub monodromy: Matrix2,
    /// The integrations' counters, summed.
    pub stats: Stats,
}

// ANCHOR: warm_start
/// The stable periodic orbit that the motion from `from` (at forcing phase zero) heads for, by
/// Newton shooting from `guess` ((M − I) Δ = −(φ_T(y) − y), M the variational monodromy;
/// Seydel 2010, §7.1; norm |y| = √(q² + (q̇/Ω)²)) — `from` itself, or a prediction of the
/// orbit from the steps before it — within [`WARM_START_REACH`] of `from`
/// ([`warm_start_within`] tells the rules). `None` where it gives up, so that the caller
/// integrates in time instead.
pub fn warm_start_orbit<M: DriveFamily>(
    model: &M,
    from: ModalState,
    guess: ModalState,
    samples: usize,
    tolerance: f64,
    tolerances: Tolerances,
) -> Result<Option<WarmOrbit>> {
    warm_start_within(
        model,
        from,
        guess,
        Reach::within(WARM_START_REACH),
        samples,
        tolerance,
        tolerances,
    )
    .map(WarmStart::found)
}

/// The rules of a warm start's [`Reach`] at one drive, about the motion's state `from`.
struct Basin {
    from: ModalState,
    reach: Reach,
    drive_rad_s: f64,
}

impl Basin {
    fn norm(&self, q: f64, v: f64) -> f64 {
        math::hypot(q, v / self.drive_rad_s)
    }

    /// |d| / |y|.
    fn relative(&self, d: [f64; 2], y: ModalState) -> f64 {
        self.norm(d[0], d[1]) / self.norm(y.q, y.q_dot)
    }

    /// The distance of `y` from `from`, relative to `y`.
    fn distance(&self, y: ModalState) -> f64 {
        self.relative([y.q - self.from.q, y.q_dot - self.from.q_dot], y)
    }

    /// An iterate farther than twice the reach is not on its way to an orbit within it (and
    /// the periods of a runaway iterate are long to integrate).
    fn may_hold(&self, y: ModalState) -> bool {
        self.distance(y) <= 2.0 * self.reach.distance
    }

    /// The trajectory's last period against the linearisation `m` about the orbit estimate
    /// `o` (always true where the reach asks for no such test).
    fn follows(&self, m: &Matrix2, o: ModalState) -> bool {
        self.reach.follows_from.is_none_or(|before| {
            follows_the_linearisation(m, o, before, self.from, self.drive_rad_s)
        })
    }
}

/// [`warm_start_orbit`] with the reach given, and what it spent where it gave up.
///
/// After each Newton step the period from the new iterate is integrated and sampled as a
/// time-integrated one is; its residual, through the same M, is a chord correction: below
/// `tolerance` (relative) the iterate and its sampled period are the answer. Otherwise a chord
/// step is taken and checked the same way where the correction is at most `CHORD_RATIO` of
/// the step before it, else another Newton step; a Newton iterate that the quadratic
/// constant of the first check puts more than `SKIP_CHECK` tolerances from the orbit goes
/// on to the next Newton step unchecked. Given up: a first Newton step larger than the
/// reach's distance, a Newton step not smaller than the last, an iterate beyond twice the
/// reach, a trajectory that does not follow the linearisation where the reach asks for it,
/// no convergence in `WARM_START_ITERATIONS`, an integration that diverges. The answer must
/// lie within the reach of `from` (taken to be in its basin) and be asymptotically stable
/// (both Floquet multipliers inside the unit circle; from a monodromy computed at the answer
/// itself where the one at hand, a Newton step away, leaves the largest multiplier closer to 1
/// than that step).
pub fn warm_start_within<M: DriveFamily>(
    model: &M,
    from: ModalState,
    guess: ModalState,
    reach: Reach,
    samples: usize,
    tolerance: f64,
    tolerances: Tolerances,
) -> Result<WarmStart> {
    let basin = Basin {
        from,
        reach,
        drive_rad_s: model.drive_rad_s(),
    };
    let add = |y: ModalState, d: [f64; 2]| ModalState {
        q: y.q + d[0],
        q_dot: y.q_dot + d[1],
    };
    let mut y = guess;
    let mut previous_newton_step = f64::INFINITY;
    // Newton's quadratic constant, error ≈ K Δ², once a check has measured an error.
    let mut quadratic: Option<f64> = None;
    let mut stats = Stats::default();
    let mut periods = 0;
    for _ in 0..WARM_START_ITERATIONS {
        let Some(map) = diverging_is_none(monodromy_period(model, y, tolerances))? else {
            return Ok(gave_up(periods, stats));
        };
        stats += map.stats;
        periods += 1;
        let Ok(delta) = shooting_step(&map.monodromy, map.residual()) else {
            return Ok(gave_up(periods, stats));
        };
        y = add(y, delta);
        let newton_step = basin.relative(delta, y);
        let first = previous_newton_step.is_infinite();
        if !(newton_step.is_finite() && newton_step < previous_newton_step)
            || (first && newton_step > reach.distance)
            || !basin.follows(&map.monodromy, y)
            || !basin.may_hold(y)
        {
            return Ok(gave_up(periods, stats));
        }
        previous_newton_step = newton_step;
        if quadratic.is_some_and(|k| k * newton_step * newton_step > SKIP_CHECK * tolerance) {
            continue;
        }
        let mut step = newton_step;
        for check in 0..CHORD_CHECKS {
            let sampled = sampled_period(model, y, samples, tolerances);
            let Some((cycle, cycle_stats)) = diverging_is_none(sampled)? else {
                return Ok(gave_up(periods, stats));
            };
            stats += cycle_stats;
            periods += 1;
            let end = cycle[cycle.len() - 1].1;
            let residual = [end.q - y.q, end.q_dot - y.q_dot];
            let Ok(chord) = shooting_step(&map.monodromy, residual) else {
                return Ok(gave_up(periods, stats));
            };
            let correction = basin.relative(chord, y);
            if !correction.is_finite() {
                return Ok(gave_up(periods, stats));
            }
            if correction < tolerance {
                if basin.distance(y) > reach.distance {
                    return Ok(gave_up(periods, stats));
                }
                let monodromy = if 1.0 - largest_multiplier(&map.monodromy) <= newton_step {
                    let here = monodromy_period(model, y, tolerances);
                    let Some(here) = diverging_is_none(here)? else {
                        return Ok(gave_up(periods, stats));
                    };
                    stats += here.stats;
                    periods += 1;
                    here.monodromy
                } else {
                    map.monodromy
                };
                if largest_multiplier(&monodromy) >= 1.0 || !basin.follows(&monodromy, y) {
                    return Ok(gave_up(periods, stats));
                }
                return Ok(WarmStart::Found(WarmOrbit {
                    start: y,
                    correction,
                    periods,
                    last_cycle: cycle,
                    monodromy,
                    stats,
                }));
            }
            if check == 0 {
                quadratic = Some(correction / (newton_step * newton_step));
            }
            if correction > CHORD_RATIO * step {
                break;
            }
            step = correction;
            y = add(y, chord);
            if !basin.may_hold(y) {
                return Ok(gave_up(periods, stats));
            }
        }
    }
    Ok(gave_up(periods, stats))
}
// ANCHOR_END: warm_start

fn gave_up(periods: usize, stats: Stats) -> WarmStart {
    WarmStart::GaveUp { periods, stats }
}

/// Largest nonlinear part of a trajectory's step, relative to its linear part, for which the
/// trajectory counts as in the linear neighbourhood of an orbit ([`follows_the_linearisation`]).
pub const LINEAR_NEIGHBOURHOOD: f64 = 0.1;

/// Whether a trajectory's step over one period, `before` → `after` (at forcing phase zero),
/// is the linearised period map about the orbit through `orbit` with monodromy M: with
/// e = y − y0, the remainder
/// |e_after − M e_before| at most [`LINEAR_NEIGHBOURHOOD`] of |M e_before| (norm
/// √(q² + (q̇/Ω)²)). A trajectory that follows the linearisation of a stable orbit is in the
/// orbit's neighbourhood of attraction, however far from it in per cent.
pub fn follows_the_linearisation(
    monodromy: &Matrix2,
    orbit: ModalState,
    before: ModalState,
    after: ModalState,
    drive_rad_s: f64,
) -> bool {
    let e_before = [before.q - orbit.q, before.q_dot - orbit.q_dot];
    let e_after = [after.q - orbit.q, after.q_dot - orbit.q_dot];
    let linear = mat_vec(monodromy, e_before);
    let norm = |v: [f64; 2]| math::hypot(v[0], v[1] / drive_rad_s);
    let remainder = norm([e_after[0] - linear[0], e_after[1] - linear[1]]);
    remainder <= LINEAR_NEIGHBOURHOOD * norm(linear)
}

/// The largest modulus of the Floquet multipliers of a monodromy matrix.
fn largest_multiplier(monodromy: &Matrix2) -> f64 {
    let [a, b] = floquet_multipliers(monodromy);
    a.modulus().max(b.modulus())
}

/// The one periodic-orbit solver's Newton step (I − M) Δ = φ_T(y) − y
/// ([`exact_correction`]) with the monodromy M at hand.
fn shooting_step(monodromy: &Matrix2, residual: [f64; 2]) -> Result<[f64; 2]> {
    let m = monodromy;
    let d = exact_correction(&[m[0][0], m[0][1], m[1][0], m[1][1]], &residual)?;
    Ok([d[0], d[1]])
}

/// An integration that diverges or whose step underflows as `None` (the warm start gives up);
/// any other error stays an error.
fn diverging_is_none<T>(result: Result<T>) -> Result<Option<T>> {
    match result {
        Ok(value) => Ok(Some(value)),
        Err(Error::Diverged { .. }) | Err(Error::StepSizeUnderflow { .. }) => Ok(None),
        Err(e) => Err(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::fixtures::consistent_model;

    /// A step that is the linear map about the orbit follows it however large it is; one whose
    /// remainder is a fifth of the linear part does not.
    #[test]
    fn a_linear_step_follows_the_linearisation_and_a_bent_one_does_not() {
        let m: Matrix2 = [[0.6, 0.01], [-2.0, 0.7]];
        let orbit = ModalState {
            q: 1e-3,
            q_dot: 0.2,
        };
        let w = 250.0;
        let before = ModalState {
            q: 3e-3,
            q_dot: -0.1,
        };
        let e = [before.q - orbit.q, before.q_dot - orbit.q_dot];
        let linear = mat_vec(&m, e);
        let after = ModalState {
            q: orbit.q + linear[0],
            q_dot: orbit.q_dot + linear[1],
        };
        assert!(follows_the_linearisation(&m, orbit, before, after, w));
        let bent = ModalState {
            q: orbit.q + 1.2 * linear[0],
            q_dot: orbit.q_dot + 1.2 * linear[1],
        };
        assert!(!follows_the_linearisation(&m, orbit, before, bent, w));
    }

    /// The monodromy alone takes the steps, and gives the numbers, of the full period map.
    #[test]
    fn the_monodromy_period_is_the_period_maps() {
        let model = consistent_model();
        let reduced = model.reduced(90.0);
        let tol = crate::numerics::periodic::tolerances(&model.integration, model.length_m);
        let start = ModalState {
            q: 1e-4,
            q_dot: -0.02,
        };
        let a = monodromy_period(&reduced, start, tol).unwrap();
        let b = period_map(&reduced, start, Derivatives::First, 1, tol).unwrap();
        assert_eq!((a.end, a.monodromy, a.stats), (b.end, b.monodromy, b.stats));
    }
}
