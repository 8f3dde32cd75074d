//! The vortex-lattice wing pair (issue 30) on the file's wing and flight: the pair without
//! flapping; rigid flapping β = β₀ sin ωt about the root chord line at the drive frequency
//! (the comparison with Ptera Software, which flaps rigid wings); each wing bending in its
//! configuration's single mode at that configuration's tip (the motion the paper's
//! structure gives); the air's damping of that bending from the lattice's work on the wing;
//! and the tip with that damping in the structure. Every answer carries the verdict of the
//! lattice's attached-flow and periodicity checks
//! ([`piezowing_model::validity::UVLM_LEADING_EDGE_SUCTION`]), and the bending ones the
//! structural verdict of the tip that drives them.

use std::cell::RefCell;

use piezowing_model::aero::flight::grams_force;
use piezowing_model::aero::uvlm::{
    moving_pair, rigid_pair, steady_pair, Bending, ChainCycle, Kinematics, ModalCycle, PairCase,
    UvlmResult, UvlmSettings,
};
use piezowing_model::aero::wing::equivalent_damping_ratio;
use piezowing_model::error::{Error, Result};
use piezowing_model::motion::HarmonicCoordinate;
use piezowing_model::numerics::roots::brent;
use piezowing_model::structure::model::{DriveFrequency, StructuralModel};
use piezowing_model::structure::multimode::basis::modal_basis;
use piezowing_model::structure::multimode::model::MultiModeModel;
use piezowing_model::structure::verdict::{structural_verdict, StructuralPoint};
use piezowing_model::validity::{Validity, EXACT_DISCRETISATION};
use rayon::prelude::*;

use crate::context::{Context, CONFIGURATIONS};
use crate::headline::{HeadlineValue, ValueKind};
use crate::inputs::case::Case;
use crate::inputs::targets::PaperTargets;
use crate::quantities::{Quantity, UvlmQuantity as U, Volts};

/// The rigid cases: the paper's flapping angle at each voltage (Section 4, a comparison
/// target, read from the targets file) flown as rigid flapping, and the rows named after it.
const RIGID_CASES: [(i64, U, U); 2] = [
    (90, U::Rigid31Lift, U::Rigid31Thrust),
    (120, U::Rigid34Lift, U::Rigid34Thrust),
];

/// Cycles from the impulsive start of every row: with two (the speed case) the
/// periodicity check compares the last cycle with the first, which holds the start's
/// transient, and always fails; with three it compares the second and the third, whose means
/// differ by about a thousandth at the paper's case.
const ROW_CYCLES: usize = 3;

/// Relative tolerance of the coupled tip's fixed point: a tenth of the lattice's own
/// convergence in panels and steps (about 1%, `tests/uvlm.rs`).
const COUPLED_TOLERANCE: f64 = 1e-3;
/// Iterations of the coupled tip's root finder before it is called a failure.
const COUPLED_ITERATIONS: usize = 30;

/// The pair of the file: two wings of its substrate's length and width, root to root, in its
/// flight (speed, θa) and air.
pub fn pair_case(case: &Case) -> Result<PairCase> {
    let aero = case.aero()?;
    let c = PairCase {
        chord_m: case.beam.substrate.width_m,
        length_m: case.length_m(),
        root_gap_m: 0.0,
        speed_m_s: aero.operating.flight_speed_m_s,
        theta_a_rad: aero.operating.theta_a_rad,
        density_kg_m3: aero.constants.air_density_kg_m3,
    };
    c.validate()?;
    Ok(c)
}

/// The file's drive frequency (Hz), the flapping frequency of the rigid cases.
pub fn drive_hz(case: &Case) -> Result<f64> {
    match case.drive.frequency {
        DriveFrequency::Hz(f) => Ok(f),
        DriveFrequency::RatioToFirstNatural(_) => Err(Error::invalid(
            "drive.frequency",
            "a ratio to the first natural frequency",
            "the vortex lattice flaps at a frequency in Hz",
        )),
    }
}

