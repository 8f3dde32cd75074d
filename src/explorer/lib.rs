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

pub use piezowing_core::api::explore::{
    explore, explore_point, CurveSource, Curves, ExploreRequest, Explored, ExplorerData, Panel,
};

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

impl<T> From<Panel<T>> for Reply<T> {
    fn from(panel: Panel<T>) -> Self {
        match panel {
            Panel::Ok(t) => Reply::Ok(t),
            Panel::Error(e) => Reply::Error(e),
        }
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

/// One redraw from the request's JSON text, its lift curves with it.
pub fn explore_json(data: &ExplorerData, request_json: &str) -> Reply<Explored> {
    Reply::of(request_of(request_json).and_then(|request| explore(data, &request)))
}

/// The point of one redraw from the request's JSON text, and what its lift curves are flown
/// from (the page asks for them just after drawing the point: [`CurveSource::curves`]).
pub fn explore_point_json(
    data: &ExplorerData,
    request_json: &str,
) -> (Reply<Explored>, Option<CurveSource>) {
    match request_of(request_json).and_then(|request| explore_point(data, &request)) {
        Ok((explored, source)) => (Reply::Ok(explored), Some(source)),
        Err(e) => (Reply::of(Err(e)), None),
    }
}

fn request_of(request_json: &str) -> Result<ExploreRequest> {
    serde_json::from_str::<ExploreRequest>(request_json)
        .map_err(|e| Error::invalid("inputs", "(JSON)", e.to_string()))
}
