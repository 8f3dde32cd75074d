//! Atomic writes: every output goes to a temporary file in its own folder (unique per process
//! and call, so concurrent runs never share one), then is renamed onto its name. A failed
//! run leaves the previous file untouched; temporaries of runs that were killed are removed
//! by the next run.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use piezowing_model::error::{Error, Result};

/// Marker in the name of every temporary file (`.gitignore` lists it).
pub const TEMP_MARKER: &str = ".piezowing-tmp-";

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// `dir/.piezowing-tmp-<pid>-<n>-name.ext`: same folder (the rename is atomic), same extension
/// (image writers infer the format from it), the writing process in the name.
fn temp_path(path: &Path) -> PathBuf {
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    path.with_file_name(format!("{TEMP_MARKER}{}-{n}-{name}", std::process::id()))
}

fn write_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Write {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

fn create_parent(path: &Path) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| write_error(dir, e))?;
    }
    Ok(())
}

/// Write bytes to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    stage_bytes(path, bytes)?.commit()
}

/// Run `produce` into a temporary path and rename it onto `path` only if it succeeds (for
/// writers, like plotters' backends, that open the file themselves). The temporary file is
/// removed on every error path.
pub fn produce_atomic<E: std::fmt::Display>(
    path: &Path,
    produce: impl FnOnce(&Path) -> std::result::Result<(), E>,
) -> Result<()> {
    stage(path, produce)?.commit()
}

/// A file written under its temporary name next to its own, not yet in place: [`Self::commit`]
/// renames it onto its name; dropped without a commit (a run that failed elsewhere), it is
/// removed.
#[derive(Debug)]
#[must_use = "a staged file is removed unless committed"]
pub struct Staged {
    temporary: Option<PathBuf>,
    path: PathBuf,
}

impl Staged {
    /// Put the file in place (an atomic rename).
    pub fn commit(mut self) -> Result<()> {
        match self.temporary.take() {
            Some(tmp) => std::fs::rename(&tmp, &self.path).map_err(|e| {
                let _ = std::fs::remove_file(&tmp);
                write_error(&self.path, e)
            }),
            None => Ok(()),
        }
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if let Some(tmp) = self.temporary.take() {
            let _ = std::fs::remove_file(tmp);
        }
    }
}

/// Run `produce` into a temporary path next to `path` (created with its folders), the file not
/// yet in place; on an error the temporary is removed.
pub fn stage<E: std::fmt::Display>(
    path: &Path,
    produce: impl FnOnce(&Path) -> std::result::Result<(), E>,
) -> Result<Staged> {
    create_parent(path)?;
    let staged = Staged {
        temporary: Some(temp_path(path)),
        path: path.to_path_buf(),
    };
    let tmp = staged.temporary.as_deref().unwrap_or(path);
    produce(tmp).map_err(|e| write_error(path, e))?;
    Ok(staged)
}

/// [`stage`] bytes, flushed to the disk.
pub fn stage_bytes(path: &Path, bytes: &[u8]) -> Result<Staged> {
    stage(path, |tmp| {
        let mut f = std::fs::File::create(tmp)?;
        f.write_all(bytes)?;
        f.sync_all()
    })
}

/// Whether the process that wrote a temporary file is gone (so the file is stale).
fn writer_is_gone(file_name: &str) -> bool {
    let Some(rest) = file_name.strip_prefix(TEMP_MARKER) else {
        return false;
    };
    let Some(pid) = rest.split('-').next().and_then(|p| p.parse::<u32>().ok()) else {
        return true;
    };
    if pid == std::process::id() {
        return false;
    }
    let proc = Path::new("/proc");
    if proc.is_dir() {
        !proc.join(pid.to_string()).exists()
    } else {
        // Without /proc, leave files of possibly running processes alone.
        false
    }
}

/// Remove the temporaries of killed runs from `dir` (not recursive); returns how many.
pub fn remove_stale_temporaries(dir: &Path) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let mut removed = 0;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if writer_is_gone(&name) && std::fs::remove_file(entry.path()).is_ok() {
            removed += 1;
        }
    }
    removed
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("piezowing-atomic-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_failed_producer_leaves_the_file_and_no_temporary() {
        let d = scratch("fail");
        let p = d.join("x.csv");
        write_atomic(&p, b"old").unwrap();
        let r = produce_atomic(&p, |tmp| {
            std::fs::write(tmp, b"half")?;
            Err::<(), _>(std::io::Error::other("boom"))
        });
        assert!(matches!(r, Err(Error::Write { .. })));
        assert_eq!(std::fs::read(&p).unwrap(), b"old");
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_staged_file_is_in_place_only_once_committed_and_gone_if_dropped() {
        let d = scratch("staged");
        let p = d.join("x.csv");
        write_atomic(&p, b"old").unwrap();
        let kept = stage_bytes(&p, b"new").unwrap();
        let dropped = stage_bytes(&d.join("y.csv"), b"never").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"old");
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 3);
        drop(dropped);
        kept.commit().unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"new");
        let names: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("x.csv")]);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn temporaries_of_dead_processes_are_removed_and_live_ones_kept() {
        let d = scratch("stale");
        // A pid that cannot be running (above the kernel's pid_max).
        let dead = d.join(format!("{TEMP_MARKER}4194999-0-fig08.csv"));
        let mine = d.join(format!("{TEMP_MARKER}{}-9-fig08.csv", std::process::id()));
        std::fs::write(&dead, b"x").unwrap();
        std::fs::write(&mine, b"x").unwrap();
        std::fs::write(d.join("fig08.csv"), b"x").unwrap();
        if Path::new("/proc").is_dir() {
            assert_eq!(remove_stale_temporaries(&d), 1);
            assert!(!dead.exists());
        }
        assert!(mine.exists() && d.join("fig08.csv").exists());
        std::fs::remove_dir_all(&d).unwrap();
    }
}
