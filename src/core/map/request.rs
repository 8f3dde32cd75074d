//! What a response map is asked for, and its validation: every field through the named rules
//! of [`crate::inputs::quantity`], so that a flag, a file or the explorer get the same error
//! (`Error::InvalidParameter` with the origin, the key, the value and the rule: exit 2).

use serde::Serialize;

use piezowing_model::aero::flight::Grid;
use piezowing_model::error::Result;

use crate::inputs::quantity::{envelope, show, Checker};

/// Most grid points along either axis of a map (a 2001 × 2001 map is 4 million cells: beyond
/// that a map is a mistake, not a study).
pub const MAX_GRID_POINTS: usize = 2001;

/// Fewest and most links of the exact wing of a map (the exact wing's own default is 32).
pub const EXACT_LINKS: (usize, usize) = (8, 512);

/// The structural model form of a map.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum MapModel {
    /// The cubic single-mode model, Eq. (11), of the configuration (its own options).
    Cubic,
    /// The cubic single mode, and beside it the geometrically exact wing
    /// (`structure::exact`) with `links` links on the same cells; a cell where the two differ
    /// by more than [`super::EXACT_DIFFERENCE_LIMIT`] is marked.
    Exact { links: usize },
}

/// A response map over drive frequency × voltage: the grids, the flight point of the
/// aerodynamics and the model form. Build one with [`MapRequest::new`] and change fields.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapRequest {
    /// Lowest drive frequency (Hz): every up sweep starts from rest here.
    pub from_hz: f64,
    /// Highest drive frequency (Hz): every down sweep starts here, from the up sweep's end.
    pub to_hz: f64,
    /// Points of the uniform frequency grid, ends included (≥ 2).
    pub frequencies: usize,
    /// Lowest voltage amplitude (V).
    pub from_v: f64,
    /// Highest voltage amplitude (V); equal to `from_v` for a single row.
    pub to_v: f64,
    /// Points of the uniform voltage grid, ends included (1 only with `from_v == to_v`).
    pub voltages: usize,
    /// Flight speed U of the aerodynamics (m/s); `None`: the file's `[aero.operating]` one.
    pub speed_m_s: Option<f64>,
    /// Flapping-axis pitch θ_a (rad); `None`: the file's `[aero.operating]` one.
    pub theta_a_rad: Option<f64>,
    /// The `[aero.variants.NAME]` to fly; `None`: the one named like the structural
    /// configuration. Its `structure` must be the configuration mapped.
    pub aero_variant: Option<String>,
    pub model: MapModel,
    /// What the request came from, named in its errors (`command line`, a file name).
    pub origin: String,
    /// How its errors name the fields: as here, or as the flags a user typed.
    #[serde(skip)]
    pub names: FieldNames,
}

/// The names of a request's fields in its messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FieldNames {
    pub from_hz: &'static str,
    pub to_hz: &'static str,
    pub frequencies: &'static str,
    pub from_v: &'static str,
    pub to_v: &'static str,
    pub voltages: &'static str,
    pub speed: &'static str,
    pub theta_a: &'static str,
    pub links: &'static str,
    pub aero_variant: &'static str,
}

impl FieldNames {
    /// The fields of [`MapRequest`].
    pub const FIELDS: Self = Self {
        from_hz: "from_hz",
        to_hz: "to_hz",
        frequencies: "frequencies",
        from_v: "from_v",
        to_v: "to_v",
        voltages: "voltages",
        speed: "speed_m_s",
        theta_a: "theta_a_rad",
        links: "model.links",
        aero_variant: "aero_variant",
    };

    /// The flags of `piezowing map` (θ_a is checked in rad after `--theta-a-deg`'s
    /// conversion, and says so).
    pub const FLAGS: Self = Self {
        from_hz: "--from",
        to_hz: "--to",
        frequencies: "--frequencies",
        from_v: "--from-voltage",
        to_v: "--to-voltage",
        voltages: "--voltages",
        speed: "--speed",
        theta_a: "--theta-a-deg (in rad)",
        links: "--model exact:LINKS",
        aero_variant: "--aero-variant",
    };
}

impl Default for FieldNames {
    fn default() -> Self {
        Self::FIELDS
    }
}

