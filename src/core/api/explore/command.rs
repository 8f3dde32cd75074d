//! The `piezowing` command lines that reproduce the explorer's numbers natively. Each value
//! is printed as the shortest decimal that reads back as the same double (Rust's `Display`
//! of `f64`), so the command computes from exactly the explorer's inputs; a value left at the
//! configuration's own is not printed, so the command reads it from the same file.

use serde::Serialize;

use super::request::Settled;

/// The commands behind the explorer's panels.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Commands {
    /// Tip amplitude, flapping angles and their checks: `piezowing structure … --voltage V`.
    pub structure: String,
    /// Lift, thrust and payload: `piezowing aero … --voltage V …`.
    pub aero: String,
    /// The frequency response drawn: `piezowing frequency-response … --from … --to …`.
    pub frequency_response: String,
}

/// The configuration, the changed file values and the damping (they follow the subcommand),
/// the way [`Settled::settling`] settles it.
fn global_options(s: &Settled) -> Vec<String> {
    let mut out = vec![format!("--variant {}", s.configuration.name)];
    out.extend(s.sets.iter().map(|set| format!("--set {set}")));
    if s.damping_changed {
        out.push(format!("--damping-ratio {}", s.damping_ratio));
    } else if !s.sets.is_empty() {
        out.push("--keep-damping".into());
    }
    out
}

/// The commands for a settled request and the frequency range drawn (Hz, `points`
/// frequencies).
pub fn commands(s: &Settled, from_hz: f64, to_hz: f64, points: usize) -> Commands {
    let global = global_options(s).join(" ");
    let voltage = format!("--voltage {}", s.voltage_v);
    let model = if s.form.is_single() {
        String::new()
    } else {
        format!(" --model {}", s.form.spelling())
    };
    let mut aero = vec![format!("piezowing aero {global} {voltage}{model}")];
    if let Some(a) = &s.aero_variant {
        aero.push(format!("--aero-variant {a}"));
    }
    if s.speed_changed {
        aero.push(format!("--speed {}", s.flight_speed_m_s));
    }
    if s.theta_a_changed {
        // `--theta-a-deg=-3`: the subcommand takes a negative value only in the `=` form.
        aero.push(if s.theta_a_deg.is_sign_negative() {
            format!("--theta-a-deg={}", s.theta_a_deg)
        } else {
            format!("--theta-a-deg {}", s.theta_a_deg)
        });
    }
    Commands {
        structure: format!("piezowing structure {global} {voltage}{model}"),
        aero: aero.join(" "),
        frequency_response: format!(
            "piezowing frequency-response {global} --from {from_hz} --to {to_hz} --points {points} {voltage}"
        ),
    }
}
