//! The model's checks in words, for the opening page and the survival page (the stable
//! names stay in the data files).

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
