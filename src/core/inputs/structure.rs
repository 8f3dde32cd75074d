//! The `[structure]` table of a case file: the substrate and the piezoelectric patch of
//! Tables 1–2, each quantity with its unit and source, validated into the model's [`Beam`].

use serde::{Deserialize, Serialize};

use piezowing_model::error::Result;
use piezowing_model::structure::beam::{Actuation, Beam, Layer, Piezo};

use crate::inputs::quantity::{envelope, Checker, Quantity, Rule};

/// One elastic layer (the substrate wing or beam).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LayerFile {
    pub youngs_modulus: Quantity,
    pub length: Quantity,
    pub width: Quantity,
    pub thickness: Quantity,
    pub density: Quantity,
    pub poissons_ratio: Quantity,
    #[serde(default)]
    pub quoted_mass: Option<Quantity>,
}

/// How the piezoelectric layer's actuation strength is given.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ActuationFile {
    /// Strain coefficient d31 (m/V): PZT-5H in Table 2.
    D31 { d31: Quantity },
    /// Coupling coefficient h31 (V/m, "500 MV/m" in Table 1) with the clamped permittivity
    /// (F/m) that turns it into the stress coefficient e31 = h31 · ε33.
    H31 {
        h31: Quantity,
        permittivity: Quantity,
    },
}

/// The piezoelectric patch: a layer plus where it starts and how it actuates.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PiezoFile {
    pub youngs_modulus: Quantity,
    /// l1 of Eq. (4): where the patch starts, measured from the clamped root.
    pub start: Quantity,
    pub length: Quantity,
    pub width: Quantity,
    pub thickness: Quantity,
    pub density: Quantity,
    pub poissons_ratio: Quantity,
    #[serde(default)]
    pub quoted_mass: Option<Quantity>,
    pub actuation: ActuationFile,
    /// The layer's coercive field (V/m): the drive field V/t_p is checked against it.
    #[serde(default)]
    pub coercive_field: Option<Quantity>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct StructureFile {
    pub substrate: LayerFile,
    pub piezo: PiezoFile,
    /// Recorded from Table 1 but not modelled (the paper gives no tip-mass length or mass).
    #[serde(default)]
    pub tip_mass_width: Option<Quantity>,
}

/// The quantities of one layer, checked against the envelope.
fn layer(c: &Checker, prefix: &str, q: [&Quantity; 6], mass: Option<&Quantity>) -> Result<Layer> {
    let [e, l, b, t, rho, nu] = q;
    c.quantity(&format!("{prefix}.poissons_ratio"), nu, &envelope::POISSON)?;
    if let Some(m) = mass {
        c.quantity(&format!("{prefix}.quoted_mass"), m, &envelope::MASS)?;
    }
    Ok(Layer {
        youngs_modulus_pa: c.quantity(
            &format!("{prefix}.youngs_modulus"),
            e,
            &envelope::YOUNGS_MODULUS,
        )?,
        length_m: c.quantity(&format!("{prefix}.length"), l, &envelope::LENGTH)?,
        width_m: c.quantity(&format!("{prefix}.width"), b, &envelope::LENGTH)?,
        thickness_m: c.quantity(&format!("{prefix}.thickness"), t, &envelope::THICKNESS)?,
        density_kg_m3: c.quantity(&format!("{prefix}.density"), rho, &envelope::DENSITY)?,
    })
}

/// The `[structure]` table validated: both layers within the envelope, the patch within the
/// substrate, its actuation and its coercive field.
pub fn validate_structure(c: &Checker, s: &StructureFile) -> Result<Beam> {
    let b = &s.substrate;
    let substrate = layer(
        c,
        "structure.substrate",
        [
            &b.youngs_modulus,
            &b.length,
            &b.width,
            &b.thickness,
            &b.density,
            &b.poissons_ratio,
        ],
        b.quoted_mass.as_ref(),
    )?;
    let p = &s.piezo;
    let piezo_layer = layer(
        c,
        "structure.piezo",
        [
            &p.youngs_modulus,
            &p.length,
            &p.width,
            &p.thickness,
            &p.density,
            &p.poissons_ratio,
        ],
        p.quoted_mass.as_ref(),
    )?;
    let start = c.quantity("structure.piezo.start", &p.start, &envelope::START)?;
    if start + piezo_layer.length_m > substrate.length_m * (1.0 + 1e-12) {
        return Err(c.fail(
            "structure.piezo.length",
            piezo_layer.length_m,
            format!(
                "must be in (0, structure.substrate.length - structure.piezo.start] = (0, {} m]",
                substrate.length_m - start
            ),
        ));
    }
    if piezo_layer.width_m > substrate.width_m * (1.0 + 1e-12) {
        return Err(c.fail(
            "structure.piezo.width",
            piezo_layer.width_m,
            format!(
                "must be in (0, structure.substrate.width] = (0, {} m]",
                substrate.width_m
            ),
        ));
    }
    let actuation = validate_actuation(c, &p.actuation)?;
    let coercive_field_v_m = match &p.coercive_field {
        Some(q) => Some(c.quantity(
            "structure.piezo.coercive_field",
            q,
            &envelope::COERCIVE_FIELD,
        )?),
        None => None,
    };
    if let Some(w) = &s.tip_mass_width {
        c.quantity("structure.tip_mass_width", w, &envelope::LENGTH)?;
    }
    Ok(Beam {
        substrate,
        piezo: Piezo {
            layer: piezo_layer,
            start_m: start,
            actuation,
            coercive_field_v_m,
        },
    })
}

