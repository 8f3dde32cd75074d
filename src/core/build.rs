//! The digest of the sources that compute the committed studies (the design search and the
//! sensitivity studies, whose records `make figures` reads instead of rerunning them): every
//! Rust source of this crate and of the model crate outside their tests, the pipeline's
//! writers of a study's files (`sensitivity_files`, `io`), and the lock file (the versions of
//! the optimiser and the sequences). A record made by other code is stale,
//! as one made from other inputs is; `make studies` reruns them.

use std::path::{Path, PathBuf};

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        let name = entry.file_name().to_string_lossy().into_owned();
        if path.is_dir() {
            if name != "tests" && name != "examples" {
                sources(&path, out);
            }
        } else if name.ends_with(".rs") && name != "tests.rs" && name != "build.rs" {
            out.push(path);
        }
    }
}

fn main() {
    let here = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let model = here.join("../model");
    // The pipeline's writers of a study's files (its CSV tables and charts).
    let writers = here.join("../replication/sensitivity_files");
    let tables = here.join("../replication/io");
    let lock = here.join("../../Cargo.lock");
    // Names relative to each crate's folder, in one order: the digest is the same in every
    // checkout, wherever it lies.
    let mut named: Vec<(String, PathBuf)> = vec![];
    for (crate_name, dir) in [
        ("core", &here),
        ("model", &model),
        ("replication/sensitivity_files", &writers),
        ("replication/io", &tables),
    ] {
        let mut files = vec![];
        sources(dir, &mut files);
        for p in files {
            let rel = p
                .strip_prefix(dir)
                .unwrap_or(&p)
                .to_string_lossy()
                .replace('\\', "/");
            named.push((format!("{crate_name}/{rel}"), p));
        }
    }
    if lock.exists() {
        named.push(("Cargo.lock".into(), lock.clone()));
    }
    named.sort();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut feed = |bytes: &[u8]| {
        for &b in bytes {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    for (rel, path) in &named {
        feed(rel.as_bytes());
        feed(&[0]);
        feed(&std::fs::read(path).unwrap_or_default());
        feed(&[0]);
    }
    println!("cargo:rustc-env=PIEZOWING_SOURCE_DIGEST=fnv1a64:{h:016x}");
    println!("cargo:rerun-if-changed={}", here.display());
    println!("cargo:rerun-if-changed={}", model.display());
    println!("cargo:rerun-if-changed={}", writers.display());
    println!("cargo:rerun-if-changed={}", tables.display());
    println!("cargo:rerun-if-changed={}", lock.display());
}
