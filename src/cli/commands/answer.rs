//! A subcommand's answer printed: its JSON document, or its text with the warnings and notes
//! on standard error, and the lines under a result whose checks failed.

use serde::Serialize;

use piezowing::emit;
use piezowing_core::api::document::{document, to_json};
use piezowing_core::api::Provenance;
use piezowing_replication::model::error::Result;
use piezowing_replication::model::validity::Validity;

/// Print the answer of `command`: its JSON document, or `text` after its warnings and notes
/// on standard error.
pub fn answer<T: Serialize>(
    command: &str,
    json: bool,
    value: &T,
    provenance: Option<&Provenance>,
    text: impl FnOnce() -> String,
) -> Result<()> {
    let doc = document(command, value)?;
    if json {
        return emit(&to_json(&doc)?);
    }
    if let Some(p) = provenance {
        for w in &p.warnings {
            piezowing::warn("piezowing", w);
        }
        for n in &p.notes {
            piezowing::note("piezowing", n);
        }
    }
    emit(&text())
}

/// Lines under a result whose checks failed.
pub fn validity_lines(v: &Validity) -> String {
    v.failures()
        .map(|c| {
            format!(
                "      warning: {} = {:.4} exceeds {} — {}\n",
                c.name,
                c.value,
                piezowing_replication::report::format::fmt_sig(c.limit),
                c.meaning
            )
        })
        .collect()
}
