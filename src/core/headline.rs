//! The headline numbers of a configuration, typed, each with what kind of number it is: a
//! prediction, the calibration target (fitted, not predicted), a number derived from another
//! one, or the end of a sweep where the paper reports a maximum.

use serde::Serialize;

use piezowing_model::aero::flight::{AeroHeadline, Maximum};
use piezowing_model::choice;
use piezowing_model::error::Result;
use piezowing_model::structure::exact::ExactResponse;
use piezowing_model::structure::model::StructuralModel;
use piezowing_model::structure::verdict::{structural_verdict, StructuralPoint};
use piezowing_model::validity::{Check, Validity, EXACT_DISCRETISATION};

use crate::beyond::{folds, jumps};
use crate::context::Context;
use crate::inputs::targets::{PaperTargets, Target, ToleranceKind};
use crate::quantities::{Quantity, Tenths, Volts};
use crate::resolve::ResolvedVariant;

choice! {
    /// What kind of number a headline value is, for honest counting.
    pub enum ValueKind {
        /// Computed by the model from its inputs: an independent test of the replication.
        Prediction = "prediction" => "computed from the inputs: an independent prediction",
        /// Scored by the option search that chose the configuration's reading (its residual
        /// was one of those the search minimised): selected, not an independent test.
        Selected = "selected" => "scored by the option search that chose the reading: selected, not an independent prediction",
        /// Fitted to the paper's value by the one calibration: equal by construction.
        Calibrated = "calibrated" => "the calibration target: equal to the paper by construction",
        /// Computed from the calibration target alone (the flapping angle atan(tip/length) of
        /// the calibrated tip): equal to the paper by construction, counted with the target.
        FromCalibration = "from_calibration" => "computed from the calibration target alone: equal by construction",
        /// Follows from another headline value (a flapping angle from its tip amplitude, the
        /// payload from the lift): not an independent test.
        Derived = "derived" => "follows from another headline number, not an independent test",
        /// The maximum of a sweep lies at the sweep's end: no maximum was found.
        SweepEnd = "sweep_end" => "the sweep's maximum lies at its end: no interior maximum",
        /// A number of the paper's model or beyond it that the paper does not quote.
        Beyond = "beyond" => "beyond the paper: no quoted value",
    }
}

/// One headline number of one configuration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HeadlineValue {
    pub quantity: Quantity,
    pub config: String,
    /// In the quantity's unit; absent where the model has no such number (no fold in the
    /// range, no jump in the sweep).
    pub value: Option<f64>,
    pub kind: ValueKind,
    /// The verdict of the result the value comes from: its checks against the limits of
    /// the model that produced it. `None` where no verdict was evaluated (the option
    /// searches, which only rank residuals).
    pub validity: Option<Validity>,
}

impl HeadlineValue {
    /// Whether the value reproduces the paper's target within its tolerance (a sweep end
    /// never does).
    pub fn reproduces(&self, target: &Target) -> bool {
        self.kind != ValueKind::SweepEnd && self.value.is_some_and(|v| target.reproduced_by(v))
    }
}

/// The residual of a value against its target for the option searches: the relative error of
/// a magnitude; for the location of a maximum the relative error if it is interior and 1 (a
/// miss) at a sweep end; for a sign 0 or 1.
pub fn residual(v: &HeadlineValue, target: &Target) -> f64 {
    let Some(value) = v.value else { return 1.0 };
    match (v.kind, target.tolerance_kind) {
        (ValueKind::SweepEnd, _) => 1.0,
        (_, ToleranceKind::Sign) => {
            if value.signum() == target.value.signum() {
                0.0
            } else {
                1.0
            }
        }
        _ => (value - target.value) / target.value,
    }
}

