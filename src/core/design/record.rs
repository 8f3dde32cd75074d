//! The committed design study: `piezowing design --record DIR` writes the search's rows of
//! `data/beyond.csv` with the command, the wall time and the digest of its inputs to
//! `DIR/design_consistent.toml`. The search takes seconds to minutes, too long for
//! `make figures`, which reads the record instead and takes its rows only while the digest
//! equals that of today's inputs (a stale record is left out with a warning, and a test fails).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use piezowing_model::error::{Error, Result};
use piezowing_model::validity::{Check, Validity, ALL_CHECKS};

use super::bounds::DesignBounds;
use super::rows::{design_rows, static_name};
use super::DesignOutcome;
use crate::files::atomic::write_atomic;
use crate::files::digest::{fnv1a64, SOURCE_DIGEST};
use crate::headline::{HeadlineValue, ValueKind};
use crate::inputs::case::CaseFile;
use crate::inputs::targets::PaperTargets;
use crate::quantities::Quantity;

/// The record's file name, beside the parameter folder (`data/`).
pub const RECORD_FILE: &str = "design_consistent.toml";

/// The configuration whose rows the record holds (the design's physics).
pub const RECORD_CONFIG: &str = "consistent";

/// One check of a recorded row.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordedCheck {
    pub name: String,
    pub value: f64,
    pub limit: f64,
    pub ok: bool,
}

/// One recorded row of `data/beyond.csv`: its quantity key, its value in the quantity's unit
/// (absent for `design_none`) and its checks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordedRow {
    pub quantity: String,
    pub value: Option<f64>,
    pub checks: Vec<RecordedCheck>,
}

/// The record: the command that made it, its input digest, its cost, and the rows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignRecord {
    pub command: String,
    pub digest: String,
    /// Wall time of the search (s) and the cores it had: a note, not part of the digest.
    pub wall_time_s: f64,
    pub cores: usize,
    pub rows: Vec<RecordedRow>,
    /// The search's target flapping angle (deg).
    #[serde(default)]
    pub target_flap_angle_deg: Option<f64>,
    /// The largest reachable angle against the field limit ([`super::tradeoff`]).
    #[serde(default)]
    pub tradeoff: Vec<super::tradeoff::TradeoffPoint>,
}

/// The input digest of a design search: FNV-1a (64 bit) over the program's version and the
/// digest of the sources that compute it ([`SOURCE_DIGEST`]), the
/// parsed wing file (with the run's changes), the validated design file (without its path)
/// and the paper's targets (the default target is one of them). Not cryptographic: it tells
/// a stale record from a current one.
pub fn design_digest(wing: &CaseFile, bounds: &DesignBounds, targets: &PaperTargets) -> String {
    design_digest_of(SOURCE_DIGEST, wing, bounds, targets)
}

/// [`design_digest`] with the digest of the sources given (a test changes it).
fn design_digest_of(
    sources: &str,
    wing: &CaseFile,
    bounds: &DesignBounds,
    targets: &PaperTargets,
) -> String {
    // Where the files lie is not an input: the design file's path and the target's
    // provenance (which names the targets file's path) are left out.
    let mut bounds = bounds.clone();
    bounds.file.clear();
    bounds.target.source.clear();
    fnv1a64(&format!(
        "piezowing-replication {} {sources}\n{}\n{}\n{:?}",
        env!("CARGO_PKG_VERSION"),
        serde_json::to_string(wing).unwrap_or_default(),
        serde_json::to_string(&bounds).unwrap_or_default(),
        targets.targets,
    ))
}

