//! The pole-placement path for general (n, m, μ), beyond the arm.

mod common;

use nalgebra::DMatrix;
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;
use tvsmc_core::controllability::step1;
use tvsmc_core::jet::Jet;
use tvsmc_core::linalg::{pivot_order, Lu, Mat};
use tvsmc_core::numeric::GainsAt;
use tvsmc_core::placement::{
    elimination_order, identity_residual, lambda_inv_d, place, r_matrix, rates, values, Design,
    Placement,
};

const N: usize = 13;
type J = Jet<f64, N>;

/// Monic polynomial coefficients [a_0 … a_{k−1}] of Π (p − r).
fn poly_from_roots(roots: &[f64]) -> Vec<f64> {
    let mut c = vec![1.0]; // highest first
    for &r in roots {
        let mut next = vec![0.0; c.len() + 1];
        for (i, &x) in c.iter().enumerate() {
            next[i] += x;
            next[i + 1] -= r * x;
        }
        c = next;
    }
    c.iter().rev().take(roots.len()).copied().collect()
}

fn constant(m: &[Vec<f64>]) -> Mat<J> {
    Mat::from_fn(m.len(), m[0].len(), |i, j| J::constant(m[i][j]))
}

/// The f64 data of identity (26) from a placement (no reference state: (26) does not need it).
fn gains_of(a: &Mat<J>, b: &Mat<J>, p: &Placement<f64, N>) -> GainsAt {
    GainsAt {
        t: 0.0,
        xs: vec![],
        us: vec![],
        a: values(a),
        b: values(b),
        t_mat: values(&p.t),
        t_dot: rates(&p.t),
        d: values(&p.d),
        lambda: values(&p.lambda),
        mu: p.mu.clone(),
    }
}

proptest! {
    // A failing case is appended to general.proptest-regressions, next to this file and checked
    // in, and replayed before the new cases on every run. (The default, SourceParallel, finds no
    // lib.rs above tests/ and falls back to the same file with a warning.)
    #![proptest_config(ProptestConfig {
        cases: 64,
        ..ProptestConfig::with_failure_persistence(
            FileFailurePersistence::WithSource("proptest-regressions"),
        )
    })]

    /// Constant (A, B): the eigenvalues of A − BΛ⁻¹D are the roots of the chosen α^i.
    #[test]
    fn closed_loop_poles_are_the_chosen_roots(
        n in 2usize..=5,
        m_pick in 0usize..3,
        seed in proptest::collection::vec(-1.0f64..1.0, 25 + 15),
        root_seed in proptest::collection::vec(0.0f64..1.0, 5),
        lambda_seed in proptest::collection::vec(0.5f64..2.0, 3),
    ) {
        let m = 1 + m_pick.min(n - 1).min(2);
        let a: Vec<Vec<f64>> = (0..n).map(|i| (0..n).map(|j| seed[i * 5 + j]).collect()).collect();
        let b: Vec<Vec<f64>> = (0..n).map(|i| (0..m).map(|j| seed[25 + i * 3 + j]).collect()).collect();
        let (aj, bj) = (constant(&a), constant(&b));
        let idx = step1(&aj, &bj);
        prop_assume!(idx.is_ok());
        let idx = idx.unwrap();
        prop_assume!(idx.margin > 1e-2);
        let mu = idx.mu.clone();
        // Distinct negative real roots, spaced, per channel.
        let mut all_roots = Vec::new();
        let mut alpha = Vec::new();
        let mut k = 0;
        for &mi in &mu {
            let roots: Vec<f64> = (0..mi).map(|j| { k += 1; -(1.0 + 1.5 * k as f64 + 0.5 * root_seed[j % 5]) }).collect();
            alpha.push(poly_from_roots(&roots));
            all_roots.extend(roots);
        }
        let lambda: Vec<f64> = (0..m).map(|i| if i % 2 == 0 { lambda_seed[i] } else { -lambda_seed[i] }).collect();
        let design = Design { lambda, alpha };
        let order = elimination_order(&r_matrix(&aj, &bj, &mu));
        let p = place(&aj, &bj, &mu, &design, &order);
        // Random pairs: (26) evaluates only to some 1e-9 here and perturbing T can leave it
        // almost unchanged, so the check is that both computations of it agree.
        common::residuals(&gains_of(&aj, &bj, &p), &design.alpha);
        let k_gain = lambda_inv_d(&values(&p.lambda), &values(&p.d));
        let closed = values(&aj).sub(&values(&bj).mul(&k_gain));
        // Each chosen root r is an eigenvalue: A − BK − rI is singular to working precision
        // (backward error; robust where the eigenvalues themselves are ill-conditioned, as for
        // companion-like closed loops). The n roots are distinct, so they are all of them.
        let dm = DMatrix::from_fn(n, n, |i, j| closed.get(i, j));
        let norm = dm.norm();
        for &r in &all_roots {
            let shifted = &dm - DMatrix::identity(n, n) * r;
            let smin = shifted.singular_values().min();
            prop_assert!(smin <= 1e-9 * (norm + r.abs()),
                "root {r} is not an eigenvalue of A − BΛ⁻¹D: σ_min = {smin:e} (μ = {mu:?}, eigenvalues {:?})",
                dm.complex_eigenvalues());
        }
    }
}

