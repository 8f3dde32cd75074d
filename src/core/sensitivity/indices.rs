//! First-order and total Sobol indices from the outputs of a [`Design`](super::saltelli::Design),
//! with bootstrap confidence intervals, computed as SALib's `sobol.analyze(...,
//! calc_second_order=False)` computes them: S1 by Saltelli et al. (2010), ST by Jansen (1999),
//! the variance that of A and B together, and the interval 1.96 σ of the bootstrap.

use rand_pcg::rand_core::Rng;
use rand_pcg::Pcg64;
use serde::Serialize;

use crate::distributions::inverse_normal_cdf;

/// Bootstrap resamples of SALib's default.
pub const BOOTSTRAP_RESAMPLES: usize = 100;

/// Confidence level of the intervals (SALib's default), two-sided.
pub const CONFIDENCE_LEVEL: f64 = 0.95;

/// The first-order and total index of one input, with the half-widths of their intervals.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct InputIndices {
    pub s1: f64,
    pub s1_conf: f64,
    pub st: f64,
    pub st_conf: f64,
}

/// The outputs of one base point: f(A_i), f(A_B^(j)_i) for each j, f(B_i).
#[derive(Debug, Clone, PartialEq)]
pub struct Block {
    pub a: f64,
    pub ab: Vec<f64>,
    pub b: f64,
}

/// Split the N (D + 2) outputs of a design, in its row order, into base points.
pub fn blocks(y: &[f64], dimensions: usize) -> Vec<Block> {
    y.chunks_exact(dimensions + 2)
        .map(|c| Block {
            a: c[0],
            ab: c[1..=dimensions].to_vec(),
            b: c[dimensions + 1],
        })
        .collect()
}

/// Population variance of f(A) and f(B) together (SALib: `np.var(np.r_[A, B])`).
fn variance(blocks: &[Block], pick: &[usize]) -> f64 {
    let n = 2.0 * pick.len() as f64;
    let mean = pick.iter().map(|&i| blocks[i].a + blocks[i].b).sum::<f64>() / n;
    pick.iter()
        .map(|&i| (blocks[i].a - mean).powi(2) + (blocks[i].b - mean).powi(2))
        .sum::<f64>()
        / n
}

/// The outputs less their mean over the whole design, as SALib centres them before it
/// estimates (`Y = (Y - Y.mean()) / Y.std()`; the scaling cancels in every ratio). The first-order
/// estimator multiplies f(B) by a difference: with an uncentred output of small spread about a
/// large mean (the lift's 0.59 ± 0.005 g), its bootstrap interval is wider than the index itself.
fn centred(blocks: &[Block]) -> Vec<Block> {
    let (sum, count) = blocks.iter().fold((0.0, 0usize), |(s, c), b| {
        (s + b.a + b.b + b.ab.iter().sum::<f64>(), c + 2 + b.ab.len())
    });
    let mean = sum / count.max(1) as f64;
    blocks
        .iter()
        .map(|b| Block {
            a: b.a - mean,
            ab: b.ab.iter().map(|x| x - mean).collect(),
            b: b.b - mean,
        })
        .collect()
}

// ANCHOR: estimators
/// S1_j = (1/N) Σ f(B)(f(A_B^(j)) − f(A)) / V(Y): Saltelli et al. (2010), Table 2 (b).
///
/// # References
/// Saltelli, A. et al. (2010). Variance based sensitivity analysis of model output. Computer
/// Physics Communications 181, 259–270.
fn first_order(blocks: &[Block], pick: &[usize], j: usize, var: f64) -> f64 {
    pick.iter()
        .map(|&i| blocks[i].b * (blocks[i].ab[j] - blocks[i].a))
        .sum::<f64>()
        / pick.len() as f64
        / var
}

/// ST_j = (1/2N) Σ (f(A) − f(A_B^(j)))² / V(Y): Jansen (1999), Saltelli et al. (2010), Table 2 (f).
///
/// # References
/// Jansen, M. J. W. (1999). Analysis of variance designs for model output. Computer Physics
/// Communications 117, 35–43.
fn total_order(blocks: &[Block], pick: &[usize], j: usize, var: f64) -> f64 {
    pick.iter()
        .map(|&i| (blocks[i].a - blocks[i].ab[j]).powi(2))
        .sum::<f64>()
        / (2.0 * pick.len() as f64)
        / var
}
// ANCHOR_END: estimators

/// A uniform integer in [0, n) from the generator, without bias (Lemire's multiply-and-reject).
fn below(rng: &mut Pcg64, n: usize) -> usize {
    let n = n as u64;
    let threshold = n.wrapping_neg() % n;
    loop {
        let m = u128::from(rng.next_u64()) * u128::from(n);
        if (m as u64) >= threshold {
            return (m >> 64) as usize;
        }
    }
}

