//! The multi-start search: a coarse grid over the free parameters, screened in parallel,
//! then a COBYLA run (Powell 1994, the `cobyla` crate) from each of the best cells, in
//! parallel, minimising the wing's mass subject to every constraint of
//! [`super::candidate::CONSTRAINTS`]; or, where no start meets them all, maximising the
//! flapping angle subject to the others, to say how far the bounds reach.

use std::cell::RefCell;
use std::f64::consts::PI;
use std::sync::atomic::{AtomicU64, Ordering};

use cobyla::{minimize, Func, RhoBeg, StopTols};
use rayon::prelude::*;
use serde::Serialize;

use piezowing_model::choice::Choice;
use piezowing_model::error::Result;

use super::bounds::Variable;
use super::candidate::{
    bound_name, mms_peak_rad_s, screen, DesignParams, Problem, Screen, CONSTRAINTS,
};

/// Margin below which a constraint counts as met by a local search's answer (COBYLA ends
/// within its own tolerance of the boundary); the hard limits (bounds, field) are repaired
/// exactly afterwards ([`repair`]).
pub const MARGIN_TOLERANCE: f64 = 1e-6;
/// A constraint within this margin of its boundary binds.
pub const BINDING_MARGIN: f64 = 1e-3;
/// Weight of the voltage (over its upper bound) beside the mass in the objective: it only
/// breaks ties between designs of equal mass, in favour of the lower drive.
pub const VOLTAGE_TIE_BREAK: f64 = 1e-3;
/// COBYLA's initial step in the unit cube of the free parameters.
pub const INITIAL_STEP: f64 = 0.1;

/// What a local search looks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Goal {
    /// The lightest wing meeting every constraint.
    LightestMeetingTarget,
    /// The largest angle meeting every constraint but the target.
    LargestAngle,
}

/// One local search's answer.
#[derive(Debug, Clone, PartialEq)]
pub struct Start {
    pub from: DesignParams,
    pub found: DesignParams,
    pub screen: Screen,
    /// Every constraint (all but the target for [`Goal::LargestAngle`]) met.
    pub feasible: bool,
    pub evaluations: u64,
}

/// The outcome of the multi-start search.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SearchSummary {
    pub grid_cells: usize,
    pub grid_screened: usize,
    pub starts: usize,
    pub feasible_starts: usize,
    /// Feasible starts whose answer agrees with the best one.
    pub starts_agreeing: usize,
    pub evaluations: u64,
}

/// The unit cube of the free parameters mapped to a design (fixed ones at their value).
pub fn from_unit(problem: &Problem, free: &[Variable], u: &[f64]) -> DesignParams {
    let mut x: Vec<f64> = Variable::ALL
        .iter()
        .map(|v| problem.bounds.bound(*v).min)
        .collect();
    for (k, v) in free.iter().enumerate() {
        let b = problem.bounds.bound(*v);
        x[v.index()] = b.min + u[k].clamp(0.0, 1.0) * (b.max - b.min);
    }
    DesignParams::from_slice(&x)
}

/// A design mapped to the unit cube of the free parameters.
pub fn to_unit(problem: &Problem, free: &[Variable], p: &DesignParams) -> Vec<f64> {
    free.iter()
        .map(|v| {
            let b = problem.bounds.bound(*v);
            (p.get(*v) - b.min) / (b.max - b.min)
        })
        .collect()
}

/// A design put back within its bounds and its field limit (a local search ends within its
/// tolerance of a boundary, on either side): each parameter clamped, then, if the field
/// exceeds the limit, the voltage lowered to just below E_max t_p, and where the voltage
/// bound forbids that, the PZT thickened to V/E_max (the bounds file guarantees that
/// V_min / t_p,max ≤ E_max, see [`super::bounds::load_bounds`]).
pub fn repair(problem: &Problem, p: &DesignParams) -> DesignParams {
    let b = &problem.bounds;
    let e = problem.field_limit_v_m;
    let mut q = p.clamped(b);
    if q.drive_field_v_m() > e {
        let v_min = b.bound(Variable::Voltage).min;
        q.voltage_v = (e * q.piezo_thickness_m * (1.0 - FIELD_SLACK)).max(v_min);
        if q.drive_field_v_m() > e {
            q.piezo_thickness_m =
                (q.voltage_v / e * (1.0 + FIELD_SLACK)).min(b.bound(Variable::PiezoThickness).max);
        }
    }
    q
}

