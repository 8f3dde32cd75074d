//! One question, one function: a typed request in (where the inputs come from, which
//! configuration, how its damping is settled), a typed, serialisable result with its validity
//! out. The command line, the figure registry and the book's explorer call these and only
//! print or serialise what they return; the explorer's redraw ([`explore`]) asks the same
//! questions its printed command lines ask.
//!
//! | file | question |
//! |---|---|
//! | [`structure`] | the single-mode model and its steady response at each voltage |
//! | [`response`] | the multiple-scales frequency response over a range |
//! | [`aero`] | lift, thrust and payload at one operating point |
//! | [`map`] | the response over frequency × voltage, swept both ways |
//! | [`design`] | a redesign of the unimorph and wing for a target flapping angle |
//! | [`keys`] | every key a `--set` may change, with its unit, rule and value |
//! | [`document`] | the JSON document of every answer, and of every error |
//! | [`explore`] | one redraw of the book's explorer: the questions above for the page's inputs |

pub mod aero;
pub mod design;
pub mod document;
pub mod explore;
pub mod keys;
pub mod map;
pub mod response;
pub mod structure;
pub mod uvlm;

use std::path::PathBuf;

use serde::Serialize;

use piezowing_model::error::{Error, Result};
use piezowing_model::structure::options::AmplitudeSource;

use crate::inputs::case::{load_case, load_case_with, Case, DampingSpec};
use crate::inputs::flags;
use crate::inputs::overrides::Overrides;
use crate::inputs::source::{embedded, read_file, DataSource, SourceText};
use crate::inputs::targets::PaperTargets;
use crate::resolve::{
    resolve_keeping_damping, resolve_variant, resolve_with_damping, ResolvedVariant,
};

/// Where a question's inputs come from: a parameter file (else the one found at run time) and
/// what the run changes in it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Inputs {
    /// `--config`: the wing file; the other files come from its folder (or embedded).
    pub config: Option<PathBuf>,
    /// `--set` assignments and the flags that set a key of the file.
    pub overrides: Overrides,
}

/// How a configuration's damping ratio is settled.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Damping {
    /// As the file says: stated, or calibrated to the paper's target (re-fitted after a
    /// change of the wing).
    #[default]
    AsConfigured,
    /// The ratio the paper's own wing file settles for the configuration (`--keep-damping`;
    /// on the paper's file changed by `--set`, the unchanged file's), so a change shows its
    /// effect.
    KeepUnchanged,
    /// Given outright (`--damping-ratio`), checked by the rule of a stated ratio.
    Given(f64),
}

/// Which configuration answers, and how.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Configuration {
    /// A `[variants.NAME]` of the file (default `paper`).
    pub variant: Option<String>,
    pub damping: Damping,
    /// Where the steady amplitude comes from, for every configuration (default: the file's).
    pub amplitude_source: Option<AmplitudeSource>,
    /// A result whose checks fail is an error (`--strict`).
    pub strict: bool,
}

impl Configuration {
    /// The configuration's name.
    pub fn name(&self) -> &str {
        self.variant.as_deref().unwrap_or("paper")
    }
}

/// Where the numbers of an answer come from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Provenance {
    /// The parameter file as named to the user.
    pub file: String,
    /// Where the other parameter files came from.
    pub data: String,
    /// Values accepted outside their plausible range.
    pub warnings: Vec<String>,
    /// What the run did that the user should know (a re-fitted calibration).
    pub notes: Vec<String>,
}

/// A configuration settled: its model with its damping, what settling did, and the warnings of
/// values given outside their plausible range.
#[derive(Debug, Clone)]
pub struct Settled {
    pub variant: ResolvedVariant,
    pub notes: Vec<String>,
    pub warnings: Vec<String>,
}

/// A question's inputs, loaded and validated.
#[derive(Debug, Clone)]
pub struct Loaded {
    pub source: DataSource,
    /// The wing file's text, unchanged.
    pub text: SourceText,
    /// The wing file with the run's changes, validated.
    pub case: Case,
    pub overrides: Overrides,
    pub targets: PaperTargets,
}

/// Read and validate the inputs: `--config` or the wing file found at run time, with the run's
/// changes; the other files from the same folder (or embedded).
pub fn load(inputs: &Inputs) -> Result<Loaded> {
    let (source, text) = wing_source(inputs)?;
    let case = load_case_with(&text, &inputs.overrides)?;
    let targets = PaperTargets::load(&source.read("paper_targets.toml")?)?;
    Ok(Loaded {
        source,
        text,
        case,
        overrides: inputs.overrides.clone(),
        targets,
    })
}

/// Where the parameter files come from and the wing file's text: `--config`'s folder and
/// file, else the folder found at run time (or the embedded copies) and its `wing.toml`.
pub fn wing_source(inputs: &Inputs) -> Result<(DataSource, SourceText)> {
    Ok(match &inputs.config {
        Some(path) => {
            let dir = path
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .map(|d| d.to_path_buf())
                .unwrap_or_else(|| ".".into());
            (DataSource::folder(dir), read_file(path)?)
        }
        None => {
            let s = DataSource::discover()?;
            let t = s.read("wing.toml")?;
            (s, t)
        }
    })
}

