//! The wing study end to end at a small N: shards merged equal the unsharded run byte for
//! byte, a stale or incomplete set of shards is refused, the staleness check follows the
//! inputs; and (ignored, `--ignored`) the timing of the cubic model's study.

use std::path::PathBuf;

use super::output;
use super::*;
use piezowing_core::inputs::source::embedded;
use piezowing_core::sensitivity::*;

fn inputs() -> StudyInputs {
    StudyInputs::load(
        &embedded("wing.toml").unwrap(),
        &[],
        &embedded("paper_targets.toml").unwrap(),
        &embedded("uncertainty.toml").unwrap(),
    )
    .unwrap()
}

fn temp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "piezowing-sensitivity-{tag}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn settings(n: usize) -> StudySettings {
    StudySettings {
        base_samples: n,
        seed: 3,
        resamples: 20,
        phase_points: Some(64),
        strips: Some(8),
        model: piezowing_core::model_forms::ModelForm::Single,
    }
}

/// A better model form: its tips in the study (the exact wing's nominal tip is the exact
/// wing's `structure` answer), its files named after it, its record keyed by that name, and
/// its digest apart from the single mode's.
#[test]
fn a_model_form_study_is_named_after_its_form() {
    use piezowing_core::model_forms::{form_answer, ModelForm};
    let inputs = inputs();
    let form = ModelForm::Exact { links: 8 };
    let s = StudySettings {
        model: form,
        ..settings(2)
    };
    let study = sensitivity(&inputs, "consistent", &s, &|_, _| {}).unwrap();
    assert_eq!(study.name(), "consistent_exact8");
    assert_ne!(
        study.digest,
        study::digest(&inputs, "consistent", &settings(2))
    );
    let case = piezowing_core::inputs::case::validate_case(&inputs.file, &inputs.wing).unwrap();
    let resolved =
        piezowing_core::resolve::resolve_variant(&case, "consistent", &inputs.targets).unwrap();
    let exact = form_answer(&resolved.model, form, &[90.0, 120.0])
        .unwrap()
        .unwrap();
    let tip = study
        .outputs
        .iter()
        .find(|o| o.output == "tip_amplitude_120V")
        .unwrap();
    assert_eq!(tip.nominal, Some(exact.results[1].tip_amplitude_m * 1e3));
    let dir = temp("form");
    write_study(&study, &dir).unwrap();
    assert!(dir.join("sensitivity_consistent_exact8.csv").is_file());
    assert!(dir.join("uncertainty_consistent_exact8.csv").is_file());
    assert!(!dir.join("sensitivity_consistent.csv").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sensitivity_four_shards_merge_byte_identical_to_the_unsharded_run() {
    let inputs = inputs();
    let s = settings(4);
    let whole = sensitivity(&inputs, "paper", &s, &|_, _| {}).unwrap();
    let dir = temp("shards");
    let mut shards = vec![];
    for k in 0..4 {
        let shard = run_shard(&inputs, "paper", &s, ShardSpec { k, n: 4 }, &|_, _| {}).unwrap();
        let path = dir.join(format!("shard-{k}-of-4.jsonl"));
        write_shard(&path, &shard).unwrap();
        shards.push(read_shard(&path).unwrap());
    }
    // In any order.
    shards.reverse();
    let merged = merge_shards(&inputs, "paper", &s, &shards).unwrap();
    let (a, b) = (dir.join("whole"), dir.join("merged"));
    write_study(&whole, &a).unwrap();
    write_study(&merged, &b).unwrap();
    for f in [
        "sensitivity_paper.csv",
        "uncertainty_paper.csv",
        "sensitivity_paper.json",
        "sensitivity_paper.svg",
    ] {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(x == y, "{f} differs");
    }
    let csv = std::fs::read_to_string(a.join("sensitivity_paper.csv")).unwrap();
    assert!(
        csv.starts_with("output,input,S1,S1_conf,ST,ST_conf\n"),
        "{csv}"
    );
    let csv = std::fs::read_to_string(a.join("uncertainty_paper.csv")).unwrap();
    assert!(
        csv.starts_with("output,unit,nominal,mean,std,q05,q50,q95,paper,invalid_fraction\n"),
        "{csv}"
    );
    // A missing shard and a shard of other inputs are refused, naming the rows or the digest.
    let e = merge_shards(&inputs, "paper", &s, &shards[1..])
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing"), "{e}");
    let other = StudySettings { seed: 4, ..s };
    let e = merge_shards(&inputs, "paper", &other, &shards)
        .unwrap_err()
        .to_string();
    assert!(e.contains("other inputs"), "{e}");
    // A truncated shard file (a killed writer that bypassed the atomic rename) is refused.
    let path = dir.join("shard-0-of-4.jsonl");
    let text = std::fs::read_to_string(&path).unwrap();
    let cut: String = text.lines().take(3).map(|l| format!("{l}\n")).collect();
    std::fs::write(&path, cut).unwrap();
    assert!(read_shard(&path)
        .unwrap_err()
        .to_string()
        .contains("rerun shard 0/4"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A merged study's record states its shards' cost (their wall times summed, their cores),
/// not the merge's; a whole run's has no shard count, and its sidecar reads back the same.
#[test]
fn sensitivity_merged_record_sums_the_shards_cost() {
    let inputs = inputs();
    let s = settings(2);
    let dir = temp("cost");
    let mut shards = vec![];
    for k in 0..2 {
        let mut shard = run_shard(&inputs, "paper", &s, ShardSpec { k, n: 2 }, &|_, _| {}).unwrap();
        assert!(shard.header.wall_time_s > 0.0 && shard.header.cores >= 1);
        // As if run elsewhere: 12.34 s and 4 cores, 5.01 s and 2 cores.
        (shard.header.wall_time_s, shard.header.cores) = [(12.34, 4), (5.01, 2)][k];
        let path = dir.join(format!("shard-{k}.jsonl"));
        write_shard(&path, &shard).unwrap();
        shards.push(read_shard(&path).unwrap());
    }
    assert_eq!(shards[1].header.cores, 2, "the header keeps its cost");
    let merged = merge_shards(&inputs, "paper", &s, &shards).unwrap();
    let path = dir.join("sensitivity.toml");
    let cost = StudyCost::of_shards(&shards);
    output::record_study(&path, &merged, "merge", cost).unwrap();
    let r = &read_sidecar(&path).unwrap().studies["paper"];
    assert_eq!((r.wall_time_s, r.cores, r.shards), (17.4, 4, Some(2)));
    let whole = sensitivity(&inputs, "paper", &s, &|_, _| {}).unwrap();
    output::record_study(&path, &whole, "whole", StudyCost::this_run(0.04)).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(!text.contains("shards"), "{text}");
    let r = &read_sidecar(&path).unwrap().studies["paper"];
    assert_eq!((r.wall_time_s, r.shards), (0.0, None));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sensitivity_paper_calibration_pins_the_90v_tip_and_the_nominal_is_the_headline() {
    let inputs = inputs();
    let study = sensitivity(&inputs, "paper", &settings(8), &|_, _| {}).unwrap();
    // Many sampled wings cannot reach 24 mm at any damping: their calibration fails, and they
    // are counted, never estimated.
    assert!(study.failed_rows < study.rows, "{:?}", study.failures);
    assert!(
        study
            .failures
            .iter()
            .all(|(_, e)| e.contains("calibration")),
        "{:?}",
        study.failures
    );
    let tip90 = &study.outputs[1];
    assert_eq!(tip90.output, "tip_amplitude_90V");
    assert!(tip90.indices.is_none(), "the calibrated tip has no spread");
    let d = tip90.distribution.as_ref().unwrap();
    assert!(
        (d.q05 - 24.0).abs() < 1e-4 && (d.q95 - 24.0).abs() < 1e-4,
        "{d:?}"
    );
    // The 120 V tip at the nominal point is the headline's 25.94 mm (data/headline.csv).
    let tip120 = study
        .outputs
        .iter()
        .find(|o| o.output == "tip_amplitude_120V")
        .unwrap();
    assert!(
        (tip120.nominal.unwrap() - 25.9403212).abs() < 1e-5,
        "{tip120:?}"
    );
    assert!(tip120.base_points_used <= 8 && tip120.distribution.is_some());
}

#[test]
fn sensitivity_staleness_follows_the_inputs() {
    let inputs = inputs();
    let s = settings(2);
    let study = sensitivity(&inputs, "paper", &s, &|_, _| {}).unwrap();
    let dir = temp("sidecar");
    let path = dir.join("sensitivity.toml");
    output::record_study(&path, &study, "test", StudyCost::this_run(1.0)).unwrap();
    let sidecar = read_sidecar(&path).unwrap();
    assert!(is_current(&sidecar, &inputs, "paper"));
    assert!(!is_current(&sidecar, &inputs, "consistent"), "not recorded");
    let changed = StudyInputs::load(
        &embedded("wing.toml").unwrap(),
        &["structure.substrate.youngs_modulus=4.7e9".into()],
        &embedded("paper_targets.toml").unwrap(),
        &embedded("uncertainty.toml").unwrap(),
    )
    .unwrap();
    assert!(!is_current(&sidecar, &changed, "paper"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The timing of the acceptance: `consistent`, N = 2^13 base samples over its 11 inputs.
/// `cargo test -p piezowing-replication --release sensitivity_timing -- --ignored --nocapture`
#[test]
#[ignore]
fn sensitivity_timing_consistent() {
    let inputs = inputs();
    let n: usize = std::env::var("PIEZOWING_SENS_N")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1 << 13);
    let env = |k: &str| std::env::var(k).ok().and_then(|s| s.parse().ok());
    let phase: Option<usize> = env("PIEZOWING_SENS_PHASE");
    let strips: Option<usize> = env("PIEZOWING_SENS_STRIPS");
    let s = StudySettings {
        base_samples: n,
        seed: 0,
        resamples: 100,
        phase_points: phase,
        strips,
        ..StudySettings::default()
    };
    let t = std::time::Instant::now();
    let study = sensitivity(&inputs, "consistent", &s, &|_, _| {}).unwrap();
    eprintln!(
        "consistent: N = {n}, {} rows, {} failed, {:.2} s",
        study.rows,
        study.failed_rows,
        t.elapsed().as_secs_f64()
    );
}
