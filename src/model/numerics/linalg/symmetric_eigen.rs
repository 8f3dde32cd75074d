//! The eigenpairs of symmetric (generalised) problems: the smallest by inverse iteration, every
//! one by cyclic Jacobi rotations, and the generalised problem K x = λ M x reduced with the
//! Cholesky factor of K.

use super::{cholesky, cholesky_solve};
use crate::error::{Error, Result};

/// Smallest eigenvalue λ and eigenvector of K x = λ M x (both symmetric, K positive definite)
/// by inverse iteration with the Rayleigh quotient.
pub fn smallest_generalized_eigen(k: &[f64], m: &[f64], n: usize) -> Result<(f64, Vec<f64>)> {
    let l = cholesky(k, n)?;
    let mut x = vec![1.0; n];
    let mut lambda = 0.0;
    for _ in 0..500 {
        let mx = mat_vec(m, n, &x);
        let y = cholesky_solve(&l, n, &mx);
        let ky = mat_vec(k, n, &y);
        let my = mat_vec(m, n, &y);
        let num: f64 = y.iter().zip(&ky).map(|(a, b)| a * b).sum();
        let den: f64 = y.iter().zip(&my).map(|(a, b)| a * b).sum();
        let new_lambda = num / den;
        let norm = den.sqrt();
        x = y.iter().map(|v| v / norm).collect();
        if (new_lambda - lambda).abs() <= 1e-14 * new_lambda.abs() {
            return Ok((new_lambda, x));
        }
        lambda = new_lambda;
    }
    Ok((lambda, x))
}

fn mat_vec(a: &[f64], n: usize, x: &[f64]) -> Vec<f64> {
    (0..n)
        .map(|i| (0..n).map(|j| a[i * n + j] * x[j]).sum())
        .collect()
}

/// Every eigenpair of a symmetric matrix A (row-major n×n) by the cyclic Jacobi method:
/// eigenvalues ascending, eigenvectors (orthonormal) as the columns of the returned row-major
/// n×n matrix.
///
/// # References
/// G. H. Golub, C. F. Van Loan, Matrix Computations, 4th ed., Johns Hopkins 2013, §8.5
/// (cyclic Jacobi with the stable rotation formulas).
pub fn symmetric_eigen(a: &[f64], n: usize) -> Result<(Vec<f64>, Vec<f64>)> {
    let mut m = a.to_vec();
    let mut v = vec![0.0; n * n];
    for i in 0..n {
        v[i * n + i] = 1.0;
    }
    let total: f64 = m.iter().map(|x| x * x).sum();
    if !total.is_finite() {
        return Err(Error::NonFinite {
            what: "symmetric eigenproblem: matrix entries".into(),
        });
    }
    const MAX_SWEEPS: usize = 100;
    let mut converged = false;
    for _ in 0..MAX_SWEEPS {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| m[i * n + j] * m[i * n + j])
            .sum();
        if off <= 1e-30 * total || off == 0.0 {
            converged = true;
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = m[p * n + q];
                if apq == 0.0 {
                    continue;
                }
                let (app, aqq) = (m[p * n + p], m[q * n + q]);
                let tau = (aqq - app) / (2.0 * apq);
                let t = tau.signum() / (tau.abs() + (1.0 + tau * tau).sqrt());
                let t = if tau == 0.0 { 1.0 } else { t };
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (mkp, mkq) = (m[k * n + p], m[k * n + q]);
                    m[k * n + p] = c * mkp - s * mkq;
                    m[k * n + q] = s * mkp + c * mkq;
                }
                for k in 0..n {
                    let (mpk, mqk) = (m[p * n + k], m[q * n + k]);
                    m[p * n + k] = c * mpk - s * mqk;
                    m[q * n + k] = s * mpk + c * mqk;
                }
                for k in 0..n {
                    let (vkp, vkq) = (v[k * n + p], v[k * n + q]);
                    v[k * n + p] = c * vkp - s * vkq;
                    v[k * n + q] = s * vkp + c * vkq;
                }
            }
        }
    }
    if !converged {
        return Err(Error::NotConverged {
            what: "Jacobi eigenvalue iteration",
            iterations: MAX_SWEEPS,
            detail: format!("{n}×{n} symmetric matrix"),
        });
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| m[i * n + i].total_cmp(&m[j * n + j]));
    let values = order.iter().map(|&i| m[i * n + i]).collect();
    let mut vectors = vec![0.0; n * n];
    for (new, &old) in order.iter().enumerate() {
        for k in 0..n {
            vectors[k * n + new] = v[k * n + old];
        }
    }
    Ok((values, vectors))
}

/// Every eigenpair of K x = λ M x (K and M symmetric positive definite; row-major n×n):
/// λ ascending and the eigenvectors as columns of a row-major n×n matrix, normalised to
/// xᵀ M x = 1. Solved as M x = μ K x, μ = 1/λ, with the Cholesky factor K = L Lᵀ:
/// A = L⁻¹ M L⁻ᵀ, x = L⁻ᵀ y. Reducing with K (not M) makes the *lowest* frequencies the
/// largest eigenvalues of A, accurate to round-off relative to themselves, however large the
/// spread of the spectrum (a fine chain or mesh has λ_max/λ_min ~ 10⁸).
pub fn generalized_symmetric_eigen(k: &[f64], m: &[f64], n: usize) -> Result<(Vec<f64>, Vec<f64>)> {
    let l = cholesky(k, n)?;
    // B = L⁻¹ M (forward substitution on each column), then A = L⁻¹ Bᵀ (M symmetric).
    let forward = |b: &mut [f64]| {
        for col in 0..n {
            for i in 0..n {
                let mut s = b[i * n + col];
                for j in 0..i {
                    s -= l[i * n + j] * b[j * n + col];
                }
                b[i * n + col] = s / l[i * n + i];
            }
        }
    };
    let mut b = m.to_vec();
    forward(&mut b);
    let mut a = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            a[i * n + j] = b[j * n + i];
        }
    }
    forward(&mut a);
    // Symmetrise against round-off.
    for i in 0..n {
        for j in i + 1..n {
            let s = 0.5 * (a[i * n + j] + a[j * n + i]);
            a[i * n + j] = s;
            a[j * n + i] = s;
        }
    }
    let (mu, y) = symmetric_eigen(&a, n)?;
    let mut values = Vec::with_capacity(n);
    let mut x = vec![0.0; n * n];
    // μ ascending ⇒ λ = 1/μ descending: take the columns in reverse.
    for (new_col, old_col) in (0..n).rev().enumerate() {
        if mu[old_col].is_nan() || mu[old_col] <= 0.0 {
            return Err(Error::NotPositiveDefinite {
                what: "generalised eigenproblem: mass matrix",
                index: old_col,
                pivot: mu[old_col],
            });
        }
        values.push(1.0 / mu[old_col]);
        // x = L⁻ᵀ y (back substitution), then xᵀ M x = 1.
        let mut col: Vec<f64> = (0..n).map(|i| y[i * n + old_col]).collect();
        for i in (0..n).rev() {
            let mut s = col[i];
            for j in i + 1..n {
                s -= l[j * n + i] * col[j];
            }
            col[i] = s / l[i * n + i];
        }
        let mx = mat_vec(m, n, &col);
        let norm: f64 = col.iter().zip(&mx).map(|(a, b)| a * b).sum::<f64>().sqrt();
        for i in 0..n {
            x[i * n + new_col] = col[i] / norm;
        }
    }
    Ok((values, x))
}
