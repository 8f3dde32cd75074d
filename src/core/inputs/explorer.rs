//! Presentation settings of the book's explorer (`explorer.toml`): the ranges of its sliders
//! and how it frames the frequency response. Read through the same checker as the other files.

use serde::{Deserialize, Serialize};

use crate::api::explore::schema::{Presentation, ResponseFraming, Slider, Sliders};
use piezowing_model::error::{Error, Result};

use crate::inputs::figures::MAX_FREQUENCY_POINTS;
use crate::inputs::overrides::{parse_table, EXCERPT_CHARS};
use crate::inputs::quantity::{envelope, Checker, Quantity};
use crate::inputs::source::{excerpt, SourceText};

/// Most points of a lift curve (each is one cycle average of DeLaurier's model).
pub const MAX_CURVE_POINTS: usize = 400;

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct SlidersFile {
    voltage_v: Slider,
    drive_frequency_hz: Slider,
    piezo_length_mm: Slider,
    piezo_thickness_um: Slider,
    d31_pm_v: Slider,
    substrate_thickness_um: Slider,
    wing_length_mm: Slider,
    chord_mm: Slider,
    damping_ratio: Slider,
    theta_a_deg: Slider,
    flight_speed_m_s: Slider,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct ExplorerFile {
    start_voltage: Quantity,
    sliders: SlidersFile,
    frequency_response: ResponseFraming,
    curves: CurvesFile,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct CurvesFile {
    points: usize,
}

/// A slider's range must be finite with from < to and a step in (0, to - from].
fn slider(c: &Checker, key: &str, s: Slider) -> Result<Slider> {
    if !(s.from.is_finite() && s.to.is_finite() && s.step.is_finite())
        || s.from >= s.to
        || s.step <= 0.0
        || s.step > s.to - s.from
    {
        return Err(c.fail(
            &format!("sliders.{key}"),
            format!("{{ from = {}, to = {}, step = {} }}", s.from, s.to, s.step),
            "need finite from < to and 0 < step <= to - from",
        ));
    }
    Ok(s)
}

/// Load and validate `explorer.toml`.
pub fn load_presentation(source: &SourceText) -> Result<Presentation> {
    let (text, _) = parse_table(source, &[])?;
    let raw: ExplorerFile = toml::from_str(&text).map_err(|e| Error::Unreadable {
        file: source.name.clone(),
        message: excerpt(&e.to_string(), EXCERPT_CHARS),
    })?;
    let c = Checker::new(&source.name);
    let s = &raw.sliders;
    let sliders = Sliders {
        voltage_v: slider(&c, "voltage_v", s.voltage_v)?,
        drive_frequency_hz: slider(&c, "drive_frequency_hz", s.drive_frequency_hz)?,
        piezo_length_mm: slider(&c, "piezo_length_mm", s.piezo_length_mm)?,
        piezo_thickness_um: slider(&c, "piezo_thickness_um", s.piezo_thickness_um)?,
        d31_pm_v: slider(&c, "d31_pm_v", s.d31_pm_v)?,
        substrate_thickness_um: slider(&c, "substrate_thickness_um", s.substrate_thickness_um)?,
        wing_length_mm: slider(&c, "wing_length_mm", s.wing_length_mm)?,
        chord_mm: slider(&c, "chord_mm", s.chord_mm)?,
        damping_ratio: slider(&c, "damping_ratio", s.damping_ratio)?,
        theta_a_deg: slider(&c, "theta_a_deg", s.theta_a_deg)?,
        flight_speed_m_s: slider(&c, "flight_speed_m_s", s.flight_speed_m_s)?,
    };
    let r = raw.frequency_response;
    c.count(
        "frequency_response.points",
        r.points,
        2,
        MAX_FREQUENCY_POINTS,
        "the command line's --points",
    )?;
    if !(r.margin.is_finite() && (0.0..1.0).contains(&r.margin)) {
        return Err(c.fail(
            "frequency_response.margin",
            r.margin,
            "must be in [0, 1) (a fraction of the range on each side)",
        ));
    }
    if !(r.max_over_natural.is_finite() && r.max_over_natural >= 1.0) {
        return Err(c.fail(
            "frequency_response.max_over_natural",
            r.max_over_natural,
            "must be finite and >= 1",
        ));
    }
    c.count(
        "curves.points",
        raw.curves.points,
        2,
        MAX_CURVE_POINTS,
        "points of a lift curve",
    )?;
    Ok(Presentation {
        curve_points: raw.curves.points,
        start_voltage_v: c.quantity("start_voltage", &raw.start_voltage, &envelope::VOLTAGE)?,
        sliders,
        frequency_response: r,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::inputs::source::embedded;

    #[test]
    fn the_committed_file_loads() {
        let p = load_presentation(&embedded("explorer.toml").unwrap()).unwrap();
        assert!(p.frequency_response.points >= 2);
        assert!(p.start_voltage_v > 0.0);
    }

    #[test]
    fn a_backwards_slider_and_a_wide_margin_are_refused() {
        let text = embedded("explorer.toml").unwrap().text;
        let bad = SourceText {
            name: "explorer.toml".into(),
            text: text.replace(
                "voltage_v = { from = 1.0, to = 200.0",
                "voltage_v = { from = 300.0, to = 200.0",
            ),
        };
        let e = load_presentation(&bad).unwrap_err().to_string();
        assert!(e.contains("sliders.voltage_v"), "{e}");
        let bad = SourceText {
            name: "explorer.toml".into(),
            text: text.replace("margin = 0.15", "margin = 1.5"),
        };
        let e = load_presentation(&bad).unwrap_err().to_string();
        assert!(e.contains("frequency_response.margin"), "{e}");
    }
}
