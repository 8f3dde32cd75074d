//! The sensitivity and uncertainty study of one configuration: the design evaluated (whole or
//! in shards), then the indices, the distributions and the local elasticities assembled from
//! the rows. Assembly depends only on the rows, so shards merged give the unsharded result
//! exactly.

use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use piezowing_model::error::{Error, Result};

use super::evaluate::{BranchKind, Evaluator, Outputs, Row};
use super::indices::{blocks, reported, sobol_indices, Block, IndexRow, BOOTSTRAP_RESAMPLES};
use super::saltelli::Design;
use super::success::{failure_note, success_study, SuccessStudy};
use super::summary::{summarise, Summary};
use crate::inputs::case::{load_case_file, validate_case, CaseFile};
use crate::inputs::source::SourceText;
use crate::inputs::targets::PaperTargets;
use crate::inputs::uncertainty::{load_uncertainty, quantity_mut, InputFile, Uncertainty};
use crate::model_forms::ModelForm;

/// A study's progress: called with (rows done, rows to do) after each row, from any thread.
pub type RowProgress<'a> = &'a (dyn Fn(u64, u64) + Sync);

/// The numerical settings of a study.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySettings {
    /// N, a power of two: N (D + 2) samples.
    pub base_samples: usize,
    /// Seed of the scrambled Sobol sequence and of the bootstrap.
    pub seed: u32,
    /// Bootstrap resamples (SALib's default 100).
    pub resamples: usize,
    /// Phase points of each cycle average; `None`: the wing file's.
    pub phase_points: Option<usize>,
    /// Strips of strip integration along the span; `None`: the wing file's.
    pub strips: Option<usize>,
    /// The model form of the tip amplitudes (default: the single mode, then left out of the
    /// record and the digest, as before the field existed).
    #[serde(default, skip_serializing_if = "ModelForm::is_single")]
    pub model: ModelForm,
}

impl Default for StudySettings {
    fn default() -> Self {
        Self {
            base_samples: 1 << 10,
            seed: 0,
            resamples: BOOTSTRAP_RESAMPLES,
            phase_points: None,
            strips: None,
            model: ModelForm::Single,
        }
    }
}

/// The files of a study, parsed and validated.
#[derive(Debug, Clone)]
pub struct StudyInputs {
    /// The wing file as named to the user.
    pub file: String,
    pub wing: CaseFile,
    pub targets: PaperTargets,
    pub uncertainty: Uncertainty,
}

impl StudyInputs {
    /// Read the wing file (with `--set` overrides), the targets and the uncertainty file;
    /// the wing is validated as every run validates it, the uncertainty file against it.
    pub fn load(
        wing: &SourceText,
        overrides: &[String],
        targets: &SourceText,
        uncertainty: &SourceText,
    ) -> Result<Self> {
        let raw = load_case_file(wing, overrides)?;
        validate_case(&wing.name, &raw)?;
        Ok(Self {
            file: wing.name.clone(),
            uncertainty: load_uncertainty(uncertainty, &raw)?,
            targets: PaperTargets::load(targets)?,
            wing: raw,
        })
    }
}

/// One configuration's study, prepared: its inputs, design and evaluator.
pub struct Prepared<'a> {
    pub variant: String,
    pub inputs: Vec<InputFile>,
    pub design: Design,
    pub settings: StudySettings,
    pub evaluator: Evaluator<'a>,
    pub digest: String,
}

