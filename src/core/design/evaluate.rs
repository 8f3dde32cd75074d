//! A given design evaluated in full, without a search: the configuration's steady answer at
//! the drive (time integration for `consistent`), the frequency response's peak by
//! continuation of Eq. (11), the limits, the aerodynamics at the headline flight speed, the
//! angle at half and twice the damping, and (optionally) the geometrically exact wing.

use std::f64::consts::PI;

use piezowing_model::aero::flight::WingAerodynamics;
use piezowing_model::aero::flight::{aero_validity, grams_force, pair_weight_g, payload_g};
use piezowing_model::error::{Error, Result};
use piezowing_model::structure::continuation::{frequency_response, ContinuationSettings};
use piezowing_model::structure::model::StructuralModel;
use piezowing_model::structure::options::FlappingAngleReading;
use piezowing_model::structure::steady::{steady_result, SteadyResult};
use piezowing_model::validity::{Check, Validity, MODEL_FORM_TOLERANCE};

use super::bounds::{DesignBounds, Variable};
use super::candidate::{mms_peak_rad_s, wing_mass_kg, DesignParams, Problem};
use super::result::{AtDamping, DesignAero, DesignResult, ExactConfirmation};
use crate::beyond::exact_wing;
use crate::inputs::case::Case;

/// Half-width of the window, relative to the drive, over which the frequency response is
/// continued to find its peak: wider than the peak tolerance, so a peak just outside it is
/// seen as outside, not cut off.
pub const PEAK_WINDOW: f64 = 0.15;

/// Links of the exact wing of the confirmation: the default of the exact wing's settings
/// (its discretisation at the paper's operating points is within 0.1% for `consistent`).
pub fn exact_links() -> usize {
    piezowing_model::structure::exact::ExactSettings::default().links
}

/// How much of the verification to do.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verification {
    /// The single-mode model, the continuation's peak, the aerodynamics and the damping
    /// spread.
    SingleMode,
    /// All of that and the geometrically exact wing's confirmation.
    WithExactWing,
}

/// Evaluate a design as given (no search) under `bounds`'s configuration and limits.
pub fn evaluate_design(
    case: &Case,
    bounds: &DesignBounds,
    params: &DesignParams,
    verification: Verification,
) -> Result<DesignResult> {
    let problem = Problem::new(case, bounds)?;
    evaluate(case, &problem, params, verification)
}

/// The configuration's reading of the flapping angle of a steady result (deg).
fn reading_deg(model: &StructuralModel, r: &SteadyResult) -> f64 {
    match model.options.flapping_angle {
        FlappingAngleReading::TipOverLength => r.flapping_angle_tip_over_length_deg,
        FlappingAngleReading::ChordAngle => r.flapping_angle_chord_deg,
    }
}

/// The peak of the frequency response of Eq. (11) at voltage V (Hz): the orbit of largest
/// first-harmonic amplitude along the continuation over the drive ± [`PEAK_WINDOW`].
pub fn continued_peak_hz(model: &StructuralModel, voltage_v: f64) -> Result<f64> {
    let f = model.drive_hz();
    let settings = ContinuationSettings {
        start_hz: f * (1.0 - PEAK_WINDOW),
        end_hz: f * (1.0 + PEAK_WINDOW),
        ..ContinuationSettings::default()
    };
    let response = frequency_response(model, voltage_v, &settings)
        .map_err(|e| e.context(format!("the design's frequency response at {voltage_v} V")))?;
    response
        .points
        .iter()
        .max_by(|a, b| a.first_harmonic_m.total_cmp(&b.first_harmonic_m))
        .map(|p| p.drive_hz)
        .ok_or_else(|| Error::NonFinite {
            what: "the design's frequency response (no orbit)".into(),
        })
}

/// The design's angle at another damping ratio.
fn at_damping(model: &StructuralModel, ratio: f64, voltage_v: f64) -> AtDamping {
    let m = model.with_damping(ratio);
    match steady_result(&m, voltage_v) {
        Ok(r) => AtDamping {
            damping_ratio: ratio,
            flap_angle_deg: Some(reading_deg(&m, &r)),
            tip_amplitude_m: Some(r.tip_amplitude_m),
            model_holds: Some(r.validity.ok),
            error: None,
        },
        Err(e) => AtDamping {
            damping_ratio: ratio,
            flap_angle_deg: None,
            tip_amplitude_m: None,
            model_holds: None,
            error: Some(e.to_string()),
        },
    }
}

