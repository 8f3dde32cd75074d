//! A map written: its cells and its jump lines as CSV tables (polars), and a heat map of the
//! tip amplitude swept up and down (plotters, SVG and PNG), all atomically.

use std::path::Path;

use piezowing_model::error::{Error, Result};

use crate::io::plot::{quoted, stage_heatmap, HeatLine, HeatMap, HeatPanel};
use crate::io::table::{stage_csv, Table};
use piezowing_core::files::atomic::commit_all;
use piezowing_core::map::{CellValues, MapModel, ResponseMap};

fn yes_no(b: bool) -> String {
    if b { "yes" } else { "no" }.to_string()
}

/// The cells as a table, one row per cell (ascending voltage, then frequency). `_up`
/// columns: the up sweep's steady state; `_down`: the down sweep's, empty where it equals
/// the up sweep's; `exact_`: the exact wing's, empty without it. Angles: `flap_angle` is
/// tan β = v(l)/l, `chord_angle` the root-to-tip chord's.
pub fn map_table(map: &ResponseMap) -> Table {
    let cells: Vec<_> = map.cells().collect();
    let up =
        |f: &dyn Fn(&CellValues) -> f64| -> Vec<f64> { cells.iter().map(|c| f(&c.up)).collect() };
    let down = |f: &dyn Fn(&CellValues) -> f64| -> Vec<Option<f64>> {
        cells.iter().map(|c| c.down.as_ref().map(f)).collect()
    };
    let lift = |v: &CellValues| v.aero.map_or(0.0, |a| a.lift_g);
    let thrust = |v: &CellValues| v.aero.map_or(0.0, |a| a.thrust_n);
    let payload = |v: &CellValues| v.aero.and_then(|a| a.payload_g);
    let tip_mm = |v: &CellValues| v.tip_amplitude_m * 1e3;
    let flap = |v: &CellValues| v.flap_angle_tip_over_length_deg;
    let chord = |v: &CellValues| v.flap_angle_chord_deg;
    let mut t = Table::new(&format!("map of {} `{}`", map.file, map.variant))
        .float(
            "frequency_hz",
            cells.iter().map(|c| c.frequency_hz).collect(),
        )
        .float("voltage_v", cells.iter().map(|c| c.voltage_v).collect())
        .float("tip_up_mm", up(&tip_mm))
        .optional("tip_down_mm", down(&tip_mm))
        .float("flap_angle_up_deg", up(&flap))
        .optional("flap_angle_down_deg", down(&flap))
        .float("chord_angle_up_deg", up(&chord))
        .optional("chord_angle_down_deg", down(&chord));
    if cells.iter().all(|c| c.up.aero.is_some()) {
        t = t
            .float("lift_up_g", up(&lift))
            .optional("lift_down_g", down(&lift))
            .float("thrust_up_n", up(&thrust))
            .optional("thrust_down_n", down(&thrust))
            .optional(
                "payload_up_g",
                cells.iter().map(|c| payload(&c.up)).collect(),
            )
            .optional(
                "payload_down_g",
                cells
                    .iter()
                    .map(|c| c.down.as_ref().and_then(payload))
                    .collect(),
            );
    }
    t = t
        .text(
            "model_holds_up",
            cells.iter().map(|c| yes_no(c.up.model_holds)).collect(),
        )
        .text(
            "failed_checks_up",
            cells.iter().map(|c| c.up.failed_checks.join(" ")).collect(),
        )
        .text(
            "model_holds_down",
            cells
                .iter()
                .map(|c| {
                    c.down
                        .as_ref()
                        .map_or(String::new(), |d| yes_no(d.model_holds))
                })
                .collect(),
        )
        .text(
            "failed_checks_down",
            cells
                .iter()
                .map(|c| {
                    c.down
                        .as_ref()
                        .map_or(String::new(), |d| d.failed_checks.join(" "))
                })
                .collect(),
        );
    if matches!(map.model, MapModel::Exact { .. }) {
        let exact =
            |f: &dyn Fn(&piezowing_core::map::ExactCell) -> Option<f64>| -> Vec<Option<f64>> {
                cells.iter().map(|c| c.exact.as_ref().and_then(f)).collect()
            };
        t = t
            .optional("exact_tip_up_mm", exact(&|e| Some(e.tip_up_m * 1e3)))
            .optional(
                "exact_tip_down_mm",
                exact(&|e| e.tip_down_m.map(|m| m * 1e3)),
            )
            .optional(
                "exact_relative_difference",
                exact(&|e| Some(e.relative_difference)),
            )
            .text(
                "exact_differs",
                cells
                    .iter()
                    .map(|c| {
                        c.exact
                            .as_ref()
                            .map_or(String::new(), |e| yes_no(e.differs_from_cubic))
                    })
                    .collect(),
            );
    }
    t
}