/// One answer of the vortex lattice: the pair at rest (`amplitude_deg` = None) or flapping
/// rigidly at `amplitude_deg` and `frequency_hz`.
pub fn answer(
    pair: &PairCase,
    amplitude_deg: Option<f64>,
    frequency_hz: f64,
    settings: &UvlmSettings,
) -> Result<UvlmResult> {
    match amplitude_deg {
        None => steady_pair(pair, settings),
        Some(a) => rigid_pair(
            pair,
            &Kinematics::Flapping {
                amplitude_rad: a.to_radians(),
                frequency_hz,
            },
            settings,
        ),
    }
    .map_err(|e| e.context("the vortex-lattice pair"))
}

/// The paper's flapping angle at `volts` (deg), the amplitude of a rigid case.
fn quoted_flap_angle_deg(targets: &PaperTargets, volts: i64) -> Result<f64> {
    let q = Quantity::FlapAngle(Volts(volts));
    targets.get(q).map(|t| t.value).ok_or_else(|| {
        Error::invalid(
            format!("targets.{}", q.key()),
            "absent",
            "the vortex lattice's rigid case flies the paper's flapping angle",
        )
    })
}

/// The pair with each wing bending in `model`'s single mode φ (φ(l) = 1) at tip amplitude
/// `tip_m` (m), q = a cos ωt at the drive.
pub fn bending_answer(
    pair: &PairCase,
    model: &StructuralModel,
    tip_m: f64,
    settings: &UvlmSettings,
) -> Result<UvlmResult> {
    let motion = Bending {
        shape: &model.mode,
        coordinate: HarmonicCoordinate {
            amplitude: tip_m,
            omega_rad_s: model.drive_rad_s,
        },
    };
    moving_pair(pair, &motion, settings).map_err(|e| {
        e.context(format!(
            "the vortex-lattice pair bending at a {:.2} mm tip",
            tip_m * 1e3
        ))
    })
}

/// The air's equivalent damping ratio of `model`'s single mode from the lattice's work on
/// the bending wing: one wing's mean input power over M ω_n ω² a².
pub fn lattice_air_ratio(model: &StructuralModel, answer: &UvlmResult, tip_m: f64) -> Result<f64> {
    equivalent_damping_ratio(
        answer.wing_mean_power_w,
        model.coefficients.modal_mass_kg,
        model.coefficients.omega_rad_s,
        model.drive_rad_s,
        tip_m,
    )
}

/// The bending pair of one configuration at one voltage.
#[derive(Debug, Clone, PartialEq)]
pub struct FlexiblePair {
    pub tip_m: f64,
    /// None where the single mode at that tip cannot be placed: its slope a·max|φ′| reaches
    /// 1, the wing would fold (the structural verdict's `tip_slope` says so).
    pub answer: Option<UvlmResult>,
    /// The lattice's and the structure's verdicts at the structural tip (the structure's
    /// alone where there is no answer).
    pub validity: Validity,
    /// The air's equivalent damping ratio at the structural tip (1).
    pub air_ratio: Option<f64>,
}

/// The tip with the lattice's air damping in the structure, and its verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct CoupledTip {
    /// The fixed point a = A(ζ_s + ζ_air(a)) (m).
    pub tip_m: f64,
    pub validity: Validity,
}

/// Configuration `name`'s structure and the pair of the file.
fn configuration<'c>(
    ctx: &'c Context,
    name: &str,
) -> Result<(PairCase, &'c crate::resolve::ResolvedVariant)> {
    let case = &ctx.inputs.wing;
    let structure = ctx.variant(&case.aero()?.variant(name, &case.file)?.structure)?;
    Ok((pair_case(case)?, structure))
}

/// The lattice's and the structure's verdicts of a bending answer at `tip_m` (m).
fn bending_verdict(
    model: &StructuralModel,
    voltage_v: f64,
    tip_m: f64,
    answer: &UvlmResult,
) -> Validity {
    let structural =
        structural_verdict(model, voltage_v, StructuralPoint::Single { tip_m }, vec![]);
    Validity::inherit(&[&structural, &answer.validity], vec![])
}

