//! The one registry of everything the replication writes: the paper's Figs. 6–15, the figures
//! beyond the paper, and the report. `piezowing figures`, the per-figure binaries, the
//! Makefile and the tests all run entries of [`REGISTRY`]; adding a figure is adding an entry
//! (and its builder).

mod claims;
mod continuation;
mod curves;
mod explorer;
mod flight;
mod forms;
mod micro;
mod response;
mod validity;
mod wing;

pub use crate::product::{Figure, Product};
pub use explorer::explorer_data;

use std::path::Path;
use std::sync::OnceLock;

use piezowing_model::error::{Error, Result};

use piezowing_core::context::Context;
use piezowing_core::files::atomic::{commit_all, remove_stale_temporaries};
use piezowing_core::schedule::{self, Heavy::*, HeavyCell, Job};

/// One entry of the registry.
pub struct Entry {
    /// `fig08`: the paper's figure 8 and nothing else; other names say what they are.
    pub name: &'static str,
    /// One line on what it shows.
    pub what: &'static str,
    pub build: fn(&Context) -> Result<Vec<Product>>,
    /// Whether it reads the flight sweeps ([`Context::flight`]): a run that builds it
    /// computes those first, on every core ([`Context::warm_flight`]).
    pub uses_flight: bool,
    /// The heavy cells of the context it reads on the paper's files (a test checks that they
    /// are exactly these): a run computes them as jobs of their own ([`piezowing_core::schedule`]),
    /// beside the entries. On another wing file an entry may read one more (the model-forms
    /// figure of a configuration that drops k3 draws the all-terms continuation too), which it
    /// then computes itself, later.
    pub reads: &'static [HeavyCell],
}

const BOTH_AT_DRIVE: &[HeavyCell] = &[(ModesAtDrive, "paper"), (ModesAtDrive, "consistent")];

/// The cells of one configuration's model-forms figures, and the all-terms continuation for
/// one that drops k3 (`paper`).
macro_rules! forms_reads {
    ($c:literal $(, $extra:expr)?) => {
        &[
            (ExactAtDrive, $c),
            (ModesAtDrive, $c),
            (Continuation, $c),
            $(($extra, $c),)?
            (ModesResponse { converged: false }, $c),
            (ModesResponse { converged: true }, $c),
            (ExactResponse, $c),
        ]
    };
}

const BEYOND_REPORT_READS: &[HeavyCell] = &[
    (ModesAtDrive, "paper"),
    (ModesAtDrive, "consistent"),
    (Continuation, "paper"),
    (Continuation, "consistent"),
    (SlowSweep, "paper"),
    (SlowSweep, "consistent"),
    (ExactAtDrive, "paper"),
    (ExactAtDrive, "consistent"),
    (ExactConvergence, "paper"),
    (ExactConvergence, "consistent"),
    (ExactCalibrated, "paper"),
    (ExactCalibrated, "consistent"),
    (ContinuationAllTerms, "paper"),
    (ContinuationAllTerms, "consistent"),
];