/// Prepare the study of `variant`: the inputs that apply to it, the design, the digest.
pub fn prepare<'a>(
    inputs: &'a StudyInputs,
    variant: &str,
    settings: &StudySettings,
) -> Result<Prepared<'a>> {
    let case = validate_case(&inputs.file, &inputs.wing)?;
    case.variant(variant)?;
    let aero = case.aero()?;
    let aero_options = aero.variant(variant, &case.file)?.options;
    if settings.resamples < 2 {
        return Err(Error::invalid(
            "resamples",
            settings.resamples,
            "must be >= 2",
        ));
    }
    if let Some(p) = settings.phase_points {
        if !(8..=1 << 16).contains(&p) {
            return Err(Error::invalid("phase points", p, "must be in [8, 65536]"));
        }
    }
    if let Some(s) = settings.strips {
        if !(1..=piezowing_model::aero::options::MAX_STRIPS).contains(&s) {
            return Err(Error::invalid("strips", s, "must be in [1, 4096]"));
        }
    }
    let chosen: Vec<InputFile> = inputs
        .uncertainty
        .for_variant(variant)
        .into_iter()
        .cloned()
        .collect();
    let design = Design::new(settings.base_samples, chosen.len(), settings.seed)?;
    let mut base = inputs.wing.clone();
    // The weight of a sampled wing is its density times volume (Table 2's quoted masses are
    // exactly that at the nominal wing).
    base.structure.substrate.quoted_mass = None;
    base.structure.piezo.quoted_mass = None;
    let outputs = Outputs::new(
        &case.drive.voltages_v,
        &inputs.targets,
        aero.operating.flight_speed_m_s,
    )?;
    let digest = digest(inputs, variant, settings);
    Ok(Prepared {
        variant: variant.to_string(),
        design,
        settings: *settings,
        evaluator: Evaluator {
            // The samples' messages name the file, not where it lies: a committed study reads
            // the same wherever it was made.
            file: std::path::Path::new(&inputs.file)
                .file_name()
                .map_or_else(|| inputs.file.clone(), |n| n.to_string_lossy().into_owned()),
            base,
            keys: chosen.iter().map(|i| i.key.clone()).collect(),
            variant: variant.to_string(),
            targets: &inputs.targets,
            outputs,
            aero_options,
            phase_points: settings.phase_points,
            strips: settings.strips,
            form: settings.model,
        },
        inputs: chosen,
        digest,
    })
}

/// The input digest of a study: FNV-1a (64 bit) over the program's version, the parsed
/// wing file, the targets, the uncertainty file, the configuration and the settings. Not
/// cryptographic: it tells a stale result from a current one.
pub fn digest(inputs: &StudyInputs, variant: &str, settings: &StudySettings) -> String {
    let text = format!(
        "piezowing-replication {} {}\n{}\n{:?}\n{}\n{variant}\n{}",
        env!("CARGO_PKG_VERSION"),
        crate::files::digest::SOURCE_DIGEST,
        serde_json::to_string(&inputs.wing).unwrap_or_default(),
        inputs.targets.targets,
        serde_json::to_string(&inputs.uncertainty.inputs).unwrap_or_default(),
        serde_json::to_string(settings).unwrap_or_default(),
    );
    crate::files::digest::fnv1a64(&text)
}

impl Prepared<'_> {
    /// The input values of design row r (each input's inverse CDF at the row's point).
    pub fn values(&self, r: usize) -> Vec<f64> {
        self.design
            .unit_row(r)
            .iter()
            .zip(&self.inputs)
            .map(|(&u, i)| i.distribution.quantile(u))
            .collect()
    }

    /// The nominal input values (the wing file's).
    pub fn nominal(&self) -> Vec<f64> {
        let mut raw = self.evaluator.base.clone();
        self.inputs
            .iter()
            .map(|i| {
                quantity_mut(&mut raw, &i.key)
                    .map(|(q, _)| q.value)
                    .unwrap_or(f64::NAN)
            })
            .collect()
    }

    /// Evaluate rows [from, to) on every core, in order; `progress` gets the count done.
    pub fn evaluate(&self, from: usize, to: usize, progress: RowProgress) -> Vec<Row> {
        let done = AtomicU64::new(0);
        let total = to.saturating_sub(from) as u64;
        (from..to)
            .into_par_iter()
            .map(|r| {
                let row = self.evaluator.row(r, &self.values(r));
                progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
                row
            })
            .collect()
    }
}