/// Configuration `name` at `voltage_v` (V): its single-mode tip drives the bending pair.
pub fn flexible_pair(
    ctx: &Context,
    name: &str,
    voltage_v: f64,
    settings: &UvlmSettings,
) -> Result<FlexiblePair> {
    let (pair, structure) = configuration(ctx, name)?;
    let model = &structure.model;
    let tip = structure.amplitude(voltage_v)?;
    if tip.abs() * model.max_abs_slope_per_m >= 1.0 {
        let structural = structural_verdict(
            model,
            voltage_v,
            StructuralPoint::Single { tip_m: tip },
            vec![],
        );
        return Ok(FlexiblePair {
            tip_m: tip,
            answer: None,
            validity: structural,
            air_ratio: None,
        });
    }
    let answer = bending_answer(&pair, model, tip, settings)?;
    Ok(FlexiblePair {
        tip_m: tip,
        validity: bending_verdict(model, voltage_v, tip, &answer),
        air_ratio: Some(lattice_air_ratio(model, &answer, tip)?),
        answer: Some(answer),
    })
}

/// The tip of configuration `name` at `voltage_v` (V) with the lattice's air damping added
/// to the structural ratio: the root of A(ζ_s + ζ_air(a)) − a (Brent) between the tip with
/// the air's ratio at the structural tip (`flexible`) and the structural tip.
pub fn coupled_tip(
    ctx: &Context,
    name: &str,
    voltage_v: f64,
    flexible: &FlexiblePair,
    air_ratio: f64,
    settings: &UvlmSettings,
) -> Result<CoupledTip> {
    let (pair, structure) = configuration(ctx, name)?;
    let model = &structure.model;
    let tried: RefCell<Vec<(f64, UvlmResult)>> = RefCell::new(vec![]);
    let failure = RefCell::new(None);
    let residual = |a: f64| -> f64 {
        let next = bending_answer(&pair, model, a, settings).and_then(|r| {
            let z = lattice_air_ratio(model, &r, a)?;
            tried.borrow_mut().push((a, r));
            model
                .with_damping(model.damping_ratio + z)
                .amplitude(voltage_v)
        });
        match next {
            Ok(next) => next - a,
            Err(e) => {
                failure.borrow_mut().get_or_insert(e);
                f64::NAN
            }
        }
    };
    let low = model
        .with_damping(model.damping_ratio + air_ratio)
        .amplitude(voltage_v)?;
    let root = brent(
        "the tip with the lattice's air damping",
        residual,
        low,
        flexible.tip_m,
        COUPLED_TOLERANCE * flexible.tip_m,
        COUPLED_ITERATIONS,
    );
    if let Some(e) = failure.into_inner() {
        return Err(e.context(format!(
            "the tip with the lattice's air damping at {voltage_v} V"
        )));
    }
    let tip_m = root?;
    let answer = match tried.into_inner().into_iter().find(|(a, _)| *a == tip_m) {
        Some((_, r)) => r,
        None => bending_answer(&pair, model, tip_m, settings)?,
    };
    Ok(CoupledTip {
        tip_m,
        validity: bending_verdict(model, voltage_v, tip_m, &answer),
    })
}

/// The pair with each wing moving as configuration `name`'s exact wing does over its steady
/// cycle at `voltage_v` (V) at the drive, with the lattice's verdict and the exact wing's
/// (its chord angle and its convergence in links).
pub fn exact_pair(
    ctx: &Context,
    name: &str,
    voltage_v: f64,
    settings: &UvlmSettings,
) -> Result<(UvlmResult, Validity)> {
    let (pair, structure) = configuration(ctx, name)?;
    let index = ctx
        .comparison_voltages()
        .iter()
        .position(|&v| v == voltage_v)
        .ok_or_else(|| {
            Error::invalid(
                "voltage",
                voltage_v.to_string(),
                "must be one of the comparison voltages (the exact wing is solved there)",
            )
        })?;
    let response = &ctx.exact_at_drive(name)?[index];
    let motion = ChainCycle::of(ctx.exact_wing(name)?, response)?;
    let answer = moving_pair(&pair, &motion, settings).map_err(|e| {
        e.context(format!(
            "the vortex-lattice pair moving as the exact wing at {voltage_v} V"
        ))
    })?;
    let own = EXACT_DISCRETISATION.check(ctx.exact_convergence(name)?.relative_error());
    let chord_angle_rad = response.chord_angle_rad.max_abs();
    let structural = structural_verdict(
        &structure.model,
        voltage_v,
        StructuralPoint::Exact { chord_angle_rad },
        vec![own],
    );
    let validity = Validity::inherit(&[&structural, &answer.validity], vec![]);
    Ok((answer, validity))
}

