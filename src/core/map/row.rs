//! One voltage row of a map: the stepped-sine sweeps up and down of Eq. (11) over the
//! frequency grid (`structure::sweep::sweep_up_down`), the folds (`super::FoldLine`), each cell's
//! flapping angles, aerodynamics and validity, and optionally the exact wing on the same
//! cells.

use std::f64::consts::PI;

use piezowing_model::aero::flight::{aero_validity, grams_force, payload_g, WingAerodynamics};
use piezowing_model::error::{Error, Result};
use piezowing_model::structure::continuation::{folds_of_frequency_response, ContinuationSettings};
use piezowing_model::structure::exact::ExactWing;
use piezowing_model::structure::model::StructuralModel;
use piezowing_model::structure::sweep::{
    disagree, sweep_folds, sweep_jumps, sweep_up_down, SweepStep,
};
use piezowing_model::structure::verdict::{form_disagreement, structural_verdict, StructuralPoint};
use piezowing_model::validity::{Check, COEXISTING};

use super::{
    CellAero, CellValues, ExactCell, FoldLine, FoldSource, JumpPair, MapCell, MapRow,
    EXACT_DIFFERENCE_LIMIT,
};
use crate::beyond::fold_frequencies;

/// The aerodynamics of a map: DeLaurier's model on the configuration's mode shape, at one
/// flight point, and the pair's weight for the payload.
pub(super) struct Flight<'a> {
    /// The model at the map's first frequency; each cell sets its own ω.
    pub wing: WingAerodynamics<'a>,
    pub speed_m_s: f64,
    pub theta_a_rad: f64,
    pub pair_weight_g: f64,
    pub constants: &'a piezowing_model::aero::delaurier::AeroConstants,
}

/// What every row shares.
pub(super) struct Setting<'a> {
    pub model: &'a StructuralModel,
    pub frequencies_hz: &'a [f64],
    pub flight: Option<Flight<'a>>,
    pub exact: Option<&'a ExactWing>,
    /// Relative gap beyond which an up and a down value differ.
    pub gap: f64,
}

/// The values of a cell at tip amplitude `tip_m` (m), drive `drive_hz` (Hz) and voltage
/// `voltage_v` (V): both flapping-angle readings (tan β = v(l)/l, and the root-to-tip chord of
/// the inextensible wing, Eq. 3), DeLaurier's cycle-averaged lift and thrust (Eqs. 24–28) and
/// the payload of a pair (Fig. 15), and the checks a single `structure` plus `aero` run by
/// time integration gives there: the point's (`verdict::structural_verdict`: the drive field,
/// the truncation's), the number of coexisting stable states (the multiple-scales branches of
/// Eq. 13 at this drive), and the aerodynamics' (`aero_validity`); `more` are the cell's other
/// checks (the disagreement with the exact wing where it is computed on the cell). A cell
/// whose mean thrust is not positive has no payload.
pub(super) fn cell_values(
    s: &Setting,
    drive_hz: f64,
    voltage_v: f64,
    tip_m: f64,
    more: Vec<Check>,
) -> Result<CellValues> {
    let model = s.model;
    let drive_rad_s = 2.0 * PI * drive_hz;
    let (_, branches) = model.mms_at(voltage_v, drive_rad_s);
    let mut own = more;
    own.push(COEXISTING.check(branches.iter().filter(|b| b.stable).count() as f64));
    let structural = structural_verdict(model, voltage_v, StructuralPoint::Single { tip_m }, own);
    let mut checks = vec![];
    let aero = match &s.flight {
        None => None,
        Some(f) => {
            let wing = WingAerodynamics {
                omega_rad_s: drive_rad_s,
                ..f.wing
            };
            let a = wing
                .average(tip_m, f.speed_m_s, f.theta_a_rad)
                .map_err(|e| {
                    e.context(format!(
                        "the aerodynamics of the cell {drive_hz} Hz, {voltage_v} V"
                    ))
                })?;
            checks.extend(aero_validity(&a, tip_m, model.length_m, f.constants).checks);
            let lift_g = grams_force(a.mean_lift_n);
            Some(CellAero {
                lift_n: a.mean_lift_n,
                lift_g,
                thrust_n: a.mean_thrust_n,
                payload_g: (a.mean_thrust_n > 0.0).then(|| payload_g(lift_g, f.pair_weight_g)),
            })
        }
    };
    let validity = structural.with(checks);
    Ok(CellValues {
        tip_amplitude_m: tip_m,
        flap_angle_tip_over_length_deg: model.tip_over_length_angle_rad(tip_m).to_degrees(),
        flap_angle_chord_deg: model.chord_angle_rad(tip_m).to_degrees(),
        aero,
        model_holds: validity.ok,
        failed_checks: validity.failures().map(|c| c.name).collect(),
    })
}

