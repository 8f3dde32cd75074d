//! Parsing a parameter file into a TOML table, with `--set dotted.key=value` overrides applied
//! before validation (so an override is checked by the same rules as the file).

use piezowing_model::error::{Error, Result};

use crate::inputs::source::{excerpt, SourceText};

/// Longest excerpt of user text echoed in a message.
pub const EXCERPT_CHARS: usize = 300;

/// A dedicated flag that sets a key of the parameter file (`--voltage 120` sets
/// `drive.voltages`): its value is checked by the same rule as the key, and a message about it
/// names the flag.
#[derive(Debug, Clone, PartialEq)]
pub struct FlagValue {
    /// The flag as given, e.g. `--voltage 120`.
    pub given: String,
    /// The dotted key of the file it sets.
    pub key: String,
    /// The value in the file's units and TOML form (e.g. `[120.0]`).
    pub toml: String,
}

/// What a run changes in a parameter file: `--set KEY=VALUE` assignments, then the dedicated
/// flags, applied in that order to the file's table before it is validated — so every value
/// passes the rules of its key whichever way it comes in.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    pub sets: Vec<String>,
    pub flags: Vec<FlagValue>,
}

impl Overrides {
    /// `--set` assignments only.
    pub fn sets(sets: &[String]) -> Self {
        Self {
            sets: sets.to_vec(),
            flags: vec![],
        }
    }

    pub fn is_empty(&self) -> bool {
        self.sets.is_empty() && self.flags.is_empty()
    }

    /// Each changed key with where its value comes from, for the messages of the checker.
    pub fn origins(&self, file: &str) -> Vec<(String, String)> {
        let mut o: Vec<(String, String)> = self
            .sets
            .iter()
            .filter_map(|s| {
                let (key, _) = s.split_once('=')?;
                Some((
                    key.trim().to_string(),
                    format!("--set {} (on {file})", excerpt(s, 80)),
                ))
            })
            .collect();
        o.extend(self.flags.iter().map(|f| {
            (
                f.key.clone(),
                format!("{} (sets {} of {file})", f.given, f.key),
            )
        }));
        o
    }

    /// The changes in words, for a message.
    pub fn describe(&self) -> String {
        let mut parts: Vec<String> = self.sets.iter().map(|s| format!("--set {s}")).collect();
        parts.extend(self.flags.iter().map(|f| f.given.clone()));
        excerpt(&parts.join(" "), EXCERPT_CHARS)
    }
}

/// The file's text as a table, with the overrides applied; the returned text is the one to
/// deserialise (re-serialised when there are overrides).
pub fn parse_table(source: &SourceText, overrides: &[String]) -> Result<(String, toml::Table)> {
    parse_table_with(source, &Overrides::sets(overrides))
}

/// [`parse_table`] with `--set` assignments and dedicated flags.
pub fn parse_table_with(
    source: &SourceText,
    overrides: &Overrides,
) -> Result<(String, toml::Table)> {
    let fail = |message: String| Error::Unreadable {
        file: source.name.clone(),
        message,
    };
    if source.text.trim().is_empty() {
        return Err(fail("the file is empty".into()));
    }
    let mut table: toml::Table =
        toml::from_str(&source.text).map_err(|e| fail(excerpt(&e.to_string(), EXCERPT_CHARS)))?;
    refuse_repeated_keys(overrides)?;
    for assignment in &overrides.sets {
        apply_override(&mut table, assignment)?;
    }
    for flag in &overrides.flags {
        apply_assignment(&mut table, &flag.key, &flag.toml, &flag.given)?;
    }
    let text = if overrides.is_empty() {
        source.text.clone()
    } else {
        toml::to_string(&table).map_err(|e| fail(e.to_string()))?
    };
    Ok((text, table))
}

/// A key set twice (two `--set`, or a `--set` and the flag that sets the same key) is refused:
/// silently keeping the last would hide a typo.
fn refuse_repeated_keys(overrides: &Overrides) -> Result<()> {
    let mut seen: Vec<(String, String)> = vec![];
    let keys = overrides
        .sets
        .iter()
        .filter_map(|s| {
            let (k, _) = s.split_once('=')?;
            Some((k.trim().to_string(), format!("--set {}", excerpt(s, 80))))
        })
        .chain(
            overrides
                .flags
                .iter()
                .map(|f| (f.key.clone(), f.given.clone())),
        );
    for (key, given) in keys {
        if let Some((_, first)) = seen.iter().find(|(k, _)| *k == key) {
            return Err(Error::invalid(
                given,
                key,
                format!("sets the same key as {first}: give each key once"),
            ));
        }
        seen.push((key, given));
    }
    Ok(())
}

