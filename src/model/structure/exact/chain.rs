//! The discretisation of the inextensible cantilever: a chain of rigid links joined by
//! rotational springs (a Hencky bar chain), with exact planar kinematics.
//!
//! Link i (0-based, i = 0 at the root) runs from node sᵢ to sᵢ₊₁ along the undeformed span,
//! has length hᵢ, mass mᵢ = ∫m ds over it, its centroid at dᵢ = hᵢ/2 from its root-side node
//! and rotary inertia mᵢhᵢ²/12 about the centroid (a uniform bar: each link lies in one
//! uniform segment of the [`SectionModel`], so the patch ends are nodes). Its absolute angle
//! θᵢ is the rotation ψ of Eq. (1), exact: node j sits at (Σ_{i<j} hᵢ cos θᵢ, Σ_{i<j} hᵢ sin θᵢ).
//!
//! Joint J at node s_J (J = 0 is the clamp, θ₋₁ = 0) carries the bending of the cell between
//! the centroids of links J − 1 and J (from the root for J = 0). With the moment constant
//! across a short cell, κ = M/EI integrates to a relative rotation Δθ_J = M ∫ds/EI, so the
//! joint stiffness is the series stiffness k_J = 1/∫_cell ds/EI(s) of the configuration's
//! stepped EI — for a uniform interior cell EI/h, at the clamp 2EI/h₀. The piezo moment
//! (the b C_d/C_β P_e term of Eq. 8, M_p = Γ V) gives the covered part a free curvature
//! M_p/EI: the cell energy is ½ k_J (Δθ_J − Θ_J)² with Θ_J = ∫_{cell ∩ [l1, l2]} M_p/EI ds,
//! whose term linear in Δθ_J is the work M_p w_J Δθ_J with w_J = k_J ∫_{cell ∩ [l1, l2]}
//! ds/EI, the fraction of the cell's compliance inside the patch (1 inside, 0 outside, in
//! between for the cells that straddle l1 or l2). Summed,
//! Σ_J w_J Δθ_J is the chain's ψ(l2) − ψ(l1): equal and opposite couples at the patch ends,
//! as in the Galerkin reduction, and with the same sign.
//!
//! As the links shrink the chain converges to the Euler–Bernoulli beam of the
//! [`SectionModel`] without the rotary inertia J of the cross-section (assumption 2): the
//! links' own rotary inertia mᵢhᵢ²/12 is the distributed mass, and vanishes with h².
//!
//! # References
//! H. Hencky, "Über die angenäherte Lösung von Stabilitätsproblemen im Raum mittels der
//! elastischen Gelenkkette", Der Eisenbau 11 (1920) 437–452; C. M. Wang, H. Zhang, R. P.
//! Gao, W. H. Duan, N. Challamel, "Hencky bar-chain model for buckling and vibration of beams
//! with elastic end restraints", Int. J. Struct. Stab. Dyn. 15 (2015) 1540007.

use crate::error::{Error, Result};
use crate::numerics::linalg::generalized_symmetric_eigen;
use crate::numerics::math;
use crate::structure::section::SectionModel;

/// The link chain of one configuration (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct LinkChain {
    pub length_m: f64,
    /// s₀ = 0 … s_M = l along the undeformed span (m).
    pub nodes_m: Vec<f64>,
    pub link_length_m: Vec<f64>,
    pub link_mass_kg: Vec<f64>,
    /// About the link's centroid, mᵢhᵢ²/12 (kg·m²).
    pub link_rotary_inertia_kg_m2: Vec<f64>,
    /// Distance of the centroid from the link's root-side node, hᵢ/2 (m).
    pub centroid_offset_m: Vec<f64>,
    /// k_J of the joint at node J (J = 0: the clamp), N·m/rad.
    pub joint_stiffness_n_m_rad: Vec<f64>,
    /// w_J: the fraction of joint J's compliance inside the patch.
    pub piezo_joint_weight: Vec<f64>,
    /// Γ of the configuration (N·m/V).
    pub piezo_moment_per_volt: f64,
    /// Generalised piezo torque on each link angle per volt, Γ (w_k − w_{k+1}) (N·m/V).
    pub piezo_torque_per_volt: Vec<f64>,
    /// G_kk = m_k d_k² + I_k + h_k² Σ_{i>k} mᵢ (kg·m²).
    coupling_diagonal: Vec<f64>,
    /// u_l = m_l d_l + h_l Σ_{i>l} mᵢ (kg·m): G_kl = h_k u_l for k < l.
    coupling_tail: Vec<f64>,
}

/// The linear modes of the chain about the straight configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainModes {
    /// Natural frequencies ω (rad/s), ascending.
    pub omega_rad_s: Vec<f64>,
    /// Mode shapes in link angles, columns of a row-major M × M matrix, xᵀ G x = 1 (1/√(kg·m²)).
    pub shapes: Vec<f64>,
}

