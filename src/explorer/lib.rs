//! # piezowing-explorer
//!
//! The book's chapter "Explore the wing" as a face of the light core: compiled to WebAssembly
//! (`wasm32-unknown-unknown`), it parses the page's request, asks the core's
//! [`explore`](piezowing_core::api::explore::explore) — the questions the `piezowing` command
//! lines ask, through the same functions — and serialises the typed answer. It computes
//! nothing itself, and an error keeps its kind (input, model, output), as the command line's
//! JSON error document has it.
//!
//! | module | what |
//! |---|---|
//! | [`ffi`] | the module's exports: bytes in, JSON out, never a panic across the boundary |

pub mod ffi;

use serde::Serialize;

use piezowing_core::api::document::ErrorBody;
use piezowing_core::api::explore::schema::SCHEMA_VERSION;
use piezowing_model::error::{Error, Result};

pub use piezowing_core::api::explore::{explore, ExploreRequest, Explored, ExplorerData, Panel};

/// A reply of the module: `{"ok": …}`, or `{"error": {"kind", "message", "key"}}`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Reply<T> {
    Ok(T),
    Error(ErrorBody),
}

impl<T: Serialize> Reply<T> {
    /// The reply of a result.
    pub fn of(result: Result<T>) -> Self {
        match result {
            Ok(t) => Reply::Ok(t),
            Err(e) => Reply::Error(ErrorBody::of(&e)),
        }
    }

    /// The reply as JSON text.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_else(|e| {
            Reply::<()>::of(Err(Error::Write {
                path: "the explorer's reply".into(),
                message: format!("cannot be written as JSON: {e}"),
            }))
            .to_json()
        })
    }
}

/// Read the explorer's data (the JSON of `configurations.js`), refusing another schema
/// version.
pub fn read_data(json: &str) -> Result<ExplorerData> {
    let data: ExplorerData = serde_json::from_str(json)
        .map_err(|e| Error::invalid("explorer data", "(JSON)", e.to_string()))?;
    if data.schema_version != SCHEMA_VERSION {
        return Err(Error::invalid(
            "explorer data: schema_version",
            data.schema_version,
            format!("this module reads {SCHEMA_VERSION}"),
        ));
    }
    Ok(data)
}

/// One redraw from the request's JSON text.
pub fn explore_json(data: &ExplorerData, request_json: &str) -> Reply<Explored> {
    Reply::of(
        serde_json::from_str::<ExploreRequest>(request_json)
            .map_err(|e| Error::invalid("inputs", "(JSON)", e.to_string()))
            .and_then(|request| explore(data, &request)),
    )
}
