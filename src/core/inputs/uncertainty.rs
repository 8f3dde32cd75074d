//! The uncertain inputs of a sensitivity study (`uncertainty.toml`): each names the wing-file
//! key it perturbs, a bounded distribution and the source of its width, validated like the
//! other parameter files (a rule broken is [`Error::InvalidParameter`], exit 2): bounds in
//! order, positive spreads, a key the study can perturb, each key once, and a support inside
//! the key's hard range (no sample may be a negative thickness).

use serde::{Deserialize, Serialize};

use piezowing_model::error::{Error, Result};

use crate::distributions::Distribution;
use crate::inputs::case::{ActuationFile, CaseFile, DampingFile, VariantFile};
use crate::inputs::overrides::{parse_table, EXCERPT_CHARS};
use crate::inputs::quantity::{envelope, show, Checker, Quantity, Rule};
use crate::inputs::source::{excerpt, SourceText};

/// One uncertain input as written.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct InputFile {
    /// Short name (the `input` column of the results).
    pub name: String,
    /// The dotted key of the wing file it perturbs.
    pub key: String,
    pub unit: String,
    pub distribution: Distribution,
    /// Where the width comes from: a datasheet range, a paper, or `assumed: reason`.
    pub source: String,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct UncertaintyFile {
    title: String,
    inputs: Vec<InputFile>,
}

/// The validated uncertain inputs, in file order (the dimensions of the design).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Uncertainty {
    pub file: String,
    pub title: String,
    pub inputs: Vec<InputFile>,
    /// The file's text (part of a study's input digest).
    #[serde(skip)]
    pub text: String,
}

impl Uncertainty {
    /// The inputs that apply to configuration `variant`: a damping ratio only to its own
    /// configuration (`variants.NAME.damping.ratio`), every other input to all.
    pub fn for_variant(&self, variant: &str) -> Vec<&InputFile> {
        self.inputs
            .iter()
            .filter(|i| match variant_of(&i.key) {
                Some(v) => v == variant,
                None => true,
            })
            .collect()
    }
}

/// The configuration a `variants.NAME.…` key belongs to.
pub fn variant_of(key: &str) -> Option<&str> {
    key.strip_prefix("variants.")
        .and_then(|rest| rest.split('.').next())
}

/// The quantity at a dotted key of a case file that a study may perturb (a layer's modulus,
/// size or density, d31, the drive frequency, a stated damping ratio) with the rule that
/// validates it; `None` for any other key.
pub fn quantity_mut<'a>(
    raw: &'a mut CaseFile,
    key: &str,
) -> Option<(&'a mut Quantity, &'static Rule)> {
    let parts: Vec<&str> = key.split('.').collect();
    match parts.as_slice() {
        ["structure", "substrate", field] => {
            let l = &mut raw.structure.substrate;
            match *field {
                "youngs_modulus" => Some((&mut l.youngs_modulus, &envelope::YOUNGS_MODULUS)),
                "length" => Some((&mut l.length, &envelope::LENGTH)),
                "width" => Some((&mut l.width, &envelope::LENGTH)),
                "thickness" => Some((&mut l.thickness, &envelope::THICKNESS)),
                "density" => Some((&mut l.density, &envelope::DENSITY)),
                _ => None,
            }
        }
        ["structure", "piezo", "actuation", "d31"] => match &mut raw.structure.piezo.actuation {
            ActuationFile::D31 { d31 } => Some((d31, &envelope::D31)),
            ActuationFile::H31 { .. } => None,
        },
        ["structure", "piezo", field] => {
            let p = &mut raw.structure.piezo;
            match *field {
                "youngs_modulus" => Some((&mut p.youngs_modulus, &envelope::YOUNGS_MODULUS)),
                "start" => Some((&mut p.start, &envelope::START)),
                "length" => Some((&mut p.length, &envelope::LENGTH)),
                "width" => Some((&mut p.width, &envelope::LENGTH)),
                "thickness" => Some((&mut p.thickness, &envelope::THICKNESS)),
                "density" => Some((&mut p.density, &envelope::DENSITY)),
                _ => None,
            }
        }
        ["drive", "frequency"] => raw
            .drive
            .frequency
            .as_mut()
            .map(|f| (f, &envelope::FREQUENCY)),
        ["variants", name, "damping", "ratio"] => match raw.variants.get_mut(*name) {
            Some(VariantFile {
                damping: DampingFile::Fixed { ratio },
                ..
            }) => Some((ratio, &envelope::DAMPING_RATIO)),
            _ => None,
        },
        _ => None,
    }
}

