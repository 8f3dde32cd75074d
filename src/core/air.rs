//! The air's own damping (issue 30): the paper flaps its wing in vacuum, with a damping
//! ratio fitted to one tip, yet the aerodynamics that give the lift take work from the wing
//! every cycle. Here that work, as DeLaurier's section model computes it for the
//! configuration's own wing and flight, is read as an equivalent damping ratio of the single
//! mode ([`equivalent_damping_ratio`]); the tip with the air's damping added to the
//! structure's (their fixed point, since the air's ratio depends on the tip); and the
//! structural ratio that would still give the configuration's own tip with the air in it.

use piezowing_model::aero::flight::{aero_validity, WingAerodynamics};
use piezowing_model::aero::wing::equivalent_damping_ratio;
use piezowing_model::error::{Error, Result};
use piezowing_model::structure::model::StructuralModel;
use piezowing_model::structure::verdict::{structural_verdict, StructuralPoint};
use piezowing_model::validity::Validity;

use crate::context::Context;
use crate::headline::{HeadlineValue, ValueKind};
use crate::quantities::{Quantity, Volts};

/// Relative change of the tip between two iterations at which the fixed point is taken.
const FIXED_POINT_TOLERANCE: f64 = 1e-9;
/// Iterations of the fixed point before it is called a failure.
const FIXED_POINT_ITERATIONS: usize = 200;

/// The air's answer at one voltage.
#[derive(Debug, Clone, PartialEq)]
pub struct AirDamping {
    /// The air's equivalent damping ratio at the structural tip (1).
    pub ratio: f64,
    /// The tip with the air's damping added (m).
    pub coupled_tip_m: f64,
    /// The structural ratio that gives the structural tip with the air (1); none where the
    /// air alone damps more than the configuration's ratio.
    pub structural_ratio_left: Option<f64>,
    /// The verdict at the structural tip (its structural and aerodynamic checks).
    pub validity: Validity,
    /// The verdict at the coupled tip.
    pub coupled_validity: Validity,
}

/// The air's equivalent damping ratio of `model` flown by `wing` at tip `tip_m` (m), speed
/// U (m/s) and pitch θa (rad): one wing's mean input power over M ω_n ω² a².
fn air_ratio(
    model: &StructuralModel,
    wing: &WingAerodynamics,
    tip_m: f64,
    speed_m_s: f64,
    theta_a_rad: f64,
) -> Result<f64> {
    let power = wing.mean_input_power_w(tip_m, speed_m_s, theta_a_rad)?;
    equivalent_damping_ratio(
        power,
        model.coefficients.modal_mass_kg,
        model.coefficients.omega_rad_s,
        model.drive_rad_s,
        tip_m,
    )
}

/// The air's damping of configuration `name` at `voltage_v` (V).
pub fn air_damping(ctx: &Context, name: &str, voltage_v: f64) -> Result<AirDamping> {
    let case = &ctx.inputs.wing;
    let aero = case.aero()?;
    let spec = aero.variant(name, &case.file)?;
    let structure = ctx.variant(&spec.structure)?;
    let model = &structure.model;
    let wing = ctx.wing_aerodynamics(structure, spec.options)?;
    let (u, theta) = (aero.operating.flight_speed_m_s, aero.operating.theta_a_rad);
    let verdict = |tip_m: f64| -> Result<Validity> {
        let average = wing.average(tip_m, u, theta)?;
        let flow = aero_validity(&average, tip_m, case.length_m(), &aero.constants);
        let structural =
            structural_verdict(model, voltage_v, StructuralPoint::Single { tip_m }, vec![]);
        Ok(Validity::inherit(&[&structural, &flow], vec![]))
    };
    let tip = structure.amplitude(voltage_v)?;
    let ratio = air_ratio(model, &wing, tip, u, theta)?;
    // The fixed point a = A(ζ_s + ζ_air(a)), halving each step (the air's ratio falls
    // as the tip it damps grows smaller).
    let mut a = tip;
    let mut converged = false;
    for _ in 0..FIXED_POINT_ITERATIONS {
        let z = model.damping_ratio + air_ratio(model, &wing, a, u, theta)?;
        let next = model.with_damping(z).amplitude(voltage_v)?;
        let change = (next - a).abs() / a.abs().max(f64::MIN_POSITIVE);
        a = 0.5 * (a + next);
        if change < FIXED_POINT_TOLERANCE {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err(Error::NoSolution {
            what: format!(
                "the tip with the air's damping at {voltage_v} V (configuration `{name}`): its fixed point did not settle in {FIXED_POINT_ITERATIONS} iterations"
            ),
        });
    }
    let left = model.damping_ratio - ratio;
    Ok(AirDamping {
        ratio,
        coupled_tip_m: a,
        structural_ratio_left: (left > 0.0).then_some(left),
        validity: verdict(tip)?,
        coupled_validity: verdict(a)?,
    })
}

/// The `air_damping_ratio_*`, `tip_amplitude_*_coupled` and
/// `structural_damping_ratio_with_air_*` rows of `data/beyond.csv` for configuration `name`
/// at each comparison voltage.
pub fn air_rows(ctx: &Context, name: &str) -> Result<Vec<HeadlineValue>> {
    let mut out = vec![];
    for v in ctx.comparison_voltages() {
        let air = air_damping(ctx, name, v)
            .map_err(|e| e.context(format!("the air's damping of `{name}` at {v} V")))?;
        let volts = Volts::of(v);
        let row = |quantity, value, validity: &Validity| HeadlineValue {
            quantity,
            config: name.to_string(),
            value,
            kind: ValueKind::Beyond,
            validity: Some(validity.clone()),
        };
        out.push(row(
            Quantity::AirDamping(volts),
            Some(air.ratio),
            &air.validity,
        ));
        out.push(row(
            Quantity::TipAmplitudeCoupled(volts),
            Some(air.coupled_tip_m * 1e3),
            &air.coupled_validity,
        ));
        out.push(row(
            Quantity::StructuralDampingWithAir(volts),
            air.structural_ratio_left,
            &air.validity,
        ));
    }
    Ok(out)
}
