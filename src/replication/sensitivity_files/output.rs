//! The study's files: `sensitivity_<variant>.csv` (`output,input,S1,S1_conf,ST,ST_conf`),
//! `uncertainty_<variant>.csv` (`output,unit,nominal,mean,std,q05,q50,q95,paper,
//! invalid_fraction`), the whole study as JSON (notes, failures, branches, elasticities) and
//! the figures; and the staleness check of committed results by their input digest, recorded
//! with the command that made them in a sidecar (`data/sensitivity.toml`).

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use piezowing_model::error::{Error, Result};

use super::figure::stage_figures;
use crate::io::table::{csv_bytes, Table};
use piezowing_core::files::atomic::{commit_all, stage_bytes, Staged};
use piezowing_core::sensitivity::shard::Shard;
use piezowing_core::sensitivity::study::{digest, Study, StudyInputs, StudySettings};

/// The indices as a table, one row per output × input (empty where an output has none), and
/// the success indicator's (`success`) where some rows have no answer.
pub fn sensitivity_table(study: &Study) -> Table {
    let (mut out, mut input) = (vec![], vec![]);
    let mut cols: [Vec<Option<f64>>; 4] = Default::default();
    // The outputs, then the success indicator where rows can fail.
    let success = study.success.as_ref().map(|s| {
        (
            piezowing_core::sensitivity::success::SUCCESS_OUTPUT.to_string(),
            &s.indices,
        )
    });
    let every = study
        .outputs
        .iter()
        .map(|o| (o.output.clone(), &o.indices))
        .chain(success);
    for (name, indices) in every {
        for (j, i) in study.inputs.iter().enumerate() {
            out.push(name.clone());
            input.push(i.name.clone());
            let r = indices.as_ref().map(|ix| &ix[j]);
            cols[0].push(r.map(|r| r.s1.value));
            cols[1].push(r.map(|r| r.s1.conf));
            cols[2].push(r.map(|r| r.st.value));
            cols[3].push(r.map(|r| r.st.conf));
        }
    }
    let [s1, s1c, st, stc] = cols;
    Table::new(&format!("sensitivity_{}", study.name()))
        .text("output", out)
        .text("input", input)
        .optional("S1", s1)
        .optional("S1_conf", s1c)
        .optional("ST", st)
        .optional("ST_conf", stc)
}

/// The distributions as a table, one row per output.
pub fn uncertainty_table(study: &Study) -> Table {
    let o = &study.outputs;
    let dist = |f: fn(&piezowing_core::sensitivity::summary::Summary) -> f64| {
        o.iter().map(|x| x.distribution.as_ref().map(f)).collect()
    };
    Table::new(&format!("uncertainty_{}", study.name()))
        .text("output", o.iter().map(|x| x.output.clone()).collect())
        .text("unit", o.iter().map(|x| x.unit.clone()).collect())
        .optional("nominal", o.iter().map(|x| x.nominal).collect())
        .optional("mean", dist(|s| s.mean))
        .optional("std", dist(|s| s.std))
        .optional("q05", dist(|s| s.q05))
        .optional("q50", dist(|s| s.q50))
        .optional("q95", dist(|s| s.q95))
        .optional("paper", o.iter().map(|x| x.paper).collect())
        .float(
            "invalid_fraction",
            o.iter().map(|x| x.invalid_fraction).collect(),
        )
}

/// Write the study's CSVs, its JSON and its figures into `dir`, as one set.
pub fn write_study(study: &Study, dir: &Path) -> Result<()> {
    commit_all(stage_study(study, dir)?).map(|_| ())
}

/// The study's CSVs, its JSON and its figures in `dir` under temporary names ([`Staged`]), to
/// be put in place as one set ([`commit_all`]).
pub fn stage_study(study: &Study, dir: &Path) -> Result<Vec<Staged>> {
    let v = &study.name();
    let mut files = vec![
        stage_bytes(
            &dir.join(format!("sensitivity_{v}.csv")),
            &csv_bytes(&sensitivity_table(study))?,
        )?,
        stage_bytes(
            &dir.join(format!("uncertainty_{v}.csv")),
            &csv_bytes(&uncertainty_table(study))?,
        )?,
    ];
    let json = serde_json::to_string_pretty(study).map_err(|e| Error::Write {
        path: format!("sensitivity_{v}.json"),
        message: e.to_string(),
    })?;
    files.push(stage_bytes(
        &dir.join(format!("sensitivity_{v}.json")),
        (json + "\n").as_bytes(),
    )?);
    files.extend(stage_figures(study, dir)?);
    Ok(files)
}

