//! The registry's declared reads (issue 20): a run computes the heavy cells each entry
//! declares as jobs of their own before the entry, so the declarations must be exactly the
//! cells the entry's builder computes. An undeclared cell would be computed inside the entry
//! (late, on one core); a declared one it does not read would be computed for nothing.

mod common;

use piezowing_core::schedule::ORDER;
use piezowing_core::schedule::{HeavyCell, Job};
use piezowing_replication::figures::REGISTRY;

/// Every heavy cell that the schedule knows.
fn every_cell() -> Vec<HeavyCell> {
    ORDER
        .iter()
        .filter_map(|job| match job {
            Job::Cell(cell) => Some(*cell),
            Job::Entry(_) => None,
        })
        .collect()
}

#[test]
fn each_entry_declares_the_heavy_cells_it_computes() {
    let cells = every_cell();
    for entry in REGISTRY {
        let ctx = common::context();
        (entry.build)(&ctx).unwrap();
        let mut computed: Vec<HeavyCell> = cells
            .iter()
            .copied()
            .filter(|c| ctx.is_computed(*c))
            .collect();
        let mut declared = entry.reads.to_vec();
        let key = |c: &HeavyCell| format!("{c:?}");
        computed.sort_by_key(key);
        declared.sort_by_key(key);
        assert_eq!(computed, declared, "`{}`: computed vs declared", entry.name);
    }
}

#[test]
fn the_order_names_every_cell_an_entry_reads() {
    let cells = every_cell();
    for entry in REGISTRY {
        for cell in entry.reads {
            assert!(cells.contains(cell), "`{}` reads {cell:?}", entry.name);
        }
    }
}