/// The patch's actuation: d31, or h31 with the clamped permittivity.
fn validate_actuation(c: &Checker, actuation: &ActuationFile) -> Result<Actuation> {
    Ok(match actuation {
        ActuationFile::D31 { d31 } => {
            signed_coefficient(
                c,
                "structure.piezo.actuation.d31",
                "d31",
                d31,
                &envelope::D31,
            )?;
            Actuation::D31 { d31_m_v: d31.value }
        }
        ActuationFile::H31 { h31, permittivity } => {
            signed_coefficient(
                c,
                "structure.piezo.actuation.h31",
                "h31",
                h31,
                &envelope::H31,
            )?;
            Actuation::H31 {
                h31_v_m: h31.value,
                permittivity_f_m: c.quantity(
                    "structure.piezo.actuation.permittivity",
                    permittivity,
                    &envelope::PERMITTIVITY,
                )?,
            }
        }
    })
}

/// The quoted masses (kg) of the substrate and the patch, where the file gives them. A quoted
/// mass is the paper's (Table 2) and equals density × volume of its layer. A layer the run
/// changes (a `--set` of its size or density, the quoted mass itself left alone) weighs what
/// it is: its quoted mass follows it as density × volume, and the run says so. A quoted mass
/// the file itself gives apart from its layer is the file's statement: it stays, with a
/// warning.
pub fn quoted_masses(c: &Checker, s: &StructureFile, beam: &Beam) -> (Option<f64>, Option<f64>) {
    let quoted = |prefix: &str, q: Option<&Quantity>, layer_kg: f64| {
        let q = q?;
        let key = format!("{prefix}.quoted_mass");
        let layer_changed = ["length", "width", "thickness", "density"]
            .iter()
            .any(|k| c.changed(&format!("{prefix}.{k}")));
        if (q.value - layer_kg).abs() <= QUOTED_MASS_TOLERANCE * layer_kg {
            return Some(q.value);
        }
        if layer_changed && !c.changed(&key) {
            c.warn(format!(
                "{key} = {:.4e} kg follows the changed layer: its density × volume = \
                 {layer_kg:.4e} kg is the mass in the weight and the payload",
                q.value
            ));
            return Some(layer_kg);
        }
        c.warn(format!(
            "{key} = {:.4e} kg is not the layer's density × volume = {layer_kg:.4e} kg: the \
             payload (Fig. 15) uses the quoted mass; change or remove it with the layer",
            q.value
        ));
        Some(q.value)
    };
    (
        quoted(
            "structure.substrate",
            s.substrate.quoted_mass.as_ref(),
            beam.substrate.mass_kg(),
        ),
        quoted(
            "structure.piezo",
            s.piezo.quoted_mass.as_ref(),
            beam.piezo.layer.mass_kg(),
        ),
    )
}

/// Relative difference beyond which a quoted mass and density × volume disagree.
const QUOTED_MASS_TOLERANCE: f64 = 1e-6;

/// A piezoelectric coefficient of either sign: its unit, and its magnitude against `rule`.
fn signed_coefficient(
    c: &Checker,
    key: &str,
    symbol: &str,
    q: &Quantity,
    rule: &Rule,
) -> Result<()> {
    c.unit(key, q, rule.unit)?;
    c.value(key, q.value.abs(), rule)
        .map_err(|_| c.fail(key, q.value, format!("|{symbol}| {}", rule_text(rule))))?;
    Ok(())
}

fn rule_text(r: &Rule) -> String {
    format!(
        "must be in ({}, {}] {} ({})",
        r.min, r.max, r.unit, r.reason
    )
}
