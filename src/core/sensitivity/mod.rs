//! Global sensitivity and uncertainty of the headline numbers (issue 18): which uncertain
//! input drives which number, and how widely each number can move.
//!
//! | module | content |
//! |---|---|
//! | [`saltelli`] | Saltelli's design over a scrambled Sobol sequence |
//! | [`indices`] | S1 (Saltelli 2010), ST (Jansen 1999), bootstrap intervals |
//! | [`evaluate`] | one sample of the wing: its headline numbers, verdicts and branches |
//! | [`study`] | a configuration's study assembled from its rows |
//! | [`summary`] | one output's distribution: mean, spread, quantiles, histogram |
//! | [`shard`] | the same study in shards, and their merge |
//!
//! The estimators (`saltelli`, `indices`, and the inputs' distributions in the crate's
//! `distributions`, which the uncertainty file's inputs name) are generic (no polars, no wing)
//! and tested against closed forms; they sit here rather than in a crate of their own because
//! they are small and the core already compiles rand_pcg and sobol_burley only
//! for them.

pub mod evaluate;
pub mod indices;
pub mod saltelli;
pub mod shard;
pub mod study;
pub mod success;
pub mod summary;

pub use shard::{merge_shards, read_shard, run_shard, write_shard, Shard, ShardSpec};
pub use study::{sensitivity, RowProgress, Study, StudyInputs, StudySettings};