/// One configuration's entry in the sidecar: what made the committed files.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Record {
    /// The command that wrote the files.
    pub command: String,
    pub settings: StudySettings,
    /// The input digest of the study ([`digest`]).
    pub digest: String,
    /// Wall time of the run (s) and the cores it had: a note, not part of the digest. For a
    /// study merged from shards, its cost: the sum of the shards' wall times and the most
    /// cores a shard had (`shards` counts them), not the merge's own.
    pub wall_time_s: f64,
    pub cores: usize,
    /// The number of shards a merged study was run in (absent for a whole run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shards: Option<usize>,
}

/// What a study cost, as its [`Record`] states it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StudyCost {
    pub wall_time_s: f64,
    pub cores: usize,
    pub shards: Option<usize>,
}

impl StudyCost {
    /// A whole run in this process that took `wall_time_s`, on rayon's threads.
    pub fn this_run(wall_time_s: f64) -> Self {
        Self {
            wall_time_s,
            cores: rayon::current_num_threads(),
            shards: None,
        }
    }

    /// A study merged from `shards`: their wall times summed, the most cores one had.
    pub fn of_shards(shards: &[Shard]) -> Self {
        Self {
            wall_time_s: shards.iter().map(|s| s.header.wall_time_s).sum(),
            cores: shards.iter().map(|s| s.header.cores).max().unwrap_or(0),
            shards: Some(shards.len()),
        }
    }
}

impl Record {
    /// The `--set KEY=VALUE` overrides of the recorded command (a study may change a
    /// numerical setting of the wing file): the inputs its digest was taken of are the wing
    /// file with these applied.
    pub fn overrides(&self) -> Vec<String> {
        let words: Vec<&str> = self.command.split_whitespace().collect();
        words
            .windows(2)
            .filter(|w| w[0] == "--set")
            .map(|w| w[1].to_string())
            .collect()
    }
}

/// The sidecar: a record per configuration.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sidecar {
    pub studies: BTreeMap<String, Record>,
}

/// Read a sidecar (absent: empty).
pub fn read_sidecar(path: &Path) -> Result<Sidecar> {
    if !path.exists() {
        return Ok(Sidecar::default());
    }
    let text = piezowing_core::inputs::source::read_file(path)?.text;
    toml::from_str(&text).map_err(|e| Error::Unreadable {
        file: path.display().to_string(),
        message: e.to_string(),
    })
}

/// Record `study` (made by `command` at `cost`) in the sidecar at `path`, keeping the other
/// configurations' records.
pub fn record_study(path: &Path, study: &Study, command: &str, cost: StudyCost) -> Result<()> {
    stage_record(path, study, command, cost)?
        .commit()
        .map(|_| ())
}

/// [`record_study`] under a temporary name ([`Staged`]), to be put in place with the study's
/// files.
pub fn stage_record(path: &Path, study: &Study, command: &str, cost: StudyCost) -> Result<Staged> {
    let mut s = read_sidecar(path)?;
    s.studies.insert(
        study.name(),
        Record {
            command: command.into(),
            settings: study.settings,
            digest: study.digest.clone(),
            wall_time_s: (cost.wall_time_s * 10.0).round() / 10.0,
            cores: cost.cores,
            shards: cost.shards,
        },
    );
    let text = toml::to_string(&s).map_err(|e| Error::Write {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    let head = "# Written by `piezowing sensitivity` (src/replication/sensitivity_files/output.rs): the command,\n\
                # settings and input digest behind each committed data/sensitivity_*.csv and\n\
                # data/uncertainty_*.csv. `make figures` does not rerun the study; it checks the digest.\n";
    stage_bytes(path, format!("{head}{text}").as_bytes())
}

/// Whether the committed study of `variant` is current: the sidecar records it, and the
/// digest of today's inputs with the recorded settings equals the recorded digest.
pub fn is_current(sidecar: &Sidecar, inputs: &StudyInputs, variant: &str) -> bool {
    sidecar
        .studies
        .get(variant)
        .is_some_and(|r| digest(inputs, variant, &r.settings) == r.digest)
}