/// The exact wing at the design's drive and voltage against the single-mode angle (deg).
pub fn confirm_exact(
    model: &StructuralModel,
    voltage_v: f64,
    angle_deg: f64,
) -> Result<ExactConfirmation> {
    let wing = exact_wing(model, exact_links())?;
    let r = wing
        .steady_state(voltage_v, model.drive_hz())
        .map_err(|e| e.context("the exact wing at the design's drive and voltage"))?;
    let chord_deg = r.chord_angle_rad.max_abs().to_degrees();
    let tol_deg = r.tip_over_length_angle_rad.max_abs().to_degrees();
    let flap = match model.options.flapping_angle {
        FlappingAngleReading::TipOverLength => tol_deg,
        FlappingAngleReading::ChordAngle => chord_deg,
    };
    let relative_difference = (flap / angle_deg - 1.0).abs();
    Ok(ExactConfirmation {
        links: wing.chain.links(),
        tip_first_harmonic_m: r.tip_first_harmonic_m,
        chord_angle_deg: chord_deg,
        tip_over_length_angle_deg: tol_deg,
        flap_angle_deg: flap,
        relative_difference,
        confirmed: relative_difference <= MODEL_FORM_TOLERANCE,
    })
}

/// Evaluate a design of `problem` in full.
pub fn evaluate(
    case: &Case,
    problem: &Problem,
    params: &DesignParams,
    verification: Verification,
) -> Result<DesignResult> {
    let model = problem.model(params)?;
    let v = params.voltage_v;
    let steady = steady_result(&model, v)
        .map_err(|e| e.context(format!("the design at {v} V, {} Hz", problem.drive_hz)))?;
    let angle_deg = reading_deg(&model, &steady);
    let peak_hz = continued_peak_hz(&model, v)?;
    let mass_kg = wing_mass_kg(&model.beam);
    let field = params.drive_field_v_m();
    let b = &problem.bounds;

    let mut checks = vec![
        Check::at_most(
            "flap_angle_target",
            (angle_deg / problem.target_angle_deg - 1.0).abs(),
            b.target.tolerance,
            "the design's flapping angle misses the target by more than the file's tolerance",
        ),
        Check::at_most(
            "peak_at_drive",
            (peak_hz / problem.drive_hz - 1.0).abs(),
            problem.peak_tolerance,
            "the design's frequency response at its voltage does not peak at the drive",
        ),
        Check::at_most(
            "drive_field",
            field,
            problem.field_limit_v_m,
            "the drive field V/t_p exceeds the PZT's field limit (a fraction of its coercive field)",
        ),
        Check::at_most(
            "mass_budget",
            mass_kg,
            problem.mass_budget_kg,
            "the wing with its actuator is heavier than the budget",
        ),
        Check::at_most(
            "within_bounds",
            if params.within(b) { 0.0 } else { 1.0 },
            0.0,
            "a parameter lies outside its bound in the design file",
        ),
    ];
    checks.extend(steady.validity.checks.iter().cloned());

    let exact = match verification {
        Verification::SingleMode => None,
        Verification::WithExactWing => {
            let c = confirm_exact(&model, v, angle_deg)?;
            checks.push(Check::at_most(
                "exact_wing_confirms",
                c.relative_difference,
                MODEL_FORM_TOLERANCE,
                "the geometrically exact wing's flapping angle differs from the single-mode design's by more than the model-form tolerance",
            ));
            Some(c)
        }
    };

    let aero = design_aero(case, problem, &model, &steady)?;
    let zeta = model.damping_ratio;
    Ok(DesignResult {
        case_file: case.file.clone(),
        bounds_file: b.file.clone(),
        configuration: problem.configuration.clone(),
        params: *params,
        damping_ratio: zeta,
        drive_hz: problem.drive_hz,
        f1_hz: model.coefficients.frequency_hz(),
        response_peak_hz: peak_hz,
        response_peak_mms_hz: mms_peak_rad_s(&model, v) / (2.0 * PI),
        tip_amplitude_m: steady.tip_amplitude_m,
        flap_angle_tip_over_length_deg: steady.flapping_angle_tip_over_length_deg,
        flap_angle_chord_deg: steady.flapping_angle_chord_deg,
        flap_angle_deg: angle_deg,
        target_flap_angle_deg: problem.target_angle_deg,
        drive_field_v_m: field,
        field_limit_v_m: problem.field_limit_v_m,
        case_field_v_m: case_field_v_m(case),
        mass_kg,
        mass_budget_kg: problem.mass_budget_kg,
        aero,
        exact,
        at_half_damping: at_damping(&model, 0.5 * zeta, v),
        at_double_damping: at_damping(&model, 2.0 * zeta, v),
        validity: Validity::new(checks),
        search: None,
        elapsed_s: None,
    })
}