/// The structural headline values of a configuration: f1, and at each voltage the paper
/// quotes, the tip amplitude and the flapping angle. Their verdict is the steady result's
/// checks and `truncation(V)`: the single-mode truncation check at that voltage (the single
/// mode against the converged N-mode answer, [`SINGLE_MODE_TRUNCATION`][smt]).
///
/// [smt]: piezowing_model::validity::SINGLE_MODE_TRUNCATION
pub fn structural_values(
    v: &ResolvedVariant,
    voltages_v: &[f64],
    targets: &PaperTargets,
    truncation: &dyn Fn(f64) -> Result<Check>,
) -> Result<Vec<HeadlineValue>> {
    let make = |quantity, value: f64, kind, validity| HeadlineValue {
        quantity,
        config: v.name.clone(),
        value: Some(value),
        kind,
        validity: Some(validity),
    };
    // The first natural frequency is a linear eigenvalue: no limit of the model applies.
    let mut out = vec![make(
        Quantity::FirstNaturalFrequency,
        v.model.coefficients.frequency_hz(),
        ValueKind::Beyond,
        Validity::new(vec![]),
    )];
    let calibrated = v.calibration().map(|c| c.target.clone());
    for &volt in voltages_v {
        let tip = Quantity::TipAmplitude(Volts::of(volt));
        if targets.get(tip).is_none() {
            continue;
        }
        let a = v.amplitude(volt)?;
        let mut checks = v.steady(volt)?.validity.checks;
        checks.push(truncation(volt)?);
        let verdict = Validity::new(checks);
        let kind = if calibrated.as_deref() == Some(tip.key().as_str()) {
            ValueKind::Calibrated
        } else {
            ValueKind::Prediction
        };
        out.push(make(tip, a * 1e3, kind, verdict.clone()));
        let angle_kind = if kind == ValueKind::Calibrated {
            ValueKind::FromCalibration
        } else {
            ValueKind::Derived
        };
        out.push(make(
            Quantity::FlapAngle(Volts::of(volt)),
            v.model.flapping_angle_rad(a).to_degrees(),
            angle_kind,
            verdict,
        ));
    }
    Ok(out)
}

fn at_maximum(m: Maximum) -> ValueKind {
    match m {
        Maximum::Interior(_) => ValueKind::Prediction,
        Maximum::AtSweepEnd(_) => ValueKind::SweepEnd,
    }
}

/// The aerodynamic headline values of a configuration.
pub fn aero_values(
    h: &AeroHeadline,
    config: &str,
    flight_speed_m_s: f64,
    check_angle_rad: f64,
) -> Vec<HeadlineValue> {
    let u = Tenths::of(flight_speed_m_s);
    let make = |quantity, value: f64, kind| HeadlineValue {
        quantity,
        config: config.to_string(),
        value: Some(value),
        kind,
        validity: None,
    };
    let mut out = vec![];
    for &(v, lift_g, _) in &h.operating {
        out.push(make(
            Quantity::Lift(Volts::of(v), u),
            lift_g,
            ValueKind::Prediction,
        ));
    }
    if let Some(&(v, _, thrust)) = h.operating.last() {
        let v = Volts::of(v);
        out.push(make(Quantity::Thrust(v, u), thrust, ValueKind::Prediction));
        // The payload is what the pair carries in cruise, which needs a thrust that balances
        // the drag: where the mean thrust is negative there is no cruise, and no payload.
        out.push(HeadlineValue {
            value: (thrust > 0.0).then_some(h.payload_g),
            ..make(Quantity::Payload(v, u), h.payload_g, ValueKind::Derived)
        });
        out.push(make(
            Quantity::ThetaAtMaxLift(v),
            h.theta_a_at_max_lift.location().to_degrees(),
            at_maximum(h.theta_a_at_max_lift),
        ));
    }
    let angle = Tenths::of(check_angle_rad.to_degrees());
    for &(v, t) in &h.thrust_at_check_n {
        out.push(make(
            Quantity::ThrustAtAngle(angle, Volts::of(v)),
            t,
            ValueKind::Prediction,
        ));
    }
    for &(v, m) in &h.speed_at_max_lift {
        out.push(make(
            Quantity::SpeedAtMaxLift(Volts::of(v)),
            m.location(),
            at_maximum(m),
        ));
    }
    out
}

