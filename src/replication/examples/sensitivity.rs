//! Run the sensitivity study of one configuration and write its files (until the CLI's
//! `piezowing sensitivity` subcommand calls the same library functions):
//!
//! ```text
//! cargo run --release -p piezowing-replication --example sensitivity -- \
//!     VARIANT BASE_SAMPLES SEED OUT_DIR [PHASE_POINTS STRIPS]
//! ```
//!
//! The parameter files are the nearest `data/params/` (else the embedded copies); the sidecar
//! `OUT_DIR/sensitivity.toml` records the command, the settings and the input digest.

use std::time::Instant;

use piezowing_core::inputs::source::DataSource;
use piezowing_core::sensitivity::{sensitivity, StudyInputs, StudySettings};
use piezowing_replication::sensitivity_files::{record_study, write_study, StudyCost};

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(i32::from(e.kind().exit_code()));
    }
}

fn run() -> piezowing_replication::model::error::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, default: &str| args.get(i).cloned().unwrap_or_else(|| default.into());
    let number = |i: usize, default: &str| -> piezowing_replication::model::error::Result<usize> {
        arg(i, default).parse().map_err(|_| {
            piezowing_replication::model::Error::invalid(
                format!("argument {}", i + 1),
                arg(i, default),
                "must be a whole number",
            )
        })
    };
    let variant = arg(0, "consistent");
    let settings = StudySettings {
        base_samples: number(1, "1024")?,
        seed: number(2, "0")? as u32,
        resamples: 100,
        phase_points: args.get(4).map(|_| number(4, "0")).transpose()?,
        strips: args.get(5).map(|_| number(5, "0")).transpose()?,
        ..StudySettings::default()
    };
    let out = std::path::PathBuf::from(arg(3, "data"));
    let source = DataSource::discover()?;
    let inputs = StudyInputs::load(
        &source.read("wing.toml")?,
        &[],
        &source.read("paper_targets.toml")?,
        &source.read("uncertainty.toml")?,
    )?;
    let start = Instant::now();
    let study = sensitivity(&inputs, &variant, &settings, &|done, total| {
        let step = (total / 20).max(1);
        if done % step == 0 {
            eprintln!(
                "{done}/{total} rows, {:.1} s",
                start.elapsed().as_secs_f64()
            );
        }
    })?;
    let wall = start.elapsed().as_secs_f64();
    eprintln!(
        "{} rows ({} failed) in {wall:.1} s",
        study.rows, study.failed_rows
    );
    write_study(&study, &out)?;
    let command = format!(
        "cargo run --release -p piezowing-replication --example sensitivity -- {}",
        args.join(" ")
    );
    record_study(
        &out.join("sensitivity.toml"),
        &study,
        &command,
        StudyCost::this_run(wall),
    )
}
