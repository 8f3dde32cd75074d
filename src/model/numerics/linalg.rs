//! Dense linear algebra for the small systems of the model: Cholesky, LU with partial
//! pivoting, the smallest generalised eigenpair, every symmetric (generalised) eigenpair, and
//! the eigenvalues of a small real matrix (row-major n×n matrices).

use crate::error::{Error, Result};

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

/// Solve A x = b (A row-major n×n) for a Newton step: Cramer's rule at n = 2, failing where
/// |det A| ≤ 1e-14 max|A|² (a Floquet multiplier at 1, for a shooting), and [`lu_solve`]
/// above. `what` names the step in the error.
pub fn newton_solve(a: &[f64], n: usize, b: &[f64], what: &'static str) -> Result<Vec<f64>> {
    if n != 2 {
        return lu_solve(a, n, b).map_err(|_| Error::Singular { what });
    }
    let det = a[0] * a[3] - a[1] * a[2];
    let scale = a[..4].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if !det.is_finite() || det.abs() <= 1e-14 * scale * scale {
        return Err(Error::Singular { what });
    }
    Ok(vec![
        (b[0] * a[3] - a[1] * b[1]) / det,
        (a[0] * b[1] - a[2] * b[0]) / det,
    ])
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

/// An LU factorisation with partial pivoting (row-major n × n), factored once and solved for
/// many right-hand sides (the vortex lattice's bound matrix, every step of a cycle).
#[derive(Debug, Clone, PartialEq)]
pub struct LuFactors {
    n: usize,
    m: Vec<f64>,
    perm: Vec<usize>,
}

impl LuFactors {
    /// Factor `m` (row-major n × n, consumed); `what` names the matrix in the error of a
    /// zero or NaN pivot.
    pub fn new(mut m: Vec<f64>, n: usize, what: &'static str) -> Result<Self> {
        let mut perm: Vec<usize> = (0..n).collect();
        for col in 0..n {
            let p = (col..n)
                .max_by(|&i, &j| m[i * n + col].abs().total_cmp(&m[j * n + col].abs()))
                .unwrap_or(col);
            let pivot = m[p * n + col].abs();
            if pivot.is_nan() || pivot == 0.0 {
                return Err(Error::Singular { what });
            }
            if p != col {
                for k in 0..n {
                    m.swap(col * n + k, p * n + k);
                }
                perm.swap(col, p);
            }
            let d = m[col * n + col];
            for row in col + 1..n {
                let f = m[row * n + col] / d;
                m[row * n + col] = f;
                if f != 0.0 {
                    let (top, bottom) = m.split_at_mut(row * n);
                    let pivot_row = &top[col * n + col + 1..col * n + n];
                    for (x, y) in bottom[col + 1..n].iter_mut().zip(pivot_row) {
                        *x -= f * y;
                    }
                }
            }
        }
        Ok(Self { n, m, perm })
    }

    /// x with A x = b.
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let n = self.n;
        let mut x: Vec<f64> = self.perm.iter().map(|&p| b[p]).collect();
        for i in 0..n {
            let s: f64 = (0..i).map(|k| self.m[i * n + k] * x[k]).sum();
            x[i] -= s;
        }
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|k| self.m[i * n + k] * x[k]).sum();
            x[i] = (x[i] - s) / self.m[i * n + i];
        }
        x
    }
}

mod hessenberg_qr;
mod symmetric_eigen;
pub use hessenberg_qr::{eigenvalues, Complex};
pub use symmetric_eigen::{
    generalized_symmetric_eigen, smallest_generalized_eigen, symmetric_eigen,
};

#[cfg(test)]
mod tests;
