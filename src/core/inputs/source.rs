//! Where the parameter files come from, decided at run time: `--config`'s folder, the folder
//! named by `PIEZOWING_DATA`, the nearest `data/params/` above the working directory, or the
//! copies of the paper's files embedded in the binary (so an installed `piezowing` runs
//! anywhere). Files are read with a size limit and must be regular files.

use std::io::Read;
use std::path::{Path, PathBuf};

use piezowing_model::error::{Error, Result};

/// The parameter files of the paper, embedded at build time.
pub const EMBEDDED: &[(&str, &str)] = &[
    ("wing.toml", include_str!("../../../data/params/wing.toml")),
    (
        "microcantilever.toml",
        include_str!("../../../data/params/microcantilever.toml"),
    ),
    (
        "paper_targets.toml",
        include_str!("../../../data/params/paper_targets.toml"),
    ),
    (
        "figures.toml",
        include_str!("../../../data/params/figures.toml"),
    ),
    (
        "explorer.toml",
        include_str!("../../../data/params/explorer.toml"),
    ),
    (
        "design.toml",
        include_str!("../../../data/params/design.toml"),
    ),
    (
        "uncertainty.toml",
        include_str!("../../../data/params/uncertainty.toml"),
    ),
];

/// The environment variable naming a folder of parameter files.
pub const DATA_ENV: &str = "PIEZOWING_DATA";

/// Largest parameter file read (bytes): the paper's files are a few kB.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// The text of one parameter file and the name it is reported under.
#[derive(Debug, Clone, PartialEq)]
pub struct SourceText {
    /// A path as the user gave or as found, or `embedded:NAME`.
    pub name: String,
    pub text: String,
}

/// A folder of parameter files, or the embedded copies only.
#[derive(Debug, Clone, PartialEq)]
pub struct DataSource {
    /// The folder searched first; files missing there come from the embedded copies.
    pub dir: Option<PathBuf>,
}

impl DataSource {
    /// The embedded files only.
    pub fn embedded() -> Self {
        Self { dir: None }
    }

    /// A given folder (files missing there come from the embedded copies).
    pub fn folder(dir: impl Into<PathBuf>) -> Self {
        Self {
            dir: Some(dir.into()),
        }
    }

    /// Found at run time: `PIEZOWING_DATA` if set, else the nearest `data/params/` at or above
    /// the working directory, else the embedded files.
    pub fn discover() -> Result<Self> {
        if let Some(dir) = std::env::var_os(DATA_ENV) {
            let dir = PathBuf::from(dir);
            if !dir.is_dir() {
                return Err(Error::invalid(
                    DATA_ENV,
                    dir.display(),
                    "must name a folder of parameter files",
                ));
            }
            return Ok(Self::folder(dir));
        }
        Ok(match project_root() {
            Some(root) => Self::folder(root.join("data").join("params")),
            None => Self::embedded(),
        })
    }

    /// The text of `name` (e.g. `wing.toml`).
    pub fn read(&self, name: &str) -> Result<SourceText> {
        if let Some(dir) = &self.dir {
            let path = dir.join(name);
            if path.exists() {
                return read_file(&path);
            }
        }
        embedded(name)
    }

    /// A description for messages and JSON.
    pub fn describe(&self) -> String {
        match &self.dir {
            Some(d) => d.display().to_string(),
            None => "embedded".into(),
        }
    }
}

/// The embedded copy of `name`.
pub fn embedded(name: &str) -> Result<SourceText> {
    EMBEDDED
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(n, t)| SourceText {
            name: format!("embedded:{n}"),
            text: (*t).to_string(),
        })
        .ok_or_else(|| Error::Unreadable {
            file: name.to_string(),
            message: "no such parameter file (and none embedded)".into(),
        })
}

/// The nearest folder at or above the working directory that holds `data/params/`.
pub fn project_root() -> Option<PathBuf> {
    let cwd = std::env::current_dir().ok()?;
    cwd.ancestors()
        .find(|d| d.join("data").join("params").is_dir())
        .map(Path::to_path_buf)
}

/// Read a parameter file: a regular file of at most [`MAX_FILE_BYTES`], valid UTF-8.
pub fn read_file(path: &Path) -> Result<SourceText> {
    read_bounded(path, MAX_FILE_BYTES, "a parameter file")
}

/// Read an input of the tool (`what`, for messages): a regular file (a symlink to one) of at
/// most `max_bytes`, valid UTF-8; a folder, device, FIFO or socket is refused before any read.
pub fn read_bounded(path: &Path, max_bytes: u64, what: &str) -> Result<SourceText> {
    let name = path.display().to_string();
    let fail = |message: String| Error::Unreadable {
        file: name.clone(),
        message,
    };
    let meta = std::fs::metadata(path).map_err(|e| fail(format!("cannot read: {e}")))?;
    if !meta.is_file() {
        return Err(fail(format!(
            "not a regular file ({what} must be a plain file, not a folder, device or pipe)"
        )));
    }
    if meta.len() > max_bytes {
        return Err(fail(format!(
            "{} bytes: larger than the limit of {max_bytes} bytes for {what}",
            meta.len()
        )));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(max_bytes + 1).read_to_end(&mut bytes))
        .map_err(|e| fail(format!("cannot read: {e}")))?;
    if bytes.len() as u64 > max_bytes {
        return Err(fail(format!(
            "larger than the limit of {max_bytes} bytes for {what}"
        )));
    }
    let text = String::from_utf8(bytes).map_err(|e| fail(format!("not UTF-8 text: {e}")))?;
    Ok(SourceText { name, text })
}

/// At most `max` characters of a message, for echoing user text.
pub fn excerpt(text: &str, max: usize) -> String {
    if text.chars().count() <= max {
        return text.to_string();
    }
    let cut: String = text.chars().take(max).collect();
    format!("{cut}… ({} characters in all)", text.chars().count())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_folder_and_a_device_are_refused() {
        let e = read_file(Path::new("/")).unwrap_err();
        assert!(e.to_string().contains("not a regular file"), "{e}");
        if Path::new("/dev/zero").exists() {
            let e = read_file(Path::new("/dev/zero")).unwrap_err();
            assert!(e.to_string().contains("not a regular file"), "{e}");
        }
    }

    #[test]
    fn excerpts_are_cut() {
        assert_eq!(excerpt("abc", 5), "abc");
        assert!(excerpt(&"x".repeat(1000), 10).starts_with("xxxxxxxxxx…"));
    }
}