/// The keys [`quantity_mut`] knows, for messages.
const PERTURBABLE: &str = "structure.substrate.{youngs_modulus,length,width,thickness,density}, \
    structure.piezo.{youngs_modulus,start,length,width,thickness,density}, \
    structure.piezo.actuation.d31, drive.frequency, variants.NAME.damping.ratio (a fixed damping)";

/// Load and validate an uncertainty file against the case file it perturbs.
pub fn load_uncertainty(source: &SourceText, case: &CaseFile) -> Result<Uncertainty> {
    let (text, _) = parse_table(source, &[])?;
    let raw: UncertaintyFile = toml::from_str(&text).map_err(|e| Error::Unreadable {
        file: source.name.clone(),
        message: excerpt(&e.to_string(), EXCERPT_CHARS),
    })?;
    let c = Checker::new(&source.name);
    if raw.inputs.is_empty() {
        return Err(c.fail("inputs", "[]", "at least one uncertain input is needed"));
    }
    let mut probe = case.clone();
    for (i, input) in raw.inputs.iter().enumerate() {
        let at = |field: &str| format!("inputs[{i}].{field}");
        if input.name.trim().is_empty() || raw.inputs[..i].iter().any(|o| o.name == input.name) {
            return Err(c.fail(
                &at("name"),
                format!("{:?}", input.name),
                "must be non-empty and unique",
            ));
        }
        if raw.inputs[..i].iter().any(|o| o.key == input.key) {
            return Err(c.fail(&at("key"), &input.key, "each key may be perturbed once"));
        }
        let Some((nominal, rule)) = quantity_mut(&mut probe, &input.key) else {
            return Err(c.fail(
                &at("key"),
                &input.key,
                format!("not a key this study can perturb in the wing file; one of {PERTURBABLE}"),
            ));
        };
        if input.unit != rule.unit {
            return Err(c.fail(
                &at("unit"),
                format!("{:?}", input.unit),
                format!(
                    "must be \"{}\" (the unit of {} in the wing file)",
                    rule.unit, input.key
                ),
            ));
        }
        if input.source.trim().is_empty() {
            return Err(c.fail(
                &at("source"),
                "\"\"",
                "every width needs a source (datasheet, paper, or `assumed: reason`)",
            ));
        }
        let nominal = nominal.value;
        distribution_rules(&c, &at("distribution"), &input.distribution)?;
        // The support against the key's hard range (d31: its magnitude, one sign throughout).
        let (lo, hi) = input.distribution.support();
        let signed = input.key.ends_with(".d31");
        for (bound, x) in [("min", lo), ("max", hi)] {
            let key = at(&format!("distribution.{bound}"));
            let v = if signed { x.abs() } else { x };
            c.value(&key, v, rule).map_err(|_| {
                c.fail(
                    &key,
                    show(x),
                    format!(
                        "the distribution reaches a value that {} may not take: {}{}",
                        input.key,
                        hard_text(rule),
                        if signed { " in magnitude" } else { "" }
                    ),
                )
            })?;
        }
        if signed && lo.signum() != hi.signum() {
            return Err(c.fail(
                &at("distribution"),
                format!("[{}, {}]", show(lo), show(hi)),
                "a piezoelectric coefficient keeps its sign: min and max must share it",
            ));
        }
        if !(lo..=hi).contains(&nominal) {
            c.warn(format!(
                "{}: {} = {} (the wing file's value) lies outside its distribution [{}, {}]",
                source.name,
                input.key,
                show(nominal),
                show(lo),
                show(hi)
            ));
        }
    }
    cross_key_rules(&c, &raw.inputs, case)?;
    Ok(Uncertainty {
        file: source.name.clone(),
        title: raw.title,
        inputs: raw.inputs,
        text: source.text.clone(),
    })
}

