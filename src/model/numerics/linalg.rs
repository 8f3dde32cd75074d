//! Dense linear algebra for the small systems of the model: Cholesky, LU with partial
//! pivoting, the smallest generalised eigenpair, every symmetric (generalised) eigenpair, and
//! the eigenvalues of a small real matrix (row-major n×n matrices).

use crate::error::{Error, Result};
use crate::numerics::math;

/// Cholesky factor L (lower, row-major n×n) of a symmetric positive-definite matrix.
pub fn cholesky(a: &[f64], n: usize) -> Result<Vec<f64>> {
    let mut l = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= l[i * n + k] * l[j * n + k];
            }
            if i == j {
                if s <= 0.0 || !s.is_finite() {
                    return Err(Error::NotPositiveDefinite {
                        what: "Cholesky factorisation",
                        index: i,
                        pivot: s,
                    });
                }
                l[i * n + i] = s.sqrt();
            } else {
                l[i * n + j] = s / l[j * n + j];
            }
        }
    }
    Ok(l)
}

/// Solve L Lᵀ x = b given the Cholesky factor L.
pub fn cholesky_solve(l: &[f64], n: usize, b: &[f64]) -> Vec<f64> {
    let mut y = b.to_vec();
    cholesky_solve_in_place(l, n, &mut y);
    y
}

/// Solve L Lᵀ x = b in place given the Cholesky factor L (row-major n×n).
pub fn cholesky_solve_in_place(l: &[f64], n: usize, y: &mut [f64]) {
    for i in 0..n {
        let mut s = y[i];
        for k in 0..i {
            s -= l[i * n + k] * y[k];
        }
        y[i] = s / l[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = y[i];
        for k in i + 1..n {
            s -= l[k * n + i] * y[k];
        }
        y[i] = s / l[i * n + i];
    }
}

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

/// Solve A x = b (A row-major n×n) by Gaussian elimination with partial pivoting.
pub fn lu_solve(a: &[f64], n: usize, b: &[f64]) -> Result<Vec<f64>> {
    let mut m = a.to_vec();
    let mut x = b.to_vec();
    lu_solve_in_place(&mut m, n, &mut x)?;
    Ok(x)
}

/// [`lu_solve`] in the caller's buffers (no allocation, for right-hand sides evaluated in
/// an integrator's inner loop): `m` (row-major n×n) is overwritten by its elimination, `x`
/// holds b on entry and the solution on return. Inlined, so that a caller with a constant n
/// (the N-mode accelerations) gets it compiled for that n.
#[inline(always)]
pub fn lu_solve_in_place(m: &mut [f64], n: usize, x: &mut [f64]) -> Result<()> {
    let m = &mut m[..n * n];
    let x = &mut x[..n];
    let scale = m.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&i, &j| m[i * n + col].abs().total_cmp(&m[j * n + col].abs()))
            .unwrap_or(col);
        let p = m[pivot * n + col];
        if !p.is_finite() || p.abs() <= 1e-300 * scale.max(1e-300) {
            return Err(Error::Singular {
                what: "linear solve",
            });
        }
        if pivot != col {
            for k in 0..n {
                m.swap(col * n + k, pivot * n + k);
            }
            x.swap(col, pivot);
        }
        let d = m[col * n + col];
        for row in col + 1..n {
            let f = m[row * n + col] / d;
            if f != 0.0 {
                for k in col..n {
                    m[row * n + k] -= f * m[col * n + k];
                }
                x[row] -= f * x[col];
            }
        }
    }
    for row in (0..n).rev() {
        let mut s = x[row];
        for k in row + 1..n {
            s -= m[row * n + k] * x[k];
        }
        x[row] = s / m[row * n + row];
    }
    if x.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(Error::Singular {
            what: "linear solve",
        })
    }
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

/// A complex number (re, im) as the eigenvalue routines return it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Complex {
    pub re: f64,
    pub im: f64,
}

impl Complex {
    /// |z|.
    pub fn norm(self) -> f64 {
        math::hypot(self.re, self.im)
    }
}