/// Relative slack of [`repair`] below the field limit, against round-off of V / t_p.
pub const FIELD_SLACK: f64 = 1e-12;

/// The grid cells of the free parameters, `n` points per parameter (ends included).
fn grid(problem: &Problem, free: &[Variable], n: usize) -> Vec<DesignParams> {
    let cells = n.pow(free.len() as u32);
    (0..cells)
        .map(|mut i| {
            let u: Vec<f64> = free
                .iter()
                .map(|_| {
                    let k = i % n;
                    i /= n;
                    k as f64 / (n - 1) as f64
                })
                .collect();
            from_unit(problem, free, &u)
        })
        .collect()
}

/// Most steps of [`tune_substrate`].
pub const TUNING_STEPS: usize = 40;
/// [`tune_substrate`] stops when the peak is this close to the drive (relative): far inside
/// any peak tolerance.
pub const TUNING_TOLERANCE: f64 = 1e-5;

/// The substrate thickness within its bound that puts the peak of the multiple-scales
/// response at the drive (f_peak rises with t_s: the bending stiffness grows as t_s³, the
/// mass as t_s), by the Illinois variant of regula falsi; the nearer end of the bound where
/// the peak cannot reach the drive.
pub fn tune_substrate(problem: &Problem, p: &DesignParams) -> DesignParams {
    let b = problem.bounds.bound(Variable::SubstrateThickness);
    let at = |t: f64| DesignParams {
        substrate_thickness_m: t,
        ..*p
    };
    let offset = |t: f64| {
        problem
            .model(&at(t))
            .map(|m| mms_peak_rad_s(&m, p.voltage_v) / (2.0 * PI) / problem.drive_hz - 1.0)
            .unwrap_or(f64::NAN)
    };
    let (mut lo, mut hi) = (b.min, b.max);
    let (mut g_lo, mut g_hi) = (offset(lo), offset(hi));
    if !(g_lo.is_finite() && g_hi.is_finite()) || g_lo >= 0.0 {
        return at(lo);
    }
    if g_hi <= 0.0 {
        return at(hi);
    }
    let mut side = 0i8;
    let mut t = 0.5 * (lo + hi);
    for _ in 0..TUNING_STEPS {
        t = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
        let g = offset(t);
        if !g.is_finite() || g.abs() <= TUNING_TOLERANCE {
            break;
        }
        if g < 0.0 {
            (lo, g_lo) = (t, g);
            if side == -1 {
                g_hi *= 0.5;
            }
            side = -1;
        } else {
            (hi, g_hi) = (t, g);
            if side == 1 {
                g_lo *= 0.5;
            }
            side = 1;
        }
    }
    at(t)
}

/// The free parameters a local search moves: all but the substrate thickness where that is
/// tuned (see [`tune_substrate`]), and whether it is.
fn searched(problem: &Problem) -> (Vec<Variable>, bool) {
    let free = problem.bounds.free();
    let tuned = free.contains(&Variable::SubstrateThickness);
    let others = free
        .into_iter()
        .filter(|v| !tuned || *v != Variable::SubstrateThickness)
        .collect();
    (others, tuned)
}

/// The objective of a goal at a screened design (to be minimised).
fn objective(problem: &Problem, goal: Goal, p: &DesignParams, s: &Screen) -> f64 {
    match goal {
        Goal::LightestMeetingTarget => {
            s.mass_kg / problem.mass_budget_kg
                + VOLTAGE_TIE_BREAK * p.voltage_v / problem.bounds.bound(Variable::Voltage).max
        }
        Goal::LargestAngle => -s.angle_deg / problem.target_angle_deg,
    }
}

