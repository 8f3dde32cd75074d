//! # piezowing-replication
//!
//! The replication pipeline on top of the light core (`piezowing-core`): the registry of
//! figures, the report and the book's fragments, and the writers of CSV (polars) and charts
//! (plotters). It computes nothing the core does not: each entry asks the core and writes
//! the answer.
//!
//! | module | content |
//! |---|---|
//! | [`figures`] | the registry of everything written: Figs. 6–15, beyond, the report |
//! | [`product`] | what an entry writes, and where |
//! | [`report`] | headline numbers, tables and the book's fragments |
//! | [`io`] | CSV tables (polars), SVG/PNG charts (plotters) |
//! | [`map_files`] | a response map's CSV, SVG and PNG |
//! | [`sensitivity_files`] | a sensitivity study run and written: CSVs, sidecar, figures |

pub mod figures;
pub mod io;
pub mod map_files;
pub mod product;
pub mod report;
pub mod sensitivity_files;

pub use piezowing_model as model;
