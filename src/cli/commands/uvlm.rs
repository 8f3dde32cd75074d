//! `piezowing uvlm`: the vortex-lattice wing pair (issue 30) of the file's wing and flight,
//! at rest, in rigid flapping or bending in a configuration's single mode, with its verdict
//! ([`piezowing_core::api::uvlm`]).

use piezowing_core::api::uvlm::{uvlm, UvlmAnswer, UvlmMotion, UvlmRequest, UvlmRow};
use piezowing_replication::model::aero::uvlm::UvlmSettings;
use piezowing_replication::model::error::Result;

use super::answer::{answer as print_answer, validity_lines};
use super::request::{configuration, inputs};
use crate::{ConfigArgs, InputArgs, UvlmArgs};

pub fn run(json: bool, input: &InputArgs, config: &ConfigArgs, a: &UvlmArgs) -> Result<()> {
    let request = UvlmRequest {
        inputs: inputs(
            input,
            &[
                ("--speed", a.speed),
                ("--theta-a-deg", a.theta_a_deg),
                ("--voltage", a.voltage),
            ],
        ),
        configuration: configuration(config, None),
        motion: match (a.bending, a.flap_amplitude_deg) {
            (true, _) => UvlmMotion::Bending,
            (false, 0.0) => UvlmMotion::Rest,
            (false, amplitude_deg) => UvlmMotion::Rigid {
                amplitude_deg,
                frequency_hz: a.frequency_hz,
            },
        },
        settings: UvlmSettings {
            chordwise: a.chordwise,
            spanwise: a.spanwise,
            steps_per_cycle: a.steps_per_cycle,
            cycles: a.cycles,
            wake_cycles: a.cycles as f64,
            ..UvlmSettings::default()
        },
    };
    let out = uvlm(&request)?;
    print_answer("uvlm", json, &out, None, || text(&out))
}

fn motion(a: &UvlmRow, s: &UvlmSettings) -> String {
    let f = a.frequency_hz.unwrap_or(0.0);
    match a.motion {
        "rest" => "at rest (steady lattice)".to_string(),
        "bending" => format!(
            "bending in `{}`'s single mode at {} V, tip {:.3} mm, at {f:.4} Hz, averaged over \
             cycle {} of {}; air's damping ratio {:.4}",
            a.configuration.as_deref().unwrap_or("?"),
            a.voltage_v.unwrap_or(f64::NAN),
            a.tip_amplitude_m.unwrap_or(f64::NAN) * 1e3,
            s.cycles,
            s.cycles,
            a.air_damping_ratio.unwrap_or(f64::NAN)
        ),
        _ => format!(
            "rigid flapping ±{} deg at {f} Hz, averaged over cycle {} of {}",
            a.flap_amplitude_deg, s.cycles, s.cycles
        ),
    }
}

fn text(answer: &UvlmAnswer) -> String {
    let s = &answer.settings;
    answer
        .results
        .iter()
        .map(|a| {
            format!(
                "vortex-lattice pair, {} x {} panels a wing, {} steps a cycle; {}; U = {} m/s, \
                 theta_a = {:.3} deg (inviscid)\n  lift {:.4} g ({:.4e} N), thrust {:.4e} N, \
                 one wing's power {:.4e} W, peak LESP {:.3}: {}\n{}",
                s.spanwise,
                s.chordwise,
                s.steps_per_cycle,
                motion(a, s),
                a.speed_m_s,
                a.theta_a_deg,
                a.lift_g,
                a.lift_n,
                a.thrust_n,
                a.wing_mean_power_w,
                a.peak_lesp,
                if a.validity.ok {
                    "holds"
                } else {
                    "outside its assumptions"
                },
                validity_lines(&a.validity)
            )
        })
        .collect::<Vec<_>>()
        .join("\n")
}
