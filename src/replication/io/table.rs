//! Figure data as tables: CSV files through polars, written atomically, with no NaN in any
//! file (an absent value belongs in an optional column and is written empty).

use polars::prelude::*;
use std::path::Path;

use piezowing_core::files::atomic::{stage_bytes, Staged};
use piezowing_model::error::{Error, Result};

/// A column of a table to be written.
#[derive(Debug, Clone)]
pub enum ColumnData {
    /// Finite numbers only: a NaN or infinity is refused when the table is written.
    Float(Vec<f64>),
    /// Numbers that may be absent (written as an empty field), e.g. a branch that does not
    /// exist at some frequency.
    Optional(Vec<Option<f64>>),
    Text(Vec<String>),
}

/// A named table of columns (names carry units, e.g. `t_s`, `tip_mm`).
#[derive(Debug, Clone, Default)]
pub struct Table {
    pub name: String,
    pub columns: Vec<(String, ColumnData)>,
}

impl Table {
    pub fn new(name: &str) -> Self {
        Self {
            name: name.to_string(),
            columns: Vec::new(),
        }
    }

    pub fn float(mut self, column: &str, values: Vec<f64>) -> Self {
        self.columns
            .push((column.to_string(), ColumnData::Float(values)));
        self
    }

    pub fn optional(mut self, column: &str, values: Vec<Option<f64>>) -> Self {
        self.columns
            .push((column.to_string(), ColumnData::Optional(values)));
        self
    }

    pub fn text(mut self, column: &str, values: Vec<String>) -> Self {
        self.columns
            .push((column.to_string(), ColumnData::Text(values)));
        self
    }

    fn to_frame(&self) -> Result<DataFrame> {
        let height = self.columns.first().map(|(_, c)| c.len()).unwrap_or(0);
        let mut cols = Vec::new();
        for (name, data) in &self.columns {
            if data.len() != height {
                return Err(Error::Write {
                    path: self.name.clone(),
                    message: format!(
                        "column {name} has {} rows, expected {height} (a program defect)",
                        data.len()
                    ),
                });
            }
            if let ColumnData::Float(v) = data {
                if let Some((row, &value)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
                    return Err(Error::NonFinite {
                        what: format!(
                            "table {}: column {name} row {row} is {value}: a numerical fault, \
                             not data (an absent value belongs in an optional column)",
                            self.name
                        ),
                    });
                }
            }
            cols.push(match data {
                ColumnData::Float(v) => Column::new(name.as_str().into(), v.as_slice()),
                ColumnData::Optional(v) => Column::new(name.as_str().into(), v.as_slice()),
                ColumnData::Text(v) => Column::new(name.as_str().into(), v.as_slice()),
            });
        }
        DataFrame::new(height, cols).map_err(|e| Error::Write {
            path: self.name.clone(),
            message: e.to_string(),
        })
    }
}

impl ColumnData {
    fn len(&self) -> usize {
        match self {
            ColumnData::Float(v) => v.len(),
            ColumnData::Optional(v) => v.len(),
            ColumnData::Text(v) => v.len(),
        }
    }
}

/// Write a table as CSV (floats in scientific notation with 9 significant digits: stable and
/// byte-identical across runs), atomically.
pub fn write_csv(path: &Path, table: &Table) -> Result<()> {
    stage_csv(path, table)?.commit().map(|_| ())
}

/// [`write_csv`] under a temporary name ([`Staged`]).
pub fn stage_csv(path: &Path, table: &Table) -> Result<Staged> {
    let buffer = csv_bytes(table).map_err(|e| match e {
        Error::Write { message, .. } => Error::Write {
            path: path.display().to_string(),
            message,
        },
        e => e,
    })?;
    stage_bytes(path, &buffer)
}

/// A table as CSV bytes (floats in scientific notation with 9 significant digits: stable and
/// byte-identical across runs).
pub fn csv_bytes(table: &Table) -> Result<Vec<u8>> {
    let mut frame = table.to_frame()?;
    let mut buffer: Vec<u8> = Vec::new();
    CsvWriter::new(&mut buffer)
        .include_header(true)
        .with_float_scientific(Some(true))
        .with_float_precision(Some(8))
        .finish(&mut frame)
        .map_err(|e| Error::Write {
            path: table.name.clone(),
            message: e.to_string(),
        })?;
    Ok(buffer)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_nan_in_a_float_column_is_refused_and_an_absent_value_is_empty() {
        let bad = Table::new("t").float("x_m", vec![1.0, f64::NAN]);
        assert!(matches!(bad.to_frame(), Err(Error::NonFinite { .. })));
        let ok = Table::new("t").optional("x_m", vec![Some(1.0), None]);
        let text = String::from_utf8(csv_bytes(&ok).unwrap()).unwrap();
        assert_eq!(text, "x_m\n1.00000000e0\n\n");
    }
}