/// The indices of every input with their bootstrap intervals: `resamples` resamples of the
/// base points with replacement (a PCG-64 stream of `seed`), the half-width z σ with z =
/// Φ⁻¹(0.975) = 1.95996 and σ the resamples' standard deviation (ddof 1), as SALib does. An
/// output with no variance has no indices (`None`).
pub fn sobol_indices(blocks: &[Block], resamples: usize, seed: u64) -> Option<Vec<InputIndices>> {
    let blocks = &centred(blocks);
    let n = blocks.len();
    let d = blocks.first()?.ab.len();
    let all: Vec<usize> = (0..n).collect();
    let var = variance(blocks, &all);
    if !(var.is_finite() && var > 0.0) {
        return None;
    }
    let mut rng = Pcg64::new(
        0xcafe_f00d_d15e_a5e5_u128 ^ u128::from(seed),
        0x0a02_bdbf_7bb3_c0a7_ac28_fa16_a64a_bf96,
    );
    let mut boot_s1 = vec![Vec::with_capacity(resamples); d];
    let mut boot_st = vec![Vec::with_capacity(resamples); d];
    let mut pick = vec![0; n];
    for _ in 0..resamples {
        for p in pick.iter_mut() {
            *p = below(&mut rng, n);
        }
        let v = variance(blocks, &pick);
        for j in 0..d {
            boot_s1[j].push(first_order(blocks, &pick, j, v));
            boot_st[j].push(total_order(blocks, &pick, j, v));
        }
    }
    let z = inverse_normal_cdf(0.5 + CONFIDENCE_LEVEL / 2.0);
    Some(
        (0..d)
            .map(|j| InputIndices {
                s1: first_order(blocks, &all, j, var),
                s1_conf: z * std_ddof1(&boot_s1[j]),
                st: total_order(blocks, &all, j, var),
                st_conf: z * std_ddof1(&boot_st[j]),
            })
            .collect(),
    )
}

/// Sample standard deviation (ddof 1) of the finite values; 0 with fewer than two.
fn std_ddof1(x: &[f64]) -> f64 {
    let f: Vec<f64> = x.iter().copied().filter(|v| v.is_finite()).collect();
    if f.len() < 2 {
        return 0.0;
    }
    let mean = f.iter().sum::<f64>() / f.len() as f64;
    (f.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (f.len() - 1) as f64).sqrt()
}

/// An index as reported: a negative estimate whose interval covers zero is sampling noise
/// around an index of zero, reported as 0 with `clamped` set (so the file says so).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Reported {
    pub value: f64,
    pub conf: f64,
    pub clamped: bool,
}

/// S1 and ST of one input for one output, as reported.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IndexRow {
    pub input: String,
    pub s1: Reported,
    pub st: Reported,
}