/// The numbers beyond the paper (`paper` column empty): the folds of Eq. (11) by
/// continuation and the jumps of its slow sweeps at the highest voltage; the exact wing's tip
/// amplitude, the paper's flapping-angle reading of it and its largest chord angle; and the
/// converged N-mode tip amplitude.
pub fn beyond_values(ctx: &Context, name: &str) -> Result<Vec<HeadlineValue>> {
    let model = &ctx.variant(name)?.model;
    let mut out = fold_and_jump_values(ctx, name, model)?;
    out.extend(exact_values(ctx, name, model)?);
    out.extend(exact_calibrated_values(ctx, name, model)?);
    out.extend(modes_values(ctx, name, model)?);
    Ok(out)
}

/// A number beyond the paper of configuration `name`, with its verdict.
fn beyond_value(
    name: &str,
    quantity: Quantity,
    value: Option<f64>,
    validity: Validity,
) -> HeadlineValue {
    HeadlineValue {
        quantity,
        config: name.to_string(),
        value,
        kind: ValueKind::Beyond,
        validity: Some(validity),
    }
}

/// The folds of Eq. (11) by continuation and the jumps of the slow sweeps at the highest
/// voltage.
fn fold_and_jump_values(
    ctx: &Context,
    name: &str,
    model: &StructuralModel,
) -> Result<Vec<HeadlineValue>> {
    // The point's checks (the drive field, the truncation's) at an orbit's amplitude at the
    // highest voltage (the folds, the jumps).
    let top_v = ctx.top_voltage();
    let at =
        |tip_m: f64| structural_verdict(model, top_v, StructuralPoint::Single { tip_m }, vec![]);
    let top = Volts::of(top_v);
    let mut out = vec![];
    if let Some(c) = ctx.continuation(name)?.last() {
        let (upper, lower) = folds(c);
        // A fold's verdict is the truncation's at its orbit; with no fold, at the largest
        // orbit of the continuation (the answer "none" is only as good as the model there).
        let largest = c
            .points
            .iter()
            .map(|p| p.first_harmonic_m)
            .fold(0.0f64, f64::max);
        let fold_amplitude = |f: Option<f64>| {
            f.and_then(|hz| {
                c.folds
                    .iter()
                    .find(|x| x.orbit.drive_hz == hz)
                    .map(|x| x.orbit.first_harmonic_m)
            })
            .unwrap_or(largest)
        };
        let (upper_a, lower_a) = (fold_amplitude(upper), fold_amplitude(lower));
        out.push(beyond_value(
            name,
            Quantity::UpperFoldFrequency(top),
            upper,
            at(upper_a),
        ));
        out.push(beyond_value(
            name,
            Quantity::LowerFoldFrequency(top),
            lower,
            at(lower_a),
        ));
        let (up, down) = jumps(ctx.slow_sweep(name)?);
        // A sweep jumps off the fold it reaches: the verdict of that fold's orbit.
        out.push(beyond_value(
            name,
            Quantity::JumpUpFrequency(top),
            up,
            at(upper_a),
        ));
        out.push(beyond_value(
            name,
            Quantity::JumpDownFrequency(top),
            down,
            at(lower_a),
        ));
    }
    Ok(out)
}

/// The exact wing's verdict at voltage `v`: its point's (the drive field, the chord angle)
/// and its discretisation's, the convergence `c` in links where it bends most (the exact
/// wing has no small-rotation limit; a steady state it cannot find is an error).
fn exact_verdict(
    model: &StructuralModel,
    c: &crate::beyond::Convergence,
    v: f64,
    r: &ExactResponse,
) -> Validity {
    let chord_angle_rad = r.chord_angle_rad.max_abs();
    let own = vec![EXACT_DISCRETISATION.check(c.relative_error())];
    structural_verdict(model, v, StructuralPoint::Exact { chord_angle_rad }, own)
}