/// Everything the replication writes, in the order it is written.
pub const REGISTRY: &[Entry] = &[
    Entry {
        name: "fig06",
        what: "paper Fig. 6: microcantilever tip deflection at 0.5 V",
        build: micro::fig06,
        uses_flight: false,
        reads: &[],
    },
    Entry {
        name: "fig07",
        what: "paper Fig. 7: microcantilever tip deflection at 1.5 V",
        build: micro::fig07,
        uses_flight: false,
        reads: &[],
    },
    Entry {
        name: "fig08",
        what: "paper Fig. 8: wing tip deflection at 41 Hz for each voltage",
        build: wing::fig08,
        uses_flight: false,
        reads: &[],
    },
    Entry {
        name: "fig09",
        what: "paper Fig. 9: the flapping angle from the deflected wing, both readings",
        build: wing::fig09,
        uses_flight: false,
        reads: &[],
    },
    Entry {
        name: "fig10",
        what: "paper Fig. 10: flapping angle over one cycle",
        build: wing::fig10,
        uses_flight: false,
        reads: &[],
    },
    Entry {
        name: "freq_response_paper",
        what: "beyond the paper: multiple-scales frequency response of `paper`",
        build: response::paper,
        uses_flight: false,
        reads: &[],
    },
    Entry {
        name: "freq_response_consistent",
        what: "beyond the paper: multiple-scales frequency response of `consistent`",
        build: response::consistent,
        uses_flight: false,
        reads: &[],
    },
    Entry {
        name: "fig11",
        what: "paper Fig. 11: average lift against the flapping-axis pitch",
        build: flight::fig11,
        uses_flight: true,
        reads: &[],
    },
    Entry {
        name: "fig12",
        what: "paper Fig. 12: average thrust against the flapping-axis pitch",
        build: flight::fig12,
        uses_flight: true,
        reads: &[],
    },
    Entry {
        name: "fig13",
        what: "paper Fig. 13: average lift against flight speed",
        build: flight::fig13,
        uses_flight: true,
        reads: &[],
    },
    Entry {
        name: "fig14",
        what: "paper Fig. 14: average thrust against flight speed",
        build: flight::fig14,
        uses_flight: true,
        reads: &[],
    },
    Entry {
        name: "fig15",
        what: "paper Fig. 15: net lift (payload) of a pair against flight speed",
        build: flight::fig15,
        uses_flight: true,
        reads: &[],
    },
    Entry {
        name: "validity_map_paper",
        what: "beyond the paper: where the single-mode model holds over drive frequency and voltage, `paper`",
        build: validity::paper,
        uses_flight: false,
        reads: &[],
    },
    Entry {
        name: "validity_map_consistent",
        what: "beyond the paper: the same for `consistent`",
        build: validity::consistent,
        uses_flight: false,
        reads: &[],
    },
    Entry {
        name: "continuation_paper",
        what: "beyond the paper: periodic orbits of Eq. (11) by continuation, every multiple-scales branch, the backbone and slow sweeps, `paper`",
        build: continuation::continuation_paper,
        uses_flight: false,
        reads: &[(Continuation, "paper"), (SlowSweep, "paper")],
    },
    Entry {
        name: "continuation_consistent",
        what: "beyond the paper: the same for `consistent`",
        build: continuation::continuation_consistent,
        uses_flight: false,
        reads: &[(Continuation, "consistent"), (SlowSweep, "consistent")],
    },
    Entry {
        name: "model_forms_paper",
        what: "beyond the paper: cubic single mode vs N modes vs the exact wing, over voltage at the drive and over frequency at the highest voltage, `paper`",
        build: forms::forms_paper,
        uses_flight: false,
        reads: forms_reads!("paper", ContinuationAllTerms),
    },
    Entry {
        name: "model_forms_consistent",
        what: "beyond the paper: the same for `consistent`",
        build: forms::forms_consistent,
        uses_flight: false,
        reads: forms_reads!("consistent"),
    },
    Entry {
        name: "claims",
        what: "beyond the paper: every quoted number, both configurations over the paper's value",
        build: claims::claims,
        uses_flight: true,
        reads: BOTH_AT_DRIVE,
    },
    Entry {
        name: "explorer",
        what: "the book's explorer: both configurations as resolved, for the WebAssembly module (book/src/explorer/configurations.js)",
        build: explorer::explorer,
        uses_flight: false,
        reads: &[],
    },
    Entry {
        name: "beyond_report",
        what: "beyond the paper: data/beyond.csv (continuation, N modes and the exact wing's numbers with their verdicts), the fragments of 'How far the model holds', and the opening verdict",
        build: crate::report::build_beyond,
        uses_flight: true,
        reads: BEYOND_REPORT_READS,
    },
    Entry {
        name: "headline",
        what: "the replication report: data/headline.csv (the paper's numbers), the option searches, the ablation, the assumption register and the book's generated fragments",
        build: crate::report::build,
        uses_flight: true,
        reads: BOTH_AT_DRIVE,
    },
];

/// The entry named `name`.
pub fn entry(name: &str) -> Result<&'static Entry> {
    REGISTRY.iter().find(|e| e.name == name).ok_or_else(|| {
        Error::invalid(
            "--only",
            name,
            format!(
                "no such output; the registry has: {}",
                REGISTRY
                    .iter()
                    .map(|e| e.name)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )
    })
}

/// Build the named entries (all when `names` is empty) in parallel; the products come back in
/// registry order, so the result does not depend on the threads.
pub fn build(ctx: &Context, names: &[String]) -> Result<Vec<(&'static str, Vec<Product>)>> {
    run(ctx, names, &|_| {}, |name, products| Ok((name, products)))
}

/// The entries [`build`] would build, in registry order.
pub fn selected(names: &[String]) -> Result<Vec<&'static Entry>> {
    if names.is_empty() {
        Ok(REGISTRY.iter().collect())
    } else {
        names.iter().map(|n| entry(n)).collect()
    }
}