impl Loaded {
    /// The provenance of an answer from these inputs and the configuration it settled.
    pub fn provenance(&self, settled: &Settled) -> Provenance {
        let mut warnings = self.case.warnings.clone();
        warnings.extend(settled.warnings.iter().cloned());
        Provenance {
            file: self.case.file.clone(),
            data: self.source.describe(),
            warnings,
            notes: settled.notes.clone(),
        }
    }

    /// The wing file's text with the run's changes applied: the file itself when there are
    /// none; else its own text with each changed value (and its `source`, now the user's)
    /// replaced, comments and layout kept ([`crate::inputs::edit`]), under a header line
    /// naming the changes.
    pub fn changed_text(&self) -> Result<String> {
        if self.overrides.is_empty() {
            return Ok(self.text.text.clone());
        }
        let body = crate::inputs::edit::edited_text(&self.text, &self.overrides)?;
        Ok(format!(
            "# Written by `piezowing params` from {} with {}.\n{body}",
            self.text.name,
            self.overrides.describe()
        ))
    }

    /// The structural configuration `name` with its damping settled as `configuration` asks,
    /// and the notes of what settling did (a calibration re-fitted after a change says from
    /// which ratio to which).
    pub fn resolve(&self, configuration: &Configuration, name: &str) -> Result<Settled> {
        let mut case = self.case.clone();
        if let Some(source) = configuration.amplitude_source {
            for v in case.variants.values_mut() {
                v.options.amplitude_source = source;
            }
        }
        match configuration.damping {
            Damping::Given(z) => {
                let (z, warnings) = flags::checked("--damping-ratio", z)?;
                Ok(Settled {
                    variant: resolve_with_damping(&case, name, z)?,
                    notes: vec![],
                    warnings,
                })
            }
            Damping::KeepUnchanged
                if !self.overrides.is_empty() || self.text.text != embedded("wing.toml")?.text =>
            {
                let base = self.unchanged(configuration)?;
                Ok(Settled {
                    variant: resolve_keeping_damping(&case, &base, name, &self.targets)?,
                    notes: vec![],
                    warnings: vec![],
                })
            }
            Damping::KeepUnchanged | Damping::AsConfigured => {
                let v = resolve_variant(&case, name, &self.targets)?;
                let notes = self.refit_note(configuration, &case, name, &v)?;
                Ok(Settled {
                    variant: v,
                    notes,
                    warnings: vec![],
                })
            }
        }
    }

    /// The reference of `--keep-damping`: the paper's own wing file (embedded), with the
    /// configuration's amplitude source. On the paper's file changed by `--set`, it is the
    /// unchanged file; on a wing file of the user's own, the paper's calibration.
    fn unchanged(&self, configuration: &Configuration) -> Result<Case> {
        let mut base = load_case(&embedded("wing.toml")?, &[])?;
        if let Some(source) = configuration.amplitude_source {
            for v in base.variants.values_mut() {
                v.options.amplitude_source = source;
            }
        }
        Ok(base)
    }

    /// After a change of the file, a calibrated damping is fitted again to the same target:
    /// the note says from which ratio to which, and how to keep the old one.
    fn refit_note(
        &self,
        configuration: &Configuration,
        case: &Case,
        name: &str,
        resolved: &ResolvedVariant,
    ) -> Result<Vec<String>> {
        let calibrated = matches!(case.variant(name)?.damping, DampingSpec::Calibrated { .. });
        if !calibrated || self.overrides.is_empty() {
            return Ok(vec![]);
        }
        let base = self.unchanged(configuration)?;
        let before = resolve_variant(&base, name, &self.targets)
            .map_err(|e| e.context(format!("the unchanged {}", base.file)))?
            .model
            .damping_ratio;
        let after = resolved.model.damping_ratio;
        if before == after {
            return Ok(vec![]);
        }
        Ok(vec![format!(
            "the calibration of `{name}` re-fitted the damping ratio to the paper's target after {}: {before:.5} (the paper's own file) -> {after:.5}; this masks the change's effect — keep {before:.5} with --keep-damping",
            self.overrides.describe()
        )])
    }
}

/// A result refused under `--strict` when its checks fail.
pub fn enforce(
    strict: bool,
    what: &str,
    validity: &piezowing_model::validity::Validity,
) -> Result<()> {
    if strict && !validity.ok {
        return Err(Error::ValidityFailed {
            what: what.to_string(),
            checks: validity.summary(),
        });
    }
    Ok(())
}

/// Under `--strict`, a study whose parts fail their checks is an error (exit 1), raised after
/// it is written and printed: how many of its parts (`what`: "map cells") fail, and which
/// checks. `parts` gives each part's failed checks (none: it holds).
pub fn enforce_parts<'a>(
    strict: bool,
    what: &str,
    parts: impl IntoIterator<Item = Vec<&'a str>>,
) -> Result<()> {
    if !strict {
        return Ok(());
    }
    let (mut total, mut failing, mut names) = (0usize, 0usize, Vec::<&str>::new());
    for failed in parts {
        total += 1;
        failing += usize::from(!failed.is_empty());
        for n in failed {
            if !names.contains(&n) {
                names.push(n);
            }
        }
    }
    if failing == 0 {
        return Ok(());
    }
    Err(Error::ValidityFailed {
        what: format!("{failing} of {total} {what} (--strict)"),
        checks: names.join(", "),
    })
}