impl ChainModes {
    /// Mode n (0-based) as link angles.
    pub fn shape(&self, n: usize) -> Vec<f64> {
        let m = self.omega_rad_s.len();
        (0..m).map(|i| self.shapes[i * m + n]).collect()
    }
}

/// ∫ ds/EI over [a, b] ∩ [from, to] on the piecewise-uniform beam (1/(N·m)).
fn compliance(sections: &SectionModel, a: f64, b: f64, from: f64, to: f64) -> f64 {
    sections
        .segments
        .iter()
        .map(|g| {
            let lo = a.max(g.start_m).max(from);
            let hi = b.min(g.end_m).min(to);
            if hi > lo {
                (hi - lo) / g.properties.bending_stiffness_n_m2
            } else {
                0.0
            }
        })
        .sum()
}

impl LinkChain {
    /// The chain of about `links` links: each uniform segment of `sections` gets
    /// max(1, round(links · its length / l)) equal links (exactly `links` when the segment
    /// lengths are multiples of l/links, e.g. links divisible by 4 for the Table 2 wing).
    pub fn build(sections: &SectionModel, links: usize) -> Result<Self> {
        if links < sections.segments.len() {
            return Err(Error::invalid(
                "links",
                links,
                format!(
                    "must be at least the number of uniform segments ({})",
                    sections.segments.len()
                ),
            ));
        }
        let l = sections.length_m;
        let mut nodes = vec![0.0];
        let mut mass = Vec::new();
        for g in &sections.segments {
            let len = g.end_m - g.start_m;
            let count = ((links as f64 * len / l).round() as usize).max(1);
            for i in 1..=count {
                let end = if i == count {
                    g.end_m
                } else {
                    g.start_m + len * i as f64 / count as f64
                };
                let start = *nodes.last().unwrap_or(&0.0);
                nodes.push(end);
                mass.push(g.properties.mass_per_length_kg_m * (end - start));
            }
        }
        let m = mass.len();
        let h: Vec<f64> = nodes.windows(2).map(|w| w[1] - w[0]).collect();
        let d: Vec<f64> = h.iter().map(|x| 0.5 * x).collect();
        let rotary: Vec<f64> = mass
            .iter()
            .zip(&h)
            .map(|(mi, hi)| mi * hi * hi / 12.0)
            .collect();
        // Joint cells: [centroid of link J − 1 (or the clamp), centroid of link J].
        let mut stiffness = Vec::with_capacity(m);
        let mut weight = Vec::with_capacity(m);
        for j in 0..m {
            let a = if j == 0 { 0.0 } else { nodes[j - 1] + d[j - 1] };
            let b = nodes[j] + d[j];
            let total = compliance(sections, a, b, f64::NEG_INFINITY, f64::INFINITY);
            let patch = compliance(sections, a, b, sections.patch_start_m, sections.patch_end_m);
            stiffness.push(1.0 / total);
            weight.push(patch / total);
        }
        let gamma = sections.piezo_moment_per_volt;
        let torque = (0..m)
            .map(|k| gamma * (weight[k] - weight.get(k + 1).copied().unwrap_or(0.0)))
            .collect();
        // Tail masses Σ_{i>k} mᵢ.
        let mut tail = vec![0.0; m];
        for k in (0..m.saturating_sub(1)).rev() {
            tail[k] = tail[k + 1] + mass[k + 1];
        }
        let diagonal = (0..m)
            .map(|k| mass[k] * d[k] * d[k] + rotary[k] + h[k] * h[k] * tail[k])
            .collect();
        let coupling_tail = (0..m).map(|k| mass[k] * d[k] + h[k] * tail[k]).collect();
        let chain = Self {
            length_m: l,
            nodes_m: nodes,
            link_length_m: h,
            link_mass_kg: mass,
            link_rotary_inertia_kg_m2: rotary,
            centroid_offset_m: d,
            joint_stiffness_n_m_rad: stiffness,
            piezo_joint_weight: weight,
            piezo_moment_per_volt: gamma,
            piezo_torque_per_volt: torque,
            coupling_diagonal: diagonal,
            coupling_tail,
        };
        if chain
            .joint_stiffness_n_m_rad
            .iter()
            .any(|k| !(k.is_finite() && *k > 0.0))
        {
            return Err(Error::invalid(
                "bending stiffness",
                "non-positive",
                "every segment's E I must be finite and > 0",
            ));
        }
        Ok(chain)
    }

    /// The number of links M.
    pub fn links(&self) -> usize {
        self.link_length_m.len()
    }

