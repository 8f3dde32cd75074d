//! The question `piezowing map` asks: the steady response over drive frequency × voltage of a
//! configuration, swept up and down so that hysteresis shows, with lift, thrust and payload
//! and the verdict of every cell ([`crate::map::response_map`]).

use serde::Serialize;

use piezowing_model::error::Result;

use crate::api::{load, Configuration, Inputs, Provenance};
use crate::map::{response_map, MapRequest, ResponseMap};

/// The question: the inputs, the configuration and the map's grid and model.
#[derive(Debug, Clone, PartialEq)]
pub struct MapQuestion {
    pub inputs: Inputs,
    pub configuration: Configuration,
    pub request: MapRequest,
}

/// The answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapAnswer {
    #[serde(flatten)]
    pub provenance: Provenance,
    pub variant: String,
    pub map: ResponseMap,
}

/// Answer the question; `progress(n)` is called with the sweep steps done since its last call.
pub fn map(question: &MapQuestion, progress: &(dyn Fn(u64) + Sync)) -> Result<MapAnswer> {
    question.request.plan()?;
    let loaded = load(&question.inputs)?;
    let name = question.configuration.name();
    let settled = loaded.resolve(&question.configuration, name)?;
    let map = response_map(&loaded.case, &settled.variant, &question.request, progress)?;
    Ok(MapAnswer {
        provenance: loaded.provenance(&settled),
        variant: name.to_string(),
        map,
    })
}