/// The pair with each wing moving as configuration `name`'s N-mode model does over its
/// steady cycle at `voltage_v` (V) at the drive (N the modal convergence's at that voltage),
/// with the lattice's verdict and the N-mode model's (the cubic truncation's limits at its
/// tip and its convergence in N).
pub fn modes_pair(
    ctx: &Context,
    name: &str,
    voltage_v: f64,
    settings: &UvlmSettings,
) -> Result<(UvlmResult, Validity)> {
    let (pair, structure) = configuration(ctx, name)?;
    let model = &structure.model;
    let convergence = ctx
        .modal_convergence(name)?
        .iter()
        .find(|c| c.voltage_v == voltage_v)
        .ok_or_else(|| {
            Error::invalid(
                "voltage",
                voltage_v.to_string(),
                "must be one of the file's voltages (the N-mode model is converged there)",
            )
        })?;
    let n = convergence.mode_count();
    let mm = MultiModeModel::with_basis(model, n, convergence.basis)?;
    let basis = modal_basis(&model.sections, convergence.basis, n)?;
    for f in &basis {
        // The coordinates are tip deflections (v(l) = Σ qₙ): each function is 1 at the tip.
        let tip = f.at(model.length_m).phi;
        if (tip - 1.0).abs() > 1e-9 {
            return Err(Error::NoSolution {
                what: format!(
                    "the N-mode basis for the lattice: a function is {tip} at the tip, not 1"
                ),
            });
        }
    }
    let response = mm.steady_state(voltage_v, model.drive_hz())?;
    let motion = ModalCycle {
        basis: &basis,
        samples: ModalCycle::samples_of(&response),
    };
    let answer = moving_pair(&pair, &motion, settings).map_err(|e| {
        e.context(format!(
            "the vortex-lattice pair moving as the {n}-mode wing at {voltage_v} V"
        ))
    })?;
    let tip_m = response.tip_first_harmonic_m;
    let structural = structural_verdict(
        model,
        voltage_v,
        StructuralPoint::Modes { tip_m },
        vec![convergence.check.clone()],
    );
    let validity = Validity::inherit(&[&structural, &answer.validity], vec![]);
    Ok((answer, validity))
}