/// The constraints a goal keeps (indices into [`CONSTRAINTS`]).
fn kept(goal: Goal) -> Vec<usize> {
    match goal {
        Goal::LightestMeetingTarget => (0..CONSTRAINTS.len()).collect(),
        Goal::LargestAngle => (1..CONSTRAINTS.len()).collect(),
    }
}

/// Whether a screen meets the goal's constraints.
pub fn feasible(goal: Goal, s: &Screen) -> bool {
    kept(goal)
        .into_iter()
        .all(|i| s.margins[i] >= -MARGIN_TOLERANCE)
}

/// The screened grid, best first: least violation, then the goal's objective.
pub fn ranked_grid(
    problem: &Problem,
    goal: Goal,
    progress: &(dyn Fn(u64) + Sync),
) -> (usize, Vec<(DesignParams, Screen)>) {
    // The drive must sit at the response's peak: a cell's substrate thickness (if it is
    // searched) is tuned to put it there, so that every cell lies on that thin manifold.
    let (others, tuned) = searched(problem);
    let cells = grid(problem, &others, problem.bounds.search.grid_points);
    let total = cells.len();
    let mut screened: Vec<(DesignParams, Screen)> = cells
        .into_par_iter()
        .filter_map(|p| {
            let p = if tuned {
                tune_substrate(problem, &p)
            } else {
                p
            };
            let r = screen(problem, &p).ok().map(|s| (p, s));
            progress(1);
            r
        })
        .collect();
    let key = |(p, s): &(DesignParams, Screen)| {
        let violation: f64 = kept(goal).iter().map(|&i| (-s.margins[i]).max(0.0)).sum();
        (violation, objective(problem, goal, p, s))
    };
    screened.sort_by(|a, b| {
        let (ka, kb) = (key(a), key(b));
        ka.0.total_cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
    });
    (total, screened)
}

/// A design with its screening.
type Screened = (DesignParams, Screen);

/// One COBYLA run of `goal` from `from`.
pub fn local_search(problem: &Problem, goal: Goal, from: &DesignParams) -> Result<Start> {
    let (free, tuned) = searched(problem);
    let evaluations = AtomicU64::new(0);
    // The objective and each constraint are separate closures: the last screen is shared.
    let last: RefCell<Option<(Vec<f64>, Option<Screened>)>> = RefCell::new(None);
    let eval = |u: &[f64]| -> Option<(DesignParams, Screen)> {
        if let Some((x, r)) = last.borrow().as_ref() {
            if x.as_slice() == u {
                return r.clone();
            }
        }
        evaluations.fetch_add(1, Ordering::Relaxed);
        let p = from_unit(problem, &free, u);
        let p = if tuned {
            tune_substrate(problem, &p)
        } else {
            p
        };
        let r = screen(problem, &p).ok().map(|s| (p, s));
        *last.borrow_mut() = Some((u.to_vec(), r.clone()));
        r
    };
    // Where the model has no answer the objective is poor and every constraint unmet.
    let f = |u: &[f64], _: &mut ()| match eval(u) {
        Some((p, s)) => objective(problem, goal, &p, &s),
        None => 10.0,
    };
    let margin = |i: usize| {
        let eval = &eval;
        move |u: &[f64], _: &mut ()| eval(u).map_or(-1.0, |(_, s)| s.margins[i])
    };
    let closures: Vec<_> = kept(goal).into_iter().map(margin).collect();
    let cons: Vec<&dyn Func<()>> = closures.iter().map(|c| c as &dyn Func<()>).collect();
    let bounds01 = vec![(0.0, 1.0); free.len()];
    let u0 = to_unit(problem, &free, from);
    let at = |u: &[f64]| {
        let p = from_unit(problem, &free, u);
        if tuned {
            tune_substrate(problem, &p)
        } else {
            p
        }
    };
    let stop = StopTols {
        ftol_rel: 1e-10,
        xtol_rel: 1e-8,
        ..StopTols::default()
    };
    // With nothing to move (every parameter fixed, or only the tuned substrate free) there
    // is no problem for COBYLA (it crashes on zero variables): the start is the answer.
    let u = if free.is_empty() {
        u0
    } else {
        match minimize(
            f,
            &u0,
            &bounds01,
            &cons,
            (),
            problem.bounds.search.max_evaluations,
            RhoBeg::All(INITIAL_STEP),
            Some(stop),
        ) {
            Ok((_, u, _)) => u,
            // A run that stops early (round-off) still returns its best point.
            Err((_, u, _)) => u,
        }
    };
    let found = repair(problem, &at(&u));
    let s = screen(problem, &found)?;
    Ok(Start {
        from: *from,
        found,
        feasible: feasible(goal, &s),
        screen: s,
        evaluations: evaluations.load(Ordering::Relaxed),
    })
}