    /// G_kl (kg·m²): the mass matrix of the straight chain; the mass matrix at θ is
    /// G_kl cos(θ_k − θ_l).
    pub fn coupling(&self, k: usize, l: usize) -> f64 {
        match k.cmp(&l) {
            std::cmp::Ordering::Equal => self.coupling_diagonal[k],
            std::cmp::Ordering::Less => self.link_length_m[k] * self.coupling_tail[l],
            std::cmp::Ordering::Greater => self.link_length_m[l] * self.coupling_tail[k],
        }
    }

    // ANCHOR: chain_mass
    /// out_k = α_k (G (c∘x))_k + β_k (G (s∘x))_k in O(M) with the semi-separable structure
    /// G_kl = h_k u_l (k < l); c, s = cos θ, sin θ. With (α, β) = (c, s) this is the mass
    /// matrix at θ times x, Σ_l G_kl cos(θ_k − θ_l) x_l; with (α, β) = (s, −c) it is
    /// Σ_l G_kl sin(θ_k − θ_l) x_l (the velocity-squared terms with x = θ̇²).
    pub fn rotated_coupling_times(
        &self,
        trig: &[(f64, f64)],
        x: &[f64],
        sine_form: bool,
        out: &mut [f64],
    ) {
        self.rotated_coupling_times_of(trig, [x], [sine_form], [out]);
    }

    /// [`Self::rotated_coupling_times`] of several vectors at once (each with its form), in
    /// one pass over the chain: the residual's mass and velocity-squared terms share the
    /// sweeps. Every output gets the operations of its own call, in the same order.
    #[inline(always)]
    pub fn rotated_coupling_times_of<const K: usize>(
        &self,
        trig: &[(f64, f64)],
        x: [&[f64]; K],
        sine_form: [bool; K],
        out: [&mut [f64]; K],
    ) {
        let m = self.links();
        let h = &self.link_length_m;
        let u = &self.coupling_tail;
        let weights = |j: usize, (s, c): (f64, f64)| {
            if sine_form[j] {
                (s, -c)
            } else {
                (c, s)
            }
        };
        // Σ_{l>k} u_l (c_l x_l, s_l x_l), from the tip.
        let mut above = [(0.0, 0.0); K];
        for k in (0..m).rev() {
            let (s, c) = trig[k];
            for j in 0..K {
                let (alpha, beta) = weights(j, trig[k]);
                let (above_c, above_s) = &mut above[j];
                out[j][k] = h[k] * (alpha * *above_c + beta * *above_s);
                *above_c += u[k] * c * x[j][k];
                *above_s += u[k] * s * x[j][k];
            }
        }
        // Σ_{l<k} h_l (c_l x_l, s_l x_l) and the diagonal, from the root.
        let mut below = [(0.0, 0.0); K];
        for k in 0..m {
            let (s, c) = trig[k];
            for j in 0..K {
                let (alpha, beta) = weights(j, trig[k]);
                let (below_c, below_s) = &mut below[j];
                out[j][k] += u[k] * (alpha * *below_c + beta * *below_s)
                    + self.coupling_diagonal[k] * (alpha * c + beta * s) * x[j][k];
                *below_c += h[k] * c * x[j][k];
                *below_s += h[k] * s * x[j][k];
            }
        }
    }
    // ANCHOR_END: chain_mass

    /// out = K x: the joint springs, (Kx)_k = k_k (x_k − x_{k−1}) − k_{k+1} (x_{k+1} − x_k),
    /// x₋₁ = 0 (the clamp), no spring beyond the tip link.
    pub fn stiffness_times(&self, x: &[f64], out: &mut [f64]) {
        // Each spring's moment k_J (x_J − x_{J−1}) once, on both links it joins.
        let mut below = 0.0;
        for (i, (&k, &xi)) in self.joint_stiffness_n_m_rad.iter().zip(x).enumerate() {
            let moment = k * (xi - below);
            below = xi;
            if i > 0 {
                out[i - 1] -= moment;
            }
            out[i] = moment;
        }
    }

    /// K as a dense row-major M × M matrix (N·m/rad).
    pub fn stiffness_matrix(&self) -> Vec<f64> {
        let m = self.links();
        let k = &self.joint_stiffness_n_m_rad;
        let mut out = vec![0.0; m * m];
        for i in 0..m {
            out[i * m + i] = k[i] + k.get(i + 1).copied().unwrap_or(0.0);
            if i + 1 < m {
                out[i * m + i + 1] = -k[i + 1];
                out[(i + 1) * m + i] = -k[i + 1];
            }
        }
        out
    }

    /// G as a dense row-major M × M matrix (kg·m²).
    pub fn coupling_matrix(&self) -> Vec<f64> {
        let m = self.links();
        let mut out = vec![0.0; m * m];
        for k in 0..m {
            for l in 0..m {
                out[k * m + l] = self.coupling(k, l);
            }
        }
        out
    }