/// A time-varying transformation of an LTI pair with known μ: Ã = (Ṗ + P A) P⁻¹, B̃ = P B,
/// P(t) = I + polynomial in (t − t0). Controllability indices are invariant under it.
fn transformed(
    a0: &[Vec<f64>],
    b0: &[Vec<f64>],
    p1: &[Vec<f64>],
    p2: &[Vec<f64>],
    t: f64,
) -> (Mat<J>, Mat<J>) {
    let n = a0.len();
    let tt = J::variable(t);
    let p = Mat::from_fn(n, n, |i, j| {
        let id = if i == j { 1.0 } else { 0.0 };
        J::constant(id) + tt * p1[i][j] + tt * tt * p2[i][j]
    });
    let p_dot = Mat::from_fn(n, n, |i, j| p.get(i, j).deriv());
    // Rows of Ã: solve Pᵀ ãᵢᵀ = (rows of Ṗ + P A)ᵀ, i.e. Ã = M P⁻¹.
    let mm = p_dot.add(&p.mul(&constant(a0)));
    let lut = Lu::new(&p.transpose(), &pivot_order(&values(&p.transpose())));
    let rows: Vec<Vec<J>> = (0..n).map(|i| lut.solve(&mm.row(i))).collect();
    (Mat::from_rows(n, &rows), p.mul(&constant(b0)))
}

fn check_ltv(a0: Vec<Vec<f64>>, b0: Vec<Vec<f64>>, expect_mu: Vec<usize>) {
    let n = a0.len();
    let p1: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| 0.1 * ((i * 7 + j * 3) % 5) as f64 - 0.2)
                .collect()
        })
        .collect();
    let p2: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| 0.05 * ((i * 2 + j * 5) % 7) as f64 - 0.15)
                .collect()
        })
        .collect();
    let m = b0[0].len();
    let design = Design {
        lambda: (0..m).map(|i| 1.0 + i as f64).collect(),
        alpha: expect_mu
            .iter()
            .map(|&k| poly_from_roots(&(0..k).map(|j| -2.0 - j as f64).collect::<Vec<_>>()))
            .collect(),
    };
    let (a, b) = transformed(&a0, &b0, &p1, &p2, 0.0);
    let idx = step1(&a, &b).unwrap();
    assert_eq!(idx.mu, expect_mu);
    let order = elimination_order(&r_matrix(&a, &b, &idx.mu));
    for k in 0..20 {
        let t = -0.5 + 0.05 * k as f64;
        let (a, b) = transformed(&a0, &b0, &p1, &p2, t);
        assert_eq!(step1(&a, &b).unwrap().mu, expect_mu, "t = {t}");
        let p = place(&a, &b, &idx.mu, &design, &order);
        let res = identity_residual(&a, &b, &p, &design.alpha);
        assert!(res < 1e-9, "identity (26) residual {res:e} at t = {t}");
        common::check_identity(&gains_of(&a, &b, &p), &design.alpha);
        // Λ is upper triangular with λ on the diagonal when μ is non-increasing, (14).
        let l = values(&p.lambda);
        for i in 0..m {
            assert!((l.get(i, i) - design.lambda[i]).abs() < 1e-9, "{l:?}");
            for j in 0..i {
                assert!(l.get(i, j).abs() < 1e-9, "Λ below the diagonal: {l:?}");
            }
        }
    }
}

#[test]
fn ltv_with_mu_3_1() {
    let a0 = vec![
        vec![0.0, 1.0, 0.0, 0.0],
        vec![0.0, 0.0, 1.0, 0.0],
        vec![0.3, -0.4, 0.2, 0.5],
        vec![-0.2, 0.1, 0.7, -0.3],
    ];
    let b0 = vec![
        vec![0.0, 0.0],
        vec![0.0, 0.0],
        vec![1.0, 0.3],
        vec![0.0, 1.0],
    ];
    check_ltv(a0, b0, vec![3, 1]);
}

#[test]
fn ltv_single_input_mu_3() {
    let a0 = vec![
        vec![0.0, 1.0, 0.0],
        vec![0.0, 0.0, 1.0],
        vec![0.4, -0.3, 0.1],
    ];
    let b0 = vec![vec![0.0], vec![0.0], vec![1.0]];
    check_ltv(a0, b0, vec![3]);
}

#[test]
fn uncontrollable_pair_is_reported() {
    // x2 is not reachable from u.
    let a = constant(&[vec![0.0, 0.0], vec![0.0, -1.0]]);
    let b = constant(&[vec![1.0], vec![0.0]]);
    let e = step1(&a, &b).unwrap_err();
    assert!(e.to_string().contains("rank U_c = 1 < n = 2"), "{e}");
}
