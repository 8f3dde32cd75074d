//! Saltelli's sampling design over a scrambled Sobol sequence, laid out as SALib's
//! `saltelli.sample(..., calc_second_order=False)` lays it out: for each base point i the
//! rows A_i, A_B^(1)_i, …, A_B^(D)_i, B_i, so N (D + 2) rows in all. Row r is computed from r
//! alone (no state), so a shard of rows is computed the same way as the whole design.

use serde::Serialize;

use piezowing_model::error::{Error, Result};

/// Largest number of base points: the scrambled sequence of `sobol_burley` supports 2¹⁶.
pub const MAX_BASE_SAMPLES: usize = 1 << 16;

/// The design: N base points in D dimensions from the Owen-scrambled Sobol sequence of seed
/// `seed` (dimensions 0..D give matrix A, D..2D matrix B).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Design {
    pub base_samples: usize,
    pub dimensions: usize,
    pub seed: u32,
}

impl Design {
    /// A design; N must be a power of two (the balance of the Sobol net) in [2, 2¹⁶] and 2D
    /// at most the sequence's 256 dimensions.
    pub fn new(base_samples: usize, dimensions: usize, seed: u32) -> Result<Self> {
        if !(base_samples.is_power_of_two() && (2..=MAX_BASE_SAMPLES).contains(&base_samples)) {
            return Err(Error::invalid(
                "base samples N",
                base_samples,
                format!(
                    "must be a power of two in [2, {MAX_BASE_SAMPLES}] (a Sobol net is balanced \
                     at powers of two; the scrambled sequence holds 2^16 points)"
                ),
            ));
        }
        let max_d = sobol_burley::NUM_DIMENSIONS as usize / 2;
        if !(1..=max_d).contains(&dimensions) {
            return Err(Error::invalid(
                "uncertain inputs D",
                dimensions,
                format!("must be in [1, {max_d}] (A and B take 2D dimensions of the sequence)"),
            ));
        }
        Ok(Self {
            base_samples,
            dimensions,
            seed,
        })
    }

    /// Rows per base point, D + 2.
    pub fn block(&self) -> usize {
        self.dimensions + 2
    }

    /// All rows, N (D + 2).
    pub fn rows(&self) -> usize {
        self.base_samples * self.block()
    }

    fn sobol(&self, i: usize, dim: usize) -> f64 {
        f64::from(sobol_burley::sample(i as u32, dim as u32, self.seed))
    }

    // ANCHOR: saltelli_row
    /// Row r in the unit hypercube: with i = r div (D+2) and k = r mod (D+2), A_i for k = 0,
    /// A_i with its column k taken from B_i for 1 ≤ k ≤ D (the matrix A_B^(k) of Saltelli
    /// et al. 2010, Sect. 3), B_i for k = D + 1.
    ///
    /// # References
    /// Saltelli, A., Annoni, P., Azzini, I., Campolongo, F., Ratto, M., Tarantola, S. (2010).
    /// Variance based sensitivity analysis of model output. Computer Physics Communications
    /// 181, 259–270.
    pub fn unit_row(&self, r: usize) -> Vec<f64> {
        let (i, k) = (r / self.block(), r % self.block());
        let d = self.dimensions;
        (0..d)
            .map(|j| {
                let from_b = k == d + 1 || k == j + 1;
                self.sobol(i, if from_b { d + j } else { j })
            })
            .collect()
    }
    // ANCHOR_END: saltelli_row
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_follow_salibs_layout_and_are_reproducible() {
        let d = Design::new(8, 3, 7).unwrap();
        assert_eq!(d.rows(), 40);
        let (a, b) = (d.unit_row(5 * 5), d.unit_row(5 * 5 + 4));
        for k in 1..=3 {
            let ab = d.unit_row(5 * 5 + k);
            for j in 0..3 {
                assert_eq!(ab[j], if j + 1 == k { b[j] } else { a[j] });
            }
        }
        assert_eq!(d.unit_row(17), Design::new(8, 3, 7).unwrap().unit_row(17));
        assert_ne!(d.unit_row(0), Design::new(8, 3, 8).unwrap().unit_row(0));
        // A net: each dimension's N points fall one per interval of width 1/N.
        for j in 0..6 {
            let mut cells: Vec<usize> = (0..8)
                .map(|i| (d.sobol(i, j) * 8.0).floor() as usize)
                .collect();
            cells.sort();
            assert_eq!(cells, (0..8).collect::<Vec<_>>());
        }
        assert!(Design::new(6, 3, 0).is_err());
        assert!(Design::new(8, 0, 0).is_err());
        assert!(Design::new(8, 129, 0).is_err());
        assert!(Design::new(1 << 17, 3, 0).is_err());
    }
}
