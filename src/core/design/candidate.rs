//! One candidate design: its parameters, the wing they make, and the cheap screening of the
//! search — the single-mode model's multiple-scales answer at the drive, with every
//! constraint as a margin (≥ 0 when met) — so that a grid and a local search can afford
//! thousands of them. The time-integrated answer of the configuration is [`super::evaluate`]'s.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use piezowing_model::choice::Choice;
use piezowing_model::error::{Error, Result};
use piezowing_model::numerics::periodic::IntegrationSettings;
use piezowing_model::structure::beam::Beam;
use piezowing_model::structure::mms::{self, ResponseEquation};
use piezowing_model::structure::model::{DriveFrequency, StructuralModel};
use piezowing_model::structure::options::StructuralOptions;
use piezowing_model::validity::{TIP_OVER_LENGTH_LIMIT, TIP_SLOPE_LIMIT};

use super::bounds::{check_field_reachable, drive_field_v_m, DesignBounds, MassBudget, Variable};
use crate::inputs::case::{Case, DampingSpec};

/// The parameters of a design (SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignParams {
    pub patch_length_m: f64,
    pub piezo_thickness_m: f64,
    pub substrate_thickness_m: f64,
    pub wing_length_m: f64,
    pub width_m: f64,
    pub voltage_v: f64,
}

impl DesignParams {
    /// The parameters by [`Variable::ALL`].
    pub fn to_vec(&self) -> Vec<f64> {
        Variable::ALL.iter().map(|v| self.get(*v)).collect()
    }

    /// From values by [`Variable::ALL`].
    pub fn from_slice(x: &[f64]) -> Self {
        let at = |v: Variable| x[v.index()];
        Self {
            patch_length_m: at(Variable::PatchLength),
            piezo_thickness_m: at(Variable::PiezoThickness),
            substrate_thickness_m: at(Variable::SubstrateThickness),
            wing_length_m: at(Variable::WingLength),
            width_m: at(Variable::Width),
            voltage_v: at(Variable::Voltage),
        }
    }

    /// The value of one parameter.
    pub fn get(&self, v: Variable) -> f64 {
        match v {
            Variable::PatchLength => self.patch_length_m,
            Variable::PiezoThickness => self.piezo_thickness_m,
            Variable::SubstrateThickness => self.substrate_thickness_m,
            Variable::WingLength => self.wing_length_m,
            Variable::Width => self.width_m,
            Variable::Voltage => self.voltage_v,
        }
    }

    /// The case's own wing at `voltage_v` (V).
    pub fn of_beam(beam: &Beam, voltage_v: f64) -> Self {
        Self {
            patch_length_m: beam.piezo.layer.length_m,
            piezo_thickness_m: beam.piezo.layer.thickness_m,
            substrate_thickness_m: beam.substrate.thickness_m,
            wing_length_m: beam.substrate.length_m,
            width_m: beam.substrate.width_m,
            voltage_v,
        }
    }

    /// The drive field E = V / t_p across the PZT (V/m).
    pub fn drive_field_v_m(&self) -> f64 {
        drive_field_v_m(self.voltage_v, self.piezo_thickness_m)
    }

    /// Whether every parameter lies within its bound.
    pub fn within(&self, bounds: &DesignBounds) -> bool {
        Variable::ALL.iter().all(|v| {
            let b = bounds.bound(*v);
            let x = self.get(*v);
            x >= b.min && x <= b.max
        })
    }

    /// Each parameter clamped into its bound.
    pub fn clamped(&self, bounds: &DesignBounds) -> Self {
        let x: Vec<f64> = Variable::ALL
            .iter()
            .map(|v| {
                let b = bounds.bound(*v);
                self.get(*v).clamp(b.min, b.max)
            })
            .collect();
        Self::from_slice(&x)
    }
}

/// The mass of one wing with its actuator, ρ_s l b t_s + ρ_p l_p b_p t_p (kg).
pub fn wing_mass_kg(beam: &Beam) -> f64 {
    beam.substrate.mass_kg() + beam.piezo.layer.mass_kg()
}