/// The `uvlm_*` rows of `data/beyond.csv`: the steady lift and the rigid cases (the pair's
/// geometry and flight are the file's, shared by both configurations), and for each
/// configuration the bending pair at each comparison voltage, at the mesh (24 × 8
/// panels a wing, 120 steps a cycle, a two-cycle wake) over [`ROW_CYCLES`] cycles.
pub fn uvlm_rows(ctx: &Context) -> Result<Vec<HeadlineValue>> {
    let case = &ctx.inputs.wing;
    let pair = pair_case(case)?;
    let f = drive_hz(case)?;
    let s = UvlmSettings {
        cycles: ROW_CYCLES,
        ..UvlmSettings::default()
    };
    let mut amplitudes = vec![None];
    for (volts, _, _) in RIGID_CASES {
        amplitudes.push(Some(quoted_flap_angle_deg(&ctx.inputs.targets, volts)?));
    }
    let answers = amplitudes
        .par_iter()
        .map(|&a| answer(&pair, a, f, &s))
        .collect::<Result<Vec<_>>>()?;
    let mut values = vec![(
        Quantity::Uvlm(U::SteadyLift),
        grams_force(answers[0].lift_n),
        0,
    )];
    for (k, (_, lift, thrust)) in RIGID_CASES.iter().enumerate() {
        let r = &answers[k + 1];
        values.push((Quantity::Uvlm(*lift), grams_force(r.lift_n), k + 1));
        values.push((Quantity::Uvlm(*thrust), r.thrust_n, k + 1));
    }
    let row = |quantity, config: &str, value, validity: &Validity| HeadlineValue {
        quantity,
        config: config.to_string(),
        value,
        kind: ValueKind::Beyond,
        validity: Some(validity.clone()),
    };
    let mut rows: Vec<HeadlineValue> = CONFIGURATIONS
        .iter()
        .flat_map(|config| {
            values
                .iter()
                .map(|&(q, v, i)| row(q, config, Some(v), &answers[i].validity))
                .collect::<Vec<_>>()
        })
        .collect();
    let points: Vec<(&str, f64)> = CONFIGURATIONS
        .iter()
        .flat_map(|c| ctx.comparison_voltages().into_iter().map(move |v| (*c, v)))
        .collect();
    let flexible = points
        .par_iter()
        .map(|&(name, v)| {
            flexible_pair(ctx, name, v, &s).map_err(|e| {
                e.context(format!(
                    "the bending vortex-lattice pair of `{name}` at {v} V"
                ))
            })
        })
        .collect::<Result<Vec<_>>>()?;
    for (&(name, v), p) in points.iter().zip(&flexible) {
        let volts = Volts::of(v);
        let lift = p.answer.as_ref().map(|a| grams_force(a.lift_n));
        rows.push(row(
            Quantity::UvlmFlexibleLift(volts),
            name,
            lift,
            &p.validity,
        ));
        let thrust = p.answer.as_ref().map(|a| a.thrust_n);
        rows.push(row(
            Quantity::UvlmFlexibleThrust(volts),
            name,
            thrust,
            &p.validity,
        ));
        rows.push(row(
            Quantity::UvlmAirDamping(volts),
            name,
            p.air_ratio,
            &p.validity,
        ));
    }
    // The coupled tip (a root found on several lattice solutions) at the lowest voltage whose
    // tip the paper quotes (90 V, the calibration's): what it gives with the air in the
    // damping.
    let targets = &ctx.inputs.targets;
    let first = ctx
        .comparison_voltages()
        .into_iter()
        .find(|&v| targets.get(Quantity::TipAmplitude(Volts::of(v))).is_some());
    let coupled = points
        .iter()
        .zip(&flexible)
        .filter(|((_, v), _)| Some(*v) == first)
        .filter_map(|((name, v), p)| p.air_ratio.map(|z| (*name, *v, p, z)))
        .collect::<Vec<_>>()
        .par_iter()
        .map(|&(name, v, p, z)| Ok((name, v, coupled_tip(ctx, name, v, p, z, &s)?)))
        .collect::<Result<Vec<_>>>()?;
    for (name, v, c) in coupled {
        let tip = Some(c.tip_m * 1e3);
        rows.push(row(
            Quantity::UvlmTipCoupled(Volts::of(v)),
            name,
            tip,
            &c.validity,
        ));
    }
    rows.extend(form_rows(ctx, &points, &s)?);
    Ok(rows)
}

/// The lattice driven by the N-mode model's and the exact wing's own cycles, at the voltages
/// among `points` whose tip the paper quotes: the `uvlm_modes_*` and `uvlm_exact_*` rows.
fn form_rows(
    ctx: &Context,
    points: &[(&str, f64)],
    s: &UvlmSettings,
) -> Result<Vec<HeadlineValue>> {
    let targets = &ctx.inputs.targets;
    let quoted: Vec<(&str, f64)> = points
        .iter()
        .copied()
        .filter(|(_, v)| targets.get(Quantity::TipAmplitude(Volts::of(*v))).is_some())
        .collect();
    type Form = fn(&Context, &str, f64, &UvlmSettings) -> Result<(UvlmResult, Validity)>;
    type Row = fn(Volts) -> Quantity;
    let forms: [(Form, Row, Row); 2] = [
        (
            modes_pair,
            Quantity::UvlmModesLift,
            Quantity::UvlmModesThrust,
        ),
        (
            exact_pair,
            Quantity::UvlmExactLift,
            Quantity::UvlmExactThrust,
        ),
    ];
    let mut rows = vec![];
    for (form, lift, thrust) in forms {
        let answers = quoted
            .par_iter()
            .map(|&(name, v)| form(ctx, name, v, s))
            .collect::<Result<Vec<_>>>()?;
        for (&(name, v), (answer, validity)) in quoted.iter().zip(&answers) {
            let volts = Volts::of(v);
            for (quantity, value) in [
                (lift(volts), grams_force(answer.lift_n)),
                (thrust(volts), answer.thrust_n),
            ] {
                rows.push(HeadlineValue {
                    quantity,
                    config: name.to_string(),
                    value: Some(value),
                    kind: ValueKind::Beyond,
                    validity: Some(validity.clone()),
                });
            }
        }
    }
    Ok(rows)
}
