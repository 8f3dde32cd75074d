//! The one output writer (issue 33), from the command line: a FIFO or a folder where a file
//! goes is refused and left as it is, a symlink is written through (the link kept), an output
//! folder that is a file fails before any computation, a replaced file is said so, and an
//! interruption (SIGINT or SIGTERM at a random moment) of `figures`, `map` and `sensitivity`
//! leaves no temporary file and no mixed set of old and new files.

#![cfg(unix)]

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{piezowing, stderr, stdout, Scratch};

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_piezowing")
}

fn mkfifo(path: &Path) -> bool {
    Command::new("mkfifo")
        .arg(path)
        .status()
        .is_ok_and(|s| s.success())
}

fn is_fifo(path: &Path) -> bool {
    use std::os::unix::fs::FileTypeExt;
    std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_fifo())
}

/// Every file under `dir`, relative, with its bytes.
fn files_under(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.is_file() {
                // Regular files only: reading a FIFO would wait for a writer.
                let bytes = std::fs::read(&p).unwrap_or_default();
                out.insert(p.strip_prefix(dir).unwrap().to_path_buf(), bytes);
            }
        }
    }
    out
}

fn temporaries(dir: &Path) -> Vec<PathBuf> {
    files_under(dir)
        .into_keys()
        .filter(|p| {
            p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with(".piezowing-tmp-"))
        })
        .collect()
}

const SHARD: [&str; 7] = [
    "sensitivity",
    "--variant",
    "paper",
    "--base-samples",
    "4",
    "--shard",
    "0/2",
];

#[test]
fn a_fifo_or_folder_as_a_target_is_refused_before_the_work_and_left_alone() {
    let dir = Scratch::new("fifo");
    let fifo = dir.path().join("shard.jsonl");
    if !mkfifo(&fifo) {
        eprintln!("skipped: no mkfifo");
        return;
    }
    let folder = dir.path().join("afolder");
    std::fs::create_dir(&folder).unwrap();
    for target in [&fifo, &folder] {
        let clock = Instant::now();
        let mut args = SHARD.to_vec();
        args.extend(["--shard-out", target.to_str().unwrap()]);
        let out = piezowing(&args);
        let e = stderr(&out);
        assert_eq!(out.status.code(), Some(1), "{}: {e}", target.display());
        assert!(e.contains("nothing replaced"), "{e}");
        assert!(clock.elapsed() < Duration::from_secs(20), "checked late");
    }
    assert!(is_fifo(&fifo), "the FIFO was replaced");
    assert!(folder.is_dir());
    assert!(temporaries(dir.path()).is_empty());
}

#[test]
fn a_symlink_is_written_through_and_kept() {
    let dir = Scratch::new("symlink");
    let real = dir.path().join("real.jsonl");
    std::fs::write(&real, b"old").unwrap();
    let link = dir.path().join("link.jsonl");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    let mut args = SHARD.to_vec();
    args.extend(["--shard-out", link.to_str().unwrap()]);
    let out = piezowing(&args);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    let text = std::fs::read_to_string(&real).unwrap();
    assert!(text.starts_with("{\"format\""), "{text}");
    assert!(stdout(&out).contains("replaced"), "{}", stdout(&out));
    // A symlink to nothing is refused, and stays.
    let dangling = dir.path().join("dangling.jsonl");
    std::os::unix::fs::symlink(dir.path().join("nowhere"), &dangling).unwrap();
    let mut args = SHARD.to_vec();
    args.extend(["--shard-out", dangling.to_str().unwrap()]);
    let out = piezowing(&args);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(std::fs::symlink_metadata(&dangling).is_ok());
    assert!(!dir.path().join("nowhere").exists());
}

#[test]
fn an_output_folder_that_is_a_file_fails_at_once() {
    let dir = Scratch::new("afile");
    let file = dir.path().join("afile");
    std::fs::write(&file, b"x").unwrap();
    let f = file.to_str().unwrap();
    let below = file.join("sub");
    let b = below.to_str().unwrap();
    for args in [
        vec!["figures", "--out", f],
        vec!["map", "--frequencies", "5", "--voltages", "2", "--out", f],
        vec!["sensitivity", "--base-samples", "4", "--out", b],
        vec!["design", "--record", f],
    ] {
        let clock = Instant::now();
        let out = piezowing(&args);
        let e = stderr(&out);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {e}");
        assert!(e.contains("cannot be an output folder"), "{args:?}: {e}");
        assert!(
            clock.elapsed() < Duration::from_secs(5),
            "{args:?}: checked after {:?}",
            clock.elapsed()
        );
    }
    assert_eq!(std::fs::read(&file).unwrap(), b"x");
}

