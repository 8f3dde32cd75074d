//! The success indicator of a study whose rows can fail (the `paper` configuration redoes its
//! calibration per sample, and a sample whose target cannot be reached has no answer): the
//! failure rate and the Sobol indices of the 0/1 indicator. On the rows that succeeded the
//! inputs are no longer independent, so indices computed there would not be Sobol indices;
//! the indicator is defined on every row, and its indices are.

use serde::Serialize;

use super::evaluate::Row;
use super::indices::{blocks, reported, sobol_indices, IndexRow};
use crate::inputs::uncertainty::InputFile;

/// The success indicator of a study whose rows can fail (a calibration redone per sample that
/// cannot reach its target): 1 where a row has an answer, 0 where not, defined on every row,
/// so that its Sobol indices are those of independent inputs — which uncertain inputs decide
/// whether the target can be reached at all.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SuccessStudy {
    /// Of all N (D + 2) rows, the fraction without an answer.
    pub failure_rate: f64,
    /// Per input; `None` when every row failed or none did.
    pub indices: Option<Vec<IndexRow>>,
}

/// The name of the success indicator in the study's files.
pub const SUCCESS_OUTPUT: &str = "success";

/// The success indicator's failure rate and Sobol indices over every base point (Saltelli
/// 2010 and Jansen 1999 on a 0/1 output: valid, since it is defined on every row), for the
/// study's uncertain `inputs` (`dimensions` of them), with `resamples` bootstrap resamples
/// seeded from the study's `seed`.
pub(super) fn success_study(
    inputs: &[InputFile],
    dimensions: usize,
    resamples: usize,
    seed: u32,
    rows: &[Row],
    failed: usize,
) -> SuccessStudy {
    let d = dimensions;
    let y: Vec<f64> = rows
        .iter()
        .map(|r| if r.error.is_none() { 1.0 } else { 0.0 })
        .collect();
    let indices = sobol_indices(&blocks(&y, d), resamples, u64::from(seed) << 8 | 0xff).map(|ix| {
        ix.iter()
            .zip(inputs)
            .map(|(x, input)| IndexRow {
                input: input.name.clone(),
                s1: reported(x.s1, x.s1_conf),
                st: reported(x.st, x.st_conf),
            })
            .collect()
    });
    SuccessStudy {
        failure_rate: failed as f64 / rows.len().max(1) as f64,
        indices,
    }
}

/// Why rows failed, counted by kind, and the first natural frequencies of the rows that
/// solved (output 0): a calibration fails when its target is outside the amplitudes of its
/// damping bracket, or when the target lies in a jump of the amplitude over the damping
/// ratio (no stable state has it).
pub(super) fn failure_note(rows: &[Row], failed: &[&Row]) -> String {
    let message = |r: &&&Row| r.error.as_deref().unwrap_or_default().to_string();
    let jump = failed
        .iter()
        .filter(|r| message(r).contains("the target lies in a jump"))
        .count();
    let out_of_range = failed
        .iter()
        .filter(|r| {
            let m = message(r);
            m.contains("the amplitude spans") && !m.contains("the target lies in a jump")
        })
        .count();
    let other = failed.len() - jump - out_of_range;
    let f1: Vec<f64> = rows
        .iter()
        .filter_map(|r| r.values.first().copied().flatten())
        .collect();
    let range = match (
        f1.iter().copied().reduce(f64::min),
        f1.iter().copied().reduce(f64::max),
    ) {
        (Some(lo), Some(hi)) => {
            format!("; the rows that solved have f1 from {lo:.2} to {hi:.2} Hz")
        }
        _ => String::new(),
    };
    format!(
        "{} of {} rows failed: {out_of_range} calibrations whose target is outside the amplitudes of the damping bracket, {jump} whose target lies in a jump of the amplitude over the damping ratio, {other} other failures{range}",
        failed.len(),
        rows.len()
    )
}
