//! Gauss–Legendre quadrature: the one rule of the crate (Galerkin integrals, spanwise strips).

use std::sync::OnceLock;

use crate::numerics::math;

/// Largest order whose rule [`Quadrature::composite`] keeps after computing it once.
const CACHED_ORDERS: usize = 64;

/// The rules of orders 1..=[`CACHED_ORDERS`], each computed on first use: the Galerkin
/// integrals ask for the same 12-point rule hundreds of times per model, and the Newton
/// iteration of [`gauss_legendre`] costs far more than the integrand.
static RULES: [OnceLock<(Vec<f64>, Vec<f64>)>; CACHED_ORDERS + 1] =
    [const { OnceLock::new() }; CACHED_ORDERS + 1];

/// Nodes (ascending) and weights of the n-point Gauss–Legendre rule on [−1, 1], n ≥ 1, by
/// Newton iteration on the Legendre polynomial from a Chebyshev-like initial guess; weights
/// 2/((1 − x²) P_n′(x)²).
///
/// # References
/// M. Abramowitz, I. A. Stegun, Handbook of Mathematical Functions, §25.4.29.
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut nodes = vec![0.0; n];
    let mut weights = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        let mut x = math::cos(std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5));
        let mut dp = 0.0;
        for _ in 0..100 {
            let (p, d) = legendre_and_derivative(n, x);
            dp = d;
            let dx = p / d;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        let (_, d) = legendre_and_derivative(n, x);
        if d != 0.0 {
            dp = d;
        }
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        nodes[i] = -x;
        nodes[n - 1 - i] = x;
        weights[i] = w;
        weights[n - 1 - i] = w;
    }
    (nodes, weights)
}

/// (P_n(x), P_n′(x)) by the three-term recurrence.
fn legendre_and_derivative(n: usize, x: f64) -> (f64, f64) {
    let mut p0 = 1.0;
    let mut p1 = x;
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    let d = n as f64 * (x * p1 - p0) / (x * x - 1.0);
    (p1, d)
}

/// A quadrature rule on an interval: nodes and weights.
#[derive(Debug, Clone, PartialEq)]
pub struct Quadrature {
    pub nodes: Vec<f64>,
    pub weights: Vec<f64>,
}

impl Quadrature {
    /// The composite Gauss–Legendre rule on [a, b]: `panels` equal panels of `order` points.
    pub fn composite(a: f64, b: f64, panels: usize, order: usize) -> Self {
        let computed;
        let (x, w) = match RULES.get(order) {
            Some(cell) => cell.get_or_init(|| gauss_legendre(order)),
            None => {
                computed = gauss_legendre(order);
                &computed
            }
        };
        let h = (b - a) / panels as f64;
        let mut nodes = Vec::with_capacity(panels * order);
        let mut weights = Vec::with_capacity(panels * order);
        for p in 0..panels {
            let lo = a + p as f64 * h;
            for (xi, wi) in x.iter().zip(w.iter()) {
                nodes.push(lo + 0.5 * h * (xi + 1.0));
                weights.push(0.5 * h * wi);
            }
        }
        Self { nodes, weights }
    }

    /// The n-point midpoint rule on [a, b] (equal strips evaluated at their centres).
    pub fn midpoint(a: f64, b: f64, n: usize) -> Self {
        let h = (b - a) / n as f64;
        Self {
            nodes: (0..n).map(|i| a + (i as f64 + 0.5) * h).collect(),
            weights: vec![h; n],
        }
    }

    /// ∫ f over the rule's interval.
    pub fn integrate(&self, f: impl Fn(f64) -> f64) -> f64 {
        self.nodes
            .iter()
            .zip(&self.weights)
            .map(|(&x, &w)| w * f(x))
            .sum()
    }

    /// (node, weight) pairs.
    pub fn points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.nodes.iter().copied().zip(self.weights.iter().copied())
    }
}

/// The running integral F(x) = ∫ₐˣ g of a smooth g on [a, b] from g at n Chebyshev points of
/// the first kind: g's Chebyshev interpolant integrated term by term, ∫Tₖ = Tₖ₊₁/(2(k+1)) −
/// Tₖ₋₁/(2(k−1)), and summed by Clenshaw's recurrence (Trefethen 2013, *Approximation Theory
/// and Approximation Practice*, ch. 3 and 19). Exact for polynomials of degree below n; for an
/// analytic g the error falls geometrically with n. One set of n values serves every x, where
/// a Gauss rule on [a, x] would evaluate g afresh for each.
#[derive(Debug, Clone, PartialEq)]
pub struct RunningIntegral {
    a: f64,
    b: f64,
    /// Chebyshev coefficients C₁, …, Cₙ of F in t = (2x − a − b)/(b − a), times (b − a)/2.
    coefficients: Vec<f64>,
    /// F(a) of the series, subtracted so that F(a) = 0.
    at_start: f64,
}

impl RunningIntegral {
    /// The running integral of `g` on [a, b] from n ≥ 2 values of g.
    pub fn new(a: f64, b: f64, n: usize, g: impl Fn(f64) -> f64) -> Self {
        let values: Vec<f64> = Self::nodes(a, b, n).into_iter().map(g).collect();
        Self::from_values(a, b, &values)
    }

    /// The n ≥ 2 Chebyshev points of the first kind on [a, b] at which [`Self::from_values`]
    /// takes g, in the order it takes them.
    pub fn nodes(a: f64, b: f64, n: usize) -> Vec<f64> {
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        Self::unit_nodes(n.max(2))
            .into_iter()
            .map(|t| mid + half * t)
            .collect()
    }

