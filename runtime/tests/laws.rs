//! Each law's defining property on the nominal linear system (DESIGN.md §2, issue 4):
//! the discrete law gives σ(k+1) = (1 − η)σ(k); the continuous law gives σ̇ = −q sgn σ − kσ off
//! the surface; pole placement alone decays with the poles of p² + 20p + 100.
//!
//! The test system is LTI with a non-trivial T, D and Λ: pick T, Λ, D, then
//! B = T⁻¹B*Λ and A = T⁻¹A*T + BΛ⁻¹D, so that under Δu = Λ⁻¹(−DΔx + v) the closed loop is
//! exactly ω̇ = A*ω + B*v with ω = TΔx (26), (29).

use tvsmc_runtime::gains::Gains;
use tvsmc_runtime::law::discrete::zoh;
use tvsmc_runtime::law::{sgn, ContinuousSmc, DiscreteSmc, Law, PolePlacement};

const ALPHA: [[f64; 2]; 2] = [[100.0, 20.0], [100.0, 20.0]];

type M4 = [[f64; 4]; 4];

fn mul(a: &M4, b: &M4) -> M4 {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..4).map(|k| a[i][k] * b[k][j]).sum()))
}

fn inv4(a: &M4) -> M4 {
    // Gauss–Jordan with partial pivoting (test helper).
    let mut m: Vec<Vec<f64>> = (0..4)
        .map(|i| {
            let mut r = a[i].to_vec();
            r.extend((0..4).map(|j| if i == j { 1.0 } else { 0.0 }));
            r
        })
        .collect();
    for c in 0..4 {
        let p = (c..4)
            .max_by(|&x, &y| m[x][c].abs().partial_cmp(&m[y][c].abs()).unwrap())
            .unwrap();
        m.swap(c, p);
        let d = m[c][c];
        for v in m[c].iter_mut() {
            *v /= d;
        }
        for r in 0..4 {
            if r != c {
                let f = m[r][c];
                let row = m[c].clone();
                for (v, w) in m[r].iter_mut().zip(row) {
                    *v -= f * w;
                }
            }
        }
    }
    std::array::from_fn(|i| std::array::from_fn(|j| m[i][4 + j]))
}

/// The test system: gains and (A, B).
/// A_i* of (21) for μ_i = 2, written out here (not the runtime's) so the test system is
/// independent of the code under test.
fn a_star(alpha: [f64; 2]) -> [[f64; 2]; 2] {
    [[0.0, 1.0], [-alpha[0], -alpha[1]]]
}

/// Λ⁻¹(−D x + v) (27) by the explicit 2×2 inverse.
fn feedback(g: &Gains, x: &[f64; 4], v: [f64; 2]) -> [f64; 2] {
    let l = &g.lambda;
    let det = l[0][0] * l[1][1] - l[0][1] * l[1][0];
    let r: [f64; 2] = std::array::from_fn(|i| v[i] - (0..4).map(|k| g.d[i][k] * x[k]).sum::<f64>());
    [
        (l[1][1] * r[0] - l[0][1] * r[1]) / det,
        (l[0][0] * r[1] - l[1][0] * r[0]) / det,
    ]
}