/// The case's own drive field: its highest voltage over its PZT thickness (V/m).
pub fn case_field_v_m(case: &Case) -> f64 {
    let v = case
        .drive
        .voltages_v
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    super::bounds::drive_field_v_m(v, case.beam.piezo.layer.thickness_m)
}

/// Lift, thrust and payload of the design at the headline flight speed and θ_a (DeLaurier's
/// model, Eqs. 24–28, on the aerodynamic configuration flown on the design's structural one).
fn design_aero(
    case: &Case,
    problem: &Problem,
    model: &StructuralModel,
    steady: &SteadyResult,
) -> Result<DesignAero> {
    let tip_m = steady.tip_amplitude_m;
    let aero = case.aero()?;
    let name = if aero
        .variants
        .get(&problem.configuration)
        .is_some_and(|s| s.structure == problem.configuration)
    {
        problem.configuration.clone()
    } else {
        aero.variants
            .iter()
            .find(|(_, s)| s.structure == problem.configuration)
            .map(|(n, _)| n.clone())
            .ok_or_else(|| Error::InvalidParameter {
                file: case.file.clone(),
                key: "aero.variants".into(),
                value: problem.configuration.clone(),
                rule: "the design's aerodynamics need an [aero.variants] entry flown on its configuration".into(),
            })?
    };
    let spec = aero.variant(&name, &case.file)?;
    let speed = aero.operating.flight_speed_m_s;
    let theta = aero.operating.theta_a_rad;
    let wa = WingAerodynamics {
        constants: &aero.constants,
        options: spec.options,
        sampling: aero.sampling,
        shape: &model.mode,
        omega_rad_s: model.drive_rad_s,
        chord_m: model.beam.substrate.width_m,
        phase_points: aero.phase_points,
    };
    let a = wa.average(tip_m, speed, theta)?;
    let lift_g = grams_force(a.mean_lift_n);
    let pair = pair_weight_g(&model.beam, (None, None));
    Ok(DesignAero {
        aero_configuration: name,
        flight_speed_m_s: speed,
        theta_a_deg: theta.to_degrees(),
        lift_g,
        thrust_n: a.mean_thrust_n,
        pair_weight_g: pair,
        payload_g: payload_g(lift_g, pair),
        // The lift is computed from the tip: it inherits the tip's verdict.
        validity: Validity::inherit(
            &[&steady.validity],
            aero_validity(&a, tip_m, model.length_m, &aero.constants).checks,
        ),
    })
}

/// The voltage at which the configuration's own answer (time integration for `consistent`)
/// meets the target angle, the geometry fixed: secant steps on the angle from the search's
/// voltage, kept within the voltage bound and the field limit. Returns the design with that
/// voltage (unchanged where the search's voltage already meets the target to a quarter of
/// the tolerance).
pub fn settle_voltage(problem: &Problem, params: &DesignParams) -> Result<DesignParams> {
    let vb = problem.bounds.bound(Variable::Voltage);
    let hi = vb
        .max
        .min(problem.field_limit_v_m * params.piezo_thickness_m);
    let lo = vb.min;
    let model = problem.model(params)?;
    let target = problem.target_angle_deg;
    let angle = |v: f64| -> Result<f64> {
        let r = steady_result(&model, v)?;
        Ok(reading_deg(&model, &r))
    };
    let good = |a: f64| (a / target - 1.0).abs() <= 0.25 * problem.bounds.target.tolerance;
    let (mut v0, mut a0) = (params.voltage_v, angle(params.voltage_v)?);
    if good(a0) {
        return Ok(*params);
    }
    // The angle grows about in proportion to the voltage: the first step scales it.
    let mut v1 = (v0 * target / a0).clamp(lo, hi);
    for _ in 0..SETTLE_STEPS {
        let a1 = angle(v1)?;
        if good(a1) {
            return Ok(DesignParams {
                voltage_v: v1,
                ..*params
            });
        }
        let slope = (a1 - a0) / (v1 - v0);
        let next = if slope.is_finite() && slope > 0.0 {
            v1 + (target - a1) / slope
        } else {
            v1 * target / a1
        }
        .clamp(lo, hi);
        if next == v1 {
            break;
        }
        (v0, a0, v1) = (v1, a1, next);
    }
    Ok(DesignParams {
        voltage_v: v1,
        ..*params
    })
}

/// Most secant steps of [`settle_voltage`].
pub const SETTLE_STEPS: usize = 8;