/// The record of `outcome` and its trade-off, made by `command` in `wall_time_s` seconds.
pub fn record_of(
    outcome: &DesignOutcome,
    tradeoff: Vec<super::tradeoff::TradeoffPoint>,
    command: &str,
    digest: &str,
    wall_time_s: f64,
) -> DesignRecord {
    let result = match outcome {
        DesignOutcome::Found(r) => r,
        DesignOutcome::Unreachable { best, .. } => best,
    };
    let rows = design_rows(outcome, RECORD_CONFIG)
        .into_iter()
        .map(|v| RecordedRow {
            quantity: v.quantity.key(),
            value: v.value,
            checks: v
                .validity
                .iter()
                .flat_map(|val| val.checks.iter())
                .map(|c| RecordedCheck {
                    name: c.name.to_string(),
                    value: c.value,
                    limit: c.limit,
                    ok: c.ok,
                })
                .collect(),
        })
        .collect();
    DesignRecord {
        command: command.to_string(),
        digest: digest.to_string(),
        wall_time_s: (wall_time_s * 10.0).round() / 10.0,
        cores: std::thread::available_parallelism().map_or(1, |n| n.get()),
        rows,
        target_flap_angle_deg: Some(result.target_flap_angle_deg),
        tradeoff,
    }
}

/// Write `record` to `dir/RECORD_FILE` (atomically) and return the path.
pub fn write_record(dir: &Path, record: &DesignRecord) -> Result<PathBuf> {
    let path = dir.join(RECORD_FILE);
    let body = toml::to_string(record).map_err(|e| Error::Write {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    let text = format!(
        "# Written by `piezowing design --record` (src/core/design/record.rs): the design\n\
         # search's rows of data/beyond.csv, the command and the digest of its inputs.\n\
         # `make figures` does not rerun the search; it takes these rows while the digest is current.\n\
         {body}"
    );
    write_atomic(&path, text.as_bytes())?;
    Ok(path)
}

/// Read a record; `None` if the file does not exist.
pub fn read_record(path: &Path) -> Result<Option<DesignRecord>> {
    if !path.exists() {
        return Ok(None);
    }
    let text = crate::inputs::source::read_file(path)?.text;
    toml::from_str(&text)
        .map(Some)
        .map_err(|e| Error::Unreadable {
            file: path.display().to_string(),
            message: e.to_string(),
        })
}

/// The record's rows as values of `data/beyond.csv`. A quantity or check the program does not
/// know is an error naming the file and the row (the record was written by another version).
pub fn recorded_rows(record: &DesignRecord, file: &str) -> Result<Vec<HeadlineValue>> {
    record
        .rows
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let bad = |key: String, value: &str, rule: &str| Error::InvalidParameter {
                file: file.to_string(),
                key,
                value: value.to_string(),
                rule: rule.to_string(),
            };
            let quantity = Quantity::parse(&r.quantity).ok_or_else(|| {
                bad(
                    format!("rows[{i}].quantity"),
                    &r.quantity,
                    "a quantity of data/beyond.csv",
                )
            })?;
            let checks = r
                .checks
                .iter()
                .enumerate()
                .map(|(j, c)| {
                    let name = static_name(&c.name).ok_or_else(|| {
                        bad(
                            format!("rows[{i}].checks[{j}].name"),
                            &c.name,
                            "a check, constraint or bound of the design",
                        )
                    })?;
                    let meaning = ALL_CHECKS
                        .iter()
                        .find(|s| s.name == name)
                        .map_or("a constraint of the design", |s| s.meaning);
                    Ok(Check {
                        name,
                        value: c.value,
                        limit: c.limit,
                        ok: c.ok,
                        meaning,
                    })
                })
                .collect::<Result<Vec<_>>>()?;
            Ok(HeadlineValue {
                quantity,
                config: RECORD_CONFIG.to_string(),
                value: r.value,
                kind: ValueKind::Beyond,
                validity: Some(Validity::new(checks)),
            })
        })
        .collect()
}

/// The committed record as a run of the paper's own files finds it.
#[derive(Debug, Clone, PartialEq)]
pub enum Committed {
    /// No record applies: a wing of the user's own (or changed by `--set`), the embedded files
    /// only, or no record beside the parameter folder.
    Absent,
    /// A record of other inputs: its rows are left out (rerun its command).
    Stale(DesignRecord),
    /// A record of today's inputs, with its rows.
    Current {
        record: DesignRecord,
        rows: Vec<HeadlineValue>,
    },
}

