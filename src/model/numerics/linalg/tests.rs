use super::*;

#[test]
fn generalized_eigen_of_diagonal() {
    let k = [4.0, 0.0, 0.0, 9.0];
    let m = [1.0, 0.0, 0.0, 1.0];
    let (l, _) = smallest_generalized_eigen(&k, &m, 2).unwrap();
    assert!((l - 4.0).abs() < 1e-10);
}

#[test]
fn lu_solves_a_permuted_system_and_refuses_a_singular_one() {
    let a = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 2.0, 0.0, 3.0];
    let x = lu_solve(&a, 3, &[7.0, 3.0, 11.0]).unwrap();
    for (got, want) in x.iter().zip([1.0, 2.0, 3.0]) {
        assert!((got - want).abs() < 1e-12, "{x:?}");
    }
    assert!(lu_solve(&[1.0, 2.0, 2.0, 4.0], 2, &[1.0, 1.0]).is_err());
}

#[test]
fn symmetric_eigen_of_a_known_matrix() {
    // [[2, 1], [1, 2]]: eigenvalues 1 and 3, eigenvectors (1, −1)/√2 and (1, 1)/√2.
    let (values, vectors) = symmetric_eigen(&[2.0, 1.0, 1.0, 2.0], 2).unwrap();
    assert!((values[0] - 1.0).abs() < 1e-14 && (values[1] - 3.0).abs() < 1e-14);
    assert!((vectors[0].abs() - 0.5f64.sqrt()).abs() < 1e-14);
    assert!((vectors[0] + vectors[2]).abs() < 1e-14);
}

#[test]
fn generalized_eigen_of_a_two_mass_chain() {
    // Two unit masses, springs 1 (to the wall) and 1 (between): λ = (3 ∓ √5)/2.
    let k = [2.0, -1.0, -1.0, 1.0];
    let m = [1.0, 0.0, 0.0, 1.0];
    let (values, x) = generalized_symmetric_eigen(&k, &m, 2).unwrap();
    let s5 = 5f64.sqrt();
    assert!((values[0] - 0.5 * (3.0 - s5)).abs() < 1e-14);
    assert!((values[1] - 0.5 * (3.0 + s5)).abs() < 1e-14);
    // M-normalised: xᵀ M x = 1.
    assert!((x[0] * x[0] + x[2] * x[2] - 1.0).abs() < 1e-14);
    // And it agrees with inverse iteration for the smallest.
    let (l, _) = smallest_generalized_eigen(&k, &m, 2).unwrap();
    assert!((l - values[0]).abs() < 1e-13);
}

#[test]
fn eigenvalues_of_a_similar_matrix_with_a_complex_pair() {
    // D = diag(0.9·R(0.3), 0.5, −0.2, 1e-6) with R a rotation; A = S D S⁻¹.
    let (c, s) = (0.9 * 0.3f64.cos(), 0.9 * 0.3f64.sin());
    let n = 5;
    let mut d = vec![0.0; n * n];
    d[0] = c;
    d[1] = -s;
    d[n] = s;
    d[n + 1] = c;
    d[2 * n + 2] = 0.5;
    d[3 * n + 3] = -0.2;
    d[4 * n + 4] = 1e-6;
    // S = I + a fixed off-diagonal pattern; S⁻¹ by solving column by column.
    let mut sm = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            sm[i * n + j] = if i == j {
                2.0
            } else {
                ((i * 7 + j * 3) % 5) as f64 / 10.0 - 0.2
            };
        }
    }
    let mut s_inv = vec![0.0; n * n];
    for col in 0..n {
        let mut e = vec![0.0; n];
        e[col] = 1.0;
        let x = lu_solve(&sm, n, &e).unwrap();
        for i in 0..n {
            s_inv[i * n + col] = x[i];
        }
    }
    let mul = |a: &[f64], b: &[f64]| -> Vec<f64> {
        let mut r = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                r[i * n + j] = (0..n).map(|k| a[i * n + k] * b[k * n + j]).sum();
            }
        }
        r
    };
    let a = mul(&mul(&sm, &d), &s_inv);
    let ev = eigenvalues(&a, n).unwrap();
    assert!((ev[0].norm() - 0.9).abs() < 1e-12 && (ev[1].norm() - 0.9).abs() < 1e-12);
    assert!((ev[0].re - c).abs() < 1e-12 && (ev[0].im - s).abs() < 1e-12);
    assert!((ev[0].im + ev[1].im).abs() < 1e-12);
    assert!((ev[2].re - 0.5).abs() < 1e-12 && ev[2].im == 0.0);
    assert!((ev[3].re + 0.2).abs() < 1e-12);
    assert!((ev[4].re - 1e-6).abs() < 1e-12);
}

#[test]
fn lu_factors_solve_many_right_hand_sides_as_one_solve_each() {
    let a = vec![0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
    let lu = LuFactors::new(a.clone(), 3, "a test matrix").unwrap();
    for b in [[1.0, 2.0, 3.0], [-4.0, 0.5, 2.0]] {
        let x = lu.solve(&b);
        let y = lu_solve(&a, 3, &b).unwrap();
        assert!(
            x.iter().zip(&y).all(|(p, q)| (p - q).abs() < 1e-14),
            "{x:?} {y:?}"
        );
    }
    let singular = LuFactors::new(vec![1.0, 2.0, 2.0, 4.0], 2, "a singular matrix");
    assert!(matches!(
        singular,
        Err(Error::Singular {
            what: "a singular matrix"
        })
    ));
}
