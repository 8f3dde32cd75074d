//! The exact wing's convergence in the number of links: its steady tip amplitude at one
//! voltage and drive on a ladder of link counts M₁ < M₂ < … < M_n, the Richardson limit
//! M → ∞ of the two finest, and the discretisation error of the finest against that limit.
//!
//! The chain converges to the stepped Euler–Bernoulli beam as M⁻² (the tests of
//! [`chain`](super::chain) show it for the frequencies), so with r = M_n/M_{n−1}
//!
//!   a(∞) ≈ a(M_n) + (a(M_n) − a(M_{n−1}))/(r² − 1),
//!
//! which for r = 2 is a(M) + (a(M) − a(M/2))/3. A third rung gives the observed order
//! log((a(M₁) − a(M₂))/(a(M₂) − a(M₃)))/log r, which should be near 2 for the limit to be
//! trusted.
//!
//! # References
//! L. F. Richardson, "The deferred approach to the limit", Phil. Trans. R. Soc. A 226 (1927)
//! 299–361; P. J. Roache, Verification and Validation in Computational Science and
//! Engineering, Hermosa 1998, ch. 5 (the grid convergence index and the observed order).

use crate::error::{Error, Result};
use crate::numerics::math;
use crate::structure::exact::response::{ExactSettings, ExactWing};
use crate::structure::section::SectionModel;

/// The tip amplitude on a ladder of link counts and its Richardson limit.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkConvergence {
    /// (links M as built, tip first-harmonic amplitude (m)), ascending in M.
    pub by_links: Vec<(usize, f64)>,
    /// The Richardson limit of the two finest (m).
    pub richardson_m: f64,
    /// The cost of each rung, independent of the machine: the period maps integrated (plain
    /// periods and Newton's), in the order of `by_links`.
    pub periods: Vec<usize>,
}

impl LinkConvergence {
    /// |a(M_n)/a(∞) − 1| of the finest chain: the discretisation error of its answer.
    pub fn relative_error(&self) -> f64 {
        self.by_links
            .last()
            .map_or(f64::INFINITY, |&(_, a)| (a / self.richardson_m - 1.0).abs())
    }

    /// The observed order of the three finest rungs (None with fewer than three, or when a
    /// difference vanishes): log|(a₁ − a₂)/(a₂ − a₃)|/log(M₂/M₁), for a ladder of constant
    /// ratio (dimensionless; 2 expected).
    pub fn observed_order(&self) -> Option<f64> {
        let n = self.by_links.len();
        if n < 3 {
            return None;
        }
        let [(m1, a1), (m2, a2), (_, a3)] = [
            self.by_links[n - 3],
            self.by_links[n - 2],
            self.by_links[n - 1],
        ];
        let ratio = ((a1 - a2) / (a2 - a3)).abs();
        let order = math::ln(ratio) / math::ln(m2 as f64 / m1 as f64);
        order.is_finite().then_some(order)
    }
}

/// The steady tip amplitude from rest at `voltage_v` (V) and `drive_hz` (Hz) of the exact
/// wing of `sections` with damping ratio ζ = `damping_ratio` (of each chain's own mode 1) for
/// each link count of `ladder` (ascending, at least two), with `settings` otherwise; and the
/// Richardson limit of the two finest (order 2, see the module documentation).
///
/// Errors: a ladder that is not ascending or has fewer than two rungs (bad input); a steady
/// state that fails, with the link count as context.
pub fn link_convergence(
    sections: &SectionModel,
    damping_ratio: f64,
    settings: ExactSettings,
    ladder: &[usize],
    voltage_v: f64,
    drive_hz: f64,
) -> Result<LinkConvergence> {
    check_ladder(ladder)?;
    let rungs = ladder
        .iter()
        .map(|&links| {
            link_rung(
                sections,
                damping_ratio,
                settings,
                links,
                voltage_v,
                drive_hz,
            )
        })
        .collect::<Result<Vec<_>>>()?;
    LinkConvergence::from_rungs(&rungs)
}

/// A ladder of link counts must hold at least two, ascending (bad input otherwise).
fn check_ladder(links: &[usize]) -> Result<()> {
    if links.len() < 2 || links.windows(2).any(|w| w[1] <= w[0]) {
        return Err(Error::invalid(
            "link ladder",
            format!("{links:?}"),
            "must hold at least two ascending link counts",
        ));
    }
    Ok(())
}

/// One rung of [`link_convergence`]: the steady state from rest of the chain of about `links`
/// links: (links M as built, tip first-harmonic amplitude (m), period maps integrated). A
/// failed steady state is an error naming the link count.
pub fn link_rung(
    sections: &SectionModel,
    damping_ratio: f64,
    settings: ExactSettings,
    links: usize,
    voltage_v: f64,
    drive_hz: f64,
) -> Result<(usize, f64, usize)> {
    let wing = ExactWing::new(sections, damping_ratio, ExactSettings { links, ..settings })?;
    let r = wing
        .steady_state(voltage_v, drive_hz)
        .map_err(|e| e.context(format!("the exact wing with {links} links")))?;
    Ok((
        wing.chain.links(),
        r.tip_first_harmonic_m,
        r.attractor.total_periods(),
    ))
}

impl LinkConvergence {
    /// The convergence of rungs computed elsewhere (in parallel, say, or the finest taken
    /// from a steady state already at hand): (links M as built, tip first-harmonic amplitude
    /// (m), period maps integrated) for each, ascending in M, at least two; the Richardson
    /// limit of the two finest (order 2, see the module documentation).
    pub fn from_rungs(rungs: &[(usize, f64, usize)]) -> Result<Self> {
        check_ladder(&rungs.iter().map(|r| r.0).collect::<Vec<_>>())?;
        let by_links: Vec<(usize, f64)> = rungs.iter().map(|&(m, a, _)| (m, a)).collect();
        let n = by_links.len();
        let ((coarse_links, coarse), (fine_links, fine)) = (by_links[n - 2], by_links[n - 1]);
        let ratio = fine_links as f64 / coarse_links as f64;
        let richardson_m = fine + (fine - coarse) / (ratio * ratio - 1.0);
        Ok(Self {
            by_links,
            richardson_m,
            periods: rungs.iter().map(|r| r.2).collect(),
        })
    }
}
