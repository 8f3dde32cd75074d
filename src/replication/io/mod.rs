//! Writing results: tables (polars CSV) and charts (plotters SVG and PNG), staged for the
//! core's atomic writes ([`piezowing_core::files::atomic`]).

pub mod plot;
pub mod table;
