//! The committed sensitivity studies (`data/sensitivity_*.csv`, `data/uncertainty_*.csv`) are
//! too slow for `make figures`: they are committed with the command that made them and the
//! digest of their inputs (`data/sensitivity.toml`). This test fails when a parameter file the
//! study reads has changed since: rerun the recorded command. A recorded command may change
//! numerical settings of the wing file with `--set` (the consistent study loosens the
//! integration's tolerance); a second test shows that the change is below what the study
//! resolves.

mod common;

use std::path::Path;

use piezowing_core::sensitivity::study::prepare;
use piezowing_core::sensitivity::StudyInputs;
use piezowing_replication::sensitivity_files::{is_current, read_sidecar, Sidecar};

fn sidecar() -> Sidecar {
    read_sidecar(&Path::new(env!("CARGO_MANIFEST_DIR")).join("data/sensitivity.toml")).unwrap()
}

fn inputs(sets: &[String]) -> StudyInputs {
    let source = common::source();
    StudyInputs::load(
        &source.read("wing.toml").unwrap(),
        sets,
        &source.read("paper_targets.toml").unwrap(),
        &source.read("uncertainty.toml").unwrap(),
    )
    .unwrap()
}

#[test]
fn the_committed_studies_are_of_the_current_inputs() {
    let sidecar = sidecar();
    for variant in ["paper", "consistent"] {
        let record = sidecar.studies.get(variant).expect("a recorded study");
        assert!(
            is_current(&sidecar, &inputs(&record.overrides()), variant),
            "data/sensitivity_{variant}.csv is stale: rerun `{}`",
            record.command
        );
    }
}

/// Largest relative change of a headline number that the recorded command's `--set`
/// overrides may cause: a thousandth of the smallest relative spread (std / mean) of the
/// committed consistent study's outputs is larger than this, so the distributions and
/// indices do not see it.
const OVERRIDE_EFFECT: f64 = 1e-6;

/// The consistent study's overrides (the integration's tolerance) move no headline number of
/// the first rows of its design by more than [`OVERRIDE_EFFECT`] against the wing file's own
/// settings, and a row that fails fails in both.
#[test]
fn the_recorded_overrides_do_not_move_the_numbers() {
    let committed = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("data/uncertainty_consistent.csv"),
    )
    .unwrap();
    let header: Vec<&str> = committed.lines().next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (mean, std) = (column("mean"), column("std"));
    let spread = committed
        .lines()
        .skip(1)
        .filter_map(|line| {
            let cells: Vec<&str> = line.split(',').collect();
            let (m, s): (f64, f64) = (cells[mean].parse().ok()?, cells[std].parse().ok()?);
            (s > 0.0).then(|| s / m.abs())
        })
        .fold(f64::INFINITY, f64::min);
    assert!(
        spread > 1e3 * OVERRIDE_EFFECT,
        "smallest relative spread {spread}"
    );
    let sidecar = sidecar();
    let record = sidecar.studies.get("consistent").expect("a recorded study");
    let sets = record.overrides();
    assert!(!sets.is_empty(), "the test has nothing to check");
    let (file, loose) = (inputs(&[]), inputs(&sets));
    let a = prepare(&file, "consistent", &record.settings).unwrap();
    let b = prepare(&loose, "consistent", &record.settings).unwrap();
    for r in (0..a.design.rows())
        .step_by(a.design.dimensions + 3)
        .take(12)
    {
        let (x, y) = (
            a.evaluator.row(r, &a.values(r)),
            b.evaluator.row(r, &b.values(r)),
        );
        assert_eq!(x.error.is_some(), y.error.is_some(), "row {r}");
        for (k, (p, q)) in x.values.iter().zip(&y.values).enumerate() {
            if let (Some(p), Some(q)) = (p, q) {
                let change = (p - q).abs() / p.abs().max(f64::MIN_POSITIVE);
                assert!(change < OVERRIDE_EFFECT, "row {r} output {k}: {p} vs {q}");
            }
        }
    }
}