/// What [`build_and_write`] wrote, and the outputs it could not build.
#[derive(Debug, Default)]
pub struct WriteOutcome {
    /// The files written, in registry order.
    pub written: Vec<String>,
    /// How many of them replaced a file of the same name.
    pub replaced: usize,
    /// Each output that failed, with its error (only when `partial`; else the run fails).
    pub failed: Vec<(&'static str, Error)>,
}

/// Build the named entries (all when `names` is empty) and write their products under `out`.
/// Each entry's files are written under temporary names by the core that built it, while the
/// others build, and renamed onto their names only once every entry is built, as one set
/// ([`commit_all`]): an interrupted run leaves every previous file in place and no temporary.
/// A failed entry fails the run (every previous file kept), unless `partial` (a user's own
/// wing): then the entries that were built are written and the failed ones listed.
/// `done` is called with each entry's name as it is built (from the worker threads, in the
/// order they finish: for a progress display).
pub fn build_and_write(
    ctx: &Context,
    names: &[String],
    out: &Path,
    partial: bool,
    done: &(dyn Fn(&'static str) + Sync),
) -> Result<WriteOutcome> {
    remove_temporaries(out);
    let built = piezowing_core::context::timed("build", || {
        run_each(ctx, names, done, |_, products| {
            let mut files = vec![];
            let mut staged = vec![];
            for p in &products {
                staged.extend(p.stage(out)?);
                files.extend(p.files());
            }
            Ok((files, staged))
        })
    })?;
    let mut outcome = WriteOutcome::default();
    let mut all = vec![];
    for (name, result) in built {
        match result {
            Ok((files, staged)) => {
                all.extend(staged);
                outcome.written.extend(files);
            }
            // The staged files of the others are dropped (removed) with `all`.
            Err(e) if !partial => return Err(e),
            Err(e) => outcome.failed.push((name, e)),
        }
    }
    piezowing_core::context::timed("write", || {
        outcome.replaced = commit_all(all)?.into_iter().filter(|r| *r).count();
        Ok(outcome)
    })
}

/// Build the entries: the heavy cells they read and the entries themselves as jobs of
/// [`schedule::in_order`], then `finish(name, products)` on the core that built each entry.
/// The results come back in registry order, so they do not depend on the threads; of several
/// failures, the first in that order is reported.
fn run<T: Send + Sync>(
    ctx: &Context,
    names: &[String],
    done: &(dyn Fn(&'static str) + Sync),
    finish: impl Fn(&'static str, Vec<Product>) -> Result<T> + Sync,
) -> Result<Vec<T>> {
    run_each(ctx, names, done, finish)?
        .into_iter()
        .map(|(_, r)| r)
        .collect()
}

/// [`run`], each entry's result apart (in registry order).
#[allow(clippy::type_complexity)]
fn run_each<T: Send + Sync>(
    ctx: &Context,
    names: &[String],
    done: &(dyn Fn(&'static str) + Sync),
    finish: impl Fn(&'static str, Vec<Product>) -> Result<T> + Sync,
) -> Result<Vec<(&'static str, Result<T>)>> {
    let entries = selected(names)?;
    if entries.iter().any(|e| e.uses_flight) {
        ctx.warm_flight();
    }
    let named: Vec<(&'static str, &'static [HeavyCell])> =
        entries.iter().map(|e| (e.name, e.reads)).collect();
    let jobs = schedule::jobs(&named);
    let built: Vec<OnceLock<Result<T>>> = entries.iter().map(|_| OnceLock::new()).collect();
    schedule::in_order(jobs.len(), |j| match jobs[j] {
        Job::Cell(cell) => {
            piezowing_core::context::timed(&format!("cell {cell:?}"), || ctx.compute_cell(cell))
        }
        Job::Entry(name) => {
            let Some(i) = entries.iter().position(|e| e.name == name) else {
                return;
            };
            let e = entries[i];
            let result =
                piezowing_core::context::timed(&format!("entry {name}"), || (e.build)(ctx))
                    .map(|p| own_wing(p, ctx.inputs.own_wing.as_deref()))
                    .and_then(|p| finish(name, p))
                    .map_err(|err| err.context(format!("output `{name}`")));
            let _ = built[i].set(result);
            done(name);
        }
    });
    Ok(entries
        .iter()
        .zip(built)
        .map(|(e, cell)| {
            let r = cell
                .into_inner()
                .unwrap_or_else(|| Err(Error::invalid("output", e.name, "was not built")));
            (e.name, r)
        })
        .collect())
}

/// A run on a wing that is not the paper's names it in every figure's title.
fn own_wing(mut products: Vec<Product>, wing: Option<&str>) -> Vec<Product> {
    if let Some(w) = wing {
        for p in &mut products {
            if let Product::Figure(f) = p {
                f.chart.title = format!("{} — {w}", f.chart.title);
            }
        }
    }
    products
}

/// Remove the temporaries that killed runs left in the output folders under `out`.
fn remove_temporaries(out: &Path) {
    for dir in ["data", "figures", "book/src/generated", "book/src/explorer"] {
        remove_stale_temporaries(&out.join(dir));
    }
}