impl MapRequest {
    /// A cubic single-mode map of `frequencies` × `voltages` points over [from_hz, to_hz] ×
    /// [from_v, to_v], at the file's flight point, from `origin`.
    pub fn new(
        (from_hz, to_hz, frequencies): (f64, f64, usize),
        (from_v, to_v, voltages): (f64, f64, usize),
    ) -> Self {
        Self {
            from_hz,
            to_hz,
            frequencies,
            from_v,
            to_v,
            voltages,
            speed_m_s: None,
            theta_a_rad: None,
            aero_variant: None,
            model: MapModel::Cubic,
            origin: "map request".into(),
            names: FieldNames::FIELDS,
        }
    }
}

/// A validated request: its grids and (optional) flight point, with the plausibility
/// warnings of its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Ascending (Hz).
    pub frequencies_hz: Vec<f64>,
    /// Ascending (V).
    pub voltages_v: Vec<f64>,
    pub speed_m_s: Option<f64>,
    pub theta_a_rad: Option<f64>,
    /// Links of the exact wing, if asked for.
    pub exact_links: Option<usize>,
    pub warnings: Vec<String>,
}

impl MapRequest {
    /// Check every field against its rule (frequencies: `envelope::FREQUENCY`; voltages:
    /// `VOLTAGE`; speed: `FLIGHT_SPEED`; θ_a: `ANGLE`; counts and order: stated here) and
    /// return the grids.
    pub fn plan(&self) -> Result<Plan> {
        let c = Checker::new(&self.origin);
        let n = &self.names;
        let from_hz = c.value(n.from_hz, self.from_hz, &envelope::FREQUENCY)?;
        let to_hz = c.value(n.to_hz, self.to_hz, &envelope::FREQUENCY)?;
        if to_hz <= from_hz {
            return Err(c.fail(
                n.to_hz,
                to_hz,
                format!(
                    "must be above {} = {} Hz (the up sweep runs from {} to {})",
                    n.from_hz,
                    show(from_hz),
                    n.from_hz,
                    n.to_hz
                ),
            ));
        }
        let nf = c.count(
            n.frequencies,
            self.frequencies,
            2,
            MAX_GRID_POINTS,
            "grid points of a sweep, both ends included",
        )?;
        let from_v = c.value(n.from_v, self.from_v, &envelope::VOLTAGE)?;
        let to_v = c.value(n.to_v, self.to_v, &envelope::VOLTAGE)?;
        if to_v < from_v {
            return Err(c.fail(
                n.to_v,
                to_v,
                format!("must be at least {} = {} V", n.from_v, show(from_v)),
            ));
        }
        let nv = c.count(
            n.voltages,
            self.voltages,
            1,
            MAX_GRID_POINTS,
            "voltage rows, both ends included",
        )?;
        if (nv == 1) != (to_v == from_v) {
            return Err(c.fail(
                n.voltages,
                nv,
                format!(
                    "must be 1 exactly when {} = {} (one row), else at least 2",
                    n.from_v, n.to_v
                ),
            ));
        }
        let speed_m_s = self
            .speed_m_s
            .map(|u| c.value(n.speed, u, &envelope::FLIGHT_SPEED))
            .transpose()?;
        let theta_a_rad = self
            .theta_a_rad
            .map(|t| c.value(n.theta_a, t, &envelope::ANGLE))
            .transpose()?;
        let exact_links = match self.model {
            MapModel::Cubic => None,
            MapModel::Exact { links } => Some(c.count(
                n.links,
                links,
                EXACT_LINKS.0,
                EXACT_LINKS.1,
                "links of the exact wing's chain",
            )?),
        };
        if let Some(name) = &self.aero_variant {
            if name.trim().is_empty() {
                return Err(c.fail(
                    n.aero_variant,
                    "\"\"",
                    "must name an [aero.variants.NAME] of the file",
                ));
            }
        }
        let frequencies_hz = Grid {
            from: from_hz,
            to: to_hz,
            points: nf,
        }
        .values();
        let voltages_v = if nv == 1 {
            vec![from_v]
        } else {
            Grid {
                from: from_v,
                to: to_v,
                points: nv,
            }
            .values()
        };
        Ok(Plan {
            frequencies_hz,
            voltages_v,
            speed_m_s,
            theta_a_rad,
            exact_links,
            warnings: c.into_warnings(),
        })
    }
}