/// The exact wing at the drive: its tip amplitude and the paper's flapping-angle reading of
/// it at each voltage with a quoted tip, and its largest chord angle at the highest.
fn exact_values(ctx: &Context, name: &str, model: &StructuralModel) -> Result<Vec<HeadlineValue>> {
    let top = Volts::of(ctx.top_voltage());
    let mut out = vec![];
    let voltages = ctx.comparison_voltages();
    let exact_at_drive = ctx.exact_at_drive(name)?;
    let at_drive = ctx.exact_convergence(name)?;
    let length = ctx.inputs.wing.length_m();
    for &v in &ctx.inputs.wing.drive.voltages_v {
        let volts = Volts::of(v);
        if ctx
            .inputs
            .targets
            .get(Quantity::TipAmplitude(volts))
            .is_none()
        {
            continue;
        }
        let Some(r) = voltages
            .iter()
            .position(|&x| x == v)
            .map(|i| &exact_at_drive[i])
        else {
            continue;
        };
        let [tip, flap, chord] = exact_readings(r, length);
        let exact = || exact_verdict(model, at_drive, v, r);
        out.push(beyond_value(
            name,
            Quantity::TipAmplitudeExact(volts),
            tip,
            exact(),
        ));
        out.push(beyond_value(
            name,
            Quantity::FlapAngleExact(volts),
            flap,
            exact(),
        ));
        if volts == top {
            out.push(beyond_value(
                name,
                Quantity::ChordAngleExact(volts),
                chord,
                exact(),
            ));
        }
    }
    Ok(out)
}

/// The exact wing calibrated as the paper's model is: its fitted ζ and the numbers that
/// follow from it.
fn exact_calibrated_values(
    ctx: &Context,
    name: &str,
    model: &StructuralModel,
) -> Result<Vec<HeadlineValue>> {
    let length = ctx.inputs.wing.length_m();
    let mut out = vec![];
    if let Some(c) = ctx.exact_calibrated(name)? {
        // A fit that failed is an error above; the fitted ζ carries the discretisation verdict
        // of the calibrated wing, and each number that follows from it its point's too.
        out.push(beyond_value(
            name,
            Quantity::DampingExactCalibrated,
            Some(c.calibration.damping_ratio),
            Validity::new(vec![
                EXACT_DISCRETISATION.check(c.convergence.relative_error())
            ]),
        ));
        for (v, r) in &c.at_voltages {
            let volts = Volts::of(*v);
            let [tip, flap, chord] = exact_readings(r, length);
            let calibrated = || exact_verdict(model, &c.convergence, *v, r);
            out.push(beyond_value(
                name,
                Quantity::TipAmplitudeExactCalibrated(volts),
                tip,
                calibrated(),
            ));
            out.push(beyond_value(
                name,
                Quantity::FlapAngleExactCalibrated(volts),
                flap,
                calibrated(),
            ));
            out.push(beyond_value(
                name,
                Quantity::ChordAngleExactCalibrated(volts),
                chord,
                calibrated(),
            ));
        }
    }
    Ok(out)
}

/// The N-mode tip at N = max_modes.
fn modes_values(ctx: &Context, name: &str, model: &StructuralModel) -> Result<Vec<HeadlineValue>> {
    let mut out = vec![];
    // The N-mode tip at N = max_modes: the cubic truncation's checks at its amplitude and its
    // convergence in the number of modes (N = max_modes against max_modes − 1).
    for c in ctx.modal_convergence(name)? {
        if Volts::of(c.voltage_v) == Volts(90) {
            let tip_m = c.tip_m();
            let point = StructuralPoint::Modes { tip_m };
            out.push(beyond_value(
                name,
                Quantity::TipAmplitudeModes(Volts::of(c.voltage_v)),
                Some(tip_m * 1e3),
                structural_verdict(model, c.voltage_v, point, vec![c.check.clone()]),
            ));
        }
    }
    Ok(out)
}