#[test]
fn shard_out_without_shard_or_with_merge_is_refused() {
    for args in [
        vec!["sensitivity", "--shard-out", "x.jsonl"],
        vec![
            "sensitivity",
            "--merge",
            "a.jsonl",
            "--shard-out",
            "x.jsonl",
        ],
    ] {
        let out = piezowing(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
    }
}

/// A deterministic sequence of delays (a linear congruential generator: the same moments on
/// every run, spread over the run's length).
fn delays(seed: u64, n: usize, max_ms: u64) -> Vec<u64> {
    let mut x = seed;
    (0..n)
        .map(|_| {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (x >> 33) % max_ms
        })
        .collect()
}

/// Run `args` into `dir` (`{out}` replaced by it) and interrupt it after `delay_ms` with
/// `signal`; returns whether it was still running when signalled.
fn interrupt(args: &[&str], dir: &Path, delay_ms: u64, signal: &str) -> bool {
    let d = dir.to_str().unwrap();
    let args: Vec<String> = args.iter().map(|a| a.replace("{out}", d)).collect();
    let mut child = Command::new(bin())
        .args(&args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(delay_ms));
    let running = child.try_wait().unwrap().is_none();
    let _ = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status();
    let _ = child.wait();
    running
}

/// Each file is the old set's or the new set's, and all of them the same one's.
fn assert_one_set(
    what: &str,
    dir: &Path,
    old: &BTreeMap<PathBuf, Vec<u8>>,
    new: &BTreeMap<PathBuf, Vec<u8>>,
) {
    let now = files_under(dir);
    let left = temporaries(dir);
    assert!(left.is_empty(), "{what}: temporaries left: {left:?}");
    let mut sets = std::collections::BTreeSet::new();
    // A study's record carries its wall time, which no two runs share, and its command, which
    // names its folder: compared without them.
    let timeless = |b: Option<&Vec<u8>>| {
        b.map(|b| {
            String::from_utf8_lossy(b)
                .lines()
                .filter(|l| !l.starts_with("wall_time_s") && !l.starts_with("command"))
                .collect::<Vec<_>>()
                .join("\n")
        })
    };
    for (name, bytes) in &now {
        let (o, n) = (old.get(name), new.get(name));
        if name.ends_with("sensitivity.toml") {
            let (o, n, b) = (timeless(o), timeless(n), timeless(Some(bytes)));
            if o == n {
                continue;
            }
            sets.insert(if o == b {
                "old"
            } else if n == b {
                "new"
            } else {
                panic!(
                    "{what}: {} is neither the old nor the new record",
                    name.display()
                )
            });
            continue;
        }
        if o == n {
            continue;
        }
        if o == Some(bytes) {
            sets.insert("old");
        } else if n == Some(bytes) {
            sets.insert("new");
        } else {
            panic!(
                "{what}: {} is neither the old nor the new file",
                name.display()
            );
        }
    }
    assert!(sets.len() <= 1, "{what}: a mixed set of old and new files");
}

/// Interrupt `old_args`-written folders by runs of `new_args` at spread moments.
fn interrupted_runs_leave_one_set(what: &str, old_args: &[&str], new_args: &[&str], max_ms: u64) {
    let reference = Scratch::new(&format!("{what}-ref"));
    let run = |args: &[&str], dir: &Path| {
        let d = dir.to_str().unwrap();
        let args: Vec<String> = args.iter().map(|a| a.replace("{out}", d)).collect();
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = piezowing(&a);
        assert_eq!(o.status.code(), Some(0), "{what}: {}", stderr(&o));
    };
    let old_dir = reference.path().join("old");
    let new_dir = reference.path().join("new");
    run(old_args, &old_dir);
    run(new_args, &new_dir);
    let (old, new) = (files_under(&old_dir), files_under(&new_dir));
    assert_ne!(old, new, "{what}: the two runs must differ");
    for (i, delay) in delays(33, 4, max_ms).into_iter().enumerate() {
        let dir = Scratch::new(&format!("{what}-{i}"));
        run(old_args, dir.path());
        let signal = if i % 2 == 0 { "-INT" } else { "-TERM" };
        interrupt(new_args, dir.path(), delay, signal);
        assert_one_set(
            &format!("{what} ({signal} after {delay} ms)"),
            dir.path(),
            &old,
            &new,
        );
    }
}

#[test]
fn an_interrupted_map_leaves_one_set_and_no_temporary() {
    let map = |from: &'static str| {
        vec![
            "map",
            "--from",
            from,
            "--to",
            "50",
            "--frequencies",
            "21",
            "--voltages",
            "3",
            "--out",
            "{out}",
        ]
    };
    interrupted_runs_leave_one_set("map", &map("30"), &map("31"), 1500);
}

#[test]
fn an_interrupted_sensitivity_leaves_one_set_and_no_temporary() {
    let study = |seed: &'static str| {
        vec![
            "sensitivity",
            "--variant",
            "paper",
            "--base-samples",
            "4",
            "--seed",
            seed,
            "--out",
            "{out}",
        ]
    };
    interrupted_runs_leave_one_set("sensitivity", &study("0"), &study("1"), 2000);
}

#[test]
fn an_interrupted_figures_leaves_one_set_and_no_temporary() {
    let only = [
        "--only",
        "fig06",
        "--only",
        "fig08",
        "--only",
        "fig10",
        "--only",
        "freq_response_paper",
    ];
    let mut old = vec!["figures"];
    old.extend(only);
    old.extend(["--out", "{out}"]);
    let mut new = vec!["figures", "--set", "drive.frequency=42"];
    new.extend(only);
    new.extend(["--out", "{out}"]);
    interrupted_runs_leave_one_set("figures", &old, &new, 2500);
}

/// A run that cannot write one of its files (here `figures/` is a file) fails with a message
/// and leaves nothing: the files of the entries built before it were only staged, and are
/// removed with the failure.
#[test]
fn a_run_that_cannot_write_every_file_writes_none() {
    let out_dir = Scratch::new("unwritable");
    std::fs::write(out_dir.path().join("figures"), b"not a folder").unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_piezowing"))
        .args(["figures", "--only", "fig06", "--only", "fig08", "--out"])
        .arg(out_dir.path())
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{e}");
    assert!(e.contains("figures") && !e.contains("panicked"), "{e}");
    let data = out_dir.path().join("data");
    let left: Vec<_> = std::fs::read_dir(&data)
        .map(|d| d.map(|e| e.unwrap().file_name()).collect())
        .unwrap_or_default();
    assert!(left.is_empty(), "left in data/: {left:?}");
}
