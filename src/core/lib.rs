//! # piezowing-core
//!
//! The light core every face shares: the parameter files and their validation, their
//! resolution into a settled model, the typed questions and answers with their verdicts, and
//! the studies that compute (design, maps, sensitivity). It holds no polars and no plotters and
//! builds for `wasm32-unknown-unknown`: the command line calls it natively, the book's explorer
//! in the browser. The pipeline crate (`piezowing-replication`) writes its answers as figures,
//! CSV and the book's fragments.
//!
//! | module | content |
//! |---|---|
//! | [`api`] | one function per question: a typed request in, a typed answer with its validity out |
//! | [`inputs`] | parameter files found at run time, validated once |
//! | [`resolve`] | a configuration with its damping settled |
//! | [`context`] | one run's inputs, resolved once |
//! | [`schedule`] | how a run spreads its cells and entries over the cores |
//! | [`quantities`] | the typed keys of the headline numbers |
//! | [`headline`] | the headline numbers, typed, each with its kind and its verdict |
//! | [`beyond`] | the numbers beyond the paper's model, each with its verdict |
//! | [`air`] | the air's damping of the wing (DeLaurier) |
//! | [`uvlm`] | the vortex lattice's cases on a settled configuration |
//! | [`model_forms`] | the model forms (single mode, N modes, exact wing), each answer with its verdict |
//! | [`distributions`] | the bounded distributions of uncertain inputs, the inverse normal CDF (AS 241) |
//! | [`search`] | the structural and aerodynamic option searches |
//! | [`design`] | the design search: a wing that reaches a target under given bounds |
//! | [`map`] | response maps over drive frequency × voltage, both sweep directions |
//! | [`sensitivity`] | Sobol indices and distributions of the headline numbers, sharded |
//! | [`files`] | atomic writes, and the digest of the sources that compute the committed studies |

pub mod air;
pub mod api;
pub mod beyond;
pub mod context;
pub mod design;
pub mod distributions;
pub mod files;
pub mod headline;
pub mod inputs;
pub mod map;
pub mod model_forms;
pub mod quantities;
pub mod resolve;
pub mod schedule;
pub mod search;
pub mod sensitivity;
pub mod uvlm;

pub use piezowing_model as model;
