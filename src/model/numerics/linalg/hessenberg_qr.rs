//! Every eigenvalue of a small real (non-symmetric) matrix: reduction to upper Hessenberg form,
//! then the Francis double-shift QR iteration.

use crate::error::{Error, Result};
use crate::numerics::math;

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
    let mut h = Square { v: a.to_vec(), n };
    h.reduce_to_hessenberg();
    let mut out = h.hessenberg_eigenvalues()?;
    out.sort_by(|a, b| b.norm().total_cmp(&a.norm()).then(b.im.total_cmp(&a.im)));
    Ok(out)
}

/// A square row-major matrix being reduced in place by [`eigenvalues`].
struct Square {
    v: Vec<f64>,
    n: usize,
}

/// The state of the QR iteration between its steps: the active block's last row, the
/// accumulated exceptional shift, and the iteration counts (on this eigenvalue, in all).
struct QrState {
    last: isize,
    shift: f64,
    iterations: usize,
    total_iterations: usize,
}

impl Square {
    fn at(&self, i: usize, j: usize) -> usize {
        i * self.n + j
    }

    fn get(&self, i: usize, j: usize) -> f64 {
        self.v[i * self.n + j]
    }

    /// Wilkinson & Reinsch's `elmhes`: upper Hessenberg form by stabilised elementary
    /// similarity transformations.
    fn reduce_to_hessenberg(&mut self) {
        let n = self.n;
        for m in 1..n.saturating_sub(1) {
            let mut x = 0.0f64;
            let mut pivot = m;
            for j in m..n {
                if self.get(j, m - 1).abs() > x.abs() {
                    x = self.get(j, m - 1);
                    pivot = j;
                }
            }
            if pivot != m {
                for j in m - 1..n {
                    let (p, q) = (self.at(pivot, j), self.at(m, j));
                    self.v.swap(p, q);
                }
                for i in 0..n {
                    let (p, q) = (self.at(i, pivot), self.at(i, m));
                    self.v.swap(p, q);
                }
            }
            if x != 0.0 {
                self.eliminate_below(m, x);
            }
        }
    }

    /// The elimination of column m − 1 below row m by the pivot x, and its similarity
    /// complement on column m.
    fn eliminate_below(&mut self, m: usize, x: f64) {
        let n = self.n;
        for i in m + 1..n {
            let mut y = self.get(i, m - 1);
            if y != 0.0 {
                y /= x;
                let k = self.at(i, m - 1);
                self.v[k] = 0.0;
                for j in m..n {
                    let (t, s) = (self.at(i, j), self.get(m, j));
                    self.v[t] -= y * s;
                }
                for j in 0..n {
                    let (t, s) = (self.at(j, m), self.get(j, i));
                    self.v[t] += y * s;
                }
            }
        }
    }

    /// Σ |h_ij| over the Hessenberg band (the scale of "small" of a zero subdiagonal).
    fn hessenberg_norm(&self) -> f64 {
        let mut norm = 0.0f64;
        for i in 0..self.n {
            for j in i.saturating_sub(1)..self.n {
                norm += self.get(i, j).abs();
            }
        }
        norm
    }

    /// Wilkinson & Reinsch's `hqr` on the Hessenberg form: the Francis double-shift QR
    /// iteration, one or two eigenvalues deflated at a time from the bottom.
    fn hessenberg_eigenvalues(&mut self) -> Result<Vec<Complex>> {
        let n = self.n;
        let mut out = vec![Complex { re: 0.0, im: 0.0 }; n];
        let norm = self.hessenberg_norm();
        let mut state = QrState {
            last: n as isize - 1,
            shift: 0.0,
            iterations: 0,
            total_iterations: 0,
        };
        while state.last >= 0 {
            let en = state.last as usize;
            let l = self.small_subdiagonal(en, norm);
            if l == en {
                out[en] = Complex {
                    re: self.get(en, en) + state.shift,
                    im: 0.0,
                };
                state.last -= 1;
                state.iterations = 0;
            } else if l + 1 == en {
                let (first, second) = self.two_by_two_eigenvalues(en, state.shift);
                out[en - 1] = first;
                out[en] = second;
                state.last -= 2;
                state.iterations = 0;
            } else {
                if state.total_iterations >= 60 * n.max(1) {
                    return Err(Error::NotConverged {
                        what: "Hessenberg QR eigenvalue iteration",
                        iterations: state.total_iterations,
                        detail: format!("{n}×{n} matrix"),
                    });
                }
                self.double_shift_step(en, l, &mut state);
            }
        }
        Ok(out)
    }

    /// The largest l ≤ en whose subdiagonal element h(l, l−1) is negligible (set to zero),
    /// or 0: the active block is rows l..=en.
    fn small_subdiagonal(&mut self, en: usize, norm: f64) -> usize {
        let eps = f64::EPSILON;
        let mut l = en;
        while l > 0 {
            let mut s = self.get(l - 1, l - 1).abs() + self.get(l, l).abs();
            if s == 0.0 {
                s = norm;
            }
            if self.get(l, l - 1).abs() <= eps * s {
                let k = self.at(l, l - 1);
                self.v[k] = 0.0;
                break;
            }
            l -= 1;
        }
        l
    }

    /// The two eigenvalues of the trailing 2 × 2 block of rows en − 1, en (a real pair or a
    /// complex conjugate pair), with the accumulated shift restored.
    fn two_by_two_eigenvalues(&self, en: usize, shift: f64) -> (Complex, Complex) {
        let w = self.get(en, en - 1) * self.get(en - 1, en);
        let p = 0.5 * (self.get(en - 1, en - 1) - self.get(en, en));
        let q = p * p + w;
        let z = q.abs().sqrt();
        let x = self.get(en, en) + shift;
        if q >= 0.0 {
            let z = if p >= 0.0 { p + z } else { p - z };
            (
                Complex { re: x + z, im: 0.0 },
                Complex {
                    re: if z != 0.0 { x - w / z } else { x + z },
                    im: 0.0,
                },
            )
        } else {
            (Complex { re: x + p, im: z }, Complex { re: x + p, im: -z })
        }
    }