/// Local searches of `goal` from the best distinct cells of the grid, in parallel.
pub fn multi_start(
    problem: &Problem,
    goal: Goal,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<(usize, usize, Vec<Start>)> {
    let (cells, ranked) = ranked_grid(problem, goal, progress);
    let screened = ranked.len();
    let starts: Vec<DesignParams> = ranked
        .iter()
        .take(problem.bounds.search.starts)
        .map(|(p, _)| *p)
        .collect();
    let runs: Vec<Start> = starts
        .par_iter()
        .filter_map(|p| {
            let r = local_search(problem, goal, p).ok();
            progress(1);
            r
        })
        .collect();
    Ok((cells, screened, runs))
}

/// The best feasible start of a goal (lowest objective), if any.
pub fn best<'a>(problem: &Problem, goal: Goal, runs: &'a [Start]) -> Option<&'a Start> {
    runs.iter().filter(|r| r.feasible).min_by(|a, b| {
        objective(problem, goal, &a.found, &a.screen)
            .total_cmp(&objective(problem, goal, &b.found, &b.screen))
    })
}

/// The feasible starts whose answer agrees with `best`: the objective and every free
/// parameter (in the unit cube) within the file's agreement.
pub fn agreeing(problem: &Problem, goal: Goal, best: &Start, runs: &[Start]) -> usize {
    let free = problem.bounds.free();
    let tol = problem.bounds.search.agreement;
    let ub = to_unit(problem, &free, &best.found);
    let ob = objective(problem, goal, &best.found, &best.screen);
    runs.iter()
        .filter(|r| r.feasible)
        .filter(|r| {
            let u = to_unit(problem, &free, &r.found);
            let o = objective(problem, goal, &r.found, &r.screen);
            (o / ob - 1.0).abs() <= tol && u.iter().zip(&ub).all(|(a, b)| (a - b).abs() <= tol)
        })
        .count()
}

/// What binds a design: the constraints within [`BINDING_MARGIN`] of their boundary (all
/// but the target for [`Goal::LargestAngle`]) and the free parameters at a bound.
pub fn binding(problem: &Problem, goal: Goal, start: &Start) -> Vec<String> {
    let mut out: Vec<String> = kept(goal)
        .into_iter()
        .filter(|&i| start.screen.margins[i] <= BINDING_MARGIN)
        .map(|i| CONSTRAINTS[i].to_string())
        .collect();
    for v in problem.bounds.free() {
        let b = problem.bounds.bound(v);
        let x = start.found.get(v);
        let span = b.max - b.min;
        if x - b.min <= BINDING_MARGIN * span {
            out.push(bound_name(v, false).to_string());
        } else if b.max - x <= BINDING_MARGIN * span {
            out.push(bound_name(v, true).to_string());
        }
    }
    out
}
