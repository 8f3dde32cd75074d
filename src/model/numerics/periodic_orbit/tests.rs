//! Unit tests of Newton shooting on the period map and of the attractor search.

use super::*;

/// The exact period map of a damped linear oscillator ẍ + 2ζẋ + x = cos Ωt, by its
/// closed-form flow: P(y) = Φ y + p. Its fixed point and multipliers are known.
struct Linear {
    phi: [f64; 4],
    p: [f64; 2],
}
impl PeriodMap for Linear {
    fn dimension(&self) -> usize {
        2
    }
    fn weights(&self) -> Vec<f64> {
        vec![1.0, 1.0]
    }
    fn period_map(&self, y: &[f64]) -> Result<Vec<f64>> {
        Ok(vec![
            self.phi[0] * y[0] + self.phi[1] * y[1] + self.p[0],
            self.phi[2] * y[0] + self.phi[3] * y[1] + self.p[1],
        ])
    }
}

#[test]
fn newton_on_an_affine_map_finds_the_fixed_point_and_the_multipliers() {
    // Φ = ρ R(α): multipliers ρ e^{±iα}.
    let (rho, alpha) = (0.8f64, 0.7f64);
    let map = Linear {
        phi: [
            rho * alpha.cos(),
            -rho * alpha.sin(),
            rho * alpha.sin(),
            rho * alpha.cos(),
        ],
        p: [0.3, -0.1],
    };
    let orbit = newton_shooting(
        &map,
        &[0.2, 0.0],
        &ShootingSettings {
            max_first_correction: 10.0,
            ..Default::default()
        },
    )
    .unwrap();
    let y = &orbit.state;
    let residual = map.period_map(y).unwrap();
    assert!((residual[0] - y[0]).abs() < 1e-12 && (residual[1] - y[1]).abs() < 1e-12);
    assert!((orbit.multipliers[0].norm() - rho).abs() < 1e-8);
    assert!((orbit.multipliers[0].im.abs() - rho * alpha.sin()).abs() < 1e-8);
    assert!(orbit.is_stable());
    // The affine map is solved in one step; the second only confirms.
    assert!(orbit.report.iterations <= 2);
}

#[test]
fn a_low_rank_subspace_with_a_vanishing_complement_is_exact_newton() {
    // y ↦ diag(0.9, 0) y + p: the second direction is contracted to nothing, so Newton in
    // the first direction with Picard in the second converges in one correction.
    struct Split;
    impl PeriodMap for Split {
        fn dimension(&self) -> usize {
            2
        }
        fn weights(&self) -> Vec<f64> {
            vec![1.0, 1.0]
        }
        fn newton_subspace(&self) -> Subspace {
            Subspace {
                basis: vec![vec![1.0, 0.0]],
                dual: vec![vec![1.0, 0.0]],
            }
        }
        fn period_map(&self, y: &[f64]) -> Result<Vec<f64>> {
            Ok(vec![0.9 * y[0] + 1.0, 2.0])
        }
    }
    let orbit = newton_shooting(
        &Split,
        &[9.0, 1.5],
        &ShootingSettings {
            max_first_correction: 10.0,
            ..Default::default()
        },
    )
    .unwrap();
    assert!((orbit.state[0] - 10.0).abs() < 1e-9 && (orbit.state[1] - 2.0).abs() < 1e-12);
    assert_eq!(orbit.multipliers.len(), 1);
    assert!((orbit.multipliers[0].re - 0.9).abs() < 1e-8);
}

