//! Shared helpers of the integration tests: the checkout's parameter files (tests may use
//! CARGO_MANIFEST_DIR; the binaries never do), scratch folders that are removed afterwards.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use piezowing_core::context::{Context, Inputs};
use piezowing_core::inputs::case::{load_case, Case};
use piezowing_core::inputs::source::DataSource;
use piezowing_core::inputs::targets::PaperTargets;

/// The checkout's `data/params/`.
pub fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data")
        .join("params")
}

pub fn source() -> DataSource {
    DataSource::folder(data_dir())
}

/// `wing.toml` with overrides.
pub fn wing(overrides: &[String]) -> Case {
    load_case(&source().read("wing.toml").unwrap(), overrides).unwrap()
}

pub fn targets() -> PaperTargets {
    PaperTargets::load(&source().read("paper_targets.toml").unwrap()).unwrap()
}

/// A run's context on the checkout's files.
pub fn context() -> Context {
    Context::new(Inputs::load(&source(), &[]).unwrap())
}

/// A scratch folder under the system's temporary folder, removed when dropped.
pub struct Scratch(pub PathBuf);

impl Scratch {
    pub fn new(tag: &str) -> Self {
        let p = std::env::temp_dir().join(format!(
            "piezowing-test-{tag}-{}-{:?}",
            std::process::id(),
            std::thread::current().id()
        ));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        Scratch(p)
    }
    pub fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Run a binary with arguments, in `cwd`, without PIEZOWING_DATA.
pub fn run_in(bin: &str, args: &[&str], cwd: &Path) -> Output {
    Command::new(bin)
        .args(args)
        .current_dir(cwd)
        .env_remove("PIEZOWING_DATA")
        .output()
        .expect("the binary runs")
}

/// Run `piezowing` in the checkout.
pub fn piezowing(args: &[&str]) -> Output {
    run_in(
        env!("CARGO_BIN_EXE_piezowing"),
        args,
        Path::new(env!("CARGO_MANIFEST_DIR")),
    )
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The names of a JSON answer row's checks (`validity.checks[].name`).
pub fn check_names(row: &serde_json::Value) -> Vec<&str> {
    row["validity"]["checks"]
        .as_array()
        .map(|checks| checks.iter().filter_map(|c| c["name"].as_str()).collect())
        .unwrap_or_default()
}
