//! The model's checks in words, for the opening page and the survival page (the stable
//! names stay in the data files), a failed one with its size against its limit.

use piezowing_model::validity::Check;

use super::format::{fmt_percent, fmt_sig};
use piezowing_core::headline::HeadlineValue;

/// A check in words, for the opening page (the stable names stay in the data files).
pub fn plain_check(name: &str) -> &'static str {
    match name {
        "mms_detuning_ratio" => {
            "the drive's distance from resonance in the multiple-scales expansion"
        }
        "mms_nonlinear_shift_ratio" => {
            "the nonlinear frequency shift in the multiple-scales expansion"
        }
        "mms_vs_integration" => "the expansion against time integration",
        "neglected_inertia_shift" => "the frequency shift of the dropped inertia term",
        "tip_slope" => "the wing's slope for the cubic truncation",
        "tip_over_length" => "the tip's travel over the length for the cubic truncation",
        "coexisting_stable_states" => "coexisting stable states",
        "exact_discretisation" => "the exact wing's convergence in links",
        "attached_flow" => "attached flow (the effective angle of attack against the stall angle)",
        "reduced_frequency" => "the reduced frequency",
        "plunge_over_span" => "the plunge over the span",
        "single_mode_truncation" => "the single mode against the converged N-mode answer",
        "modal_convergence" => "the N-mode answer's convergence in N",
        "drive_field_over_coercive" => "the drive field against the PZT's coercive field",
        "mach_number" => "the flight and flapping speed against the speed of sound",
        "chord_angle" => "the exact wing's chord angle against a folded wing's",
        "model_forms_disagree" => {
            "two model forms at the same point against the model-form tolerance"
        }
        "uvlm_leading_edge_suction" => "the vortex lattice's leading-edge suction parameter",
        "uvlm_cycle_change" => "the vortex lattice's loads against the cycle before",
        _ => "a check of the model",
    }
}

/// Check names in words, joined.
pub fn plain_checks(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| plain_check(n))
        .collect::<Vec<_>>()
        .join("; ")
}

/// A failed check with its size against its limit: "0.1264 against 0.1 (+26.4%)"; an angle in
/// degrees, a relative error in percent.
fn sized(c: &Check) -> String {
    let over = fmt_percent(c.value / c.limit - 1.0);
    match c.name {
        "attached_flow" | "chord_angle" => format!(
            "{}° against {}° ({over})",
            fmt_sig(c.value.to_degrees()),
            fmt_sig(c.limit.to_degrees())
        ),
        "exact_discretisation" | "mms_vs_integration" | "model_forms_disagree" => format!(
            "{} against {} ({over})",
            fmt_percent(c.value).trim_start_matches('+'),
            fmt_percent(c.limit).trim_start_matches('+')
        ),
        _ => format!("{} against {} ({over})", fmt_sig(c.value), fmt_sig(c.limit)),
    }
}

/// The failed checks of some values, each once at its worst (largest value over limit), in
/// words with its size.
pub fn worst_failures<'a>(values: impl Iterator<Item = &'a HeadlineValue>) -> Vec<String> {
    let mut worst: Vec<&Check> = vec![];
    for c in values
        .filter_map(|v| v.validity.as_ref())
        .flat_map(|x| x.failures())
    {
        match worst.iter_mut().find(|w| w.name == c.name) {
            Some(w) if c.value / c.limit > w.value / w.limit => *w = c,
            Some(_) => {}
            None => worst.push(c),
        }
    }
    worst.sort_by_key(|c| c.name);
    worst
        .iter()
        .map(|c| format!("{}: {}", plain_check(c.name), sized(c)))
        .collect()
}
