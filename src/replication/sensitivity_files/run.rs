//! The question `piezowing sensitivity` asks: how sure is each headline number — first-order
//! and total Sobol indices with bootstrap intervals, and each number's distribution, over the
//! uncertain inputs of `uncertainty.toml` ([`piezowing_core::sensitivity`]); whole, one shard of it, or
//! the merge of its shards.

use std::path::PathBuf;

use serde::Serialize;

use piezowing_model::error::Result;

use piezowing_core::api::{load, Inputs};
use piezowing_core::files::atomic::{check_output_file, check_output_folder, commit_all};
use piezowing_core::sensitivity::{
    merge_shards, read_shard, run_shard, sensitivity, write_shard, RowProgress, ShardSpec, Study,
    StudyInputs, StudySettings,
};

use super::output::{stage_record, stage_study, StudyCost};

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub enum StudyRun {
    /// The whole study, its files written into `out` (and its sidecar `out/sensitivity.toml`).
    Whole { out: PathBuf },
    /// Shard `K/N` of its rows, written to `file` (JSON lines).
    Shard { spec: String, file: PathBuf },
    /// The study from its shards' files, written into `out` like a whole run.
    Merge { shards: Vec<PathBuf>, out: PathBuf },
}

/// The question.
#[derive(Debug, Clone, PartialEq)]
pub struct SensitivityQuestion {
    pub inputs: Inputs,
    /// The uncertainty file (default: `uncertainty.toml` beside the wing file, else embedded).
    pub uncertainty: Option<PathBuf>,
    pub variant: String,
    pub settings: StudySettings,
    pub run: StudyRun,
    /// The command line, recorded in the sidecar beside the committed study.
    pub command: String,
}

/// The answer: what was computed and written.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SensitivityAnswer {
    pub file: String,
    pub variant: String,
    /// Rows evaluated (all of the study, or the shard's) and how many failed.
    pub rows: usize,
    pub failed_rows: usize,
    pub written: Vec<String>,
    /// How many of them replaced a file that was there (the text says so).
    #[serde(skip)]
    pub replaced: usize,
    /// The whole study (not for a shard).
    pub study: Option<Study>,
}

/// Answer the question; `progress(done, total)` gets the rows done of the rows to do (a
/// merge evaluates none).
pub fn study(q: &SensitivityQuestion, progress: RowProgress) -> Result<SensitivityAnswer> {
    // Where it writes is checked before a study of minutes or hours is computed.
    match &q.run {
        StudyRun::Whole { out } | StudyRun::Merge { out, .. } => check_output_folder(out)?,
        StudyRun::Shard { file, .. } => check_output_file(file).map(|_| ())?,
    }
    let loaded = load(&q.inputs)?;
    let uncertainty = match &q.uncertainty {
        Some(p) => piezowing_core::inputs::source::read_file(p)?,
        None => loaded.source.read("uncertainty.toml")?,
    };
    let inputs = StudyInputs::load(
        &loaded.text,
        &q.inputs.overrides.sets,
        &loaded.source.read("paper_targets.toml")?,
        &uncertainty,
    )?;
    let start = std::time::Instant::now();
    // A merged study records its shards' cost, not the merge's.
    let finish = |study: Study, out: &PathBuf, cost: StudyCost| -> Result<SensitivityAnswer> {
        // The study's files and its record are one set.
        let sidecar = out.join("sensitivity.toml");
        let mut files = stage_study(&study, out)?;
        files.push(stage_record(&sidecar, &study, &q.command, cost)?);
        let replaced = commit_all(files)?.into_iter().filter(|r| *r).count();
        Ok(SensitivityAnswer {
            replaced,
            file: loaded.case.file.clone(),
            variant: q.variant.clone(),
            rows: study.rows,
            failed_rows: study.failed_rows,
            written: vec![
                out.join(format!("sensitivity_{}.csv", study.name()))
                    .display()
                    .to_string(),
                out.join(format!("uncertainty_{}.csv", study.name()))
                    .display()
                    .to_string(),
                sidecar.display().to_string(),
            ],
            study: Some(study),
        })
    };
    match &q.run {
        StudyRun::Whole { out } => {
            let study = sensitivity(&inputs, &q.variant, &q.settings, progress)?;
            finish(
                study,
                out,
                StudyCost::this_run(start.elapsed().as_secs_f64()),
            )
        }
        StudyRun::Shard { spec, file } => {
            let shard = run_shard(
                &inputs,
                &q.variant,
                &q.settings,
                ShardSpec::parse(spec)?,
                progress,
            )?;
            let replaced = usize::from(write_shard(file, &shard)?);
            Ok(SensitivityAnswer {
                file: loaded.case.file.clone(),
                variant: q.variant.clone(),
                rows: shard.rows.len(),
                failed_rows: shard.rows.iter().filter(|r| r.error.is_some()).count(),
                written: vec![file.display().to_string()],
                replaced,
                study: None,
            })
        }
        StudyRun::Merge { shards, out } => {
            let read: Vec<_> = shards
                .iter()
                .map(|p| read_shard(p))
                .collect::<Result<_>>()?;
            let study = merge_shards(&inputs, &q.variant, &q.settings, &read)?;
            finish(study, out, StudyCost::of_shards(&read))
        }
    }
}

/// Under `--strict`, a study with rows that have no answer (a failed calibration or solve) or
/// outputs whose verdict fails in some samples is an error (exit 1), after it is written: the
/// counts, and the outputs with their failing fractions.
pub fn enforce_study(strict: bool, answer: &SensitivityAnswer) -> Result<()> {
    let failing: Vec<String> = answer
        .study
        .iter()
        .flat_map(|s| &s.outputs)
        .filter(|o| o.invalid_fraction > 0.0)
        .map(|o| {
            format!(
                "{} ({:.0}% of samples)",
                o.output,
                100.0 * o.invalid_fraction
            )
        })
        .collect();
    if !strict || (answer.failed_rows == 0 && failing.is_empty()) {
        return Ok(());
    }
    Err(piezowing_model::error::Error::ValidityFailed {
        what: format!(
            "{} of {} sensitivity rows without an answer, {} outputs failing their checks in some samples (--strict)",
            answer.failed_rows,
            answer.rows,
            failing.len()
        ),
        checks: failing.join(", "),
    })
}