/// The study of one output.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutputStudy {
    pub output: String,
    pub unit: String,
    /// At the wing file's values.
    pub nominal: Option<f64>,
    /// The paper's quoted value.
    pub paper: Option<f64>,
    pub distribution: Option<Summary>,
    /// Of the A and B samples that were solved: the fraction whose verdict fails.
    pub invalid_fraction: f64,
    /// Of the same: the fraction in a jump region (several stable states coexist).
    pub jump_fraction: f64,
    /// Of the same: how many are on each branch.
    pub branches: BranchCounts,
    /// Base points used by the estimators (those whose D + 2 rows all solved).
    pub base_points_used: usize,
    /// Per input; `None` when the output does not vary (a calibrated number).
    pub indices: Option<Vec<IndexRow>>,
    /// Per input: d ln y / d ln x at the nominal point (`None` at a nominal zero).
    pub elasticities: Vec<Option<f64>>,
}

/// Samples per branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct BranchCounts {
    pub single: usize,
    pub upper: usize,
    pub lower: usize,
}

/// A whole study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Study {
    pub variant: String,
    pub digest: String,
    pub design: Design,
    pub settings: StudySettings,
    pub inputs: Vec<InputFile>,
    pub nominal_inputs: Vec<f64>,
    pub rows: usize,
    pub failed_rows: usize,
    /// The first failures (row, reason), at most ten.
    pub failures: Vec<(usize, String)>,
    pub outputs: Vec<OutputStudy>,
    /// Whether a row has an answer at all (its calibration and solve succeeded), where some
    /// do not: the failure rate and the Sobol indices of the 0/1 indicator.
    pub success: Option<SuccessStudy>,
    pub notes: Vec<String>,
}

impl Study {
    /// The study's name in its files and its record: the configuration, and the model form
    /// where it is not the single mode (`consistent`, `consistent_exact64`, `paper_modes4`).
    pub fn name(&self) -> String {
        study_name(&self.variant, &self.settings)
    }
}

/// See [`Study::name`].
pub fn study_name(variant: &str, settings: &StudySettings) -> String {
    match settings.model {
        ModelForm::Single => variant.to_string(),
        form => format!("{variant}_{}", form.spelling().replace(':', "")),
    }
}

/// Relative spread below which an output counts as not varying (the calibrated tip: equal to
/// its target within the calibration's 1e-6).
pub const NO_SPREAD: f64 = 1e-5;

/// Fewest complete base points from which indices are reported: below it the estimate is
/// noise (S1 far outside [0, 1]), and the study says so instead.
pub const MIN_BASE_POINTS: usize = 32;

/// Relative step of the elasticities' central differences in ln x.
pub const ELASTICITY_STEP: f64 = 1e-3;

