//! The question `piezowing uvlm` asks: the vortex-lattice wing pair (issue 30) of the file's
//! wing and flight, at rest, in rigid flapping about the root chord, or bending in a
//! configuration's single mode at its tip at a voltage; its cycle-averaged loads with the
//! lattice's verdict (and, bending, the structure's and the air's damping ratio).

use serde::Serialize;

use piezowing_model::aero::flight::grams_force;
use piezowing_model::aero::uvlm::{UvlmResult, UvlmSettings};
use piezowing_model::error::{Error, Result};
use piezowing_model::structure::verdict::{structural_verdict, StructuralPoint};
use piezowing_model::validity::Validity;

use crate::api::{enforce, load, Configuration, Inputs, Provenance, Settled};
use crate::uvlm::{answer, bending_answer, drive_hz, lattice_air_ratio, pair_case};

/// How the pair moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum UvlmMotion {
    /// At rest: the steady lattice.
    Rest,
    /// β = β₀ sin ωt about the root chord line, β₀ in degrees; the frequency the file's drive
    /// unless given (Hz).
    Rigid {
        amplitude_deg: f64,
        frequency_hz: Option<f64>,
    },
    /// Each wing bending in the configuration's single mode at its tip, at each voltage of
    /// the file (or `--voltage`), at the drive.
    Bending,
}

/// The question.
#[derive(Debug, Clone, PartialEq)]
pub struct UvlmRequest {
    pub inputs: Inputs,
    /// The structural configuration of a bending wing.
    pub configuration: Configuration,
    pub motion: UvlmMotion,
    pub settings: UvlmSettings,
}

/// The answer: the file and the mesh, and its results (one, or one a voltage bending).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UvlmAnswer {
    #[serde(flatten)]
    pub provenance: Provenance,
    pub settings: UvlmSettings,
    pub results: Vec<UvlmRow>,
}

/// The case and the pair's cycle-averaged loads with their verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UvlmRow {
    /// `rest`, `rigid` or `bending`.
    pub motion: &'static str,
    /// Rigid flapping's amplitude (deg; 0 at rest and bending).
    pub flap_amplitude_deg: f64,
    /// The flapping frequency (Hz; none at rest).
    pub frequency_hz: Option<f64>,
    pub speed_m_s: f64,
    pub theta_a_deg: f64,
    /// Bending: the configuration, the voltage (V) and its tip (m).
    pub configuration: Option<String>,
    pub voltage_v: Option<f64>,
    pub tip_amplitude_m: Option<f64>,
    pub lift_n: f64,
    pub lift_g: f64,
    pub thrust_n: f64,
    pub peak_lesp: f64,
    /// The power one wing puts into the air (W).
    pub wing_mean_power_w: f64,
    /// Bending: the air's equivalent damping ratio of the single mode (1).
    pub air_damping_ratio: Option<f64>,
    pub validity: Validity,
}

/// A row of a lattice answer, its case's fields empty.
fn row(
    motion: &'static str,
    pair: &piezowing_model::aero::uvlm::PairCase,
    frequency_hz: Option<f64>,
    r: UvlmResult,
) -> UvlmRow {
    UvlmRow {
        motion,
        flap_amplitude_deg: 0.0,
        frequency_hz,
        speed_m_s: pair.speed_m_s,
        theta_a_deg: pair.theta_a_rad.to_degrees(),
        configuration: None,
        voltage_v: None,
        tip_amplitude_m: None,
        lift_n: r.lift_n,
        lift_g: grams_force(r.lift_n),
        thrust_n: r.thrust_n,
        peak_lesp: r.peak_lesp,
        wing_mean_power_w: r.wing_mean_power_w,
        air_damping_ratio: None,
        validity: r.validity,
    }
}

/// Each wing bending in `settled`'s single mode at its tip at each voltage (V).
fn bending_rows(
    pair: &piezowing_model::aero::uvlm::PairCase,
    settled: &Settled,
    voltages_v: &[f64],
    s: &UvlmSettings,
) -> Result<Vec<UvlmRow>> {
    let model = &settled.variant.model;
    let f = model.drive_rad_s / (2.0 * std::f64::consts::PI);
    voltages_v
        .iter()
        .map(|&v| {
            let tip = settled.variant.amplitude(v)?;
            let r = bending_answer(pair, model, tip, s)?;
            let structural =
                structural_verdict(model, v, StructuralPoint::Single { tip_m: tip }, vec![]);
            let validity = Validity::inherit(&[&structural, &r.validity], vec![]);
            let air = lattice_air_ratio(model, &r, tip)?;
            Ok(UvlmRow {
                configuration: Some(settled.variant.name.clone()),
                voltage_v: Some(v),
                tip_amplitude_m: Some(tip),
                air_damping_ratio: Some(air),
                validity,
                ..row("bending", pair, Some(f), r)
            })
        })
        .collect()
}

/// Answer the question.
pub fn uvlm(request: &UvlmRequest) -> Result<UvlmAnswer> {
    let loaded = load(&request.inputs)?;
    let pair = pair_case(&loaded.case)?;
    let s = request.settings;
    s.validate()?;
    let (results, settled) = match request.motion {
        UvlmMotion::Rest => (
            vec![row("rest", &pair, None, answer(&pair, None, 0.0, &s)?)],
            None,
        ),
        UvlmMotion::Rigid {
            amplitude_deg,
            frequency_hz,
        } => {
            if amplitude_deg == 0.0 {
                return Err(Error::invalid(
                    "--flap-amplitude-deg",
                    "0",
                    "must be non-zero for rigid flapping (leave it out for the pair at rest)",
                ));
            }
            let f = match frequency_hz {
                Some(f) => f,
                None => drive_hz(&loaded.case)?,
            };
            let r = answer(&pair, Some(amplitude_deg), f, &s)?;
            let out = UvlmRow {
                flap_amplitude_deg: amplitude_deg,
                ..row("rigid", &pair, Some(f), r)
            };
            (vec![out], None)
        }
        UvlmMotion::Bending => {
            let name = request.configuration.name().to_string();
            let settled = loaded.resolve(&request.configuration, &name)?;
            let rows = bending_rows(&pair, &settled, &loaded.case.drive.voltages_v, &s)?;
            (rows, Some(settled))
        }
    };
    for r in &results {
        enforce(
            request.configuration.strict,
            "the vortex-lattice pair",
            &r.validity,
        )?;
    }
    let provenance = match &settled {
        Some(s) => loaded.provenance(s),
        None => Provenance {
            file: loaded.case.file.clone(),
            data: loaded.source.describe(),
            warnings: loaded.case.warnings.clone(),
            notes: vec![],
        },
    };
    Ok(UvlmAnswer {
        provenance,
        settings: s,
        results,
    })
}