#[test]
fn an_unstable_fixed_point_is_found_but_not_accepted_as_an_attractor() {
    let map = Linear {
        phi: [1.5, 0.0, 0.0, 0.5],
        p: [1.0, 1.0],
    };
    let orbit = newton_shooting(
        &map,
        &[-2.0, 2.0],
        &ShootingSettings {
            max_first_correction: 10.0,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(!orbit.is_stable());
    let settings = SteadyStateSettings {
        warmup_cycles: 0,
        retry_cycles: 1,
        max_cycles: 3,
        ..Default::default()
    };
    assert!(matches!(
        attractor(&map, &[-2.0, 2.0], &settings),
        Err(Error::SteadyStateNotReached { .. })
    ));
}

#[test]
fn a_kept_monodromy_finds_the_same_fixed_point_in_fewer_period_maps() {
    // A nonlinear map: Newton's Jacobian changes along the way, the chord's does not.
    struct Bent;
    impl PeriodMap for Bent {
        fn dimension(&self) -> usize {
            2
        }
        fn weights(&self) -> Vec<f64> {
            vec![1.0, 1.0]
        }
        fn period_map(&self, y: &[f64]) -> Result<Vec<f64>> {
            Ok(vec![
                0.5 * y[0] + 0.1 * y[1] * y[1] + 1.0,
                0.3 * y[1] + 0.05 * y[0] * y[0],
            ])
        }
    }
    let solve = |reuse: f64| {
        newton_shooting(
            &Bent,
            &[2.0, 0.2],
            &ShootingSettings {
                reuse_monodromy_below: reuse,
                ..Default::default()
            },
        )
        .unwrap()
    };
    let (newton, chord) = (solve(0.0), solve(1e-2));
    assert!(
        chord.report.evaluations < newton.report.evaluations,
        "{} vs {}",
        chord.report.evaluations,
        newton.report.evaluations
    );
    for (a, b) in chord.state.iter().zip(&newton.state) {
        assert!((a - b).abs() < 1e-10, "{a} vs {b}");
    }
    let p = Bent.period_map(&chord.state).unwrap();
    assert!((p[0] - chord.state[0]).abs() < 1e-10 && (p[1] - chord.state[1]).abs() < 1e-10);
}

/// A map that gives its monodromy exactly (as the two-state orbits of Eq. (11) do, from their
/// variational equations) finds the finite-difference solver's fixed point, to the
/// differences' error, with one map evaluation per iteration instead of 1 + n, in no more
/// iterations.
#[test]
fn an_exact_monodromy_finds_the_same_fixed_point_with_one_map_per_iteration() {
    /// The map of the chord test, with its monodromy given exactly or not.
    struct Bent {
        exact: bool,
    }
    fn bent(y: &[f64]) -> Vec<f64> {
        vec![
            0.5 * y[0] + 0.1 * y[1] * y[1] + 1.0,
            0.3 * y[1] + 0.05 * y[0] * y[0],
        ]
    }
    impl PeriodMap for Bent {
        fn dimension(&self) -> usize {
            2
        }
        fn weights(&self) -> Vec<f64> {
            vec![1.0, 1.0]
        }
        fn period_map(&self, y: &[f64]) -> Result<Vec<f64>> {
            Ok(bent(y))
        }
        fn period_map_and_monodromy(&self, y: &[f64]) -> Option<Result<(Vec<f64>, Vec<f64>)>> {
            self.exact
                .then(|| Ok((bent(y), vec![0.5, 0.2 * y[1], 0.1 * y[0], 0.3])))
        }
    }
    let settings = ShootingSettings::default();
    let exact = newton_shooting(&Bent { exact: true }, &[2.0, 0.2], &settings).unwrap();
    let differenced = newton_shooting(&Bent { exact: false }, &[2.0, 0.2], &settings).unwrap();
    assert_eq!(exact.report.evaluations, exact.report.iterations);
    assert_eq!(
        differenced.report.evaluations,
        3 * differenced.report.iterations
    );
    for (a, b) in exact.state.iter().zip(&differenced.state) {
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }
    let fixed = bent(&exact.state);
    for (a, b) in fixed.iter().zip(&exact.state) {
        assert!((a - b).abs() < 1e-13, "{a} vs {b}");
    }
    assert!(exact.report.iterations <= differenced.report.iterations);
}
