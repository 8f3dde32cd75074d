//! `piezowing params`: write the parameter files into a folder, never overwriting a file —
//! the paper's (embedded in the binary), or your `--config` with your `--set` changes
//! validated and applied — or list every key a `--set` may change.

use std::path::Path;

use serde::Serialize;

use piezowing_core::api::keys::keys;
use piezowing_core::api::load;
use piezowing_core::files::atomic::write_atomic;
use piezowing_core::inputs::source::EMBEDDED;
use piezowing_replication::model::error::{Error, Result};

use super::answer::answer;
use super::request::inputs;
use crate::InputArgs;

/// What a run wrote.
#[derive(Serialize)]
struct Written {
    out: String,
    results: Vec<String>,
}

pub fn run(json: bool, input: &InputArgs, out: &Path, list_keys: bool) -> Result<()> {
    let request = inputs(input, &[]);
    if list_keys {
        let k = keys(&request)?;
        return answer("params", json, &k, None, || {
            let mut s = format!("settable keys of {} (--set KEY=VALUE):\n", k.file);
            for key in &k.keys {
                s += &format!(
                    "  {} = {}{}{}\n",
                    key.key,
                    key.value,
                    key.unit
                        .as_deref()
                        .map(|u| format!(" {u}"))
                        .unwrap_or_default(),
                    key.rule
                        .as_deref()
                        .map(|r| format!("  — {r}"))
                        .unwrap_or_default()
                );
            }
            s
        });
    }
    // The wing file as the run changes it (validated first), and the other files as they are.
    let loaded = load(&request)?;
    let wing = loaded.changed_text()?;
    let mut files: Vec<(&str, String)> = vec![];
    for (name, embedded) in EMBEDDED {
        let text = if *name == "wing.toml" {
            wing.clone()
        } else {
            loaded
                .source
                .read(name)
                .map(|t| t.text)
                .unwrap_or(embedded.to_string())
        };
        files.push((name, text));
    }
    for (name, _) in &files {
        let path = out.join(name);
        if path.exists() {
            return Err(Error::Write {
                path: path.display().to_string(),
                message: "exists; not overwritten (choose another --out or remove it)".into(),
            });
        }
    }
    let mut written = vec![];
    for (name, content) in &files {
        let path = out.join(name);
        write_atomic(&path, content.as_bytes())?;
        written.push(path.display().to_string());
    }
    let w = Written {
        out: out.display().to_string(),
        results: written,
    };
    answer("params", json, &w, None, || {
        let mut text: String = w.results.iter().map(|f| format!("wrote {f}\n")).collect();
        text += "Edit wing.toml, then: piezowing structure --config <folder>/wing.toml\n";
        text
    })
}