/// The exact wing's tip amplitude (mm), the paper's reading of it as an angle (deg) and its
/// largest true chord angle (deg).
fn exact_readings(r: &ExactResponse, length_m: f64) -> [Option<f64>; 3] {
    [
        Some(r.tip_first_harmonic_m * 1e3),
        Some(
            piezowing_model::motion::tip_over_length_angle_rad(r.tip_first_harmonic_m, length_m)
                .to_degrees(),
        ),
        Some(r.chord_angle_rad.max_abs().to_degrees()),
    ]
}

/// Attach to each aerodynamic headline value of configuration `name` the verdict of the
/// result it comes from: the structural checks of the tip amplitude it is computed at, and
/// the aerodynamic checks (attached flow, reduced frequency, plunge over span) of the cycle
/// average at its speed and pitch — for a maximum, at the maximum.
pub fn attach_aero_validity(
    values: &mut [HeadlineValue],
    tips: &[HeadlineValue],
    ctx: &Context,
    name: &str,
) -> Result<()> {
    use piezowing_model::aero::flight::aero_validity;
    let case = &ctx.inputs.wing;
    let aero = case.aero()?;
    let op = &aero.operating;
    let structure = ctx.variant(name)?;
    let wa = ctx.wing_aerodynamics(structure, aero.variant(name, &case.file)?.options)?;
    let mut structural: Vec<(Volts, f64, Validity)> = vec![];
    for &v in &case.drive.voltages_v {
        // The parent's verdict: the tip's headline row where there is one (with the
        // single-mode truncation), else the steady result's.
        let volts = Volts::of(v);
        let tip_row = tips
            .iter()
            .find(|t| t.quantity == Quantity::TipAmplitude(volts))
            .and_then(|t| t.validity.clone());
        let verdict = match tip_row {
            Some(verdict) => verdict,
            None => structure.steady(v)?.validity,
        };
        structural.push((volts, structure.amplitude(v)?, verdict));
    }
    for value in values.iter_mut() {
        let (volts, speed, theta) = match (value.quantity, value.value) {
            (Quantity::Lift(v, _) | Quantity::Thrust(v, _) | Quantity::Payload(v, _), _) => {
                (v, op.flight_speed_m_s, op.theta_a_rad)
            }
            (Quantity::ThetaAtMaxLift(v), Some(deg)) => (v, op.flight_speed_m_s, deg.to_radians()),
            (Quantity::ThrustAtAngle(angle, v), _) => {
                (v, op.flight_speed_m_s, angle.value().to_radians())
            }
            (Quantity::SpeedAtMaxLift(v), Some(speed)) => (v, speed, op.theta_a_rad),
            _ => continue,
        };
        let Some((_, tip, verdict)) = structural.iter().find(|(x, _, _)| *x == volts) else {
            continue;
        };
        let average = wa.average(*tip, speed, theta)?;
        let own = aero_validity(&average, *tip, case.length_m(), &aero.constants);
        value.validity = Some(Validity::inherit(&[verdict, &own], vec![]));
    }
    Ok(())
}

/// The configuration whose readings the coded option searches choose (`report::compute`
/// checks that the file's options are the searches' winners).
pub const SEARCHED: &str = "paper";

/// Mark the claims the option searches scored for the configuration they chose: every
/// prediction of [`SEARCHED`] with a paper value, and its flapping angles (the structural
/// search scores them too), are selected, not independent ([`ValueKind::Selected`]).
pub fn mark_selected(values: &mut [HeadlineValue], targets: &PaperTargets) {
    for v in values.iter_mut().filter(|v| v.config == SEARCHED) {
        let scored = targets.get(v.quantity).is_some()
            && match v.kind {
                ValueKind::Prediction => true,
                ValueKind::Derived => matches!(v.quantity, Quantity::FlapAngle(_)),
                _ => false,
            };
        if scored {
            v.kind = ValueKind::Selected;
        }
    }
}
