//! The parameter file of a design: a copy of the case file with the design's values, each
//! changed value's source saying where it came from, that every other command reads back.

use std::path::Path;

use piezowing_model::error::{Error, Result};

use super::candidate::DesignParams;
use crate::files::atomic::write_atomic;
use crate::inputs::overrides::parse_table;
use crate::inputs::source::SourceText;

/// The keys a design changes, with the parameter each takes its value from; the PZT is as
/// wide as the wing.
fn changes(p: &DesignParams) -> [(&'static str, f64); 6] {
    [
        ("structure.substrate.length", p.wing_length_m),
        ("structure.substrate.width", p.width_m),
        ("structure.substrate.thickness", p.substrate_thickness_m),
        ("structure.piezo.length", p.patch_length_m),
        ("structure.piezo.width", p.width_m),
        ("structure.piezo.thickness", p.piezo_thickness_m),
    ]
}

/// The table at a dotted key.
fn table_at<'a>(root: &'a mut toml::Table, key: &str, file: &str) -> Result<&'a mut toml::Table> {
    let mut node = root;
    for part in key.split('.') {
        node = node
            .get_mut(part)
            .and_then(toml::Value::as_table_mut)
            .ok_or_else(|| Error::InvalidParameter {
                file: file.to_string(),
                key: key.to_string(),
                value: "(absent)".into(),
                rule: "a design file is made from a case file with this table".into(),
            })?;
    }
    Ok(node)
}

/// Set a quantity's value and source.
fn set(q: &mut toml::Table, value: f64, source: String) {
    q.insert("value".into(), toml::Value::Float(value));
    q.insert("source".into(), toml::Value::String(source));
}

/// The text of the design's parameter file: `case`'s text with the design's geometry, the
/// design voltage as its only drive voltage, and quoted masses (where the case quotes them)
/// equal to the new layers' density × volume. `origin` names the search in the sources
/// (e.g. the design file).
pub fn design_file_text(case: &SourceText, p: &DesignParams, origin: &str) -> Result<String> {
    let (_, mut root) = parse_table(case, &[])?;
    let stamp = |what: &str| format!("design: piezowing design ({origin}); {what}");
    for (key, value) in changes(p) {
        let q = table_at(&mut root, key, &case.name)?;
        let old = q.get("value").and_then(toml::Value::as_float);
        if old != Some(value) {
            let was = old.map_or_else(|| "none".to_string(), |v| format!("{v:e}"));
            set(
                q,
                value,
                stamp(&format!("the case file's value was {was} m")),
            );
        }
    }
    for (layer, density_key) in [
        ("structure.substrate", "density"),
        ("structure.piezo", "density"),
    ] {
        let t = table_at(&mut root, layer, &case.name)?;
        let get = |k: &str| {
            t.get(k)
                .and_then(toml::Value::as_table)
                .and_then(|q| q.get("value"))
                .and_then(toml::Value::as_float)
        };
        let mass = match (
            get(density_key),
            get("length"),
            get("width"),
            get("thickness"),
        ) {
            (Some(rho), Some(l), Some(b), Some(h)) => rho * l * b * h,
            _ => continue,
        };
        if let Some(q) = t.get_mut("quoted_mass").and_then(toml::Value::as_table_mut) {
            set(q, mass, stamp("density x volume of the designed layer"));
        }
    }
    let drive = table_at(&mut root, "drive.voltages", &case.name)?;
    drive.insert(
        "values".into(),
        toml::Value::Array(vec![toml::Value::Float(p.voltage_v)]),
    );
    drive.insert(
        "source".into(),
        toml::Value::String(stamp("the design voltage")),
    );
    if let Some(toml::Value::String(title)) = root.get_mut("title") {
        *title = format!("{title}, redesigned by piezowing design ({origin})");
    }
    let body = toml::to_string(&root).map_err(|e| Error::Write {
        path: case.name.clone(),
        message: format!("the design file could not be serialised: {e}"),
    })?;
    Ok(format!(
        "# A design of piezowing design ({origin}), made from {}: the changed values say\n# \"design:\" in their source.\n{body}",
        case.name
    ))
}

/// Write the design's parameter file to `path` (atomically); returns whether it replaced one.
pub fn write_design_file(
    case: &SourceText,
    p: &DesignParams,
    origin: &str,
    path: &Path,
) -> Result<bool> {
    write_atomic(path, design_file_text(case, p, origin)?.as_bytes())
}