/// Assemble the study from all N (D + 2) rows, in order. Failure policy: a failed row counts
/// and is reported; an estimator uses only the base points whose D + 2 rows all solved (a
/// smaller N, never a NaN); a distribution uses the A and B rows that solved.
pub fn assemble(p: &Prepared, rows: &[Row]) -> Result<Study> {
    let d = p.design.dimensions;
    if rows.len() != p.design.rows() || rows.iter().enumerate().any(|(i, r)| r.index != i) {
        return Err(Error::invalid(
            "rows",
            rows.len(),
            format!(
                "must be the {} rows of the design, in order",
                p.design.rows()
            ),
        ));
    }
    let nominal_inputs = p.nominal();
    let nominal = p.evaluator.row(usize::MAX, &nominal_inputs);
    // Elasticities: central differences in ln x at the nominal point.
    let h = ELASTICITY_STEP;
    let shifted: Vec<(Row, Row)> = (0..d)
        .into_par_iter()
        .map(|j| {
            let at = |f: f64| {
                let mut x = nominal_inputs.clone();
                x[j] *= f;
                p.evaluator.row(usize::MAX, &x)
            };
            (at(1.0 + h), at(1.0 - h))
        })
        .collect();
    let n_out = p.evaluator.outputs.keys.len();
    let mut outputs = vec![];
    let mut notes = vec![];
    for k in 0..n_out {
        outputs.push(output_study(
            p,
            rows,
            k,
            (&nominal_inputs, &nominal),
            &shifted,
            &mut notes,
        ));
    }
    let failed: Vec<&Row> = rows.iter().filter(|r| r.error.is_some()).collect();
    if !failed.is_empty() {
        notes.push(failure_note(rows, &failed));
    }
    let success = (!failed.is_empty()).then(|| {
        success_study(
            &p.inputs,
            p.design.dimensions,
            p.settings.resamples,
            p.settings.seed,
            rows,
            failed.len(),
        )
    });
    if let Some(e) = &nominal.error {
        notes.push(format!("the nominal point failed: {e}"));
    }
    Ok(Study {
        variant: p.variant.clone(),
        digest: p.digest.clone(),
        design: p.design,
        settings: p.settings,
        inputs: p.inputs.clone(),
        nominal_inputs,
        rows: rows.len(),
        failed_rows: failed.len(),
        failures: failed
            .iter()
            .take(10)
            .map(|r| (r.index, r.error.clone().unwrap_or_default()))
            .collect(),
        outputs,
        success,
        notes,
    })
}

/// The study of output `k` over `rows`: its distribution, the shares of invalid rows and of
/// rows on a jump's branches, its Sobol indices (where it varies and every base point has an
/// answer), and its elasticities, central differences in ln x at the nominal point (its
/// inputs and row) from the `shifted` rows. What it cannot report goes to `notes`.
fn output_study(
    p: &Prepared,
    rows: &[Row],
    k: usize,
    (nominal_inputs, nominal): (&[f64], &Row),
    shifted: &[(Row, Row)],
    notes: &mut Vec<String>,
) -> OutputStudy {
    let d = p.design.dimensions;
    let h = ELASTICITY_STEP;
    let voltages = p.evaluator.outputs.voltages_v.len();
    let key = p.evaluator.outputs.keys[k];
    let voltage = voltage_of(k, voltages);
    let ab: Vec<&Row> = rows
        .iter()
        .filter(|r| r.index % (d + 2) == 0 || r.index % (d + 2) == d + 1)
        .filter(|r| r.values[k].is_some())
        .collect();
    let values: Vec<f64> = ab.iter().filter_map(|r| r.values[k]).collect();
    let fraction = |f: &dyn Fn(&Row) -> bool| {
        if ab.is_empty() {
            0.0
        } else {
            ab.iter().filter(|r| f(r)).count() as f64 / ab.len() as f64
        }
    };
    let branch = |r: &Row| voltage.and_then(|v| r.branches.get(v).copied());
    let counts = branch_counts(&ab, branch);
    let full: Vec<Block> = rows
        .chunks_exact(d + 2)
        .filter_map(|c| {
            let y: Option<Vec<f64>> = c.iter().map(|r| r.values[k]).collect();
            y.map(|y| blocks(&y, d).remove(0))
        })
        .collect();
    let summary = summarise(&values);
    let varies = summary
        .as_ref()
        .is_some_and(|s| s.std > NO_SPREAD * s.mean.abs().max(f64::MIN_POSITIVE));
    let base_points = rows.len() / (d + 2);
    let indices = output_indices(p, k, &key.key(), (varies, &full, base_points), notes);
    let y0 = nominal.values[k];
    let elasticities = shifted
        .iter()
        .enumerate()
        .map(|(j, (up, down))| match (y0, up.values[k], down.values[k]) {
            (Some(y0), Some(a), Some(b)) if y0 != 0.0 && nominal_inputs[j] != 0.0 => {
                Some((a - b) / (2.0 * h * y0))
            }
            _ => None,
        })
        .collect();
    OutputStudy {
        output: key.key(),
        unit: key.unit().to_string(),
        nominal: y0,
        paper: p.evaluator.targets.get(key).map(|t| t.value),
        distribution: summary,
        invalid_fraction: fraction(&|r| !r.valid[k]),
        jump_fraction: fraction(&|r| {
            matches!(branch(r), Some(BranchKind::Upper | BranchKind::Lower))
        }),
        branches: counts,
        base_points_used: full.len(),
        indices,
        elasticities,
    }
}

