//! The question `piezowing design` asks: which unimorph and wing, within the bounds of a
//! design file, reach the target flapping angle at the drive under the `consistent` physics,
//! with the PZT's field limit, the mass budget and every validity check — confirmed by the
//! geometrically exact wing ([`crate::design::search_design`]).

use std::path::PathBuf;

use serde::Serialize;

use piezowing_model::error::Result;

use crate::api::{load, Inputs, Provenance};
use crate::design::record::{design_digest, record_of, write_record};
use crate::design::tradeoff::tradeoff;
use crate::design::{load_bounds, search_design, write_design_file, DesignOutcome, DESIGN_FILE};
use crate::inputs::case::load_case_file_with;
use crate::inputs::source::read_file;

/// The question: the wing file and the design file (default: `design.toml` beside it, else
/// the embedded one).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DesignQuestion {
    pub inputs: Inputs,
    pub bounds: Option<PathBuf>,
    /// Where to write the design's parameter file, when a design is found.
    pub write_to: Option<PathBuf>,
    /// The folder to record the search's rows of `data/beyond.csv` in
    /// ([`crate::design::record`]), whatever the outcome.
    pub record_to: Option<PathBuf>,
    /// The command line, as the record names it.
    pub command: String,
}

/// The answer: the design found, or the best reachable one and what binds it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignAnswer {
    #[serde(flatten)]
    pub provenance: Provenance,
    /// The design file read.
    pub bounds_file: String,
    /// The parameter file of the design, where written.
    pub written: Option<String>,
    /// Whether it replaced a file that was there (the text says so).
    #[serde(skip)]
    pub replaced_written: bool,
    /// The record of the search's rows, where written.
    pub recorded: Option<String>,
    #[serde(flatten)]
    pub outcome: DesignOutcome,
}

/// Answer the question; `progress(n)` is called with the steps done since its last call.
pub fn design(question: &DesignQuestion, progress: &(dyn Fn(u64) + Sync)) -> Result<DesignAnswer> {
    let clock = std::time::Instant::now();
    // Where it writes is checked before the search (minutes): a device, FIFO or folder there
    // is refused, never replaced.
    if let Some(path) = &question.write_to {
        crate::files::atomic::check_output_file(path)?;
    }
    if let Some(dir) = &question.record_to {
        crate::files::atomic::check_output_folder(dir)?;
    }
    let loaded = load(&question.inputs)?;
    let text = match &question.bounds {
        Some(p) => read_file(p)?,
        None => loaded.source.read(DESIGN_FILE)?,
    };
    let bounds = load_bounds(&text, &loaded.targets)?;
    let outcome = search_design(&loaded.case, &bounds, progress)?;
    let mut written = None;
    let mut replaced_written = false;
    if let (DesignOutcome::Found(d), Some(path)) = (&outcome, &question.write_to) {
        let replaced = write_design_file(
            &loaded.text,
            &d.params,
            &format!("design file {}", text.name),
            path,
        )?;
        written = Some(path.display().to_string());
        replaced_written = replaced;
    }
    let recorded = match &question.record_to {
        Some(dir) => {
            let wing = load_case_file_with(&loaded.text, &loaded.overrides)?;
            let digest = design_digest(&wing, &bounds, &loaded.targets);
            let points = tradeoff(&loaded.case, &bounds, &bounds.search.tradeoff_fractions)?;
            let path = write_record(
                dir,
                &record_of(
                    &outcome,
                    points,
                    &question.command,
                    &digest,
                    clock.elapsed().as_secs_f64(),
                ),
            )?;
            Some(path.display().to_string())
        }
        None => None,
    };
    Ok(DesignAnswer {
        written,
        replaced_written,
        recorded,
        provenance: Provenance {
            file: loaded.case.file.clone(),
            data: loaded.source.describe(),
            warnings: loaded.case.warnings.clone(),
            notes: vec![],
        },
        bounds_file: text.name,
        outcome,
    })
}