/// Each input at either end of its support, the others at their nominal values, must leave a
/// valid wing file (the rules between keys: a patch on its wing, within its length): a range
/// that breaks one is refused when the file is read, not found row by row in the study.
fn cross_key_rules(c: &Checker, inputs: &[InputFile], case: &CaseFile) -> Result<()> {
    for (i, input) in inputs.iter().enumerate() {
        let (lo, hi) = input.distribution.support();
        for (bound, x) in [("min", lo), ("max", hi)] {
            let mut probe = case.clone();
            if let Some((q, _)) = quantity_mut(&mut probe, &input.key) {
                q.value = x;
            }
            if let Err(e) = crate::inputs::case::validate_case("the wing file", &probe) {
                return Err(c.fail(
                    &format!("inputs[{i}].distribution.{bound}"),
                    show(x),
                    format!(
                        "with {} = {} (the others at the wing file's values) the wing breaks a rule: {}",
                        input.key,
                        show(x),
                        excerpt(&e.to_string(), EXCERPT_CHARS)
                    ),
                ));
            }
        }
    }
    Ok(())
}

fn hard_text(r: &Rule) -> String {
    format!(
        "{}{}, {}] {} ({})",
        if r.min_exclusive { "(" } else { "[" },
        show(r.min),
        show(r.max),
        r.unit,
        r.reason
    )
}

/// The rules of a distribution's own parameters: finite, bounds in order, a positive spread,
/// a log-normal on positive values.
fn distribution_rules(c: &Checker, key: &str, d: &Distribution) -> Result<()> {
    let (lo, hi) = d.support();
    let all_finite = match *d {
        Distribution::Uniform { min, max } => [min, max, 0.0].iter().all(|x| x.is_finite()),
        Distribution::Normal {
            mean,
            std,
            min,
            max,
        } => [mean, std, min, max].iter().all(|x| x.is_finite()),
        Distribution::LogNormal {
            median,
            sigma_ln,
            min,
            max,
        } => [median, sigma_ln, min, max].iter().all(|x| x.is_finite()),
    };
    if !all_finite {
        return Err(c.fail(key, format!("{d:?}"), "every parameter must be finite"));
    }
    if lo >= hi {
        return Err(c.fail(
            &format!("{key}.min/max"),
            format!("{}/{}", show(lo), show(hi)),
            "the bounds are inverted or equal: need min < max",
        ));
    }
    match *d {
        Distribution::Uniform { .. } => Ok(()),
        Distribution::Normal { mean, std, .. } => {
            if std <= 0.0 {
                return Err(c.fail(
                    &format!("{key}.std"),
                    show(std),
                    "a standard deviation must be > 0",
                ));
            }
            if !(lo..=hi).contains(&mean) {
                return Err(c.fail(&format!("{key}.mean"), show(mean), "must lie in [min, max]"));
            }
            Ok(())
        }
        Distribution::LogNormal {
            median, sigma_ln, ..
        } => {
            if sigma_ln <= 0.0 {
                return Err(c.fail(
                    &format!("{key}.sigma_ln"),
                    show(sigma_ln),
                    "a standard deviation (of ln x) must be > 0",
                ));
            }
            if lo <= 0.0 {
                return Err(c.fail(
                    &format!("{key}.min"),
                    show(lo),
                    "a log-normal lives on positive values: need min > 0",
                ));
            }
            if !(lo..=hi).contains(&median) {
                return Err(c.fail(
                    &format!("{key}.median"),
                    show(median),
                    "must lie in [min, max]",
                ));
            }
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests;