fn system() -> Gains {
    let t: M4 = [
        [0.34, 0.07, 0.0, 0.0],
        [0.004, 0.002, 0.34, 0.07],
        [0.07, 0.0455, 0.0, 0.0],
        [0.002, 0.001, 0.07, 0.0455],
    ];
    let lambda = [[1.3, 0.2], [-0.1, 0.8]];
    let d = [[34.0, 7.2, 6.8, 1.4], [7.2, 4.5, 1.4, 0.9]];
    let ti = inv4(&t);
    let mut astar = [[0.0; 4]; 4];
    for i in 0..2 {
        let a = a_star(ALPHA[i]);
        for r in 0..2 {
            for c in 0..2 {
                astar[2 * i + r][2 * i + c] = a[r][c];
            }
        }
    }
    // B*Λ: rows 1 and 3 are the rows of Λ.
    let bsl: [[f64; 2]; 4] = [[0.0; 2], lambda[0], [0.0; 2], lambda[1]];
    let b: [[f64; 2]; 4] = std::array::from_fn(|i| {
        std::array::from_fn(|j| (0..4).map(|k| ti[i][k] * bsl[k][j]).sum())
    });
    // BΛ⁻¹D.
    let det = lambda[0][0] * lambda[1][1] - lambda[0][1] * lambda[1][0];
    let li = [
        [lambda[1][1] / det, -lambda[0][1] / det],
        [-lambda[1][0] / det, lambda[0][0] / det],
    ];
    let lid: [[f64; 4]; 2] =
        std::array::from_fn(|i| std::array::from_fn(|j| li[i][0] * d[0][j] + li[i][1] * d[1][j]));
    let tat = mul(&mul(&ti, &astar), &t);
    let a: M4 = std::array::from_fn(|i| {
        std::array::from_fn(|j| tat[i][j] + b[i][0] * lid[0][j] + b[i][1] * lid[1][j])
    });
    Gains {
        xs: [0.0; 4],
        us: [0.0; 2],
        a,
        b,
        t,
        d,
        lambda,
    }
}

fn xdot(g: &Gains, x: &[f64; 4], du: [f64; 2]) -> [f64; 4] {
    std::array::from_fn(|i| {
        (0..4).map(|k| g.a[i][k] * x[k]).sum::<f64>() + g.b[i][0] * du[0] + g.b[i][1] * du[1]
    })
}

fn omega(g: &Gains, x: &[f64; 4]) -> [f64; 4] {
    std::array::from_fn(|i| (0..4).map(|k| g.t[i][k] * x[k]).sum())
}

/// RK4 of ẋ = A x + B Λ⁻¹(−D x + v) with v held.
fn rk4(g: &Gains, x: &[f64; 4], v: [f64; 2], h: f64) -> [f64; 4] {
    rk4_with(g, x, h, |x| feedback(g, x, v))
}