/// The relative difference |a − b|/|b|.
fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The row at `voltage_v` (V): sweeps, folds, cells; `progress` is told of every sweep step.
pub(super) fn row(s: &Setting, voltage_v: f64, progress: &(dyn Fn(u64) + Sync)) -> Result<MapRow> {
    let context = |what: &str| format!("the map's row at {voltage_v} V: {what}");
    let (up, down) = sweep_up_down(s.model, voltage_v, s.frequencies_hz, &mut |_| progress(1))
        .map_err(|e| e.context(context("the stepped-sine sweeps")))?;
    let (up_jumps, down_jumps) = sweep_jumps(&up, &down, s.gap);
    let mid = |j: &piezowing_model::structure::sweep::Jump| 0.5 * (j.from_hz + j.to_hz);
    let (n, last) = (s.frequencies_hz.len(), s.frequencies_hz.len() - 1);
    let exact = match s.exact {
        None => None,
        Some(wing) => {
            let up_e = wing
                .frequency_response(voltage_v, s.frequencies_hz)
                .map_err(|e| e.context(context("the exact wing swept up")))?;
            progress(n as u64);
            let down_hz: Vec<f64> = s.frequencies_hz.iter().rev().copied().collect();
            let mut down_e = wing
                .frequency_response(voltage_v, &down_hz)
                .map_err(|e| e.context(context("the exact wing swept down")))?;
            down_e.reverse();
            progress(n as u64);
            Some((up_e, down_e))
        }
    };
    let mut cells = Vec::with_capacity(n);
    for (i, (u, d)) in up.iter().zip(&down).enumerate() {
        cells.push(cell(s, voltage_v, i, u, d, exact.as_ref())?);
    }
    // Folds only where one can be: where the sweeps disagree (from their jumps, else by the
    // continuation) or multiple scales finds several stable states at some cell (by the
    // continuation). Elsewhere the row has a unique stable orbit at every cell.
    let disagreeing = cells.iter().any(|c| c.down.is_some());
    let coexisting = cells
        .iter()
        .any(|c| c.up.failed_checks.contains(&COEXISTING.name));
    let settings = ContinuationSettings {
        start_hz: s.frequencies_hz[0],
        end_hz: s.frequencies_hz[last],
        ..ContinuationSettings::default()
    };
    let from_sweeps = disagreeing
        .then(|| sweep_folds(s.model, voltage_v, &up, &down, s.gap, &settings))
        .flatten();
    let folds = match from_sweeps {
        Some((upper_hz, lower_hz)) => FoldLine {
            upper_hz,
            lower_hz,
            source: FoldSource::Sweeps,
        },
        None if disagreeing || coexisting => {
            let folds = folds_of_frequency_response(s.model, voltage_v, &settings)
                .map_err(|e| e.context(context("the continuation of Eq. (11)")))?;
            let (upper_hz, lower_hz) = fold_frequencies(&folds);
            FoldLine {
                upper_hz,
                lower_hz,
                source: FoldSource::Continuation,
            }
        }
        None => FoldLine {
            upper_hz: None,
            lower_hz: None,
            source: FoldSource::None,
        },
    };
    Ok(MapRow {
        voltage_v,
        folds,
        sweep_jumps: JumpPair {
            up_hz: up_jumps.first().map(mid),
            down_hz: down_jumps.first().map(mid),
        },
        cells,
    })
}

type ExactSweeps = (
    Vec<piezowing_model::structure::exact::ExactFrequencyPoint>,
    Vec<piezowing_model::structure::exact::ExactFrequencyPoint>,
);

/// The cell at grid index `i` from the two sweep steps there (and the exact wing's).
fn cell(
    s: &Setting,
    voltage_v: f64,
    i: usize,
    up: &SweepStep,
    down: &SweepStep,
    exact: Option<&ExactSweeps>,
) -> Result<MapCell> {
    let f = s.frequencies_hz[i];
    let down_differs = disagree(up, down, s.gap);
    let (up_tip, cubic_down) = (
        up.first_harmonic_m,
        if down_differs {
            down.first_harmonic_m
        } else {
            up.first_harmonic_m
        },
    );
    // The exact wing on the same cell: each branch of the cubic model carries its
    // disagreement with the exact wing's on the same sweep direction.
    let (exact, up_more, down_more) = match exact {
        None => (None, vec![], vec![]),
        Some((eu, ed)) => {
            let (tu, td) = (eu[i].tip_first_harmonic_m, ed[i].tip_first_harmonic_m);
            let larger = tu.abs().max(td.abs());
            let tip_down_m = ((tu - td).abs() > s.gap * larger).then_some(td);
            let exact_down = tip_down_m.unwrap_or(tu);
            let difference = relative(up_tip, tu).max(relative(cubic_down, exact_down));
            if !difference.is_finite() {
                return Err(Error::NonFinite {
                    what: format!(
                        "the exact wing's tip amplitude at {f} Hz, {voltage_v} V is {tu} m (up), {td} m (down)"
                    ),
                });
            }
            let cell = ExactCell {
                tip_up_m: tu,
                tip_down_m,
                relative_difference: difference,
                differs_from_cubic: difference > EXACT_DIFFERENCE_LIMIT,
            };
            let down_check = form_disagreement(cubic_down, exact_down);
            let mut up_checks = vec![form_disagreement(up_tip, tu)];
            if !down_differs {
                up_checks.push(down_check.clone());
            }
            (Some(cell), up_checks, vec![down_check])
        }
    };
    let up_values = cell_values(s, f, voltage_v, up_tip, up_more)?;
    let down_values = if down_differs {
        Some(cell_values(s, f, voltage_v, cubic_down, down_more)?)
    } else {
        None
    };
    Ok(MapCell {
        frequency_hz: f,
        voltage_v,
        up: up_values,
        down: down_values,
        exact,
    })
}
