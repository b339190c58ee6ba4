//! Each law's defining property on the nominal linear system (docs/conventions.md §3):
//! the discrete law gives σ(k+1) = (1 − η)σ(k); the continuous law gives σ̇ = −q sgn σ − kσ off
//! the surface; pole placement alone decays with the poles of p² + α1 p + α0.
//!
//! The test systems are LTI with a non-trivial T, D and Λ, for m = 1, 2 and 3 channels (n = 2m),
//! so that each branch of the solve with Λ (27) runs: 1/λ, Cramer's rule, pivoted elimination
//! (the 3-channel Λ has a zero in its top-left corner, which needs a row exchange). Pick T, Λ,
//! D, then B = T⁻¹B*Λ and A = T⁻¹A*T + BΛ⁻¹D, so that under Δu = Λ⁻¹(−DΔx + v) the closed loop
//! is exactly ω̇ = A*ω + B*v with ω = TΔx (26), (29).

use tvsmc_runtime::gains::Gains;
use tvsmc_runtime::law::discrete::zoh;
use tvsmc_runtime::law::{sgn, ContinuousSmc, DiscreteSmc, Law, PolePlacement};

type Mat = Vec<Vec<f64>>;

fn mul(a: &Mat, b: &Mat) -> Mat {
    (0..a.len())
        .map(|i| {
            (0..b[0].len())
                .map(|j| (0..b.len()).map(|k| a[i][k] * b[k][j]).sum())
                .collect()
        })
        .collect()
}

fn add(a: &Mat, b: &Mat) -> Mat {
    a.iter()
        .zip(b)
        .map(|(r, s)| r.iter().zip(s).map(|(x, y)| x + y).collect())
        .collect()
}

fn inv(a: &Mat) -> Mat {
    // Gauss–Jordan with partial pivoting (test helper).
    let n = a.len();
    let mut m: Mat = (0..n)
        .map(|i| {
            let mut r = a[i].clone();
            r.extend((0..n).map(|j| if i == j { 1.0 } else { 0.0 }));
            r
        })
        .collect();
    for c in 0..n {
        let p = (c..n)
            .max_by(|&x, &y| m[x][c].abs().partial_cmp(&m[y][c].abs()).unwrap())
            .unwrap();
        m.swap(c, p);
        let d = m[c][c];
        for v in m[c].iter_mut() {
            *v /= d;
        }
        for r in 0..n {
            if r != c {
                let f = m[r][c];
                let row = m[c].clone();
                for (v, w) in m[r].iter_mut().zip(row) {
                    *v -= f * w;
                }
            }
        }
    }
    m.into_iter().map(|r| r[n..].to_vec()).collect()
}

fn flat(a: &Mat) -> Vec<f64> {
    a.concat()
}

/// A_i* of (21) for μ_i = 2, written out here (not the runtime's) so the test system is
/// independent of the code under test.
fn a_star(alpha: [f64; 2]) -> [[f64; 2]; 2] {
    [[0.0, 1.0], [-alpha[0], -alpha[1]]]
}

/// A test system: its gains and the α its A was built for.
struct System {
    g: Gains,
    alpha: Vec<[f64; 2]>,
}

impl System {
    fn m(&self) -> usize {
        self.alpha.len()
    }

    /// Λ⁻¹(−D x + v) (27) by the test's own inverse.
    fn feedback(&self, x: &[f64], v: &[f64]) -> Vec<f64> {
        let (n, m) = self.g.dims();
        let lambda: Mat = (0..m)
            .map(|i| (0..m).map(|j| self.g.lambda(i, j)).collect())
            .collect();
        let li = inv(&lambda);
        let r: Vec<f64> = (0..m)
            .map(|i| v[i] - (0..n).map(|k| self.g.d(i, k) * x[k]).sum::<f64>())
            .collect();
        (0..m)
            .map(|i| (0..m).map(|j| li[i][j] * r[j]).sum())
            .collect()
    }

    fn xdot(&self, x: &[f64], du: &[f64]) -> Vec<f64> {
        let (n, m) = self.g.dims();
        (0..n)
            .map(|i| {
                (0..n).map(|k| self.g.a(i, k) * x[k]).sum::<f64>()
                    + (0..m).map(|j| self.g.b(i, j) * du[j]).sum::<f64>()
            })
            .collect()
    }

