//! `piezowing uvlm`: the vortex-lattice wing pair (issue 30) of the file's wing and flight,
//! at rest or in rigid flapping, with the verdict of the attached-flow check.

use serde::Serialize;

use piezowing_replication::api::load;
use piezowing_replication::model::aero::flight::grams_force;
use piezowing_replication::model::aero::uvlm::UvlmSettings;
use piezowing_replication::model::error::Result;
use piezowing_replication::model::validity::Validity;
use piezowing_replication::uvlm::{answer, drive_hz, pair_case};

use super::answer::{answer as print_answer, validity_lines};
use super::request::inputs;
use crate::{InputArgs, UvlmArgs};

/// The answer: the file and the mesh, and its one result (as every command's, in `results`).
#[derive(Debug, Serialize)]
struct UvlmAnswer {
    file: String,
    data: String,
    settings: UvlmSettings,
    results: [UvlmResultRow; 1],
}

/// The case and the pair's cycle-averaged loads with their verdict.
#[derive(Debug, Serialize)]
struct UvlmResultRow {
    flap_amplitude_deg: f64,
    frequency_hz: f64,
    speed_m_s: f64,
    theta_a_deg: f64,
    lift_n: f64,
    lift_g: f64,
    thrust_n: f64,
    peak_lesp: f64,
    validity: Validity,
}

pub fn run(json: bool, input: &InputArgs, a: &UvlmArgs) -> Result<()> {
    let loaded = load(&inputs(
        input,
        &[("--speed", a.speed), ("--theta-a-deg", a.theta_a_deg)],
    ))?;
    let pair = pair_case(&loaded.case)?;
    let frequency_hz = match a.frequency_hz {
        Some(f) => f,
        None => drive_hz(&loaded.case)?,
    };
    let settings = UvlmSettings {
        chordwise: a.chordwise,
        spanwise: a.spanwise,
        steps_per_cycle: a.steps_per_cycle,
        cycles: a.cycles,
        wake_cycles: a.cycles as f64,
        ..UvlmSettings::default()
    };
    let amplitude = (a.flap_amplitude_deg != 0.0).then_some(a.flap_amplitude_deg);
    let r = answer(&pair, amplitude, frequency_hz, &settings)?;
    let out = UvlmAnswer {
        file: loaded.case.file.clone(),
        data: loaded.source.describe(),
        settings,
        results: [UvlmResultRow {
            flap_amplitude_deg: a.flap_amplitude_deg,
            frequency_hz,
            speed_m_s: pair.speed_m_s,
            theta_a_deg: pair.theta_a_rad.to_degrees(),
            lift_n: r.lift_n,
            lift_g: grams_force(r.lift_n),
            thrust_n: r.thrust_n,
            peak_lesp: r.peak_lesp,
            validity: r.validity,
        }],
    };
    print_answer("uvlm", json, &out, None, || text(&out))
}

fn text(answer: &UvlmAnswer) -> String {
    let s = &answer.settings;
    let a = &answer.results[0];
    let motion = if a.flap_amplitude_deg == 0.0 {
        "at rest (steady lattice)".to_string()
    } else {
        format!(
            "rigid flapping ±{} deg at {} Hz, averaged over cycle {} of {}",
            a.flap_amplitude_deg, a.frequency_hz, s.cycles, s.cycles
        )
    };
    format!(
        "vortex-lattice pair, {} x {} panels a wing, {} steps a cycle; {motion}; U = {} m/s, \
         theta_a = {:.3} deg (inviscid)\n  lift {:.4} g ({:.4e} N), thrust {:.4e} N, peak LESP \
         {:.3}: {}\n{}",
        s.spanwise,
        s.chordwise,
        s.steps_per_cycle,
        a.speed_m_s,
        a.theta_a_deg,
        a.lift_g,
        a.lift_n,
        a.thrust_n,
        a.peak_lesp,
        if a.validity.ok {
            "holds"
        } else {
            "outside its assumptions"
        },
        validity_lines(&a.validity)
    )
}