fn kind_of(v: &toml::Value) -> &'static str {
    match v {
        toml::Value::String(_) => "a string",
        toml::Value::Integer(_) | toml::Value::Float(_) => "a number",
        toml::Value::Boolean(_) => "a boolean",
        toml::Value::Datetime(_) => "a date",
        toml::Value::Array(_) => "an array",
        toml::Value::Table(_) => "a table",
    }
}

fn same_kind(old: &toml::Value, new: &toml::Value) -> bool {
    match (old, new) {
        (toml::Value::Array(a), toml::Value::Array(b)) => match (a.first(), b.first()) {
            (Some(x), _) => b.iter().all(|y| same_kind(x, y)),
            (None, _) => true,
        },
        _ => kind_of(old) == kind_of(new),
    }
}

/// Apply one `dotted.key=value` override to a TOML table. When the key names a quantity
/// table (`{ value, unit, source }`), its `value` is set (for a list, its `values`). The value
/// is parsed as TOML (a number, boolean, array or quoted string), anything else is taken as a
/// bare string, and it must be of the kind the file holds at that key.
pub fn apply_override(table: &mut toml::Table, assignment: &str) -> Result<()> {
    let shown = excerpt(assignment, EXCERPT_CHARS);
    let (key, raw) = assignment
        .split_once('=')
        .ok_or_else(|| Error::invalid("--set", shown.clone(), "expected dotted.key=value"))?;
    apply_assignment(
        table,
        key,
        raw,
        &format!("--set {}", excerpt(key.trim(), 80)),
    )
}

/// Set `key` to the TOML value `raw` in `table` (see [`apply_override`]); `given` names the
/// option in messages.
pub fn apply_assignment(table: &mut toml::Table, key: &str, raw: &str, given: &str) -> Result<()> {
    let key = key.trim();
    let raw = raw.trim();
    // `--set foo=1`: "--set foo = 1: no key `foo` in the file".
    let err = |rule: String| Error::invalid(given, excerpt(raw, 60), rule);
    if key.is_empty() || key.split('.').any(str::is_empty) {
        return Err(err("the key is empty or has an empty part".into()));
    }
    let value: toml::Value = toml::from_str::<toml::Table>(&format!("v = {raw}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.to_string()));
    let parts: Vec<&str> = key.split('.').collect();
    let mut node = table;
    for (i, part) in parts[..parts.len() - 1].iter().enumerate() {
        node = node
            .get_mut(*part)
            .and_then(|v| v.as_table_mut())
            .ok_or_else(|| err(format!("no table `{}` in the file", parts[..=i].join("."))))?;
    }
    let last = parts[parts.len() - 1];
    let slot = match node.get_mut(last) {
        Some(toml::Value::Table(t)) if t.contains_key("value") => t.get_mut("value"),
        Some(toml::Value::Table(t)) if t.contains_key("values") => t.get_mut("values"),
        Some(toml::Value::Table(_)) => {
            return Err(err(format!(
                "`{key}` is a table; set one of its keys (`{key}.NAME=...`)"
            )))
        }
        other => other,
    }
    .ok_or_else(|| err(format!("no key `{key}` in the file")))?;
    let value = match (&*slot, value) {
        // An integer where the file has a float is a number all the same.
        (toml::Value::Float(_), toml::Value::Integer(i)) => toml::Value::Float(i as f64),
        (_, v) => v,
    };
    if !same_kind(slot, &value) {
        return Err(err(format!(
            "`{key}` holds {} in the file, got {} (`{}`)",
            kind_of(slot),
            kind_of(&value),
            excerpt(raw, 60)
        )));
    }
    *slot = value;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> toml::Table {
        toml::from_str(
            r#"
            [a]
            x = { value = 1.0, unit = "m", source = "s" }
            flag = true
            name = "n"
            list = { values = [1.0, 2.0], unit = "V", source = "s" }
            "#,
        )
        .unwrap()
    }

    #[test]
    fn overrides_set_values_and_check_their_kind() {
        let mut t = table();
        apply_override(&mut t, "a.x=2").unwrap();
        assert_eq!(t["a"]["x"]["value"].as_float(), Some(2.0));
        apply_override(&mut t, "a.list=[3.0]").unwrap();
        apply_override(&mut t, "a.name=other").unwrap();
        assert_eq!(t["a"]["name"].as_str(), Some("other"));
        let e = apply_override(&mut t, "a.x=abc").unwrap_err().to_string();
        assert!(e.contains("a.x") && e.contains("a number"), "{e}");
        let e = apply_override(&mut t, "a.flag=3").unwrap_err().to_string();
        assert!(e.contains("a boolean"), "{e}");
        assert!(apply_override(&mut t, "a.missing=1").is_err());
        assert!(apply_override(&mut t, "b.x=1").is_err());
        assert!(apply_override(&mut t, "noequals").is_err());
        assert!(apply_override(&mut t, "a..x=1").is_err());
        assert!(apply_override(&mut t, "a=1").is_err());
    }
}