/// The jump lines as a table, one row per voltage: the folds and the first jump of each sweep
/// direction (Hz), empty where there is none; `folds_by`: how the folds were found (`none`,
/// `sweeps` or `continuation`, see [`piezowing_core::map::FoldLine`]).
pub fn jumps_table(map: &ResponseMap) -> Table {
    let rows = &map.rows;
    Table::new(&format!("jump lines of {} `{}`", map.file, map.variant))
        .float("voltage_v", rows.iter().map(|r| r.voltage_v).collect())
        .optional(
            "upper_fold_hz",
            rows.iter().map(|r| r.folds.upper_hz).collect(),
        )
        .optional(
            "lower_fold_hz",
            rows.iter().map(|r| r.folds.lower_hz).collect(),
        )
        .text(
            "folds_by",
            rows.iter()
                .map(|r| r.folds.source.name().to_string())
                .collect(),
        )
        .optional(
            "jump_up_hz",
            rows.iter().map(|r| r.sweep_jumps.up_hz).collect(),
        )
        .optional(
            "jump_down_hz",
            rows.iter().map(|r| r.sweep_jumps.down_hz).collect(),
        )
}

/// A fold as lines over the rows (frequency, voltage): a row without the fold breaks it.
fn fold_lines(
    map: &ResponseMap,
    fold: impl Fn(&piezowing_core::map::MapRow) -> Option<f64>,
    label: &str,
    dashed: bool,
) -> Vec<HeatLine> {
    let mut lines: Vec<HeatLine> = vec![];
    let mut current: Vec<(f64, f64)> = vec![];
    let flush = |current: &mut Vec<(f64, f64)>, lines: &mut Vec<HeatLine>| {
        if !current.is_empty() {
            lines.push(HeatLine {
                label: if lines.is_empty() {
                    label.to_string()
                } else {
                    String::new()
                },
                points: std::mem::take(current),
                dashed,
            });
        }
    };
    for r in &map.rows {
        match fold(r) {
            Some(f) => current.push((f, r.voltage_v)),
            None => flush(&mut current, &mut lines),
        }
    }
    flush(&mut current, &mut lines);
    lines
}

/// The heat map of the tip amplitude (mm) swept up and swept down, invalid cells hatched,
/// cells where the exact wing differs dotted, and the continuation's folds as lines.
pub fn map_chart(map: &ResponseMap) -> HeatMap {
    let mut lines = fold_lines(
        map,
        |r| r.folds.upper_hz,
        "upper fold (continuation)",
        false,
    );
    lines.extend(fold_lines(
        map,
        |r| r.folds.lower_hz,
        "lower fold (continuation)",
        true,
    ));
    let (v_lo, v_hi) = (
        map.voltages_v.first().copied().unwrap_or(0.0),
        map.voltages_v.last().copied().unwrap_or(0.0),
    );
    lines.push(HeatLine {
        label: format!("the {:.0} Hz drive", map.drive_hz),
        points: vec![(map.drive_hz, v_lo), (map.drive_hz, v_hi)],
        dashed: true,
    });
    let cells: Vec<_> = map.cells().collect();
    let differs: Vec<bool> = cells
        .iter()
        .map(|c| c.exact.is_some_and(|e| e.differs_from_cubic))
        .collect();
    let up = HeatPanel {
        title: "swept up (from rest at the lowest frequency)".into(),
        values: cells.iter().map(|c| c.up.tip_amplitude_m * 1e3).collect(),
        hatched: cells.iter().map(|c| !c.up.model_holds).collect(),
        marked: differs.clone(),
        lines: lines.clone(),
    };
    let down = HeatPanel {
        title: "swept down (from the up sweep's end)".into(),
        values: cells
            .iter()
            .map(|c| c.down.as_ref().unwrap_or(&c.up).tip_amplitude_m * 1e3)
            .collect(),
        hatched: cells
            .iter()
            .map(|c| !c.down.as_ref().unwrap_or(&c.up).model_holds)
            .collect(),
        marked: differs,
        lines,
    };
    // Where no cell's down sweep differs from its up sweep, the two panels would be one
    // picture twice: show one, and say so.
    let one_state = cells.iter().all(|c| {
        c.down.as_ref().is_none_or(|d| {
            d.tip_amplitude_m == c.up.tip_amplitude_m && d.model_holds == c.up.model_holds
        })
    });
    let panels = if one_state {
        vec![HeatPanel {
            title: "swept up and down: the same state in every cell (no jump)".into(),
            ..up
        }]
    } else {
        vec![up, down]
    };
    let model = match map.model {
        MapModel::Cubic => "cubic single mode".to_string(),
        MapModel::Exact { links } => format!("cubic single mode vs exact wing ({links} links)"),
    };
    HeatMap {
        title: format!(
            "Tip amplitude of {} ({model}), ζ = {:.4}",
            quoted(&map.variant),
            map.damping_ratio
        ),
        x_label: "drive frequency (Hz)".into(),
        y_label: "voltage amplitude (V)".into(),
        value_label: "first-harmonic tip amplitude (mm)".into(),
        x: map.frequencies_hz.clone(),
        y: map.voltages_v.clone(),
        panels,
        key: format!(
            "hatched: a validity check fails (model holds: no); dot: the exact wing differs by more than {:.0}%",
            100.0 * piezowing_core::map::EXACT_DIFFERENCE_LIMIT
        ),
    }
}

