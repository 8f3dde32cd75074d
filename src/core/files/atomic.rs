//! The one output writer: every file the tool writes goes to a temporary file in its own
//! folder (unique per process and call, so concurrent runs never share one), then is renamed
//! onto its name. A failed run leaves the previous file untouched; temporaries of runs that
//! were killed are removed by the next run, and those of an interrupted run by its signal
//! handler ([`abandon_temporaries`]).
//!
//! Only regular files are written: a folder, device, FIFO or socket at the target is refused
//! (never replaced), a symlink is written through to the regular file it names (the link
//! stays), a dangling one refused. A set of files ([`commit_all`]) is renamed under one lock,
//! so an interruption leaves the whole old set or the whole new one.

use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};

use piezowing_model::error::{Error, Result};

/// Marker in the name of every temporary file (`.gitignore` lists it).
pub const TEMP_MARKER: &str = ".piezowing-tmp-";

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// The temporaries of this process not yet renamed or removed. Its lock is also held while a
/// set is renamed, and forever once the process is interrupted.
static LIVE: Mutex<BTreeSet<PathBuf>> = Mutex::new(BTreeSet::new());

fn live() -> MutexGuard<'static, BTreeSet<PathBuf>> {
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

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

/// What a file type is, for a refusal.
fn kind_of(t: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_block_device() || t.is_char_device() {
            return "a device";
        }
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        "a folder"
    } else if t.is_file() {
        "a file"
    } else {
        "not a regular file"
    }
}

/// Where a write to `path` goes: `path` itself where it is absent or a regular file, the
/// regular file a symlink names (written through, the link kept); anything else refused.
pub fn output_target(path: &Path) -> Result<PathBuf> {
    let meta = match std::fs::symlink_metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(path.to_path_buf()),
        Err(e) => return Err(write_error(path, e)),
    };
    if meta.file_type().is_symlink() {
        let target = std::fs::canonicalize(path).map_err(|_| {
            write_error(
                path,
                "is a symlink to nothing: not written through, not replaced",
            )
        })?;
        let t = std::fs::metadata(&target).map_err(|e| write_error(path, e))?;
        if !t.is_file() {
            return Err(write_error(
                path,
                format!(
                    "is a symlink to {} ({}): only regular files are written, nothing replaced",
                    kind_of(t.file_type()),
                    target.display()
                ),
            ));
        }
        return Ok(target);
    }
    if !meta.is_file() {
        return Err(write_error(
            path,
            format!(
                "is {}: only regular files are written, nothing replaced",
                kind_of(meta.file_type())
            ),
        ));
    }
    Ok(path.to_path_buf())
}

/// Check, before any computation, that files can be written into `dir`: it is a folder (or a
/// symlink to one), or absent below a folder (it is then created at the write).
pub fn check_output_folder(dir: &Path) -> Result<()> {
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    for d in dir.ancestors().filter(|d| !d.as_os_str().is_empty()) {
        match std::fs::metadata(d) {
            Ok(m) if m.is_dir() => return Ok(()),
            Ok(m) => {
                return Err(write_error(
                    dir,
                    format!(
                        "cannot be an output folder: {} is {}",
                        d.display(),
                        kind_of(m.file_type())
                    ),
                ))
            }
            // Absent, or below a file (the file is found further up and named).
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::NotFound | std::io::ErrorKind::NotADirectory
                ) =>
            {
                continue
            }
            Err(e) => return Err(write_error(d, e)),
        }
    }
    Ok(())
}

/// Check, before any computation, that `path` can be written ([`output_target`], its folder
/// [`check_output_folder`]); returns whether a file already there would be replaced.
pub fn check_output_file(path: &Path) -> Result<bool> {
    let target = output_target(path)?;
    if let Some(dir) = target.parent() {
        check_output_folder(dir)?;
    }
    Ok(target.exists())
}

fn create_parent(path: &Path) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        check_output_folder(dir)?;
        std::fs::create_dir_all(dir).map_err(|e| write_error(dir, e))?;
    }
    Ok(())
}

