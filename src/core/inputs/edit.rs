//! A wing file with a run's `--set` changes written into its own text (`piezowing params
//! --out D --set K=V`): the comments, order and layout of the file kept (`toml_edit`), each
//! changed value's `source` saying that the user set it and with which command, so that the
//! file never claims a table of the paper for a value the user chose.

use piezowing_model::error::{Error, Result};

use crate::inputs::overrides::{parse_table_with, Overrides};
use crate::inputs::source::{excerpt, SourceText};

/// The source a changed value gets.
pub fn user_source(assignment: &str) -> String {
    format!(
        "set by user: piezowing params --set {}",
        excerpt(assignment.trim(), 200)
    )
}

/// The value at a dotted key of a parsed table.
fn value_at<'a>(table: &'a toml::Table, key: &str) -> Option<&'a toml::Value> {
    let mut parts = key.split('.');
    let first = parts.next()?;
    let mut node = table.get(first)?;
    for part in parts {
        node = node.as_table()?.get(part)?;
    }
    Some(node)
}

/// `source`'s text with `overrides` applied (each value validated by the file's rules first,
/// by [`parse_table_with`]), its layout kept.
pub fn edited_text(source: &SourceText, overrides: &Overrides) -> Result<String> {
    let fail = |message: String| Error::Write {
        path: source.name.clone(),
        message,
    };
    // Validates every assignment (key, kind) and gives the values as they land.
    let (_, table) = parse_table_with(source, overrides)?;
    let mut doc: toml_edit::DocumentMut = source
        .text
        .parse()
        .map_err(|e: toml_edit::TomlError| fail(e.to_string()))?;
    let changes = overrides
        .sets
        .iter()
        .filter_map(|a| {
            let (key, _) = a.split_once('=')?;
            Some((key.trim().to_string(), user_source(a)))
        })
        .chain(overrides.flags.iter().map(|f| {
            (
                f.key.clone(),
                format!("set by user: {}", excerpt(&f.given, 200)),
            )
        }));
    for (key, source) in changes {
        let Some(new) = value_at(&table, &key) else {
            continue;
        };
        set_in(&mut doc, &key, new, &source).map_err(fail)?;
    }
    Ok(doc.to_string())
}

/// Set `key` to `new` in `doc`: the `value`/`values` of a quantity (and its `source`), or the
/// plain value.
fn set_in(
    doc: &mut toml_edit::DocumentMut,
    key: &str,
    new: &toml::Value,
    source: &str,
) -> std::result::Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    let mut item: &mut toml_edit::Item = doc.as_item_mut();
    for part in &parts {
        item = item
            .get_mut(part)
            .ok_or_else(|| format!("no key `{key}` in the file's text"))?;
    }
    let edit_value = |text: &toml::Value| -> std::result::Result<toml_edit::Value, String> {
        let leaf = match text {
            toml::Value::Table(t) => t
                .get("value")
                .or_else(|| t.get("values"))
                .cloned()
                .unwrap_or_else(|| text.clone()),
            other => other.clone(),
        };
        leaf.to_string()
            .parse::<toml_edit::Value>()
            .map_err(|e| e.to_string())
    };
    let value = edit_value(new)?;
    if let Some(t) = item.as_table_like_mut() {
        let slot = if t.contains_key("value") {
            "value"
        } else {
            "values"
        };
        let decor = t
            .get(slot)
            .and_then(|i| i.as_value())
            .map(|v| v.decor().clone());
        let mut value = value;
        if let Some(d) = decor {
            *value.decor_mut() = d;
        }
        t.insert(slot, toml_edit::Item::Value(value));
        if t.contains_key("source") {
            let mut s = toml_edit::Value::from(source);
            if let Some(d) = t.get("source").and_then(|i| i.as_value()) {
                *s.decor_mut() = d.decor().clone();
            }
            t.insert("source", toml_edit::Item::Value(s));
        }
        return Ok(());
    }
    let decor = item.as_value().map(|v| v.decor().clone());
    let mut value = value;
    if let Some(d) = decor {
        *value.decor_mut() = d;
    }
    *item = toml_edit::Item::Value(value);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_set_keeps_comments_and_marks_its_source() {
        let text = "# the wing\n[structure.piezo]\n# the patch\nlength = { value = 0.01, unit = \"m\", source = \"Table 2 (10 mm)\" }  # kept\nflag = true\n";
        let source = SourceText {
            name: "w.toml".into(),
            text: text.into(),
        };
        let o = Overrides::sets(&[
            "structure.piezo.length=0.025".into(),
            "structure.piezo.flag=false".into(),
        ]);
        let out = edited_text(&source, &o).unwrap();
        assert!(
            out.contains("# the wing") && out.contains("# the patch") && out.contains("# kept"),
            "{out}"
        );
        assert!(out.contains("value = 0.025"), "{out}");
        assert!(
            out.contains("set by user: piezowing params --set structure.piezo.length=0.025"),
            "{out}"
        );
        assert!(!out.contains("Table 2"), "{out}");
        assert!(out.contains("flag = false"), "{out}");
        let back: toml::Table = toml::from_str(&out).unwrap();
        assert_eq!(
            back["structure"]["piezo"]["length"]["value"].as_float(),
            Some(0.025)
        );
    }
}
