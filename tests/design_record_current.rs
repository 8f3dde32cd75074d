//! The committed design search (`data/design_consistent.toml`) is too slow for `make figures`:
//! it is committed with the command that made it and the digest of its inputs, and
//! `data/beyond.csv` takes its rows only while the digest is current. This test fails when a
//! file the search reads (wing, design bounds, targets) has changed since: rerun the command.

mod common;

use piezowing_core::context::Inputs;
use piezowing_core::design::record::{committed, Committed};

#[test]
fn the_committed_design_record_is_of_the_current_inputs() {
    let inputs = Inputs::load(&common::source(), &[]).unwrap();
    match committed(&inputs).unwrap() {
        Committed::Current { rows, .. } => {
            // A design, or the answer that there is none: the rows issue 17 asks for.
            let keys: Vec<String> = rows.iter().map(|r| r.quantity.key()).collect();
            let found = keys.iter().any(|k| k == "design_flap_angle_deg");
            let none = keys.iter().any(|k| k == "design_none")
                && keys.iter().any(|k| k == "design_best_flap_angle_deg");
            assert!(
                found || none,
                "the record has neither a design nor design_none: {keys:?}"
            );
        }
        Committed::Stale(r) => panic!(
            "data/design_consistent.toml is stale: rerun `{}`",
            r.command
        ),
        Committed::Absent => panic!("no data/design_consistent.toml beside data/params"),
    }
}

#[test]
fn a_changed_wing_has_no_committed_design() {
    let set = ["structure.piezo.thickness=0.00025".to_string()];
    let inputs = Inputs::load(&common::source(), &set).unwrap();
    assert_eq!(committed(&inputs).unwrap(), Committed::Absent);
}