/// The wing of the case with the design's geometry: the substrate's span, chord and
/// thickness, the patch's length and thickness, the PZT as wide as the wing (as in the
/// paper), and everything else (materials, the patch's start, the actuation) the case's.
pub fn design_beam(base: &Beam, p: &DesignParams) -> Beam {
    let mut beam = *base;
    beam.substrate.length_m = p.wing_length_m;
    beam.substrate.width_m = p.width_m;
    beam.substrate.thickness_m = p.substrate_thickness_m;
    beam.piezo.layer.length_m = p.patch_length_m;
    beam.piezo.layer.thickness_m = p.piezo_thickness_m;
    beam.piezo.layer.width_m = p.width_m;
    beam
}

/// The fixed part of a design problem: the case's materials, configuration, damping and
/// drive, the target and the limits.
#[derive(Debug, Clone)]
pub struct Problem {
    pub base: Beam,
    pub configuration: String,
    pub options: StructuralOptions,
    pub damping_ratio: f64,
    pub drive_hz: f64,
    pub integration: IntegrationSettings,
    pub target_angle_deg: f64,
    pub peak_tolerance: f64,
    pub field_limit_v_m: f64,
    pub mass_budget_kg: f64,
    pub bounds: DesignBounds,
}

impl Problem {
    /// The problem of `case` under the design file: the configuration must state its
    /// damping (a calibrated damping belongs to the paper's wing, not to a new one) and the
    /// drive must be given in Hz.
    pub fn new(case: &Case, bounds: &DesignBounds) -> Result<Self> {
        let spec = case.variant(&bounds.configuration).map_err(|e| {
            e.context(format!(
                "{}: configuration = {:?}",
                bounds.file, bounds.configuration
            ))
        })?;
        let DampingSpec::Fixed { ratio } = &spec.damping else {
            return Err(Error::InvalidParameter {
                file: bounds.file.clone(),
                key: "configuration".into(),
                value: bounds.configuration.clone(),
                rule: format!(
                    "the design needs a configuration with a stated damping; `{}` of {} calibrates its damping to the paper's wing",
                    bounds.configuration, case.file
                ),
            });
        };
        let DriveFrequency::Hz(drive_hz) = case.drive.frequency else {
            return Err(Error::InvalidParameter {
                file: case.file.clone(),
                key: "drive.frequency".into(),
                value: "(a ratio)".into(),
                rule: "the design needs a drive frequency in Hz".into(),
            });
        };
        let mass_budget_kg = match &bounds.mass_budget {
            MassBudget::CaseWing { .. } => wing_mass_kg(&case.beam),
            MassBudget::Fixed { mass_kg, .. } => *mass_kg,
        };
        check_field_reachable(bounds)?;
        Ok(Self {
            base: case.beam,
            configuration: bounds.configuration.clone(),
            options: spec.options,
            damping_ratio: *ratio,
            drive_hz,
            integration: case.integration,
            target_angle_deg: bounds.target.flap_angle_deg,
            peak_tolerance: bounds.target.peak_tolerance,
            field_limit_v_m: bounds.field_limit.limit_v_m(),
            mass_budget_kg,
            bounds: bounds.clone(),
        })
    }

    /// The configuration's single-mode model of the design's wing, with the damping and the
    /// drive.
    pub fn model(&self, p: &DesignParams) -> Result<StructuralModel> {
        Ok(StructuralModel::build(
            &design_beam(&self.base, p),
            &self.options,
            DriveFrequency::Hz(self.drive_hz),
            self.integration,
        )?
        .with_damping(self.damping_ratio))
    }
}

/// The constraints of the search, each a margin that is ≥ 0 when met (scaled to be of order
/// one), with the name the report and `failed_checks` use.
pub const CONSTRAINTS: [&str; 7] = [
    "flap_angle_target",
    "peak_at_drive",
    "drive_field",
    "mass_budget",
    "tip_over_length",
    "tip_slope",
    "coexisting_stable_states",
];

/// The screening of one candidate by multiple scales.
#[derive(Debug, Clone, PartialEq)]
pub struct Screen {
    pub f1_hz: f64,
    /// The peak of the multiple-scales frequency response at the design voltage (Hz).
    pub peak_hz: f64,
    /// The largest stable multiple-scales tip amplitude at the drive (m).
    pub tip_m: f64,
    /// The configuration's reading of the flapping angle at that tip (deg).
    pub angle_deg: f64,
    pub mass_kg: f64,
    pub field_v_m: f64,
    /// By [`CONSTRAINTS`].
    pub margins: [f64; 7],
}

