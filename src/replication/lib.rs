//! # piezowing-replication
//!
//! The replication pipeline on top of the model crate: the parameter files and their
//! validation, one run's context, the option searches, the registry of figures and the
//! report, and the writers of CSV (polars) and charts (plotters).
//!
//! | module | content |
//! |---|---|
//! | [`api`] | one function per question: a typed request in, a typed answer with its validity out |
//! | [`inputs`] | parameter files found at run time, validated once |
//! | [`quantities`] | the typed keys of the headline numbers |
//! | [`headline`] | the headline numbers, typed, each with its kind and its verdict |
//! | [`distributions`] | the bounded distributions of uncertain inputs, the inverse normal CDF (AS 241) |
//! | [`resolve`] | a configuration with its damping settled |
//! | [`context`] | one run's inputs, resolved once |
//! | [`schedule`] | how a run spreads its cells and entries over the cores |
//! | [`search`] | the structural and aerodynamic option searches |
//! | [`design`] | the design search: a wing that reaches a target under given bounds |
//! | [`figures`] | the registry of everything written: Figs. 6–15, beyond, the report |
//! | [`product`] | what an entry writes, and where |
//! | [`report`] | headline numbers, tables and the book's fragments |
//! | [`io`] | CSV, SVG/PNG, atomic writes |
//! | [`map`] | response maps over drive frequency × voltage, both sweep directions |
//! | [`model_forms`] | the model forms (single mode, N modes, exact wing), each answer with its verdict |

pub mod air;
pub mod api;
pub mod beyond;
pub mod context;
pub mod design;
pub mod distributions;
pub mod figures;
pub mod headline;
pub mod inputs;
pub mod io;
pub mod map;
pub mod model_forms;
pub mod product;
pub mod quantities;
pub mod report;
pub mod resolve;
pub mod schedule;
pub mod search;
pub mod sensitivity;
pub mod uvlm;

pub use piezowing_model as model;