    /// One Francis double-shift QR step on the active block l..=en (with an exceptional
    /// shift every tenth iteration on the same eigenvalue).
    fn double_shift_step(&mut self, en: usize, l: usize, state: &mut QrState) {
        let mut x = self.get(en, en);
        let mut y = self.get(en - 1, en - 1);
        let mut w = self.get(en, en - 1) * self.get(en - 1, en);
        if state.iterations > 0 && state.iterations % 10 == 0 {
            // Exceptional shift.
            state.shift += x;
            for i in 0..=en {
                let k = self.at(i, i);
                self.v[k] -= x;
            }
            let s = self.get(en, en - 1).abs() + self.get(en - 1, en - 2).abs();
            x = 0.75 * s;
            y = x;
            w = -0.4375 * s * s;
        }
        state.iterations += 1;
        state.total_iterations += 1;
        let (m, pqr) = self.two_small_subdiagonals(en, l, x, y, w);
        for i in m + 2..=en {
            let k = self.at(i, i - 2);
            self.v[k] = 0.0;
            if i > m + 2 {
                let k = self.at(i, i - 3);
                self.v[k] = 0.0;
            }
        }
        self.double_qr_sweep(en, l, m, pqr);
    }

    /// The row m ≥ l where the double-shift step starts (two consecutive small subdiagonal
    /// elements), and the first column of the shifted double step there, scaled.
    fn two_small_subdiagonals(
        &self,
        en: usize,
        l: usize,
        x: f64,
        y: f64,
        w: f64,
    ) -> (usize, [f64; 3]) {
        let eps = f64::EPSILON;
        let mut m = en - 2;
        loop {
            let z = self.get(m, m);
            let rr = x - z;
            let ss = y - z;
            let mut p = (rr * ss - w) / self.get(m + 1, m) + self.get(m, m + 1);
            let mut q = self.get(m + 1, m + 1) - z - rr - ss;
            let mut r = self.get(m + 2, m + 1);
            let s = p.abs() + q.abs() + r.abs();
            p /= s;
            q /= s;
            r /= s;
            if m == l {
                return (m, [p, q, r]);
            }
            let u = self.get(m, m - 1).abs() * (q.abs() + r.abs());
            let v =
                p.abs() * (self.get(m - 1, m - 1).abs() + z.abs() + self.get(m + 1, m + 1).abs());
            if u <= eps * v {
                return (m, [p, q, r]);
            }
            m -= 1;
        }
    }

    /// The double QR step on rows l..=en and columns m..=en: Householder reflections of
    /// order 3 (2 at the end) chasing the bulge down the block.
    fn double_qr_sweep(&mut self, en: usize, l: usize, m: usize, [mut p, mut q, mut r]: [f64; 3]) {
        let mut x = 0.0;
        let mut k = m;
        while k < en {
            let not_last = k + 1 != en;
            if k != m {
                p = self.get(k, k - 1);
                q = self.get(k + 1, k - 1);
                r = if not_last {
                    self.get(k + 2, k - 1)
                } else {
                    0.0
                };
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
                // The subdiagonal (k, k − 1) exists only below the first row: with k = m = l
                // (possibly 0) nothing is written.
                if k == m {
                    if l != m {
                        let sub = self.at(k, k - 1);
                        self.v[sub] = -self.v[sub];
                    }
                } else {
                    let sub = self.at(k, k - 1);
                    self.v[sub] = -s * x;
                }
                p += s;
                let (x, y, z) = (p / s, q / s, r / s);
                q /= p;
                r /= p;
                self.reflect_rows(k, en, not_last, [x, y, z], [q, r]);
                self.reflect_columns(k, l, en, not_last, [x, y, z], [q, r]);
            }
            k += 1;
        }
    }

    /// The reflection applied to rows k, k+1 (, k+2) over columns k..=en.
    fn reflect_rows(&mut self, k: usize, en: usize, not_last: bool, xyz: [f64; 3], qr: [f64; 2]) {
        let ([x, y, z], [q, r]) = (xyz, qr);
        for j in k..=en {
            let mut pp = self.get(k, j) + q * self.get(k + 1, j);
            if not_last {
                pp += r * self.get(k + 2, j);
                let t = self.at(k + 2, j);
                self.v[t] -= pp * z;
            }
            let t = self.at(k + 1, j);
            self.v[t] -= pp * y;
            let t = self.at(k, j);
            self.v[t] -= pp * x;
        }
    }

    /// The reflection applied to columns k, k+1 (, k+2) over rows l..=min(en, k+3).
    fn reflect_columns(
        &mut self,
        k: usize,
        l: usize,
        en: usize,
        not_last: bool,
        xyz: [f64; 3],
        qr: [f64; 2],
    ) {
        let ([x, y, z], [q, r]) = (xyz, qr);
        let top = en.min(k + 3);
        for i in l..=top {
            let mut pp = x * self.get(i, k) + y * self.get(i, k + 1);
            if not_last {
                pp += z * self.get(i, k + 2);
                let t = self.at(i, k + 2);
                self.v[t] -= pp * r;
            }
            let t = self.at(i, k + 1);
            self.v[t] -= pp * q;
            let t = self.at(i, k);
            self.v[t] -= pp;
        }
    }
}