impl Screen {
    /// The total violation Σ max(0, −margin).
    pub fn violation(&self) -> f64 {
        self.margins.iter().map(|m| (-m).max(0.0)).sum()
    }
}

/// The peak of the frequency response of Eq. (13, derived form) at voltage V: the largest
/// amplitude a_pk = |k4| V / (μ ω) (where c2 a − c3 a³ = 0) lies on the backbone
/// Ω = ω + κ a_pk²/ω (rad/s).
pub fn mms_peak_rad_s(model: &StructuralModel, voltage_v: f64) -> f64 {
    let c = &model.coefficients;
    let a_pk = c.k4.abs() * voltage_v / (model.mu_per_s() * c.omega_rad_s);
    mms::backbone_rad_s(c, a_pk, model.options.mms_equation)
}

/// Whether several steady states coexist at the drive, as a margin: −D / (4(1+s²)² + 27p²)
/// with D = 4sp(9 + s²) − 4(1+s²)² − 27p² the discriminant (over p²) of the cubic of
/// Eq. (13) in y = a²/a_pk², G = p²y³ − 2spy² + (1+s²)y − 1, where s = c2/c1 (detuning over
/// damping) and p = c3 a_pk²/c1 (nonlinear shift over damping). Three real roots — a jump
/// region — iff D > 0; the margin is ≥ 0 where the response is single-valued.
pub fn single_valued_margin(eq: &ResponseEquation) -> f64 {
    let a_pk2 = (eq.c4 / eq.c1).powi(2);
    let s = eq.c2 / eq.c1;
    let p = eq.c3 * a_pk2 / eq.c1;
    let one_s2 = 1.0 + s * s;
    let d = 4.0 * s * p * (9.0 + s * s) - 4.0 * one_s2 * one_s2 - 27.0 * p * p;
    -d / (4.0 * one_s2 * one_s2 + 27.0 * p * p)
}

/// Screen a candidate: its model's multiple-scales answer at the drive and its margins.
pub fn screen(problem: &Problem, p: &DesignParams) -> Result<Screen> {
    let model = problem.model(p)?;
    let v = p.voltage_v;
    let (eq, branches) = model.mms_at(v, model.drive_rad_s);
    let tip_m = mms::largest_stable(&branches)
        .map(|b| b.amplitude_m)
        .ok_or(Error::NoStableBranch {
            voltage_v: v,
            drive_hz: problem.drive_hz,
        })?;
    let angle_deg = model.flapping_angle_rad(tip_m).to_degrees();
    let peak_hz = mms_peak_rad_s(&model, v) / (2.0 * PI);
    let mass_kg = wing_mass_kg(&model.beam);
    let field_v_m = p.drive_field_v_m();
    let margins = [
        angle_deg / problem.target_angle_deg - 1.0,
        1.0 - (peak_hz / problem.drive_hz - 1.0).abs() / problem.peak_tolerance,
        1.0 - field_v_m / problem.field_limit_v_m,
        1.0 - mass_kg / problem.mass_budget_kg,
        1.0 - tip_m / model.length_m / TIP_OVER_LENGTH_LIMIT,
        1.0 - tip_m * model.max_abs_slope_per_m / TIP_SLOPE_LIMIT,
        single_valued_margin(&eq),
    ];
    if margins.iter().any(|m| !m.is_finite()) {
        return Err(Error::NonFinite {
            what: format!("the screening of design {p:?}"),
        });
    }
    Ok(Screen {
        f1_hz: model.coefficients.frequency_hz(),
        peak_hz,
        tip_m,
        angle_deg,
        mass_kg,
        field_v_m,
        margins,
    })
}

/// The name of a free parameter at a bound: `voltage_max`, `piezo_thickness_min`, ….
pub fn bound_name(v: Variable, at_max: bool) -> &'static str {
    BOUND_NAMES[v.index()][usize::from(at_max)]
}

/// By [`Variable::ALL`]: (at its minimum, at its maximum).
pub const BOUND_NAMES: [[&str; 2]; 6] = [
    ["patch_length_min", "patch_length_max"],
    ["piezo_thickness_min", "piezo_thickness_max"],
    ["substrate_thickness_min", "substrate_thickness_max"],
    ["wing_length_min", "wing_length_max"],
    ["width_min", "width_max"],
    ["voltage_min", "voltage_max"],
];
