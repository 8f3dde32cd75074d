//! A study split into shards for a cluster: shard K of N evaluates the design rows
//! [K·M/N, (K+1)·M/N) of M = N_base (D + 2) and writes them, with the study's input digest, to
//! a JSON-lines file (a header line, then one row per line, each number as the bits of its
//! f64 so that nothing is lost in the text). [`merge_shards`] checks the digests and that the
//! shards cover every row once, and assembles the study exactly as the unsharded run does. A
//! shard is written atomically: a killed shard leaves no file, and is rerun alone. Its header
//! also carries its cost (wall time and cores), which the merge sums into the study's record.

use std::path::Path;

use serde::{Deserialize, Serialize};

use piezowing_model::error::{Error, Result};

use super::evaluate::{BranchKind, Row};
use super::study::{assemble, prepare, RowProgress, Study, StudyInputs, StudySettings};
use crate::files::atomic::write_atomic;

/// The first line's format tag.
pub const SHARD_FORMAT: &str = "piezowing-sensitivity-shard/2";

/// Largest shard file read (bytes): a row takes about 0.5 kB, so this holds some two million
/// rows (a study of 2^16 base samples over 30 inputs); `/dev/zero` or a stray file is refused.
pub const MAX_SHARD_BYTES: u64 = 1 << 30;

/// Shard K of N.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardSpec {
    pub k: usize,
    pub n: usize,
}

impl ShardSpec {
    /// Parse `K/N` (0 ≤ K < N).
    pub fn parse(text: &str) -> Result<Self> {
        let bad = || Error::invalid("--shard", text, "must be K/N with 0 <= K < N, e.g. 0/4");
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if n == 0 || k >= n {
            return Err(bad());
        }
        Ok(Self { k, n })
    }

    /// Its rows [K·M/N, (K+1)·M/N) of M.
    pub fn rows(&self, total: usize) -> (usize, usize) {
        (self.k * total / self.n, (self.k + 1) * total / self.n)
    }
}

/// The header line of a shard file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardHeader {
    pub format: String,
    pub digest: String,
    pub variant: String,
    pub settings: StudySettings,
    pub shard: ShardSpec,
    pub rows_total: usize,
    pub from: usize,
    pub to: usize,
    /// The shard's wall time (s: its preparation and rows) and the cores it had, its cost: a
    /// note, not part of the digest (two runs of one shard differ in it, never in a row).
    pub wall_time_s: f64,
    pub cores: usize,
}

/// A row as stored: each value as the bits of its f64.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StoredRow {
    index: usize,
    bits: Vec<Option<u64>>,
    valid: Vec<bool>,
    branches: Vec<BranchKind>,
    error: Option<String>,
}

/// The evaluated rows of one shard.
#[derive(Debug, Clone, PartialEq)]
pub struct Shard {
    pub header: ShardHeader,
    pub rows: Vec<Row>,
}

/// Evaluate shard `spec` of the study of `variant`.
pub fn run_shard(
    inputs: &StudyInputs,
    variant: &str,
    settings: &StudySettings,
    spec: ShardSpec,
    progress: RowProgress,
) -> Result<Shard> {
    let start = std::time::Instant::now();
    let p = prepare(inputs, variant, settings)?;
    let total = p.design.rows();
    let (from, to) = spec.rows(total);
    let rows = p.evaluate(from, to, progress);
    Ok(Shard {
        header: ShardHeader {
            format: SHARD_FORMAT.into(),
            digest: p.digest.clone(),
            variant: variant.into(),
            settings: *settings,
            shard: spec,
            rows_total: total,
            from,
            to,
            wall_time_s: start.elapsed().as_secs_f64(),
            cores: rayon::current_num_threads(),
        },
        rows,
    })
}

/// A shard as JSON lines.
pub fn shard_bytes(shard: &Shard) -> Result<Vec<u8>> {
    let fail = |e: serde_json::Error| Error::Write {
        path: "shard".into(),
        message: e.to_string(),
    };
    let mut out = serde_json::to_string(&shard.header).map_err(fail)?;
    out.push('\n');
    for r in &shard.rows {
        let stored = StoredRow {
            index: r.index,
            bits: r.values.iter().map(|v| v.map(f64::to_bits)).collect(),
            valid: r.valid.clone(),
            branches: r.branches.clone(),
            error: r.error.clone(),
        };
        out += &serde_json::to_string(&stored).map_err(fail)?;
        out.push('\n');
    }
    Ok(out.into_bytes())
}

