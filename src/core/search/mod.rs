//! The coded option searches behind the `paper` configurations: every combination of the
//! named readings, scored against the paper's numbers. Distinct combinations only; run in
//! parallel (each trial is deterministic, so the result does not depend on the threads).

pub mod aero;
pub mod structure;
