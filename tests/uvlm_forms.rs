//! The vortex-lattice pair driven by each structural form's own motion (issue 30): the
//! single mode, the N-mode model and the geometrically exact wing of `paper` at 90 V, on a
//! coarse lattice. Their forms agree on the tip within the model-form tolerance, so their
//! lattices must agree on the mean lift, and each answer carries its form's verdict beside
//! the lattice's.

mod common;

use piezowing_core::uvlm::{exact_pair, flexible_pair, modes_pair};
use piezowing_replication::model::aero::uvlm::UvlmSettings;

#[test]
fn every_structural_form_drives_the_lattice_with_its_verdict() {
    let ctx = common::context();
    let s = UvlmSettings {
        chordwise: 3,
        spanwise: 8,
        steps_per_cycle: 40,
        cycles: 3,
        ..UvlmSettings::default()
    };
    let single = flexible_pair(&ctx, "paper", 90.0, &s).unwrap();
    let single_answer = single
        .answer
        .as_ref()
        .expect("the single mode does not fold at 24 mm");
    let (modes, modes_validity) = modes_pair(&ctx, "paper", 90.0, &s).unwrap();
    let (exact, exact_validity) = exact_pair(&ctx, "paper", 90.0, &s).unwrap();
    let lifts = [single_answer.lift_n, modes.lift_n, exact.lift_n];
    println!(
        "lift single {:.5} N, modes {:.5} N, exact {:.5} N",
        lifts[0], lifts[1], lifts[2]
    );
    for l in &lifts[1..] {
        assert!((l / lifts[0] - 1.0).abs() < 0.1, "{lifts:?}");
    }
    let names = |v: &piezowing_replication::model::validity::Validity| -> Vec<&'static str> {
        v.checks.iter().map(|c| c.name).collect()
    };
    for (validity, form_check) in [
        (&single.validity, "tip_over_length"),
        (&modes_validity, "modal_convergence"),
        (&exact_validity, "exact_discretisation"),
    ] {
        let n = names(validity);
        assert!(n.contains(&"uvlm_leading_edge_suction"), "{n:?}");
        assert!(n.contains(&form_check), "{form_check}: {n:?}");
    }
    // An exact wing at a voltage where it was not solved is an input error, not a guess.
    assert!(exact_pair(&ctx, "paper", 91.0, &s).is_err());
}
