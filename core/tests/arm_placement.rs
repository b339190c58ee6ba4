//! The numeric path on the paper's arm along the paper's circle.
#![allow(clippy::needless_range_loop)]

mod common;

use tvsmc_core::arm::{forward_kinematics, ArmParams};
use tvsmc_core::numeric::{analyze, gains_at, RowsMethod, Structure};
use tvsmc_core::placement::Design;
use tvsmc_core::reference::Circle;

fn setup() -> (tvsmc_core::arm::ArmModel<f64>, Circle<f64>, Design<f64>) {
    (
        ArmParams::paper().model(),
        Circle::paper(),
        Design::default_for(2),
    )
}

#[test]
fn step1_finds_mu_2_2() {
    let (plant, circle, _) = setup();
    let s = analyze(&plant, &circle, 0.0).unwrap();
    assert_eq!(s.mu, vec![2, 2]);
    // The rows of R⁻¹ come from the mass matrix: θ* to order 2 suffices.
    assert_eq!(s.rows, RowsMethod::MassMatrix);
    assert_eq!(s.jet_len, 3);
}

#[test]
fn mass_matrix_rows_equal_the_general_inverse_along_the_circle() {
    let (plant, circle, design) = setup();
    let s = analyze(&plant, &circle, 0.0).unwrap();
    let general = Structure {
        rows: RowsMethod::Inverse,
        jet_len: 7,
        ..s.clone()
    };
    for k in 0..100 {
        let t = k as f64 * 0.1;
        let a = gains_at(&plant, &circle, &design, &s, t).unwrap();
        let b = gains_at(&plant, &circle, &design, &general, t).unwrap();
        for (x, y) in [
            (&a.t_mat, &b.t_mat),
            (&a.d, &b.d),
            (&a.lambda, &b.lambda),
            (&a.t_dot, &b.t_dot),
        ] {
            for (p, q) in x.values().iter().zip(y.values()) {
                assert!(
                    (p - q).abs() <= 1e-10 * q.abs().max(1.0),
                    "t = {t}: {p} vs {q}"
                );
            }
        }
        assert!(b.residual(&design.alpha) < 1e-9);
    }
}

#[test]
fn identity_26_holds_along_the_circle() {
    let (plant, circle, design) = setup();
    let s = analyze(&plant, &circle, 0.0).unwrap();
    let mut worst: f64 = 0.0;
    for k in 0..=400 {
        let t = k as f64 * 0.025;
        let g = gains_at(&plant, &circle, &design, &s, t).unwrap();
        worst = worst.max(common::check_identity(&g, &design.alpha));
    }
    // Far inside the tolerance of `tvsmc check`: what it measures is round-off.
    assert!(
        worst <= 1e-3 * common::TOL,
        "largest relative residual of (26): {worst:e}"
    );
}

#[test]
fn lambda_is_diag_lambda_and_c_tilde_is_inertia_weighted() {
    let (plant, circle, _) = setup();
    let design = Design {
        lambda: vec![1.5, -0.7],
        alpha: vec![vec![100.0, 20.0]; 2],
    };
    let s = analyze(&plant, &circle, 0.0).unwrap();
    for k in 0..50 {
        let t = k as f64 * 0.2;
        let g = gains_at(&plant, &circle, &design, &s, t).unwrap();
        let l = &g.lambda;
        assert!((l.get(0, 0) - 1.5).abs() < 1e-12 && (l.get(1, 1) + 0.7).abs() < 1e-12);
        assert!(
            l.get(0, 1).abs() < 1e-12 && l.get(1, 0).abs() < 1e-12,
            "{l:?}"
        );
        // ỹ_i = λ_i (row i of M(θ*)) Δθ: T rows 0 and 2 are λ_i [M_i, 0].
        let (m11, m12, m22) = plant.mass(g.xs[1]);
        let rows = [[m11, m12], [m12, m22]];
        for (i, &r) in [0usize, 2].iter().enumerate() {
            for j in 0..2 {
                let expect = design.lambda[i] * rows[i][j];
                assert!((g.t_mat.get(r, j) - expect).abs() < 1e-12);
                assert!(g.t_mat.get(r, j + 2).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn reference_follows_the_circle_with_exact_rates() {
    let (plant, circle, design) = setup();
    let s = analyze(&plant, &circle, 0.0).unwrap();
    for k in 0..20 {
        let t = k as f64 * 0.37;
        let g = gains_at(&plant, &circle, &design, &s, t).unwrap();
        let p = forward_kinematics([0.2, 0.2], [g.xs[0], g.xs[1]]);
        let want = circle.point(t);
        assert!((p[0] - want[0]).abs() < 1e-12 && (p[1] - want[1]).abs() < 1e-12);
        // End-point speed is 2πr/P.
        let [l1, l2] = [0.2, 0.2];
        let (t1, t2, w1, w2) = (g.xs[0], g.xs[1], g.xs[2], g.xs[3]);
        let vx = -l1 * t1.sin() * w1 - l2 * (t1 + t2).sin() * (w1 + w2);
        let vy = l1 * t1.cos() * w1 + l2 * (t1 + t2).cos() * (w1 + w2);
        let speed = (vx * vx + vy * vy).sqrt();
        assert!((speed - 2.0 * std::f64::consts::PI * 0.08 / 10.0).abs() < 1e-12);
    }
}