/// The reported form of an estimate and its half-width.
pub fn reported(value: f64, conf: f64) -> Reported {
    if value < 0.0 && value + conf >= 0.0 {
        Reported {
            value: 0.0,
            conf,
            clamped: true,
        }
    } else {
        Reported {
            value,
            conf,
            clamped: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::saltelli::Design;
    use super::*;
    use std::f64::consts::PI;

    fn run(
        d: &Design,
        to: impl Fn(&[f64]) -> Vec<f64>,
        f: impl Fn(&[f64]) -> f64,
    ) -> Vec<InputIndices> {
        let y: Vec<f64> = (0..d.rows()).map(|r| f(&to(&d.unit_row(r)))).collect();
        sobol_indices(&blocks(&y, d.dimensions), BOOTSTRAP_RESAMPLES, 1).unwrap()
    }

    fn check(got: &[InputIndices], s1: &[f64], st: &[f64], tol: f64) {
        for (j, g) in got.iter().enumerate() {
            assert!(
                (g.s1 - s1[j]).abs() < tol,
                "S1[{j}] = {} vs {}",
                g.s1,
                s1[j]
            );
            assert!(
                (g.st - st[j]).abs() < tol,
                "ST[{j}] = {} vs {}",
                g.st,
                st[j]
            );
            assert!(
                (g.s1 - s1[j]).abs() <= g.s1_conf,
                "S1[{j}] CI {g:?} misses {}",
                s1[j]
            );
            assert!(
                (g.st - st[j]).abs() <= g.st_conf,
                "ST[{j}] CI {g:?} misses {}",
                st[j]
            );
        }
    }

    /// Ishigami, a = 7, b = 0.1, on [−π, π]³, N = 2¹³: the closed form V1 = ½(1 + bπ⁴/5)²,
    /// V2 = a²/8, V13 = 8b²π⁸/225, V = a²/8 + bπ⁴/5 + b²π⁸/18 + ½ (Ishigami & Homma 1990;
    /// Sobol' & Levitan 1999) gives S = (0.3139, 0.4424, 0), ST = (0.5576, 0.4424, 0.2437);
    /// within 0.02, and each CI covers the exact value.
    #[test]
    fn sensitivity_ishigami_closed_form() {
        let (a, b) = (7.0, 0.1);
        let v1 = 0.5 * (1.0 + b * PI.powi(4) / 5.0).powi(2);
        let v2 = a * a / 8.0;
        let v13 = 8.0 * b * b * PI.powi(8) / 225.0;
        let v = a * a / 8.0 + b * PI.powi(4) / 5.0 + b * b * PI.powi(8) / 18.0 + 0.5;
        let s1 = [v1 / v, v2 / v, 0.0];
        let st = [(v1 + v13) / v, v2 / v, v13 / v];
        assert!((s1[0] - 0.3139).abs() < 1e-4 && (st[2] - 0.2437).abs() < 1e-4);
        let d = Design::new(1 << 13, 3, 0).unwrap();
        let got = run(
            &d,
            |u| u.iter().map(|x| -PI + 2.0 * PI * x).collect(),
            |x| x[0].sin() + a * x[1].sin().powi(2) + b * x[2].powi(4) * x[0].sin(),
        );
        check(&got, &s1, &st, 0.02);
    }

    /// Sobol's G-function, a = (0, 1, 4.5, 9, 99, 99, 99, 99), N = 2¹⁴: V_i = 1/(3(1 + a_i)²),
    /// V = Π(1 + V_i) − 1, S_i = V_i/V, ST_i = V_i Π_{j≠i}(1 + V_j)/V (Saltelli et al. 2010,
    /// Sect. 5) gives S₁ = 0.7162, S₂ = 0.1790; within 0.01, and each CI covers the exact
    /// value.
    #[test]
    fn sensitivity_g_function_closed_form() {
        let a = [0.0, 1.0, 4.5, 9.0, 99.0, 99.0, 99.0, 99.0];
        let vi: Vec<f64> = a
            .iter()
            .map(|ai| 1.0 / (3.0 * (1.0 + ai) * (1.0 + ai)))
            .collect();
        let prod: f64 = vi.iter().map(|v| 1.0 + v).product();
        let v = prod - 1.0;
        let s1: Vec<f64> = vi.iter().map(|x| x / v).collect();
        let st: Vec<f64> = vi.iter().map(|x| x * prod / (1.0 + x) / v).collect();
        assert!((s1[0] - 0.7162).abs() < 1e-4 && (s1[1] - 0.1790).abs() < 1e-4);
        let d = Design::new(1 << 14, 8, 0).unwrap();
        let got = run(
            &d,
            |u| u.to_vec(),
            |x| {
                x.iter()
                    .zip(&a)
                    .map(|(xi, ai)| ((4.0 * xi - 2.0).abs() + ai) / (1.0 + ai))
                    .product()
            },
        );
        check(&got, &s1, &st, 0.01);
    }

    /// An output's indices and their intervals do not depend on its mean: Ishigami shifted by
    /// 1000 (a spread small against the mean, like the lift's) gives the same numbers. Without
    /// the centring the first-order intervals grow with the mean.
    #[test]
    fn sensitivity_indices_do_not_depend_on_the_outputs_mean() {
        let d = Design::new(1 << 10, 3, 0).unwrap();
        let to = |u: &[f64]| u.iter().map(|x| -PI + 2.0 * PI * x).collect::<Vec<_>>();
        let ishigami =
            |x: &[f64]| x[0].sin() + 7.0 * x[1].sin().powi(2) + 0.1 * x[2].powi(4) * x[0].sin();
        let plain = run(&d, to, ishigami);
        let shifted = run(&d, to, |x| 1000.0 + ishigami(x));
        for (p, s) in plain.iter().zip(&shifted) {
            for (a, b) in [
                (p.s1, s.s1),
                (p.s1_conf, s.s1_conf),
                (p.st, s.st),
                (p.st_conf, s.st_conf),
            ] {
                assert!((a - b).abs() < 1e-6, "{p:?} vs {s:?}");
            }
        }
    }

    #[test]
    fn sensitivity_negative_noise_is_reported_as_zero_and_constant_output_has_none() {
        assert_eq!(reported(-0.01, 0.02).value, 0.0);
        assert!(reported(-0.01, 0.02).clamped);
        assert!(!reported(-0.05, 0.02).clamped);
        let flat = vec![
            Block {
                a: 1.0,
                ab: vec![1.0],
                b: 1.0,
            };
            4
        ];
        assert!(sobol_indices(&flat, 10, 0).is_none());
    }
}