    fn omega(&self, x: &[f64]) -> Vec<f64> {
        let n = self.g.n();
        (0..n)
            .map(|i| (0..n).map(|k| self.g.t(i, k) * x[k]).sum())
            .collect()
    }

    /// RK4 of ẋ = A x + B u(x).
    fn rk4_with(&self, x: &[f64], h: f64, mut u: impl FnMut(&[f64]) -> Vec<f64>) -> Vec<f64> {
        let mut f = |x: &[f64]| self.xdot(x, &u(x));
        let add = |x: &[f64], k: &[f64], s: f64| -> Vec<f64> {
            x.iter().zip(k).map(|(x, k)| x + s * k).collect()
        };
        let k1 = f(x);
        let k2 = f(&add(x, &k1, h / 2.0));
        let k3 = f(&add(x, &k2, h / 2.0));
        let k4 = f(&add(x, &k3, h));
        (0..x.len())
            .map(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
            .collect()
    }

    /// RK4 of ẋ = A x + B Λ⁻¹(−D x + v) with v held.
    fn rk4(&self, x: &[f64], v: &[f64], h: f64) -> Vec<f64> {
        self.rk4_with(x, h, |x| self.feedback(x, v))
    }
}

/// T = [c̃_i⁰; c̃_i¹] with the structure of a mechanical plant, c̃_i⁰ = [M_i, 0],
/// c̃_i¹ = [Ṁ_i, M_i]; then B and A from T, Λ, D and α as the module doc says.
fn system(mass: Mat, mass_dot: Mat, lambda: Mat, d: Mat, alpha: Vec<[f64; 2]>) -> System {
    let m = alpha.len();
    let n = 2 * m;
    let mut t = vec![vec![0.0; n]; n];
    let mut astar = vec![vec![0.0; n]; n];
    // B*Λ: row 2i + 1 is row i of Λ.
    let mut bsl = vec![vec![0.0; m]; n];
    for i in 0..m {
        for j in 0..m {
            t[2 * i][j] = mass[i][j];
            t[2 * i + 1][j] = mass_dot[i][j];
            t[2 * i + 1][m + j] = mass[i][j];
        }
        let a = a_star(alpha[i]);
        for r in 0..2 {
            for c in 0..2 {
                astar[2 * i + r][2 * i + c] = a[r][c];
            }
        }
        bsl[2 * i + 1] = lambda[i].clone();
    }
    let ti = inv(&t);
    let b = mul(&ti, &bsl);
    let a = add(
        &mul(&mul(&ti, &astar), &t),
        &mul(&b, &mul(&inv(&lambda), &d)),
    );
    let g = Gains::from_row_major(
        n,
        m,
        &vec![0.0; n],
        &vec![0.0; m],
        &flat(&a),
        &flat(&b),
        &flat(&t),
        &flat(&d),
        &flat(&lambda),
    );
    System { g, alpha }
}

/// m = 1, 2, 3.
fn systems() -> Vec<System> {
    vec![
        system(
            vec![vec![0.5]],
            vec![vec![0.01]],
            vec![vec![1.7]],
            vec![vec![50.0, 3.0]],
            vec![[64.0, 16.0]],
        ),
        system(
            vec![vec![0.34, 0.07], vec![0.07, 0.0455]],
            vec![vec![0.004, 0.002], vec![0.002, 0.001]],
            vec![vec![1.3, 0.2], vec![-0.1, 0.8]],
            vec![vec![34.0, 7.2, 6.8, 1.4], vec![7.2, 4.5, 1.4, 0.9]],
            vec![[100.0, 20.0]; 2],
        ),
        system(
            vec![
                vec![0.34, 0.07, 0.02],
                vec![0.07, 0.0455, 0.01],
                vec![0.02, 0.01, 0.03],
            ],
            vec![
                vec![0.004, 0.002, 0.001],
                vec![0.002, 0.001, 0.0005],
                vec![0.001, 0.0005, 0.0002],
            ],
            vec![
                vec![0.0, 0.9, 0.2],
                vec![1.1, 0.1, -0.3],
                vec![0.2, -0.4, 0.7],
            ],
            vec![
                vec![34.0, 7.2, 1.0, 6.8, 1.4, 0.3],
                vec![7.2, 4.5, -2.0, 1.4, 0.9, 0.1],
                vec![-1.0, 3.0, 9.0, 0.2, -0.5, 1.8],
            ],
            vec![[100.0, 20.0], [64.0, 16.0], [225.0, 30.0]],
        ),
    ]
}

/// A state of `sys` from a fixed pattern (off the sliding surfaces).
fn state(sys: &System, k: usize) -> Vec<f64> {
    let pattern = [
        [0.05, -0.05, 0.1, 0.2, 0.03, -0.4],
        [-0.01, 0.03, -0.4, 0.0, 0.02, 0.1],
        [0.2, 0.1, 0.0, -1.0, -0.06, 0.5],
    ];
    let m = sys.m();
    // Positions first, then rates: x = (q, q̇).
    let p = &pattern[k % 3];
    (0..m)
        .map(|i| p[i])
        .chain((0..m).map(|i| p[3 + i]))
        .collect()
}

#[test]
fn test_systems_are_equivalent_to_a_star() {
    // T(A − BΛ⁻¹D)T⁻¹ = A*: check ω̇ = A*ω for a few states.
    for sys in systems() {
        for k in 0..3 {
            let x = state(&sys, k);
            let w = sys.omega(&x);
            let wd = sys.omega(&sys.xdot(&x, &sys.feedback(&x, &vec![0.0; sys.m()])));
            for (i, &alpha) in sys.alpha.iter().enumerate() {
                let a = a_star(alpha);
                for r in 0..2 {
                    let expect = a[r][0] * w[2 * i] + a[r][1] * w[2 * i + 1];
                    assert!((wd[2 * i + r] - expect).abs() < 1e-12, "{wd:?}");
                }
            }
        }
    }
}

#[test]
fn feedback_solves_with_lambda_on_every_branch() {
    // Pole placement alone is Δu = −Λ⁻¹DΔx: against the test's own inverse for m = 1, 2, 3
    // (m = 3 pivots: Λ_00 = 0).
    for sys in systems() {
        let mut law = PolePlacement::with_channels(sys.m());
        let mut out = law.output();
        for k in 0..3 {
            let x = state(&sys, k);
            law.control(0.0, &sys.g, &x, &mut out);
            let want = sys.feedback(&x, &vec![0.0; sys.m()]);
            for (got, want) in out.du.iter().zip(&want) {
                assert!(
                    (got - want).abs() <= 1e-13 * (1.0 + want.abs()),
                    "m = {}: {:?} vs {want:?}",
                    sys.m(),
                    out.du
                );
            }
            assert!(out.v.iter().chain(&out.sigma).all(|&s| s == 0.0));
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
    // Three channels with their own α, ξ0 and η.
    let alpha = [[100.0, 20.0], [64.0, 16.0], [225.0, 30.0]];
    for eta in [0.3, 1.0, 1.5, 1.9] {
        for xi0 in [-0.9, 0.0, 0.5] {
            let etas = [eta, 1.0, 2.0 - eta];
            let xi0s = [xi0, -xi0, 0.25];
            let law = DiscreteSmc::from_slices(&alpha, &xi0s, &etas, 0.01).unwrap();
            let mut w = [[0.02, -0.3], [-0.004, 0.05], [0.01, 0.2]];
            let mut sigma: [f64; 3] = std::array::from_fn(|i| law.channel_list()[i].sigma(w[i]));
            for _ in 0..8 {
                for i in 0..3 {
                    let v = law.channel_list()[i].law(w[i]);
                    let (phi, gamma) = law.channel_list()[i].discretization();
                    let wi = w[i];
                    w[i] = [
                        phi[0][0] * wi[0] + phi[0][1] * wi[1] + gamma[0] * v,
                        phi[1][0] * wi[0] + phi[1][1] * wi[1] + gamma[1] * v,
                    ];
                    let next = law.channel_list()[i].sigma(w[i]);
                    let want = (1.0 - etas[i]) * sigma[i];
                    assert!(
                        (next - want).abs() <= 1e-12 * (1.0 + sigma[i].abs()),
                        "channel {i} η {} ξ0 {}: {next} vs {want}",
                        etas[i],
                        xi0s[i]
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
    let law = DiscreteSmc::from_slices(&[[100.0, 20.0]; 2], &[xi0; 2], &[1.0; 2], 0.01).unwrap();
    let mut w = [0.02, -0.3];
    let (phi, gamma) = law.channel_list()[0].discretization();
    let step = |w: [f64; 2]| {
        let v = law.channel_list()[0].law(w);
        [
            phi[0][0] * w[0] + phi[0][1] * w[1] + gamma[0] * v,
            phi[1][0] * w[0] + phi[1][1] * w[1] + gamma[1] * v,
        ]
    };
    w = step(w);
    assert!(law.channel_list()[0].sigma(w).abs() < 1e-15);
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
    // −Λ⁻¹DΔx part recomputed continuously and v held over Ts; m = 1, 2, 3.
    let ts = 0.01;
    for sys in systems() {
        let m = sys.m();
        for eta in [1.0, 1.5] {
            let mut law =
                DiscreteSmc::from_slices(&sys.alpha, &vec![-0.9; m], &vec![eta; m], ts).unwrap();
            let mut out = law.output();
            let mut x = state(&sys, 0);
            let mut prev: Option<Vec<f64>> = None;
            for k in 0..6 {
                let t = k as f64 * ts;
                law.control(t, &sys.g, &x, &mut out);
                if let Some(p) = &prev {
                    for (i, pi) in p.iter().enumerate() {
                        let want = (1.0 - eta) * pi;
                        assert!(
                            (out.sigma[i] - want).abs() < 1e-9 * (1.0 + pi.abs()),
                            "m {m} η {eta} k {k} channel {i}: {} vs {want}",
                            out.sigma[i]
                        );
                    }
                }
                prev = Some(out.sigma.clone());
                // Between samples the law must keep v (a tick inside the period does not
                // resample).
                let held: Vec<f64> = law.channel_list().iter().map(|c| c.held()).collect();
                law.control(t + ts / 2.0, &sys.g, &vec![0.0; 2 * m], &mut out);
                assert_eq!(out.v, held);
                for _ in 0..1000 {
                    x = sys.rk4(&x, &held, ts / 1000.0);
                }
            }
        }
    }
}

#[test]
fn continuous_law_gives_the_reaching_law_off_the_surface() {
    for sys in systems() {
        let m = sys.m();
        let (s0, q, k) = (
            &[10.0, 4.0, 7.0][..m],
            &[0.7, 1.3, 0.4][..m],
            &[5.0, 12.0, 3.0][..m],
        );
        for phi in [0.0, 1e-3] {
            let mut law = ContinuousSmc::from_slices(&sys.alpha, s0, q, k, &vec![phi; m]);
            let mut out = law.output();
            for n in 0..3 {
                let x = state(&sys, n);
                law.control(0.0, &sys.g, &x, &mut out);
                let wd = sys.omega(&sys.xdot(&x, &out.du));
                for i in 0..m {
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
                        "m {m} channel {i}: σ̇ {sd} vs {want}"
                    );
                    assert!(sig.abs() > 1e-6, "the test states are off the surface");
                }
            }
        }
    }
}

#[test]
fn pole_placement_alone_decays_with_the_double_pole_of_each_channel() {
    // α(p) = (p + a)², a = α1/2: ω(t) = e^{−at}(ω(0) + (ω̇(0) + a ω(0)) t).
    for sys in systems() {
        let mut law = PolePlacement::with_channels(sys.m());
        let mut out = law.output();
        let mut x = state(&sys, 0);
        let w0 = sys.omega(&x);
        let h = 1e-4;
        for n in 1..=5000 {
            // The law itself closes the loop at every RK4 stage.
            x = sys.rk4_with(&x, h, |x| {
                law.control(0.0, &sys.g, x, &mut out);
                out.du.clone()
            });
            if n % 500 == 0 {
                let t = n as f64 * h;
                let w = sys.omega(&x);
                for (i, alpha) in sys.alpha.iter().enumerate() {
                    let a = alpha[1] / 2.0;
                    assert_eq!(alpha[0], a * a, "a double pole");
                    let (p, d) = (w0[2 * i], w0[2 * i + 1]);
                    let want = (-a * t).exp() * (p + (d + a * p) * t);
                    let want_d = (-a * t).exp() * (d - a * (d + a * p) * t);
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
}