/// RK4 of ẋ = A x + B u(x).
fn rk4_with(g: &Gains, x: &[f64; 4], h: f64, mut u: impl FnMut(&[f64; 4]) -> [f64; 2]) -> [f64; 4] {
    let mut f = |x: &[f64; 4]| xdot(g, x, u(x));
    let add = |x: &[f64; 4], k: &[f64; 4], s: f64| -> [f64; 4] {
        std::array::from_fn(|i| x[i] + s * k[i])
    };
    let k1 = f(x);
    let k2 = f(&add(x, &k1, h / 2.0));
    let k3 = f(&add(x, &k2, h / 2.0));
    let k4 = f(&add(x, &k3, h));
    std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

#[test]
fn test_system_is_equivalent_to_a_star() {
    // T(A − BΛ⁻¹D)T⁻¹ = A*: check ω̇ = A*ω for a few states.
    let g = system();
    let x = [0.01, -0.02, 0.3, 0.1];
    let w = omega(&g, &x);
    let wd = omega(&g, &xdot(&g, &x, feedback(&g, &x, [0.0; 2])));
    for i in 0..2 {
        let a = a_star(ALPHA[i]);
        for r in 0..2 {
            let expect = a[r][0] * w[2 * i] + a[r][1] * w[2 * i + 1];
            assert!((wd[2 * i + r] - expect).abs() < 1e-12, "{wd:?}");
        }
    }
}

#[test]
fn zoh_matches_the_closed_form_for_a_double_pole() {
    // α(p) = (p + a)²: e^{At} = e^{−at}[[1 + at, t], [−a²t, 1 − at]], Γ = ∫ e^{−as}(s, 1 − as) ds.
    for (a, ts) in [(10.0, 0.01), (10.0, 0.5), (3.0, 0.001), (40.0, 2.0)] {
        let (phi, gamma) = zoh(a_star([a * a, 2.0 * a]), ts);
        let e = (-a * ts).exp();
        let want_phi = [
            [e * (1.0 + a * ts), e * ts],
            [-a * a * ts * e, e * (1.0 - a * ts)],
        ];
        let g0 = (1.0 - e * (1.0 + a * ts)) / (a * a);
        let g1 = ts * e;
        for r in 0..2 {
            for c in 0..2 {
                assert!(
                    (phi[r][c] - want_phi[r][c]).abs() <= 1e-14 * (1.0 + a * ts),
                    "{phi:?}"
                );
            }
        }
        // Normwise: scaling and squaring is accurate to a few ε of ‖Γ‖ (entries far below that,
        // like e^{−80} for a·Ts = 80, are not resolved relatively; each squaring adds a few ε, so
        // a large ‖A Ts‖ costs digits). The closed form of Γ0 itself
        // cancels for small a·Ts: allow its rounding, ~ε/a².
        let norm = g0.abs().max(g1.abs());
        let tol = if a * ts <= 1.0 { 1e-14 } else { 1e-12 } * norm + 4.0 * f64::EPSILON / (a * a);
        assert!(
            (gamma[0] - g0).abs() <= tol && (gamma[1] - g1).abs() <= tol,
            "{gamma:?} vs {g0}, {g1}"
        );
        if a * ts <= 1.0 {
            // In the range of practical Ts, relative accuracy on each entry.
            assert!((gamma[1] - g1).abs() <= 1e-14 * g1.abs(), "{gamma:?} {g1}");
        }
    }
}

#[test]
fn discrete_law_gives_one_minus_eta_on_the_exact_discretization() {
    for eta in [0.3, 1.0, 1.5, 1.9] {
        for xi0 in [-0.9, 0.0, 0.5] {
            let law = DiscreteSmc::new(ALPHA, [xi0, xi0], [eta, eta], 0.01).unwrap();
            let mut w = [[0.02, -0.3], [-0.004, 0.05]];
            let mut sigma: [f64; 2] = std::array::from_fn(|i| law.sigma(i, w[i]));
            for _ in 0..8 {
                for i in 0..2 {
                    let v = law.channel_law(i, w[i]);
                    let (phi, gamma) = law.discretization(i);
                    let wi = w[i];
                    w[i] = [
                        phi[0][0] * wi[0] + phi[0][1] * wi[1] + gamma[0] * v,
                        phi[1][0] * wi[0] + phi[1][1] * wi[1] + gamma[1] * v,
                    ];
                    let next = law.sigma(i, w[i]);
                    let want = (1.0 - eta) * sigma[i];
                    assert!(
                        (next - want).abs() <= 1e-12 * (1.0 + sigma[i].abs()),
                        "η {eta} ξ0 {xi0}: {next} vs {want}"
                    );
                    sigma[i] = next;
                }
            }
        }
    }
}

#[test]
fn discrete_surface_has_its_pole_at_minus_xi0() {
    // On the surface (η = 1, from the second sample on) the companion coordinate ω̃1 evolves as
    // ω̃1(k+1) = −ξ0 ω̃1(k): check the ratio of successive sampled states along the sliding motion.
    let xi0 = -0.8;
    let law = DiscreteSmc::new(ALPHA, [xi0; 2], [1.0; 2], 0.01).unwrap();
    let mut w = [0.02, -0.3];
    let (phi, gamma) = law.discretization(0);
    let step = |w: [f64; 2]| {
        let v = law.channel_law(0, w);
        [
            phi[0][0] * w[0] + phi[0][1] * w[1] + gamma[0] * v,
            phi[1][0] * w[0] + phi[1][1] * w[1] + gamma[1] * v,
        ]
    };
    w = step(w);
    assert!(law.sigma(0, w).abs() < 1e-15);
    let mut prev = w;
    for _ in 0..5 {
        let next = step(prev);
        assert!(
            (next[0] / prev[0] - (-xi0)).abs() < 1e-9,
            "{:?} {:?}",
            next,
            prev
        );
        prev = next;
    }
}

#[test]
fn discrete_law_in_the_loop_with_zoh_and_fast_pole_placement() {
    // The full law object (sample clock, hold) on the x system, integrated finely with the
    // −Λ⁻¹DΔx part recomputed continuously and v held over Ts.
    let g = system();
    let ts = 0.01;
    for eta in [1.0, 1.5] {
        let mut law = DiscreteSmc::new(ALPHA, [-0.9; 2], [eta; 2], ts).unwrap();
        let mut x = [0.05, -0.05, 0.1, 0.2];
        let mut prev: Option<[f64; 2]> = None;
        for k in 0..6 {
            let t = k as f64 * ts;
            let out = law.control(t, &g, &x);
            if let Some(p) = prev {
                for (i, pi) in p.iter().enumerate() {
                    let want = (1.0 - eta) * pi;
                    assert!(
                        (out.sigma[i] - want).abs() < 1e-9 * (1.0 + pi.abs()),
                        "η {eta} k {k}: {} vs {want}",
                        out.sigma[i]
                    );
                }
            }
            prev = Some(out.sigma);
            // Between samples the law must keep v (a tick inside the period does not resample).
            let held = law.held();
            let mid = law.control(t + ts / 2.0, &g, &[0.0; 4]);
            assert_eq!(mid.v, held);
            for _ in 0..1000 {
                x = rk4(&g, &x, held, ts / 1000.0);
            }
        }
    }
}

#[test]
fn continuous_law_gives_the_reaching_law_off_the_surface() {
    let g = system();
    let (q, k) = ([0.7, 1.3], [5.0, 12.0]);
    for phi in [0.0, 1e-3] {
        let mut law = ContinuousSmc::new(ALPHA, [10.0, 4.0], q, k, [phi; 2]);
        for x in [
            [0.05, -0.05, 0.1, 0.2],
            [-0.01, 0.03, -0.4, 0.0],
            [0.2, 0.1, 0.0, -1.0],
        ] {
            let out = law.control(0.0, &g, &x);
            let wd = omega(&g, &xdot(&g, &x, out.du));
            let s0 = [10.0, 4.0];
            for i in 0..2 {
                let sd = s0[i] * wd[2 * i] + wd[2 * i + 1];
                let sig = out.sigma[i];
                let sw = if phi > 0.0 {
                    (sig / phi).clamp(-1.0, 1.0)
                } else {
                    sgn(sig)
                };
                let want = -q[i] * sw - k[i] * sig;
                assert!(
                    (sd - want).abs() < 1e-11 * (1.0 + want.abs()),
                    "σ̇ {sd} vs {want}"
                );
                assert!(sig.abs() > 1e-6, "the test states are off the surface");
            }
        }
    }
}

#[test]
fn pole_placement_alone_decays_with_the_double_pole_at_minus_ten() {
    // ω̈ + 20ω̇ + 100ω = 0: ω(t) = e^{−10t}(ω(0) + (ω̇(0) + 10 ω(0)) t).
    let g = system();
    let mut law = PolePlacement;
    let mut x = [0.05, -0.05, 0.1, 0.2];
    let w0 = omega(&g, &x);
    let h = 1e-4;
    for n in 1..=5000 {
        // The law itself closes the loop at every RK4 stage.
        x = rk4_with(&g, &x, h, |x| law.control(0.0, &g, x).du);
        if n % 500 == 0 {
            let t = n as f64 * h;
            let w = omega(&g, &x);
            for i in 0..2 {
                let (a, b) = (w0[2 * i], w0[2 * i + 1]);
                let want = (-10.0 * t).exp() * (a + (b + 10.0 * a) * t);
                let want_d = (-10.0 * t).exp() * (b - 10.0 * (b + 10.0 * a) * t);
                assert!(
                    (w[2 * i] - want).abs() < 1e-10,
                    "t {t}: {} vs {want}",
                    w[2 * i]
                );
                assert!(
                    (w[2 * i + 1] - want_d).abs() < 1e-9,
                    "t {t}: {} vs {want_d}",
                    w[2 * i + 1]
                );
            }
        }
    }
}
