//! The fold (saddle-node) of a family of periodic orbits: the point where M − I is singular,
//! located by Newton's method on a bordered system (Govaerts 2000, §3.3).

use super::*;

/// A fold (saddle-node) of a family of periodic orbits: R(y0, Ω) = 0 with M − I singular.
#[derive(Debug, Clone, PartialEq)]
pub struct FoldPoint {
    pub start: ModalState,
    pub drive_rad_s: f64,
    /// The period map at the fold (with second derivatives).
    pub map: VariationalPeriod,
    /// The bordered test function g at the solution (zero at the fold).
    pub test_function: f64,
    pub iterations: usize,
}

/// Bordering vectors (b, c) for A = M − I near its singularity: c ≈ the right null vector,
/// b ≈ the left null vector of A, each the longer of the two candidates a 2×2 matrix offers.
pub fn fold_borders(a: &Matrix2) -> ([f64; 2], [f64; 2]) {
    let pick = |u: [f64; 2], v: [f64; 2]| {
        let (nu, nv) = (math::hypot(u[0], u[1]), math::hypot(v[0], v[1]));
        let (w, n) = if nu >= nv { (u, nu) } else { (v, nv) };
        if n > 0.0 {
            [w[0] / n, w[1] / n]
        } else {
            [1.0, 0.0]
        }
    };
    // A (a01, −a00)ᵀ = (0, −det A) and (a11, −a10)ᵀ likewise: right null vectors at det = 0.
    let right = pick([a[0][1], -a[0][0]], [a[1][1], -a[1][0]]);
    // (a10, −a00) A = (0, −det A) and (a11, −a01) A likewise: left null vectors at det = 0.
    let left = pick([a[1][0], -a[0][0]], [a[1][1], -a[0][1]]);
    (left, right)
}

/// The bordered test function g of A with borders b, c: the last unknown of
/// [A b; cᵀ 0][v; g] = [0; 1], with the right and left vectors v, w (Govaerts 2000, §3.3):
/// g = 0 iff A is singular, and ∂g/∂x = −wᵀ (∂A/∂x) v.
pub fn bordered_test_function(
    a: &Matrix2,
    b: [f64; 2],
    c: [f64; 2],
) -> Result<(f64, [f64; 2], [f64; 2])> {
    let bordered = [
        a[0][0], a[0][1], b[0], a[1][0], a[1][1], b[1], c[0], c[1], 0.0,
    ];
    let transposed = [
        a[0][0], a[1][0], c[0], a[0][1], a[1][1], c[1], b[0], b[1], 0.0,
    ];
    let what = "bordered fold system";
    let right = crate::numerics::linalg::lu_solve(&bordered, 3, &[0.0, 0.0, 1.0])
        .map_err(|_| Error::Singular { what })?;
    let left = crate::numerics::linalg::lu_solve(&transposed, 3, &[0.0, 0.0, 1.0])
        .map_err(|_| Error::Singular { what })?;
    Ok((right[2], [right[0], right[1]], [left[0], left[1]]))
}

// ANCHOR: fold_solve
/// Locate a fold of the orbit family by Newton's method on the bordered (minimally
/// augmented) system in scaled unknowns u = (q0, q̇0, Ω)/units (Govaerts 2000, §3.3):
///
///   φ_T(y0; Ω) − y0 = 0,   g(y0, Ω) = 0,
///
/// g the bordered test function of A = M − I with borders fixed from the guess, its gradient
/// −wᵀ (∂M/∂x) v from the second-order variational equations, so the iteration is exact
/// Newton and converges quadratically.
pub fn locate_fold<M: DriveFamily>(
    family: &M,
    guess: ModalState,
    guess_drive_rad_s: f64,
    scaling: &Scaling,
    settings: &Termination,
    tolerances: Tolerances,
) -> Result<FoldPoint> {
    let mut u = scaling.to_scaled(guess, guess_drive_rad_s);
    let mut borders: Option<([f64; 2], [f64; 2])> = None;
    let mut last = f64::INFINITY;
    for iteration in 1..=settings.max_iterations {
        let (y0, drive) = scaling.from_scaled(u);
        let member = family.at_drive_rad_s(drive);
        let map = period_map(&member, y0, Derivatives::Second, 1, tolerances)?;
        let a = identity_minus(&map.monodromy);
        let (b, c) = *borders.get_or_insert_with(|| fold_borders(&a));
        let (g, v, w) = bordered_test_function(&a, b, c)?;
        let (h, jac) = scaled_residual(&map, scaling);
        // Present: `Derivatives::Second` was asked for just above.
        let dm = map
            .monodromy_derivatives
            .expect("second derivatives were asked for");
        let mut g_row = [0.0; 3];
        for (k, entry) in g_row.iter_mut().enumerate() {
            let dv = mat_vec(&dm[k], v);
            *entry = -(w[0] * dv[0] + w[1] * dv[1]) * scaling.unit(k);
        }
        let system = [
            jac[0][0], jac[0][1], jac[0][2], jac[1][0], jac[1][1], jac[1][2], g_row[0], g_row[1],
            g_row[2],
        ];
        let delta =
            crate::numerics::linalg::lu_solve(&system, 3, &[-h[0], -h[1], -g]).map_err(|_| {
                Error::Singular {
                    what: "fold Newton step",
                }
            })?;
        for k in 0..3 {
            u[k] += delta[k];
        }
        last = (delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2]).sqrt();
        if !last.is_finite() {
            return Err(Error::NonFinite {
                what: "fold Newton correction".into(),
            });
        }
        if last < settings.tolerance {
            let (y0, drive) = scaling.from_scaled(u);
            let member = family.at_drive_rad_s(drive);
            let map = period_map(&member, y0, Derivatives::Second, 1, tolerances)?;
            let (g, _, _) = bordered_test_function(&identity_minus(&map.monodromy), b, c)?;
            return Ok(FoldPoint {
                start: y0,
                drive_rad_s: drive,
                map,
                test_function: g,
                iterations: iteration,
            });
        }
    }
    Err(Error::NotConverged {
        what: "fold Newton iteration",
        iterations: settings.max_iterations,
        detail: format!("last scaled correction {last:.3e} near {guess_drive_rad_s:.6} rad/s"),
    })
}
// ANCHOR_END: fold_solve
