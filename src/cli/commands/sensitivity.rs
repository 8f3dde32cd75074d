//! `piezowing sensitivity`: the Sobol indices and distributions of the headline numbers over
//! the uncertain inputs, whole, as one shard of a cluster job, or merged from the shards.

use std::path::PathBuf;

use piezowing_core::model_forms::ModelForm;
use piezowing_core::sensitivity::study::MIN_BASE_POINTS;
use piezowing_core::sensitivity::StudySettings;
use piezowing_replication::model::error::Result;
use piezowing_replication::sensitivity_files::run::{
    enforce_study, study, SensitivityAnswer, SensitivityQuestion, StudyRun,
};

use super::answer::answer;
use super::request::inputs;
use crate::InputArgs;

/// The study as given on the command line.
pub struct Args {
    pub uncertainty: Option<PathBuf>,
    pub variant: String,
    /// (base samples, seed, phase points, strips)
    pub settings: (usize, u32, Option<usize>, Option<usize>),
    /// `--model`: the form of the tip amplitudes.
    pub model: String,
    pub shard: Option<(String, PathBuf)>,
    pub merge: Vec<PathBuf>,
    pub out: Option<PathBuf>,
    /// `--strict`: rows without an answer or outputs failing their checks are an error.
    pub strict: bool,
}

pub fn run(json: bool, input: &InputArgs, a: Args) -> Result<()> {
    let (base_samples, seed, phase_points, strips) = a.settings;
    let out = || -> Result<PathBuf> {
        Ok(match a.out.clone() {
            Some(o) => o,
            None => piezowing::output_folder(None)?.join("data"),
        })
    };
    let run = match (a.shard, a.merge.is_empty()) {
        (Some((spec, file)), _) => StudyRun::Shard { spec, file },
        (None, false) => StudyRun::Merge {
            shards: a.merge.clone(),
            out: out()?,
        },
        (None, true) => StudyRun::Whole { out: out()? },
    };
    let command: Vec<String> = std::env::args().skip(1).collect();
    let q = SensitivityQuestion {
        inputs: inputs(input, &[]),
        uncertainty: a.uncertainty,
        variant: a.variant,
        settings: StudySettings {
            base_samples,
            seed,
            resamples: 100,
            phase_points,
            strips,
            model: ModelForm::parse("--model", &a.model)?,
        },
        run,
        command: format!("piezowing {}", command.join(" ")),
    };
    // The bar is made at the first row, when the number of rows is known; piped, under
    // --json or for a merge (no rows), there is none.
    let bar = std::sync::OnceLock::new();
    let answered = study(&q, &|_done, total| {
        bar.get_or_init(|| piezowing::progress::Progress::new(total, "sensitivity rows", json, 2))
            .step()
    })?;
    drop(bar);
    answer("sensitivity", json, &answered, None, || text(&answered))?;
    enforce_study(a.strict, &answered)
}

fn text(a: &SensitivityAnswer) -> String {
    let mut s = format!(
        "sensitivity of `{}` ({}): {} rows, {} failed\n",
        a.variant, a.file, a.rows, a.failed_rows
    );
    if let Some(study) = &a.study {
        let n = study.design.base_samples;
        if n < MIN_BASE_POINTS {
            s += &format!(
                "warning: {n} base samples are fewer than the {MIN_BASE_POINTS} that Sobol indices need: \
                 the study has distributions but no indices (give --base-samples {MIN_BASE_POINTS} or more)\n"
            );
        }
    }
    for w in &a.written {
        s += &format!("wrote {w}\n");
    }
    if a.replaced > 0 {
        s += &format!(
            "({} of these replaced the files that were there)\n",
            a.replaced
        );
    }
    s
}
