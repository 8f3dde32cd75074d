//! How a run spreads its work over the cores: the heavy cells of the run's context that the
//! selected entries read are computed first, each as one job, the heaviest first, then the
//! entries; each core takes the next job as soon as it is free (greedy list scheduling).
//!
//! Two rules keep this free of waits that cannot end. A cell's computation never waits on the
//! thread pool (no `par_iter` or `join` inside a cell: a waiting worker may run another job
//! that asks for the cell it is computing, and then waits on itself); a job that reads a cell
//! another core is still computing waits for it, which costs time but cannot deadlock, and
//! the order below makes it rare. Every result is the same whatever the schedule: the cells
//! are pure functions of the inputs, and the entries' products come back in registry order.

use std::sync::atomic::{AtomicUsize, Ordering};

/// A heavy cell of one configuration's `Context` (the computations beyond the cubic single
/// mode, from a tenth of a second to more than one on this machine).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Heavy {
    /// `Context::continuation`.
    Continuation,
    /// `Context::continuation_all_terms`.
    ContinuationAllTerms,
    /// `Context::slow_sweep`.
    SlowSweep,
    /// `Context::exact_at_drive`.
    ExactAtDrive,
    /// `Context::exact_convergence`.
    ExactConvergence,
    /// `Context::exact_response`.
    ExactResponse,
    /// `Context::exact_calibrated`.
    ExactCalibrated,
    /// `Context::modes_at_drive`.
    ModesAtDrive,
    /// `Context::modes_response` with `converged`.
    ModesResponse { converged: bool },
}

/// A heavy cell and its configuration.
pub type HeavyCell = (Heavy, &'static str);

/// A job of a run: a heavy cell, or a registry entry (by name).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Job {
    Cell(HeavyCell),
    Entry(&'static str),
}

use Heavy::*;
use Job::{Cell, Entry};

/// The order in which a run starts its jobs: the heavy cells and the entries with long work of
/// their own (beyond the cells they read), the longest first, as `PIEZOWING_TIMING=1
/// piezowing figures` measures them on the paper's files. A longest-first order keeps both
/// cores busy to the end; any other order gives the same results, later. The entries not
/// named here follow, in registry order.
pub const ORDER: &[Job] = &[
    Cell((ExactCalibrated, "paper")),
    Cell((ModesResponse { converged: true }, "consistent")),
    Cell((ExactResponse, "paper")),
    Entry("headline"),
    Cell((ExactAtDrive, "paper")),
    Cell((Continuation, "paper")),
    Cell((ModesResponse { converged: true }, "paper")),
    Cell((ExactResponse, "consistent")),
    Cell((ExactConvergence, "paper")),
    Cell((Continuation, "consistent")),
    Entry("validity_map_paper"),
    Entry("validity_map_consistent"),
    Cell((ExactAtDrive, "consistent")),
    Cell((ModesAtDrive, "consistent")),
    Cell((ExactConvergence, "consistent")),
    Cell((ContinuationAllTerms, "paper")),
    Cell((ContinuationAllTerms, "consistent")),
    Cell((ModesAtDrive, "paper")),
    Cell((SlowSweep, "paper")),
    Cell((SlowSweep, "consistent")),
    Cell((ModesResponse { converged: false }, "paper")),
    Cell((ModesResponse { converged: false }, "consistent")),
    Cell((ExactCalibrated, "consistent")),
];

/// The jobs of a run that builds `entries` (name and the heavy cells it reads), in the order
/// they start: [`ORDER`]'s cells that some entry reads and its entries that are built, then
/// the other entries in the order given.
pub fn jobs(entries: &[(&'static str, &'static [HeavyCell])]) -> Vec<Job> {
    let built = |name: &str| entries.iter().any(|(n, _)| *n == name);
    let read = |cell: &HeavyCell| entries.iter().any(|(_, reads)| reads.contains(cell));
    let mut out: Vec<Job> = ORDER
        .iter()
        .copied()
        .filter(|job| match job {
            Cell(cell) => read(cell),
            Entry(name) => built(name),
        })
        .collect();
    for (name, reads) in entries {
        for cell in reads.iter() {
            if !out.contains(&Cell(*cell)) {
                out.push(Cell(*cell));
            }
        }
        if !out.contains(&Entry(name)) {
            out.push(Entry(name));
        }
    }
    out
}

/// Run `job(0)`, …, `job(count − 1)` on every thread of the pool, each thread taking the next
/// index as soon as it is free: the jobs start in index order.
pub fn in_order(count: usize, job: impl Fn(usize) + Sync) {
    let next = AtomicUsize::new(0);
    let threads = rayon::current_num_threads().clamp(1, count.max(1));
    rayon::scope(|s| {
        for _ in 0..threads {
            s.spawn(|_| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= count {
                    break;
                }
                job(i);
            });
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    #[test]
    fn every_job_runs_once_and_they_start_in_order_on_one_thread() {
        let seen = Mutex::new(vec![]);
        rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| in_order(5, |i| seen.lock().unwrap().push(i)));
        assert_eq!(*seen.lock().unwrap(), vec![0, 1, 2, 3, 4]);
        let count = AtomicUsize::new(0);
        in_order(100, |_| {
            count.fetch_add(1, Ordering::Relaxed);
        });
        assert_eq!(count.load(Ordering::Relaxed), 100);
        in_order(0, |_| panic!("no job"));
    }

    #[test]
    fn the_order_names_each_job_once() {
        for (i, a) in ORDER.iter().enumerate() {
            assert!(!ORDER[i + 1..].contains(a), "{a:?} twice");
        }
    }

    #[test]
    fn a_run_computes_the_cells_its_entries_read_and_no_other() {
        const FORMS: &[HeavyCell] = &[(ExactResponse, "paper"), (Continuation, "paper")];
        const OWN: &[HeavyCell] = &[(Continuation, "mine")];
        let jobs = jobs(&[("fig06", &[]), ("model_forms_paper", FORMS), ("own", OWN)]);
        assert_eq!(
            jobs,
            vec![
                Cell((ExactResponse, "paper")),
                Cell((Continuation, "paper")),
                Entry("fig06"),
                Entry("model_forms_paper"),
                Cell((Continuation, "mine")),
                Entry("own"),
            ]
        );
        let all = super::jobs(&[("headline", &[]), ("validity_map_paper", &[])]);
        assert_eq!(all, vec![Entry("headline"), Entry("validity_map_paper")]);
    }
}