    /// cos(π(j + ½)/n), j = 0, …, n − 1: the Chebyshev points on [−1, 1].
    fn unit_nodes(n: usize) -> Vec<f64> {
        (0..n)
            .map(|j| crate::numerics::math::cos(std::f64::consts::PI * (j as f64 + 0.5) / n as f64))
            .collect()
    }

    /// The running integral on [a, b] of the g whose values at [`Self::nodes`] are `values`.
    pub fn from_values(a: f64, b: f64, values: &[f64]) -> Self {
        let n = values.len();
        let half = 0.5 * (b - a);
        let nodes = Self::unit_nodes(n);
        // c_k = (2/n) Σ_j g(t_j) T_k(t_j), T_k(t_j) by the three-term recurrence.
        let mut c = vec![0.0; n + 2];
        for (&t, &v) in nodes.iter().zip(values) {
            let (mut previous, mut current) = (1.0, t);
            c[0] += v;
            c[1] += v * t;
            for ck in c.iter_mut().take(n).skip(2) {
                let next = 2.0 * t * current - previous;
                *ck += v * next;
                previous = current;
                current = next;
            }
        }
        for ck in c.iter_mut().take(n) {
            *ck *= 2.0 / n as f64;
        }
        // g ≈ c₀/2 + Σ c_k T_k, so F's coefficients are C_k = (c_{k−1} − c_{k+1})/(2k).
        let coefficients: Vec<f64> = (1..=n)
            .map(|k| half * (c[k - 1] - c[k + 1]) / (2.0 * k as f64))
            .collect();
        let mut running = Self {
            a,
            b,
            coefficients,
            at_start: 0.0,
        };
        running.at_start = running.series(-1.0);
        running
    }

    /// Σ C_k T_k(t) by Clenshaw's recurrence.
    fn series(&self, t: f64) -> f64 {
        let (mut b1, mut b2) = (0.0, 0.0);
        for &ck in self.coefficients.iter().rev() {
            let b0 = ck + 2.0 * t * b1 - b2;
            b2 = b1;
            b1 = b0;
        }
        // With b₁, b₂ of the recurrence over k = n, …, 1 and no T₀ term: t b₁ − b₂.
        t * b1 - b2
    }

    /// ∫ₐˣ g for x in [a, b].
    pub fn at(&self, x: f64) -> f64 {
        let t = (2.0 * x - self.a - self.b) / (self.b - self.a);
        self.series(t) - self.at_start
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact for a polynomial below its degree; to rounding for an analytic function against
    /// its antiderivative; zero at the start.
    #[test]
    fn the_running_integral_is_the_antiderivative() {
        let cubic = RunningIntegral::new(0.5, 2.0, 4, |x| 3.0 * x * x - x + 2.0);
        let exact = |x: f64| (x * x * x - 0.5 * x * x + 2.0 * x) - (0.125 - 0.125 + 1.0);
        for x in [0.5, 0.7, 1.3, 2.0] {
            assert!((cubic.at(x) - exact(x)).abs() < 1e-14, "{x}");
        }
        let g = RunningIntegral::new(0.0, 0.03, 32, |x| (40.0 * x).cosh().powi(2));
        let exact = |x: f64| 0.5 * x + (80.0 * x).sinh() / 160.0;
        for i in 0..=30 {
            let x = 0.001 * i as f64;
            let (a, b) = (g.at(x), exact(x));
            assert!(
                (a - b).abs() <= 1e-14 * b.abs().max(1e-3),
                "{x}: {a} against {b}"
            );
        }
        assert_eq!(g.at(0.0), 0.0);
    }

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        for n in 1..=12 {
            let (x, w) = gauss_legendre(n);
            assert!(
                x.windows(2).all(|p| p[0] < p[1]),
                "ascending nodes, n = {n}"
            );
            let wsum: f64 = w.iter().sum();
            assert!((wsum - 2.0).abs() < 1e-13, "n {n} sum {wsum}");
            let p = 2 * n as i32 - 2;
            let integral: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(p)).sum();
            assert!((integral - 2.0 / (p as f64 + 1.0)).abs() < 1e-13, "n {n}");
        }
        let q = Quadrature::composite(0.0, 2.0, 1, 5);
        let exact = 2f64.powi(10) / 10.0;
        // The kept rule is the computed one, bit for bit, and so is one beyond the cache.
        for n in [5, 12, CACHED_ORDERS + 3] {
            let (x, w) = gauss_legendre(n);
            for _ in 0..2 {
                let q = Quadrature::composite(0.0, 2.0, 1, n);
                let nodes: Vec<f64> = x.iter().map(|xi| 0.5 * 2.0 * (xi + 1.0)).collect();
                let weights: Vec<f64> = w.iter().map(|wi| 0.5 * 2.0 * wi).collect();
                assert_eq!((q.nodes, q.weights), (nodes, weights), "n = {n}");
            }
        }
        assert!((q.integrate(|x| x.powi(9)) - exact).abs() < 1e-12 * exact);
    }

    #[test]
    fn midpoint_rule_is_exact_for_lines() {
        let q = Quadrature::midpoint(0.0, 3.0, 7);
        assert!((q.integrate(|x| 2.0 * x + 1.0) - 12.0).abs() < 1e-12);
    }
}
