//! Times response maps of the paper's wing (`data/params/wing.toml`, embedded): a cubic
//! single-mode map and an exact-wing map, each with both sweep directions and validity per
//! cell. `cargo run --release -p piezowing-replication --example map_timing -- [CONFIG NF NV
//! EXACT_NF EXACT_NV]` (defaults: paper 200 200 20 20; 0 skips the exact map). Prints the
//! wall-clock times; with `MAP_COMPONENTS=1` also one row's sweeps and continuation at
//! 120 V; with `MAP_OUT=DIR` writes each map into DIR (`map_cubic.*`, `map_exact.*`).

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use piezowing_core::inputs::case::load_case;
use piezowing_core::inputs::source::DataSource;
use piezowing_core::inputs::targets::PaperTargets;
use piezowing_core::map::{progress_total, response_map, MapModel, MapRequest};
use piezowing_core::resolve::resolve_variant;
use piezowing_replication::map_files::write_map;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, d: usize| args.get(i).and_then(|a| a.parse().ok()).unwrap_or(d);
    let config = args.first().cloned().unwrap_or_else(|| "paper".into());
    let source = DataSource::embedded();
    let case = load_case(&source.read("wing.toml")?, &[])?;
    let targets = PaperTargets::load(&source.read("paper_targets.toml")?)?;
    let t = Instant::now();
    let variant = resolve_variant(&case, &config, &targets)?;
    println!("resolve {config}: {:.3} s", t.elapsed().as_secs_f64());
    if std::env::var_os("MAP_COMPONENTS").is_some() {
        use piezowing_replication::model::structure::continuation::{
            frequency_response, ContinuationSettings,
        };
        use piezowing_replication::model::structure::sweep::sweep_up_down;
        let grid: Vec<f64> = (0..40).map(|i| 20.0 + 60.0 * i as f64 / 39.0).collect();
        let t = Instant::now();
        sweep_up_down(&variant.model, 120.0, &grid, &mut |_| {})?;
        println!("sweeps of 40 at 120 V: {:.3} s", t.elapsed().as_secs_f64());
        let t = Instant::now();
        frequency_response(&variant.model, 120.0, &ContinuationSettings::default())?;
        println!("continuation at 120 V: {:.3} s", t.elapsed().as_secs_f64());
    }
    for (nf, nv, model) in [
        (arg(1, 200), arg(2, 200), MapModel::Cubic),
        (arg(3, 20), arg(4, 20), MapModel::Exact { links: 32 }),
    ] {
        if nf == 0 || nv == 0 {
            continue;
        }
        let mut request = MapRequest::new((20.0, 80.0, nf), (10.0, 150.0, nv));
        request.model = model;
        let done = AtomicU64::new(0);
        let t = Instant::now();
        let map = response_map(&case, &variant, &request, &|n| {
            done.fetch_add(n, Ordering::Relaxed);
        })?;
        let s = t.elapsed().as_secs_f64();
        let holds = map.cells().filter(|c| c.model_holds()).count();
        let hysteresis = map.cells().filter(|c| c.down.is_some()).count();
        if let Some(dir) = std::env::var_os("MAP_OUT") {
            let stem = match model {
                MapModel::Cubic => "map_cubic",
                MapModel::Exact { .. } => "map_exact",
            };
            write_map(&map, std::path::Path::new(&dir), stem)?;
        }
        println!(
            "{nf} x {nv} {:?} map: {s:.2} s ({} of {} steps; {holds} cells hold, {hysteresis} with hysteresis)",
            map.model,
            done.load(Ordering::Relaxed),
            progress_total(&request)
        );
    }
    Ok(())
}