/// The Sobol indices of output `k` (named `key`) over the `full` base points: none, with a
/// note, where the study has too few base samples, where some base point has no answer (the
/// rest are not independent), or where the output does not vary; a negative estimate whose
/// interval covers zero is reported as 0, with a note.
fn output_indices(
    p: &Prepared,
    k: usize,
    key: &str,
    (varies, full, base_points): (bool, &[Block], usize),
    notes: &mut Vec<String>,
) -> Option<Vec<IndexRow>> {
    let n = p.design.base_samples;
    let indices = if varies && n < MIN_BASE_POINTS {
        notes.push(format!(
            "{}: the study has {n} base samples, fewer than the {MIN_BASE_POINTS} indices need: no indices (give --base-samples {MIN_BASE_POINTS} or more)",
            key
        ));
        None
    } else if varies && full.len() < base_points {
        notes.push(format!(
            "{}: {} of {base_points} base points have a row without an answer: the rest are a sample conditioned on success, on which the inputs are not independent, so indices computed on it are not Sobol indices; none reported (the success indicator's indices say which inputs decide whether there is an answer)",
            key,
            base_points - full.len()
        ));
        None
    } else if varies {
        sobol_indices(
            full,
            p.settings.resamples,
            u64::from(p.settings.seed) << 8 | k as u64,
        )
    } else {
        notes.push(format!(
            "{}: no spread (std below {NO_SPREAD} of the mean): no indices",
            key
        ));
        None
    };
    indices.map(|ix| {
        ix.iter()
            .zip(&p.inputs)
            .map(|(x, input)| {
                let (s1, st) = (reported(x.s1, x.s1_conf), reported(x.st, x.st_conf));
                for (name, r) in [("S1", s1), ("ST", st)] {
                    if r.clamped {
                        notes.push(format!(
                            "{} / {}: {name} estimated negative with an interval covering zero: reported as 0",
                            key,
                            input.name
                        ));
                    }
                }
                IndexRow {
                    input: input.name.clone(),
                    s1,
                    st,
                }
            })
            .collect()
    })
}

/// How many of the rows `ab` lie on each branch at the output's voltage (`branch` of a row).
fn branch_counts(ab: &[&Row], branch: impl Fn(&Row) -> Option<BranchKind>) -> BranchCounts {
    let mut counts = BranchCounts::default();
    for r in ab {
        match branch(r) {
            Some(BranchKind::Upper) => counts.upper += 1,
            Some(BranchKind::Lower) => counts.lower += 1,
            Some(BranchKind::Single) | None => counts.single += 1,
        }
    }
    counts
}

/// The voltage (index into the study's voltages) output k is computed at: f1 none, then tip
/// and flapping angle per voltage, lift per voltage, thrust and payload at the highest.
fn voltage_of(k: usize, voltages: usize) -> Option<usize> {
    match k {
        0 => None,
        k if k <= 2 * voltages => Some((k - 1) / 2),
        k if k <= 3 * voltages => Some(k - 1 - 2 * voltages),
        _ => Some(voltages - 1),
    }
}

/// The whole study of `variant`: every row on every core, then [`assemble`]; `progress` gets
/// the number of rows done of N (D + 2).
pub fn sensitivity(
    inputs: &StudyInputs,
    variant: &str,
    settings: &StudySettings,
    progress: RowProgress,
) -> Result<Study> {
    let p = prepare(inputs, variant, settings)?;
    let rows = p.evaluate(0, p.design.rows(), progress);
    assemble(&p, &rows)
}
