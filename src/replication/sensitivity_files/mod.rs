//! A sensitivity study run and written: the question `piezowing sensitivity` asks ([`run`]),
//! the study's CSVs, JSON and sidecar with its staleness check ([`output`]), and its figures
//! ([`figure`]). The study itself is the core's ([`piezowing_core::sensitivity`]).

pub mod figure;
pub mod output;
pub mod run;
#[cfg(test)]
mod tests;

pub use output::{
    is_current, read_sidecar, record_study, stage_record, stage_study, write_study, Record,
    Sidecar, StudyCost,
};
pub use run::{enforce_study, study, SensitivityAnswer, SensitivityQuestion, StudyRun};