/// Write `map` into `out_dir` as `<stem>.csv` (the cells, [`map_table`]), `<stem>_jumps.csv`
/// (the jump lines, [`jumps_table`]) and the heat map `<stem>.svg`, `<stem>.png`
/// ([`map_chart`]), each atomically; returns the paths written. `stem` is a file name
/// without a folder or an extension.
pub fn write_map(map: &ResponseMap, out_dir: &Path, stem: &str) -> Result<Vec<String>> {
    let simple = !stem.is_empty()
        && stem
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-'));
    if !simple {
        return Err(Error::invalid(
            "stem",
            format!("{stem:?}"),
            "must be a plain file name without an extension (letters, digits, _ and -)",
        ));
    }
    let base = out_dir.join(stem);
    let csv = out_dir.join(format!("{stem}.csv"));
    let jumps = out_dir.join(format!("{stem}_jumps.csv"));
    // One set: an interruption or a failure leaves the old four files or the new four.
    let mut files = vec![
        stage_csv(&csv, &map_table(map))?,
        stage_csv(&jumps, &jumps_table(map))?,
    ];
    files.extend(stage_heatmap(&map_chart(map), &base)?);
    let replaced = commit_all(files)?;
    Ok([
        csv,
        jumps,
        base.with_extension("svg"),
        base.with_extension("png"),
    ]
    .iter()
    .zip(replaced)
    .map(|(p, r)| {
        let what = if r { " (replaced the file there)" } else { "" };
        format!("{}{what}", p.display())
    })
    .collect())
}

#[cfg(test)]
mod tests {
    //! The files of a map, written twice.

    use std::path::PathBuf;

    use piezowing_core::inputs::case::{load_case, Case};
    use piezowing_core::inputs::source::DataSource;
    use piezowing_core::inputs::targets::PaperTargets;
    use piezowing_core::map::{
        progress_total, response_map, MapModel, MapRequest, EXACT_DIFFERENCE_LIMIT,
    };
    use piezowing_core::resolve::{resolve_variant, ResolvedVariant};
    use piezowing_model::error::Error;

    use super::write_map;

    fn case() -> Case {
        load_case(&DataSource::embedded().read("wing.toml").unwrap(), &[]).unwrap()
    }

    fn resolved(case: &Case, name: &str) -> ResolvedVariant {
        let targets =
            PaperTargets::load(&DataSource::embedded().read("paper_targets.toml").unwrap())
                .unwrap();
        resolve_variant(case, name, &targets).unwrap()
    }

    fn scratch(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("piezowing-map-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    /// The files of a map: CSV, jump lines, SVG and PNG, byte-identical from two runs, no NaN;
    /// the exact wing beside the cubic single mode on every cell, marked where they differ by
    /// more than 3%; the progress reaches its total.
    #[test]
    fn a_written_map_is_deterministic_and_the_progress_complete() {
        let case = case();
        let v = resolved(&case, "consistent");
        let mut request = MapRequest::new((40.0, 44.0, 3), (60.0, 120.0, 2));
        request.model = MapModel::Exact { links: 8 };
        let done = std::sync::atomic::AtomicU64::new(0);
        let map = response_map(&case, &v, &request, &|n| {
            done.fetch_add(n, std::sync::atomic::Ordering::Relaxed);
        })
        .unwrap();
        assert_eq!(done.into_inner(), progress_total(&request));
        for c in map.cells() {
            let e = c.exact.unwrap();
            assert!(
                e.relative_difference.is_finite() && e.tip_up_m > 0.0,
                "{c:?}"
            );
            assert_eq!(
                e.differs_from_cubic,
                e.relative_difference > EXACT_DIFFERENCE_LIMIT
            );
        }
        let (a, b) = (scratch("a"), scratch("b"));
        let written = write_map(&map, &a, "map").unwrap();
        write_map(&map, &b, "map").unwrap();
        assert_eq!(written.len(), 4);
        for name in ["map.csv", "map_jumps.csv", "map.svg", "map.png"] {
            let x = std::fs::read(a.join(name)).unwrap();
            assert_eq!(x, std::fs::read(b.join(name)).unwrap(), "{name}");
            assert!(!String::from_utf8_lossy(&x).contains("NaN"), "{name}");
        }
        let csv = std::fs::read_to_string(a.join("map.csv")).unwrap();
        assert_eq!(csv.lines().count(), 1 + 6);
        assert!(csv.lines().next().unwrap().contains("exact_differs"));
        assert!(matches!(
            write_map(&map, &a, "../x"),
            Err(Error::InvalidInput { .. })
        ));
        std::fs::remove_dir_all(&a).unwrap();
        std::fs::remove_dir_all(&b).unwrap();
    }
}
