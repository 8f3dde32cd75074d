//! # piezowing (command line)
//!
//! The binaries on top of the replication crate: `piezowing` (try your own wing; regenerate
//! every output) and one thin entry point per figure of the registry. One exit-code policy
//! for all: 0 success, 1 model or numerical fault (or an output that cannot be written),
//! 2 bad input (file, key, value, rule) — decided by the error's kind, here only.

pub mod progress;

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use piezowing_core::context::{Context, Inputs};
use piezowing_core::files::atomic::{abandon_temporaries, check_output_folder};
use piezowing_core::inputs::source::{project_root, DataSource};
use piezowing_replication::figures;
use piezowing_replication::model::error::{Error, Result};

/// The version and the commit the binary was built from (`build.rs`).
pub const VERSION: &str = concat!(
    env!("CARGO_PKG_VERSION"),
    " (commit ",
    env!("PIEZOWING_COMMIT"),
    ")"
);

/// Name this program in every JSON document (call first thing in a `main`).
pub fn name_program() {
    piezowing_core::api::document::set_program(piezowing_core::api::document::Program {
        name: "piezowing",
        version: env!("CARGO_PKG_VERSION"),
        commit: env!("PIEZOWING_COMMIT"),
    });
}

static DOCUMENT_EMITTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Say that the run's one JSON document is out (an answer that carries its error, like a
/// design search's best reachable design): `main` then prints no second one.
pub fn mark_document_emitted() {
    DOCUMENT_EMITTED.store(true, std::sync::atomic::Ordering::SeqCst);
}

/// Whether the run's JSON document is out.
pub fn document_emitted() -> bool {
    DOCUMENT_EMITTED.load(std::sync::atomic::Ordering::SeqCst)
}

/// The exit-code policy, as the README and `--help` state it.
pub const EXIT_CODES: &str = "Exit codes: 0 success; 1 model or numerical fault, or an output that cannot be written; 2 bad input (the message names the file, key, value and rule).";

/// On SIGINT, SIGTERM or SIGHUP: remove this run's temporary files (waiting for a set of
/// files being renamed, so it lands whole) and exit with 128 + the signal's number, as a
/// shell reports a killed program. Call once, first thing in a `main`.
pub fn install_interrupt_cleanup() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
        return;
    };
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            abandon_temporaries();
            let _ = writeln!(
                std::io::stderr().lock(),
                "\npiezowing: interrupted (signal {signal}): nothing half-written left"
            );
            std::process::exit(128 + signal);
        }
    });
}

/// Print an error with its chain of context and return its exit code.
pub fn report_error(program: &str, e: &Error) -> ExitCode {
    let mut lines = vec![];
    let mut cur = e;
    loop {
        match cur {
            Error::Context { context, source } => {
                lines.push(context.clone());
                cur = source;
            }
            root => {
                lines.push(root.to_string());
                break;
            }
        }
    }
    let mut err = std::io::stderr().lock();
    let _ = writeln!(
        err,
        "{program}: error ({}): {}",
        e.kind(),
        lines.last().cloned().unwrap_or_default()
    );
    for c in lines.iter().rev().skip(1) {
        let _ = writeln!(err, "  while: {c}");
    }
    ExitCode::from(e.kind().exit_code())
}

/// Run `body`, report its error, exit with the kind's code.
pub fn run(program: &str, body: impl FnOnce() -> Result<()>) -> ExitCode {
    match body() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => report_error(program, &e),
    }
}

/// Write text to standard output: a closed pipe ends quietly (Ok), any other failure is an
/// output error naming standard output.
pub fn emit(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(Error::Write {
            path: "standard output".into(),
            message: e.to_string(),
        }),
    }
}

/// A warning on standard error.
pub fn warn(program: &str, text: &str) {
    let _ = writeln!(std::io::stderr().lock(), "{program}: warning: {text}");
}

/// A note on standard error: what the run did that the user should know.
pub fn note(program: &str, text: &str) {
    let _ = writeln!(std::io::stderr().lock(), "{program}: note: {text}");
}

/// The output folder: `--out` if given, else the project root found at run time (the nearest
/// folder above the working directory with `data/params/`), else the working directory.
pub fn output_folder(out: Option<PathBuf>) -> Result<PathBuf> {
    if let Some(o) = out {
        return Ok(o);
    }
    if let Some(root) = project_root() {
        return Ok(root);
    }
    std::env::current_dir().map_err(|e| Error::Write {
        path: ".".into(),
        message: format!("the working directory is not available: {e}"),
    })
}

/// Build and write registry entries into `out` ([`figures::build_and_write`]: with
/// `partial`, the outputs that fail are listed and the others written). A progress bar shows
/// on a terminal unless `quiet`.
pub fn write_outputs(
    inputs: Inputs,
    names: &[String],
    out: &std::path::Path,
    partial: bool,
    quiet: bool,
) -> Result<figures::WriteOutcome> {
    check_output_folder(out)?;
    let ctx = Context::new(inputs);
    let total = figures::selected(names)?.len() as u64;
    // A whole run takes seconds: a bar on a terminal, nothing when piped.
    let bar = progress::Progress::new(total, "outputs", quiet, 2);
    let written = figures::build_and_write(&ctx, names, out, partial, &|name| bar.step_named(name));
    drop(bar);
    written
}

/// The `main` of a per-figure binary: `NAME [--out DIR]`, `--help`; anything else is bad
/// input (exit 2).
pub fn figure_main(program: &str, entries: &[&str]) -> ExitCode {
    let usage = format!(
        "{program}: writes {} (data/*.csv, figures/*.svg|png under the output folder).\n\n\
         Usage: {program} [--out DIR]\n\n  --out DIR  the output folder (default: the project \
         root found above the working directory, else the working directory)\n  -h, --help print this help\n\n\
         Inputs: data/params/ of the project root, or PIEZOWING_DATA, or the embedded paper files.\n{EXIT_CODES}\n",
        entries
            .iter()
            .map(|n| {
                figures::entry(n)
                    .map(|e| format!("{n} ({})", e.what))
                    .unwrap_or_else(|_| n.to_string())
            })
            .collect::<Vec<_>>()
            .join(", ")
    );
    let mut out = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "-h" | "--help" => {
                return match emit(&usage) {
                    Ok(()) => ExitCode::SUCCESS,
                    Err(e) => report_error(program, &e),
                }
            }
            "--out" => match args.next() {
                Some(d) => out = Some(PathBuf::from(d)),
                None => {
                    return report_error(program, &Error::invalid("--out", "", "needs a folder"))
                }
            },
            other => {
                if let Some(d) = other.strip_prefix("--out=") {
                    out = Some(PathBuf::from(d));
                } else {
                    return report_error(
                        program,
                        &Error::invalid(
                            "argument",
                            other,
                            format!("unknown; usage: {program} [--out DIR] (see --help)"),
                        ),
                    );
                }
            }
        }
    }
    install_interrupt_cleanup();
    run(program, || {
        let source = DataSource::discover()?;
        let out = output_folder(out)?;
        let names: Vec<String> = entries.iter().map(|s| s.to_string()).collect();
        write_outputs(Inputs::load(&source, &[])?, &names, &out, false, false)?;
        Ok(())
    })
}