/// Write a shard file atomically; returns whether it replaced one.
pub fn write_shard(path: &Path, shard: &Shard) -> Result<bool> {
    write_atomic(path, &shard_bytes(shard)?)
}

/// Read a shard file.
pub fn read_shard(path: &Path) -> Result<Shard> {
    let name = path.display().to_string();
    let unreadable = |message: String| Error::Unreadable {
        file: name.clone(),
        message,
    };
    let text = crate::inputs::source::read_bounded(path, MAX_SHARD_BYTES, "a shard file")?.text;
    let mut lines = text.lines();
    let header: ShardHeader = serde_json::from_str(lines.next().unwrap_or(""))
        .map_err(|e| unreadable(format!("header: {e}")))?;
    if header.format != SHARD_FORMAT {
        return Err(unreadable(format!(
            "format {:?}, expected {SHARD_FORMAT:?}",
            header.format
        )));
    }
    let mut rows = vec![];
    for (i, line) in lines.enumerate() {
        let s: StoredRow = serde_json::from_str(line)
            .map_err(|e| unreadable(format!("row line {}: {e}", i + 2)))?;
        rows.push(Row {
            index: s.index,
            values: s.bits.iter().map(|b| b.map(f64::from_bits)).collect(),
            valid: s.valid,
            branches: s.branches,
            error: s.error,
        });
    }
    if header.to < header.from || header.to > header.rows_total || header.shard.k >= header.shard.n
    {
        return Err(unreadable(format!(
            "header: rows {}..{} of {} (shard {}/{}) is not a shard's range",
            header.from, header.to, header.rows_total, header.shard.k, header.shard.n
        )));
    }
    if rows.len() != header.to - header.from
        || rows
            .iter()
            .enumerate()
            .any(|(i, r)| r.index != header.from + i)
    {
        return Err(unreadable(format!(
            "holds {} rows, expected rows {}..{} in order (a truncated file: rerun shard {}/{})",
            rows.len(),
            header.from,
            header.to,
            header.shard.k,
            header.shard.n
        )));
    }
    Ok(Shard { header, rows })
}

/// Merge shards into the study: every shard of the same inputs (digest), together covering
/// each row of the design once; the result equals the unsharded [`super::study::sensitivity`].
pub fn merge_shards(
    inputs: &StudyInputs,
    variant: &str,
    settings: &StudySettings,
    shards: &[Shard],
) -> Result<Study> {
    let p = prepare(inputs, variant, settings)?;
    let mut sorted: Vec<&Shard> = shards.iter().collect();
    sorted.sort_by_key(|s| s.header.from);
    for s in &sorted {
        if s.header.digest != p.digest {
            return Err(Error::invalid(
                format!("shard {}/{}", s.header.shard.k, s.header.shard.n),
                &s.header.digest,
                format!(
                    "was computed from other inputs (this study's digest is {}): rerun it",
                    p.digest
                ),
            ));
        }
    }
    let mut next = 0;
    let mut rows = Vec::with_capacity(p.design.rows());
    for s in &sorted {
        if s.header.from != next {
            return Err(Error::invalid(
                "shards",
                format!("rows {}..{}", next, s.header.from),
                "are missing or overlap: run the shard that holds them",
            ));
        }
        // A row of another shape (an edited file whose digest was kept) is refused here, not
        // found by an index out of range in the indices.
        let outputs = p.evaluator.outputs.keys.len();
        let voltages = p.evaluator.outputs.voltages_v.len();
        if let Some(r) = s.rows.iter().find(|r| {
            r.values.len() != outputs || r.valid.len() != outputs || r.branches.len() > voltages
        }) {
            return Err(Error::invalid(
                format!("shard {}/{}", s.header.shard.k, s.header.shard.n),
                format!("row {}", r.index),
                format!("must hold {outputs} outputs and their verdicts (an edited or damaged file: rerun the shard)"),
            ));
        }
        rows.extend(s.rows.iter().cloned());
        next = s.header.to;
    }
    if next != p.design.rows() {
        return Err(Error::invalid(
            "shards",
            format!("rows {next}..{}", p.design.rows()),
            "are missing: run the shard that holds them",
        ));
    }
    assemble(&p, &rows)
}
