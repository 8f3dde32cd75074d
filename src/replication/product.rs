//! What a registry entry writes: figures (data and chart), tables, the book's fragments and
//! the explorer's scripts, each with the files it goes to. Apart from the registry
//! ([`crate::figures`]) so that the report, which makes products, and the registry, which
//! lists the report's builders, do not import each other.

use std::path::Path;

use piezowing_model::error::Result;

use crate::io::plot::{stage_render, Chart};
use crate::io::table::{stage_csv, Table};
use piezowing_core::files::atomic::{stage_bytes, Staged};

/// One figure: its data (`data/NAME.csv`) and its chart (`figures/NAME.svg`, `.png`).
#[derive(Debug, Clone)]
pub struct Figure {
    pub name: String,
    pub table: Table,
    pub chart: Chart,
}

/// Something a registry entry writes.
// A run builds a few dozen products once and writes them: boxing the large figure variant
// would buy nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum Product {
    Figure(Figure),
    /// `data/NAME.csv`.
    Table(Table),
    /// `book/src/generated/NAME.md`: text the book includes.
    Fragment {
        name: String,
        text: String,
    },
    /// `book/src/explorer/NAME.js`: a script of the book's explorer.
    BookScript {
        name: String,
        text: String,
    },
}

impl Product {
    /// The files it is written to, relative to the output folder.
    pub fn files(&self) -> Vec<String> {
        match self {
            Product::Figure(f) => vec![
                format!("data/{}.csv", f.name),
                format!("figures/{}.svg", f.name),
                format!("figures/{}.png", f.name),
            ],
            Product::Table(t) => vec![format!("data/{}.csv", t.name)],
            Product::Fragment { name, .. } => vec![format!("book/src/generated/{name}.md")],
            Product::BookScript { name, .. } => vec![format!("book/src/explorer/{name}.js")],
        }
    }

    /// Write its files under `out` with temporary names ([`Staged`]): in place only once
    /// committed, removed if dropped.
    pub fn stage(&self, out: &Path) -> Result<Vec<Staged>> {
        let generated = |dir: &str, name: &str, ext: &str| {
            out.join("book")
                .join("src")
                .join(dir)
                .join(format!("{name}.{ext}"))
        };
        match self {
            Product::Figure(f) => {
                let mut files = vec![stage_csv(
                    &out.join("data").join(format!("{}.csv", f.name)),
                    &f.table,
                )?];
                files.extend(stage_render(&f.chart, &out.join("figures").join(&f.name))?);
                Ok(files)
            }
            Product::Table(t) => Ok(vec![stage_csv(
                &out.join("data").join(format!("{}.csv", t.name)),
                t,
            )?]),
            Product::Fragment { name, text } => Ok(vec![stage_bytes(
                &generated("generated", name, "md"),
                text.as_bytes(),
            )?]),
            Product::BookScript { name, text } => Ok(vec![stage_bytes(
                &generated("explorer", name, "js"),
                text.as_bytes(),
            )?]),
        }
    }
}
