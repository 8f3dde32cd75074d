//! The JSON document of every answer and of every error (schema:
//! `schema/piezowing-output.schema.json`): the schema version, the command, the answer's own
//! fields, and the meaning of every check once per document (each check in the answer carries
//! only its name, value, limit and verdict).

use serde::Serialize;

use piezowing_model::error::{Error, Result};
use piezowing_model::finite::ensure_finite;
use piezowing_model::validity::{check_descriptions, CheckDescription};

/// The version of the JSON documents' schema. 2: a check's meaning is given once per document
/// (`checks`), errors are documents too.
pub const SCHEMA_VERSION: u32 = 2;

/// The program that wrote a document: its version and the commit it was built from.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Program {
    pub name: &'static str,
    pub version: &'static str,
    /// `git rev-parse --short=12 HEAD` at build time, or "unknown".
    pub commit: &'static str,
}

static PROGRAM: std::sync::OnceLock<Program> = std::sync::OnceLock::new();

/// Name the program once, first thing in its `main` (the commit is known to the binary's
/// crate only, so that a commit does not rebuild this one).
pub fn set_program(program: Program) {
    let _ = PROGRAM.set(program);
}

/// The program named by [`set_program`], else this crate's version with an unknown commit.
pub fn program() -> Program {
    PROGRAM.get().cloned().unwrap_or(Program {
        name: "piezowing",
        version: env!("CARGO_PKG_VERSION"),
        commit: "unknown",
    })
}

/// An answer as a document.
#[derive(Debug, Clone, Serialize)]
pub struct Document<'a, T: Serialize> {
    pub schema_version: u32,
    pub program: Program,
    pub command: &'a str,
    #[serde(flatten)]
    pub answer: &'a T,
    /// What each named check means and where its limit comes from.
    pub checks: Vec<CheckDescription>,
}

/// An error as a document: the kind decides the exit code, the key is the file key or the
/// argument a bad input names.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ErrorBody {
    pub kind: &'static str,
    pub message: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub key: Option<String>,
}

/// The document of a run that failed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ErrorDocument<'a> {
    pub schema_version: u32,
    pub program: Program,
    /// The subcommand, where the arguments named one.
    pub command: Option<&'a str>,
    pub error: ErrorBody,
}

impl ErrorBody {
    /// The body of `error`.
    pub fn of(error: &Error) -> Self {
        ErrorBody {
            kind: error.kind().spelling(),
            message: error.to_string(),
            key: error.key().map(str::to_string),
        }
    }
}

impl<'a> ErrorDocument<'a> {
    /// The document of `error` in `command`.
    pub fn new(command: Option<&'a str>, error: &Error) -> Self {
        Self {
            schema_version: SCHEMA_VERSION,
            program: program(),
            command,
            error: ErrorBody::of(error),
        }
    }

    /// A document of an argument the parser refused (exit 2).
    pub fn usage(command: Option<&'a str>, message: &str) -> Self {
        Self {
            schema_version: SCHEMA_VERSION,
            program: program(),
            command,
            error: ErrorBody {
                kind: piezowing_model::ErrorKind::Input.spelling(),
                message: message.trim().to_string(),
                key: None,
            },
        }
    }
}

/// The answer of `command` as a document, checked for non-finite numbers first (an answer with
/// a NaN in it is an error, never a `null`).
pub fn document<'a, T: Serialize>(command: &'a str, answer: &'a T) -> Result<Document<'a, T>> {
    ensure_finite(&format!("the answer of `{command}`"), answer)?;
    Ok(Document {
        schema_version: SCHEMA_VERSION,
        program: program(),
        command,
        answer,
        checks: check_descriptions(),
    })
}

/// Pretty JSON with a final newline; −0.0 is written 0.0 (a sign of zero means nothing here
/// and would differ between equal runs of different paths).
pub fn to_json<T: Serialize>(value: &T) -> Result<String> {
    let fail = |e: serde_json::Error| Error::Write {
        path: "standard output".into(),
        message: e.to_string(),
    };
    let v = clean(serde_json::to_value(value).map_err(fail)?);
    Ok(format!(
        "{}\n",
        serde_json::to_string_pretty(&v).map_err(fail)?
    ))
}

fn clean(value: serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match value {
        Value::Number(n) => match n.as_f64() {
            Some(x) if x == 0.0 && x.is_sign_negative() => Value::from(0.0),
            _ => Value::Number(n),
        },
        Value::Array(a) => Value::Array(a.into_iter().map(clean).collect()),
        Value::Object(o) => Value::Object(o.into_iter().map(|(k, v)| (k, clean(v))).collect()),
        v => v,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Serialize)]
    struct Answer {
        tip_m: f64,
    }

    #[test]
    fn a_nan_is_refused_and_an_error_is_a_document() {
        let e = document("structure", &Answer { tip_m: f64::NAN }).unwrap_err();
        assert_eq!(e.kind(), piezowing_model::ErrorKind::Model);
        assert!(e.to_string().contains("tip_m"), "{e}");
        let d = document("structure", &Answer { tip_m: -0.0 }).unwrap();
        let text = to_json(&d).unwrap();
        assert!(text.contains("\"tip_m\": 0.0"), "{text}");
        assert!(text.contains("\"checks\""));
        let bad = Error::invalid("--speed", 1000.0, "must be in (0, 340]");
        let doc = to_json(&ErrorDocument::new(Some("aero"), &bad)).unwrap();
        let v: serde_json::Value = serde_json::from_str(&doc).unwrap();
        assert_eq!(v["error"]["kind"], "input");
        assert_eq!(v["error"]["key"], "--speed");
        assert_eq!(v["command"], "aero");
    }
}