    /// The tip position (x, y) in the inertial frame (m): Σ hᵢ (cos θᵢ, sin θᵢ).
    pub fn tip_position(&self, theta: &[f64]) -> (f64, f64) {
        self.link_length_m
            .iter()
            .zip(theta)
            .fold((0.0, 0.0), |(x, y), (h, t)| {
                let (sin, cos) = math::sin_cos(*t);
                (x + h * cos, y + h * sin)
            })
    }

    /// Linear modes about θ = 0: K x = ω² G x.
    pub fn linear_modes(&self) -> Result<ChainModes> {
        let m = self.links();
        let (lambda, shapes) =
            generalized_symmetric_eigen(&self.stiffness_matrix(), &self.coupling_matrix(), m)?;
        Ok(ChainModes {
            omega_rad_s: lambda.iter().map(|l| l.sqrt()).collect(),
            shapes,
        })
    }

    /// Kinetic energy ½ θ̇ᵀ M(θ) θ̇ (J) of the links' translation and rotation.
    pub fn kinetic_energy(&self, theta: &[f64], rate: &[f64]) -> f64 {
        let trig: Vec<(f64, f64)> = theta.iter().map(|&t| math::sin_cos(t)).collect();
        let mut mx = vec![0.0; self.links()];
        self.rotated_coupling_times(&trig, rate, false, &mut mx);
        0.5 * rate.iter().zip(&mx).map(|(a, b)| a * b).sum::<f64>()
    }

    /// Elastic energy ½ θᵀ K θ (J).
    pub fn elastic_energy(&self, theta: &[f64]) -> f64 {
        let mut kx = vec![0.0; self.links()];
        self.stiffness_times(theta, &mut kx);
        0.5 * theta.iter().zip(&kx).map(|(a, b)| a * b).sum::<f64>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::fixtures::{table2_wing, CONSISTENT};
    use crate::structure::section::section_model;

    #[test]
    fn chain_carries_the_beam_mass_and_the_patch_ends_are_nodes() {
        let sections = section_model(&table2_wing(), CONSISTENT.stiffness, CONSISTENT.moment_arm);
        let chain = LinkChain::build(&sections, 24).unwrap();
        assert_eq!(chain.links(), 24);
        let total: f64 = chain.link_mass_kg.iter().sum();
        let beam: f64 = sections
            .segments
            .iter()
            .map(|g| g.properties.mass_per_length_kg_m * (g.end_m - g.start_m))
            .sum();
        assert!((total / beam - 1.0).abs() < 1e-14);
        assert!(chain
            .nodes_m
            .iter()
            .any(|s| (s - sections.patch_end_m).abs() < 1e-15));
        // Root cell inside the patch, cells beyond it outside; one straddling cell at l2.
        assert_eq!(chain.piezo_joint_weight[0], 1.0);
        assert_eq!(*chain.piezo_joint_weight.last().unwrap(), 0.0);
        let partial = chain
            .piezo_joint_weight
            .iter()
            .filter(|w| **w > 0.0 && **w < 1.0)
            .count();
        assert_eq!(partial, 1);
    }

    #[test]
    fn fast_products_equal_the_dense_matrices() {
        let sections = section_model(&table2_wing(), CONSISTENT.stiffness, CONSISTENT.moment_arm);
        let chain = LinkChain::build(&sections, 12).unwrap();
        let m = chain.links();
        let theta: Vec<f64> = (0..m).map(|i| 0.1 * i as f64 - 0.3).collect();
        let x: Vec<f64> = (0..m).map(|i| (i as f64 * 0.7).sin()).collect();
        let trig: Vec<(f64, f64)> = theta.iter().map(|t| t.sin_cos()).collect();
        let (mut fast_cos, mut fast_sin) = (vec![0.0; m], vec![0.0; m]);
        chain.rotated_coupling_times(&trig, &x, false, &mut fast_cos);
        chain.rotated_coupling_times(&trig, &x, true, &mut fast_sin);
        let g = chain.coupling_matrix();
        for k in 0..m {
            let (mut c, mut s) = (0.0, 0.0);
            for l in 0..m {
                c += g[k * m + l] * (theta[k] - theta[l]).cos() * x[l];
                s += g[k * m + l] * (theta[k] - theta[l]).sin() * x[l];
            }
            assert!((fast_cos[k] - c).abs() < 1e-13 * c.abs().max(1e-12), "{k}");
            assert!((fast_sin[k] - s).abs() < 1e-12 * c.abs().max(1e-12), "{k}");
        }
        let k_dense = chain.stiffness_matrix();
        let mut kx = vec![0.0; m];
        chain.stiffness_times(&x, &mut kx);
        for i in 0..m {
            let d: f64 = (0..m).map(|j| k_dense[i * m + j] * x[j]).sum();
            assert!((kx[i] - d).abs() < 1e-12 * d.abs().max(1e-6));
        }
    }
}