/// The committed design record of a run: `RECORD_FILE` beside the parameter folder
/// (`data/design_consistent.toml` for `data/params/`), compared by its digest with the run's
/// inputs. Only a run of the paper's own wing file, unchanged, has one.
pub fn committed(inputs: &crate::context::Inputs) -> Result<Committed> {
    let Some(dir) = inputs.source.dir.as_ref().and_then(|d| d.parent()) else {
        return Ok(Committed::Absent);
    };
    if inputs.own_wing.is_some() {
        return Ok(Committed::Absent);
    }
    let path = dir.join(RECORD_FILE);
    let Some(record) = read_record(&path)? else {
        return Ok(Committed::Absent);
    };
    let wing = crate::inputs::case::load_case_file(&inputs.source.read("wing.toml")?, &[])?;
    let bounds = super::load_bounds(&inputs.source.read(super::DESIGN_FILE)?, &inputs.targets)?;
    if design_digest(&wing, &bounds, &inputs.targets) != record.digest {
        return Ok(Committed::Stale(record));
    }
    let rows = recorded_rows(&record, &path.display().to_string())?;
    Ok(Committed::Current { record, rows })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(quantity: &str, check: &str) -> DesignRecord {
        DesignRecord {
            command: "piezowing design --record data".into(),
            digest: "fnv1a64:0000000000000000".into(),
            wall_time_s: 1.0,
            cores: 2,
            tradeoff: vec![],
            target_flap_angle_deg: None,
            rows: vec![RecordedRow {
                quantity: quantity.into(),
                value: None,
                checks: vec![RecordedCheck {
                    name: check.into(),
                    value: f64::NAN,
                    limit: 0.0,
                    ok: false,
                }],
            }],
        }
    }

    #[test]
    fn a_record_survives_its_file_and_gives_its_rows_back() {
        let dir = std::env::temp_dir().join(format!("piezowing-record-{}", std::process::id()));
        let r = record("design_none", "drive_field");
        let path = write_record(&dir, &r).unwrap();
        let back = read_record(&path).unwrap().unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        // NaN is not equal to itself: compare the text of the two records.
        assert_eq!(
            toml::to_string(&back).unwrap(),
            toml::to_string(&r).unwrap()
        );
        let rows = recorded_rows(&back, "f").unwrap();
        assert_eq!(rows[0].quantity.key(), "design_none");
        let v = rows[0].validity.as_ref().unwrap();
        assert!(!v.ok);
        assert_eq!(v.failures().next().unwrap().name, "drive_field");
    }

    #[test]
    fn an_unknown_row_or_check_is_an_error_naming_it() {
        let e = recorded_rows(&record("design_colour", "drive_field"), "f").unwrap_err();
        assert!(e.to_string().contains("rows[0].quantity"), "{e}");
        let e = recorded_rows(&record("design_none", "luck"), "f").unwrap_err();
        assert!(e.to_string().contains("rows[0].checks[0].name"), "{e}");
    }

    #[test]
    fn a_missing_record_is_none_and_a_bad_one_an_error() {
        let dir = std::env::temp_dir().join(format!("piezowing-record-bad-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        assert_eq!(read_record(&dir.join("absent.toml")).unwrap(), None);
        let bad = dir.join(RECORD_FILE);
        std::fs::write(&bad, "command = 3\n").unwrap();
        let e = read_record(&bad).unwrap_err();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(e.to_string().contains(RECORD_FILE), "{e}");
    }

    #[test]
    fn the_digest_follows_the_sources_that_compute_the_search() {
        use crate::inputs::source::DataSource;
        let source = DataSource::embedded();
        let targets =
            crate::inputs::targets::PaperTargets::load(&source.read("paper_targets.toml").unwrap())
                .unwrap();
        let wing =
            crate::inputs::case::load_case_file(&source.read("wing.toml").unwrap(), &[]).unwrap();
        let bounds =
            super::super::load_bounds(&source.read(super::super::DESIGN_FILE).unwrap(), &targets)
                .unwrap();
        assert!(SOURCE_DIGEST.starts_with("fnv1a64:") && SOURCE_DIGEST.len() == 24);
        let today = design_digest(&wing, &bounds, &targets);
        assert_eq!(
            today,
            design_digest_of(SOURCE_DIGEST, &wing, &bounds, &targets)
        );
        assert_ne!(
            today,
            design_digest_of("fnv1a64:0000000000000000", &wing, &bounds, &targets)
        );
    }
}