/// Write bytes to `path` atomically; returns whether a file was replaced.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<bool> {
    stage_bytes(path, bytes)?.commit()
}

/// Run `produce` into a temporary path and rename it onto `path` only if it succeeds (for
/// writers, like plotters' backends, that open the file themselves). The temporary file is
/// removed on every error path.
pub fn produce_atomic<E: std::fmt::Display>(
    path: &Path,
    produce: impl FnOnce(&Path) -> std::result::Result<(), E>,
) -> Result<bool> {
    stage(path, produce)?.commit()
}

/// A file written under its temporary name next to its own, not yet in place: [`Self::commit`]
/// renames it onto its name; dropped without a commit (a run that failed elsewhere), it is
/// removed.
#[derive(Debug)]
#[must_use = "a staged file is removed unless committed"]
pub struct Staged {
    temporary: Option<PathBuf>,
    /// Where it goes (a symlink's target, see [`output_target`]).
    path: PathBuf,
}

impl Staged {
    /// Put the file in place (an atomic rename); returns whether a file was replaced.
    pub fn commit(self) -> Result<bool> {
        commit_all(vec![self]).map(|r| r[0])
    }

    /// Its final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn rename(&mut self, live: &mut BTreeSet<PathBuf>) -> Result<bool> {
        let Some(tmp) = self.temporary.take() else {
            return Ok(false);
        };
        live.remove(&tmp);
        // A target that turned into something else since it was staged is not replaced.
        let replaced = match std::fs::symlink_metadata(&self.path) {
            Ok(m) if m.is_file() => true,
            Ok(m) => {
                let _ = std::fs::remove_file(&tmp);
                return Err(write_error(
                    &self.path,
                    format!(
                        "became {} while it was computed: not replaced",
                        kind_of(m.file_type())
                    ),
                ));
            }
            Err(_) => false,
        };
        std::fs::rename(&tmp, &self.path).map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            write_error(&self.path, e)
        })?;
        Ok(replaced)
    }
}

/// Put a set of staged files in place together: the renames run under the lock that an
/// interruption waits for, so it leaves the whole set or none of it. Returns, per file,
/// whether it replaced one.
pub fn commit_all(files: Vec<Staged>) -> Result<Vec<bool>> {
    let mut files = files;
    let mut guard = live();
    let mut replaced = Vec::with_capacity(files.len());
    for f in &mut files {
        replaced.push(f.rename(&mut guard)?);
    }
    Ok(replaced)
}

impl Drop for Staged {
    fn drop(&mut self) {
        if let Some(tmp) = self.temporary.take() {
            let _ = std::fs::remove_file(&tmp);
            live().remove(&tmp);
        }
    }
}

/// On an interruption: remove every temporary of this process and keep the lock, so that no
/// set is renamed half and no new temporary is made until the process exits. Waits for a set
/// being renamed; removes twice (a producer may be creating its file at the first pass).
/// Never releases the lock: call it only right before the process exits.
pub fn abandon_temporaries() -> usize {
    let guard = live();
    let files: Vec<PathBuf> = guard.iter().cloned().collect();
    std::mem::forget(guard);
    let removed = files
        .iter()
        .filter(|f| std::fs::remove_file(f).is_ok())
        .count();
    std::thread::sleep(std::time::Duration::from_millis(50));
    for f in &files {
        let _ = std::fs::remove_file(f);
    }
    removed
}

/// Run `produce` into a temporary path next to `path` (created with its folders), the file not
/// yet in place; on an error the temporary is removed.
pub fn stage<E: std::fmt::Display>(
    path: &Path,
    produce: impl FnOnce(&Path) -> std::result::Result<(), E>,
) -> Result<Staged> {
    let target = output_target(path)?;
    create_parent(&target)?;
    let tmp = temp_path(&target);
    live().insert(tmp.clone());
    let staged = Staged {
        temporary: Some(tmp.clone()),
        path: target,
    };
    produce(&tmp).map_err(|e| write_error(path, e))?;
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