/// Every eigenvalue of a real (non-symmetric) matrix A (row-major n×n), sorted by descending
/// modulus: reduction to upper Hessenberg form by stabilised elementary similarity
/// transformations, then the Francis double-shift QR iteration. For the small monodromy
/// matrices of the periodic-orbit solvers (Floquet multipliers).
///
/// # References
/// J. H. Wilkinson, C. Reinsch, Handbook for Automatic Computation II, Springer 1971
/// (procedures `elmhes` and `hqr`); W. H. Press et al., Numerical Recipes, 3rd ed., §11.6.
pub fn eigenvalues(a: &[f64], n: usize) -> Result<Vec<Complex>> {
    if a.iter().any(|v| !v.is_finite()) {
        return Err(Error::NonFinite {
            what: "eigenvalues: matrix entries".into(),
        });
    }
    let mut h = a.to_vec();
    let at = |i: usize, j: usize| i * n + j;
    // Hessenberg reduction (elmhes).
    for m in 1..n.saturating_sub(1) {
        let mut x = 0.0f64;
        let mut pivot = m;
        for j in m..n {
            if h[at(j, m - 1)].abs() > x.abs() {
                x = h[at(j, m - 1)];
                pivot = j;
            }
        }
        if pivot != m {
            for j in m - 1..n {
                h.swap(at(pivot, j), at(m, j));
            }
            for i in 0..n {
                h.swap(at(i, pivot), at(i, m));
            }
        }
        if x != 0.0 {
            for i in m + 1..n {
                let mut y = h[at(i, m - 1)];
                if y != 0.0 {
                    y /= x;
                    h[at(i, m - 1)] = 0.0;
                    for j in m..n {
                        h[at(i, j)] -= y * h[at(m, j)];
                    }
                    for j in 0..n {
                        h[at(j, m)] += y * h[at(j, i)];
                    }
                }
            }
        }
    }
    // Francis double-shift QR (hqr).
    let mut out = vec![Complex { re: 0.0, im: 0.0 }; n];
    let mut norm = 0.0f64;
    for i in 0..n {
        for j in i.saturating_sub(1)..n {
            norm += h[at(i, j)].abs();
        }
    }
    let eps = f64::EPSILON;
    let mut nn = n as isize - 1;
    let mut shift = 0.0;
    let mut iterations = 0usize;
    let mut total_iterations = 0usize;
    while nn >= 0 {
        let en = nn as usize;
        // Look for a single small subdiagonal element.
        let mut l = en;
        while l > 0 {
            let mut s = h[at(l - 1, l - 1)].abs() + h[at(l, l)].abs();
            if s == 0.0 {
                s = norm;
            }
            if h[at(l, l - 1)].abs() <= eps * s {
                h[at(l, l - 1)] = 0.0;
                break;
            }
            l -= 1;
        }
        if l == en {
            out[en] = Complex {
                re: h[at(en, en)] + shift,
                im: 0.0,
            };
            nn -= 1;
            iterations = 0;
        } else if l + 1 == en {
            let w = h[at(en, en - 1)] * h[at(en - 1, en)];
            let p = 0.5 * (h[at(en - 1, en - 1)] - h[at(en, en)]);
            let q = p * p + w;
            let z = q.abs().sqrt();
            let x = h[at(en, en)] + shift;
            if q >= 0.0 {
                let z = if p >= 0.0 { p + z } else { p - z };
                out[en - 1] = Complex { re: x + z, im: 0.0 };
                out[en] = Complex {
                    re: if z != 0.0 { x - w / z } else { x + z },
                    im: 0.0,
                };
            } else {
                out[en - 1] = Complex { re: x + p, im: z };
                out[en] = Complex { re: x + p, im: -z };
            }
            nn -= 2;
            iterations = 0;
        } else {
            if total_iterations >= 60 * n.max(1) {
                return Err(Error::NotConverged {
                    what: "Hessenberg QR eigenvalue iteration",
                    iterations: total_iterations,
                    detail: format!("{n}×{n} matrix"),
                });
            }
            let mut x = h[at(en, en)];
            let mut y = h[at(en - 1, en - 1)];
            let mut w = h[at(en, en - 1)] * h[at(en - 1, en)];
            if iterations > 0 && iterations % 10 == 0 {
                // Exceptional shift.
                shift += x;
                for i in 0..=en {
                    h[at(i, i)] -= x;
                }
                let s = h[at(en, en - 1)].abs() + h[at(en - 1, en - 2)].abs();
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            iterations += 1;
            total_iterations += 1;
            // Look for two consecutive small subdiagonal elements.
            let mut m = en - 2;
            let (mut p, mut q, mut r);
            loop {
                let z = h[at(m, m)];
                let rr = x - z;
                let ss = y - z;
                p = (rr * ss - w) / h[at(m + 1, m)] + h[at(m, m + 1)];
                q = h[at(m + 1, m + 1)] - z - rr - ss;
                r = h[at(m + 2, m + 1)];
                let s = p.abs() + q.abs() + r.abs();
                p /= s;
                q /= s;
                r /= s;
                if m == l {
                    break;
                }
                let u = h[at(m, m - 1)].abs() * (q.abs() + r.abs());
                let v = p.abs() * (h[at(m - 1, m - 1)].abs() + z.abs() + h[at(m + 1, m + 1)].abs());
                if u <= eps * v {
                    break;
                }
                m -= 1;
            }
            for i in m + 2..=en {
                h[at(i, i - 2)] = 0.0;
                if i > m + 2 {
                    h[at(i, i - 3)] = 0.0;
                }
            }
            // Double QR step on rows l..=en and columns m..=en.
            let mut k = m;
            while k < en {
                let not_last = k + 1 != en;
                if k != m {
                    p = h[at(k, k - 1)];
                    q = h[at(k + 1, k - 1)];
                    r = if not_last { h[at(k + 2, k - 1)] } else { 0.0 };
                    x = p.abs() + q.abs() + r.abs();
                    if x == 0.0 {
                        k += 1;
                        continue;
                    }
                    p /= x;
                    q /= x;
                    r /= x;
                }
                let s = (p * p + q * q + r * r).sqrt().copysign(p);
                if s != 0.0 {
                    if k == m {
                        if l != m {
                            h[at(k, k - 1)] = -h[at(k, k - 1)];
                        }
                    } else {
                        h[at(k, k - 1)] = -s * x;
                    }
                    p += s;
                    x = p / s;
                    y = q / s;
                    let z = r / s;
                    q /= p;
                    r /= p;
                    for j in k..=en {
                        let mut pp = h[at(k, j)] + q * h[at(k + 1, j)];
                        if not_last {
                            pp += r * h[at(k + 2, j)];
                            h[at(k + 2, j)] -= pp * z;
                        }
                        h[at(k + 1, j)] -= pp * y;
                        h[at(k, j)] -= pp * x;
                    }
                    let top = en.min(k + 3);
                    for i in l..=top {
                        let mut pp = x * h[at(i, k)] + y * h[at(i, k + 1)];
                        if not_last {
                            pp += z * h[at(i, k + 2)];
                            h[at(i, k + 2)] -= pp * r;
                        }
                        h[at(i, k + 1)] -= pp * q;
                        h[at(i, k)] -= pp;
                    }
                }
                k += 1;
            }
        }
    }
    out.sort_by(|a, b| b.norm().total_cmp(&a.norm()).then(b.im.total_cmp(&a.im)));
    Ok(out)
}

#[cfg(test)]
mod tests;
