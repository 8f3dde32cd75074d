//! `piezowing figures`: regenerate outputs of the registry into a folder, for the paper's
//! files or for a wing file of your own.

use std::path::PathBuf;

use serde::Serialize;

use piezowing_core::api::document::{document, to_json, ErrorBody};
use piezowing_core::api::wing_source;
use piezowing_core::context::Inputs;
use piezowing_replication::figures::REGISTRY;
use piezowing_replication::model::error::{Error, ErrorKind, Result};

use super::answer::answer;
use super::request::inputs as request_inputs;
use crate::InputArgs;

/// One output of the registry.
#[derive(Serialize)]
struct Listed {
    name: &'static str,
    what: &'static str,
}

/// What a run wrote.
#[derive(Serialize)]
struct Written {
    out: String,
    data: String,
    /// The wing file, where it is not the paper's.
    wing: Option<String>,
    results: Vec<String>,
    /// The outputs that could not be built (a user's own wing), each with its error.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    failed: Vec<Failed>,
}

/// An output that could not be built.
#[derive(Serialize)]
struct Failed {
    output: &'static str,
    error: ErrorBody,
}

pub fn run(
    json: bool,
    input: &InputArgs,
    keep_damping: bool,
    only: Vec<String>,
    out: Option<PathBuf>,
    list: bool,
) -> Result<()> {
    if list {
        let listed: Vec<Listed> = REGISTRY
            .iter()
            .map(|e| Listed {
                name: e.name,
                what: e.what,
            })
            .collect();
        #[derive(Serialize)]
        struct List {
            results: Vec<Listed>,
        }
        let l = List { results: listed };
        return answer("figures", json, &l, None, || {
            l.results
                .iter()
                .map(|e| format!("{:<26} {}\n", e.name, e.what))
                .collect()
        });
    }
    for name in &only {
        piezowing_replication::figures::entry(name)?;
    }
    let out = piezowing::output_folder(out)?;
    piezowing_core::files::atomic::check_output_folder(&out)?;
    let request = request_inputs(input, &[]);
    let (source, wing) = wing_source(&request)?;
    let inputs = Inputs::load_wing(&source, &wing, &request.overrides, keep_damping)?;
    for w in &inputs.wing.warnings {
        piezowing::warn("piezowing", w);
    }
    let own = inputs.own_wing.clone();
    // A user's own wing: every output that can be built is written, the others listed.
    let partial = own.is_some();
    let outcome = piezowing::write_outputs(inputs, &only, &out, partial, json)?;
    let replaced = outcome.replaced;
    let failed: Vec<Failed> = outcome
        .failed
        .iter()
        .map(|(name, e)| Failed {
            output: name,
            error: ErrorBody::of(e),
        })
        .collect();
    let w = Written {
        out: out.display().to_string(),
        data: source.describe(),
        wing: own,
        results: outcome.written,
        failed,
    };
    if !w.failed.is_empty() {
        return partly(json, &w, &outcome.failed);
    }
    answer("figures", json, &w, None, || {
        summary(&w, replaced, keep_damping)
    })
}

/// A run that wrote some outputs and could not build others: the document (or text) lists
/// both, and the run fails (exit 1, or 2 where every failure is bad input).
fn partly(json: bool, w: &Written, failed: &[(&'static str, Error)]) -> Result<()> {
    let names: Vec<&str> = failed.iter().map(|(n, _)| *n).collect();
    let e = failed
        .iter()
        .find(|(_, e)| e.kind() != ErrorKind::Input)
        .or(failed.first())
        .map(|(_, e)| e.clone())
        .unwrap_or(Error::NoSolution {
            what: String::new(),
        })
        .context(format!(
            "{} of the outputs could not be built ({}); the other {} files were written",
            names.len(),
            names.join(", "),
            w.results.len()
        ));
    if json {
        #[derive(Serialize)]
        struct WithError<'a> {
            #[serde(flatten)]
            written: &'a Written,
            error: ErrorBody,
        }
        let with_error = WithError {
            written: w,
            error: ErrorBody::of(&e),
        };
        let doc = document("figures", &with_error)?;
        piezowing::emit(&to_json(&doc)?)?;
        piezowing::mark_document_emitted();
    } else {
        let mut s = format!("wrote {} files under {}\n", w.results.len(), w.out);
        for f in &w.failed {
            s += &format!("could not build `{}`: {}\n", f.output, f.error.message);
        }
        piezowing::emit(&s)?;
    }
    Err(e)
}

fn summary(w: &Written, replaced: usize, keep_damping: bool) -> String {
    format!(
        "wrote {} files under {}{}{}{}\n",
        w.results.len(),
        w.out,
        if replaced > 0 {
            format!(" (replacing {replaced} files of the same names)")
        } else {
            String::new()
        },
        w.wing
            .as_deref()
            .map(|f| format!(" for {f}"))
            .unwrap_or_default(),
        if keep_damping {
            ", the damping ratios kept from the paper's calibration"
        } else {
            ""
        }
    )
}
