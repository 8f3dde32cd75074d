//! The aerodynamic option search: every combination of the named aerodynamic readings on the
//! `paper` structural kinematics, scored by Σ r² over the paper's aerodynamic claims (coarse
//! sweeps; the winner is recomputed at full resolution).

use rayon::prelude::*;
use serde::Serialize;

use piezowing_model::aero::flight::{flight_sweeps, headline, ThetaSweeps, WingAerodynamics};
use piezowing_model::aero::options::AeroOptions;
use piezowing_model::error::Result;

use crate::context::Context;
use crate::headline::{aero_values, residual, HeadlineValue};
use crate::inputs::targets::{PaperTargets, ToleranceKind};
use crate::quantities::Quantity;

/// The name of the one claim that gathers the sign-only targets.
pub const SIGN_CLAIM: &str = "thrust_negative_at_check_angle_all_voltages";

/// One combination, scored.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AeroTrial {
    pub options: AeroOptions,
    /// (claim, model value, residual) for each claim of the paper.
    pub residuals: Vec<(String, Option<f64>, f64)>,
    /// Σ residual²: the search objective.
    pub score: f64,
}

// ANCHOR: claims
/// The paper's aerodynamic claims, each counted once, with its residual
/// ([`residual`]); the payload follows from the lift and is not a separate claim, and the
/// sign-only targets ("negative at 7.8° for all voltages") are one claim.
pub fn claim_residuals(
    values: &[HeadlineValue],
    targets: &PaperTargets,
) -> Vec<(String, Option<f64>, f64)> {
    let mut out = vec![];
    let mut signs_ok = true;
    let mut any_sign = false;
    for v in values {
        let Some(t) = targets.get(v.quantity) else {
            continue;
        };
        if matches!(v.quantity, Quantity::Payload(..)) {
            continue;
        }
        if t.tolerance_kind == ToleranceKind::Sign {
            any_sign = true;
            signs_ok &= residual(v, t) == 0.0;
            continue;
        }
        out.push((v.quantity.key(), v.value, residual(v, t)));
    }
    if any_sign {
        out.push((
            SIGN_CLAIM.into(),
            Some(if signs_ok { 1.0 } else { 0.0 }),
            if signs_ok { 0.0 } else { 1.0 },
        ));
    }
    out
}
// ANCHOR_END: claims

// ANCHOR: aero_search
/// Every combination, in parallel, on the kinematics of the structural configuration `structure`.
pub fn search(ctx: &Context, structure: &str) -> Result<Vec<AeroTrial>> {
    let aero = ctx.inputs.wing.aero()?;
    let variant = ctx.variant(structure)?;
    let tips = ctx.tips(variant)?;
    let s = aero.search;
    let op = piezowing_model::aero::flight::Operating {
        theta_a_sweep: aero.operating.theta_a_sweep.coarse(s.sweep_coarsening),
        speed_sweep: aero.operating.speed_sweep.coarse(s.sweep_coarsening),
        ..aero.operating
    };
    let weight = ctx.inputs.wing.pair_weight_g();
    AeroOptions::space()
        .par_iter()
        .map(|o| {
            let wa = WingAerodynamics {
                sampling: s.sampling,
                phase_points: s.phase_points,
                ..ctx.wing_aerodynamics(variant, *o)?
            };
            let h = headline(
                &flight_sweeps(&wa, &op, &tips, ThetaSweeps::HighestVoltage)?,
                weight,
            )?;
            let values = aero_values(&h, "", op.flight_speed_m_s, op.theta_a_check_rad);
            let residuals = claim_residuals(&values, &ctx.inputs.targets);
            Ok(AeroTrial {
                options: *o,
                score: residuals.iter().map(|r| r.2 * r.2).sum(),
                residuals,
            })
        })
        .collect()
}
// ANCHOR_END: aero_search

/// The best trial (lowest score; the first of equal scores).
pub fn best(trials: &[AeroTrial]) -> Option<&AeroTrial> {
    trials.iter().min_by(|a, b| a.score.total_cmp(&b.score))
}
