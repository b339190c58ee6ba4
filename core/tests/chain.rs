//! The spatial dynamics of a serial chain (`tvsmc_core::chain`): structure (M symmetric positive
//! definite, CRBA = RNEA columns, rnea = M q̈ + h), energy conservation along a free motion under
//! gravity, and Pinocchio's values for Panda and UR5 (`tests/data/pinocchio/*.json`, written by
//! `tools/pinocchio_fixtures.py`): M, rnea, ∂τ/∂q and ∂τ/∂q̇ (dual numbers here), tip position;
//! the closed-form linearization of a mechanical plant against dual numbers through f.

use nalgebra::DMatrix;
use num_dual::Dual64;
use serde::Deserialize;
use tvsmc_core::arm::ArmParams;
use tvsmc_core::chain::{ChainParams, JointKind, Link, Placement, SerialChain};
use tvsmc_core::closed_form::{
    inverse_dynamics_partials, inverse_dynamics_partials_along, mechanical_gains,
};
use tvsmc_core::jet::Jet;
use tvsmc_core::numeric::{analyze, gains_at, gains_from_jets, rows_of, RowsMethod};
use tvsmc_core::placement::{rates, try_place_rows, values, Design};
use tvsmc_core::plant::{linearize, linearize_mechanical, mechanical_reference, Mechanical, Plant};
use tvsmc_core::reference::{Circle, JointReference, JointSine};
use tvsmc_core::spatial::{dot, mat_vec, Axis};

/// Uniform in [lo, hi) (xorshift).
struct Rng(u64);

impl Rng {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
    fn vec(&mut self, n: usize, r: f64) -> Vec<f64> {
        (0..n).map(|_| self.next(-r, r)).collect()
    }
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = dot(&v, &v).sqrt();
    v.map(|x| x / n)
}

fn rotation(axis: [f64; 3], q: f64) -> [[f64; 3]; 3] {
    Axis::new(unit(axis)).rotation(q.sin(), q.cos())
}

fn link(
    kind: JointKind,
    placement: Placement,
    axis: [f64; 3],
    mass: f64,
    com: [f64; 3],
    armature: f64,
) -> Link {
    Link {
        joint: String::new(),
        kind,
        placement,
        axis: unit(axis),
        mass,
        com,
        inertia: [
            [0.03 * mass, 0.002, -0.001],
            [0.002, 0.025 * mass, 0.0015],
            [-0.001, 0.0015, 0.02 * mass],
        ],
        armature,
    }
}

/// Five joints: axis-aligned and oblique revolute axes, a prismatic joint along an oblique
/// axis, rotated placements, a zero offset, armature on two joints, oblique gravity.
fn general() -> ChainParams {
    use JointKind::{Prismatic, Revolute};
    let at = |rotation, translation| Placement {
        rotation,
        translation,
    };
    let id = Placement::IDENTITY.rotation;
    ChainParams {
        links: vec![
            link(
                Revolute,
                at(id, [0.0, 0.0, 0.3]),
                [0.0, 0.0, 1.0],
                3.0,
                [0.01, 0.02, -0.1],
                0.05,
            ),
            link(
                Revolute,
                at(rotation([1.0, 1.0, 0.0], 0.7), [0.1, -0.05, 0.2]),
                [0.3, -0.5, 0.8],
                2.0,
                [0.15, 0.0, 0.03],
                0.0,
            ),
            link(
                Prismatic,
                at(rotation([1.0, 0.0, 0.0], -1.2), [0.0, 0.25, 0.0]),
                [0.2, 0.9, -0.4],
                1.5,
                [0.0, 0.05, 0.1],
                0.3,
            ),
            link(
                Revolute,
                at(rotation([-0.4, 0.1, 0.9], 1.9), [0.2, 0.0, 0.05]),
                [1.0, 0.0, 0.0],
                0.8,
                [0.05, -0.02, 0.0],
                0.0,
            ),
            link(
                Revolute,
                Placement::IDENTITY,
                [0.0, 1.0, 0.0],
                0.3,
                [0.0, 0.0, 0.04],
                0.0,
            ),
        ],
        gravity: [0.5, -1.0, -9.7],
        tip: Placement {
            translation: [0.0, 0.0, 0.1],
            ..Placement::IDENTITY
        },
    }
}

/// max |a − b| / max |b|.
fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let err = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    err / scale
}

fn split(x: &[f64]) -> (&[f64], &[f64]) {
    x.split_at(x.len() / 2)
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_and_equals_rnea_columns() {
    let chain = general().model::<f64>();
    let n = chain.dof();
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    for _ in 0..50 {
        let q = rng.vec(n, 3.0);
        let m = chain.mass(&q);
        assert_eq!(m, m.transpose(), "M is symmetric");
        let eig = DMatrix::from_row_slice(n, n, &m.values()).symmetric_eigen();
        assert!(eig.eigenvalues.min() > 0.0, "M is positive definite");
        let cols = chain.mass_by_columns(&q);
        assert!(
            rel_err(&m.values(), &cols.values()) < 1e-14,
            "CRBA = columns"
        );
        assert_eq!(chain.mass_matrix(&q), m, "Mechanical::mass_matrix is CRBA");
    }
}

#[test]
fn rnea_is_mass_times_acceleration_plus_bias() {
    let chain = general().model::<f64>();
    let n = chain.dof();
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for _ in 0..50 {
        let (q, qd, qdd) = (rng.vec(n, 3.0), rng.vec(n, 2.0), rng.vec(n, 2.0));
        let h = chain.bias(&q, &qd);
        let zero = vec![0.0; n];
        assert_eq!(h, chain.rnea(&q, &qd, &zero), "h = rnea(q, q̇, 0)");
        let mq = chain.mass(&q).mul_vec(&qdd);
        let sum: Vec<f64> = mq.iter().zip(&h).map(|(a, b)| a + b).collect();
        assert!(rel_err(&chain.rnea(&q, &qd, &qdd), &sum) < 1e-13);
        assert_eq!(
            chain.inverse_dynamics(&q, &qd, &qdd),
            chain.rnea(&q, &qd, &qdd)
        );
        // f inverts it: f(x, rnea(q, q̇, q̈)) = (q̇, q̈)
        let x: Vec<f64> = q.iter().chain(&qd).copied().collect();
        let fx = chain.f(&x, &chain.rnea(&q, &qd, &qdd));
        assert_eq!(&fx[..n], &qd[..]);
        assert!(rel_err(&fx[n..], &qdd) < 1e-12);
    }
}

/// ½ q̇ᵀ M q̇ − Σ m_i g · c_i(q), c_i the centre of mass of body i in the root frame.
fn energy(params: &ChainParams, chain: &SerialChain<f64>, x: &[f64]) -> f64 {
    let (q, qd) = split(x);
    let kinetic = 0.5 * dot_n(qd, &chain.mass(q).mul_vec(qd));
    let potential: f64 = chain
        .frames(q)
        .iter()
        .zip(&params.links)
        .map(|(frame, l)| -l.mass * dot(&params.gravity, &frame.act_point(&l.com)))
        .sum();
    kinetic + potential
}

fn dot_n(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn rk4(chain: &SerialChain<f64>, x: &[f64], dt: f64) -> Vec<f64> {
    let u = vec![0.0; chain.dof()];
    let at = |x: &[f64], k: &[f64], h: f64| -> Vec<f64> {
        x.iter().zip(k).map(|(a, b)| a + h * b).collect()
    };
    let k1 = chain.f(x, &u);
    let k2 = chain.f(&at(x, &k1, dt / 2.0), &u);
    let k3 = chain.f(&at(x, &k2, dt / 2.0), &u);
    let k4 = chain.f(&at(x, &k3, dt), &u);
    (0..x.len())
        .map(|i| x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
        .collect()
}

/// The largest |E(t) − E(0)| over `duration` of free motion under gravity, RK4 at step dt.
fn energy_drift(params: &ChainParams, x0: &[f64], duration: f64, dt: f64) -> f64 {
    let chain = params.model::<f64>();
    let e0 = energy(params, &chain, x0);
    let mut x = x0.to_vec();
    let mut drift = 0.0f64;
    for _ in 0..(duration / dt).round() as usize {
        x = rk4(&chain, &x, dt);
        drift = drift.max((energy(params, &chain, &x) - e0).abs());
    }
    drift
}

/// Along a free motion under gravity the energy is conserved up to RK4's error, O(dt⁴): a
/// sign error in gravity or in the velocity-product term v_i × S_i q̇_i makes it drift by joules
/// at every step size (checked by flipping each). The gyroscopic term v ×* I v does no work, so
/// its sign is caught by the comparisons with the planar arm and with Pinocchio instead.
#[test]
fn energy_is_conserved_along_a_free_motion() {
    let params = general();
    let x0 = [0.3, -0.8, 0.1, 1.2, -0.4, 1.5, -1.0, 0.6, 2.0, -1.7];
    let (coarse, fine) = (
        energy_drift(&params, &x0, 0.5, 4e-3),
        energy_drift(&params, &x0, 0.5, 2e-3),
    );
    let scale = energy(&params, &params.model(), &x0).abs();
    eprintln!("energy {scale:.3} J, drift {coarse:.2e} J at 4 ms, {fine:.2e} J at 2 ms");
    assert!(fine < 1e-9 * scale, "drift {fine} J of {scale} J");
    assert!(coarse > 10.0 * fine, "fourth order: {coarse} then {fine}");
}

/// STEP 1 on Panda and UR5 along a joint sine finds μ = (2, …, 2), the mass-matrix rows agree
/// with the general ones, and the gains satisfy identity (26).
#[test]
fn numeric_path_finds_mu_two_for_every_joint() {
    for (robot, center) in [
        ("ur5", vec![0.0, -1.2, 1.4, -1.5, -1.6, 0.0]),
        ("panda", vec![0.0, -0.3, 0.0, -2.0, 0.0, 1.6, 0.8]),
    ] {
        let plant = fixture(robot).chain().model::<f64>();
        let n = plant.dof();
        let reference = JointSine {
            center,
            amplitude: (0..n).map(|i| 0.3 + 0.05 * i as f64).collect(),
            period: (0..n).map(|i| 3.0 + 0.5 * i as f64).collect(),
            phase: (0..n).map(|i| 0.7 * i as f64).collect(),
        };
        let s = analyze(&plant, &reference, 0.0).unwrap_or_else(|e| panic!("{robot}: {e}"));
        assert_eq!(s.mu, vec![2; n], "{robot}");
        assert_eq!(s.rows, RowsMethod::MassMatrix, "{robot}");
        let design = Design::default_for(n);
        for k in 0..8 {
            let g = gains_at(&plant, &reference, &design, &s, 0.5 * k as f64).unwrap();
            let res = g.residual(&design.alpha);
            assert!(res < 1e-9, "{robot}: identity (26) at t = {}: {res}", g.t);
        }
    }
}

// ------------------------------------------------------------------ against Pinocchio

#[derive(Deserialize)]
struct FixturePlacement {
    rotation: [[f64; 3]; 3],
    translation: [f64; 3],
}

#[derive(Deserialize)]
struct FixtureLink {
    joint: String,
    kind: String,
    placement: FixturePlacement,
    axis: [f64; 3],
    mass: f64,
    com: [f64; 3],
    inertia: [[f64; 3]; 3],
}

#[derive(Deserialize)]
struct FixtureState {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Vec<f64>,
    #[serde(rename = "M")]
    m: Vec<Vec<f64>>,
    dtau_dq: Vec<Vec<f64>>,
    dtau_dv: Vec<Vec<f64>>,
    tip_position: [f64; 3],
}

#[derive(Deserialize)]
struct Fixture {
    gravity: [f64; 3],
    links: Vec<FixtureLink>,
    tip_placement: FixturePlacement,
    armature: Vec<f64>,
    states: Vec<FixtureState>,
}

fn placement(p: &FixturePlacement) -> Placement {
    Placement {
        rotation: p.rotation,
        translation: p.translation,
    }
}

impl Fixture {
    /// The chain as Pinocchio holds it (independent of URDF parsing).
    fn chain(&self) -> ChainParams {
        ChainParams {
            links: self
                .links
                .iter()
                .zip(&self.armature)
                .map(|(l, &armature)| Link {
                    joint: l.joint.clone(),
                    kind: match l.kind.as_str() {
                        "revolute" => JointKind::Revolute,
                        "prismatic" => JointKind::Prismatic,
                        k => panic!("joint kind {k}"),
                    },
                    placement: placement(&l.placement),
                    axis: l.axis,
                    mass: l.mass,
                    com: l.com,
                    inertia: l.inertia,
                    armature,
                })
                .collect(),
            gravity: self.gravity,
            tip: placement(&self.tip_placement),
        }
    }
}

fn fixture(robot: &str) -> Fixture {
    let path = format!(
        "{}/tests/data/pinocchio/{robot}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// (∂τ/∂q, ∂τ/∂q̇) row-major, column j from the ε parts of rnea with q_j (or q̇_j) seeded.
fn rnea_derivatives(chain: &SerialChain<f64>, q: &[f64], v: &[f64], a: &[f64]) -> [Vec<f64>; 2] {
    let n = q.len();
    let dual = |x: &[f64], seed: Option<usize>| -> Vec<Dual64> {
        (0..n)
            .map(|i| Dual64::new(x[i], if seed == Some(i) { 1.0 } else { 0.0 }))
            .collect()
    };
    let column = |wrt_q: bool, j: usize| -> Vec<f64> {
        let (sq, sv) = if wrt_q {
            (Some(j), None)
        } else {
            (None, Some(j))
        };
        let tau = chain.rnea(&dual(q, sq), &dual(v, sv), &dual(a, None));
        tau.iter().map(|t| t.eps).collect()
    };
    [true, false].map(|wrt_q| {
        let cols: Vec<Vec<f64>> = (0..n).map(|j| column(wrt_q, j)).collect();
        (0..n * n).map(|k| cols[k % n][k / n]).collect()
    })
}

/// (∂τ/∂q, ∂τ/∂q̇) row-major by `closed_form::inverse_dynamics_partials_along`: ∂τ/∂q̇ =
/// Ṁ + P − Pᵀ, with Ṁ along q(t) = q + v t (CRBA on jets).
fn lagrangian_derivatives(
    chain: &SerialChain<f64>,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> [Vec<f64>; 2] {
    let jq: Vec<Jet<f64, 2>> = (0..q.len())
        .map(|i| Jet::from_taylor(&[q[i], v[i]]))
        .collect();
    let mj = chain.mass_matrix(&jq);
    let m_dot =
        tvsmc_core::linalg::Mat::from_fn(q.len(), q.len(), |i, j| mj.get(i, j).derivative(1));
    let (_, dq, dv) = inverse_dynamics_partials_along(chain, q, v, a, &m_dot);
    [dq.values(), dv.values()]
}

fn against_pinocchio(robot: &str, dof: usize) {
    const TOL: f64 = 1e-10;
    let fx = fixture(robot);
    assert_eq!(fx.links.len(), dof);
    assert!(fx.states.len() >= 20);
    let chain = fx.chain().model::<f64>();
    let mut worst = [0.0f64; 7];
    for (k, s) in fx.states.iter().enumerate() {
        let flat = |m: &[Vec<f64>]| m.concat();
        let [dq, dv] = rnea_derivatives(&chain, &s.q, &s.v, &s.a);
        let [ldq, ldv] = lagrangian_derivatives(&chain, &s.q, &s.v, &s.a);
        let errs = [
            rel_err(&chain.mass(&s.q).values(), &flat(&s.m)),
            rel_err(&chain.rnea(&s.q, &s.v, &s.a), &s.tau),
            rel_err(&dq, &flat(&s.dtau_dq)),
            rel_err(&dv, &flat(&s.dtau_dv)),
            rel_err(&chain.tip_position(&s.q), &s.tip_position),
            rel_err(&ldq, &flat(&s.dtau_dq)),
            rel_err(&ldv, &flat(&s.dtau_dv)),
        ];
        for (i, (e, name)) in errs
            .iter()
            .zip([
                "M",
                "tau",
                "dtau_dq",
                "dtau_dv",
                "tip_position",
                "dtau_dq (Lagrangian)",
                "dtau_dv = Mdot + P - P^T",
            ])
            .enumerate()
        {
            assert!(
                *e <= TOL,
                "{robot} state {k}: {name} relative error {e:.2e}"
            );
            worst[i] = worst[i].max(*e);
        }
    }
    eprintln!("{robot}: worst relative errors M, tau, dtau_dq, dtau_dv, tip, Lagrangian dtau_dq, dtau_dv = {worst:?}");
}

#[test]
fn panda_matches_pinocchio() {
    against_pinocchio("panda", 7);
}

#[test]
fn ur5_matches_pinocchio() {
    against_pinocchio("ur5", 6);
}

/// The dual derivatives of rnea on the general chain agree with the mass matrix (∂τ/∂q̈ = M,
/// exact by linearity) and with the time derivative along a motion: d/dt τ(q(t), q̇(t), q̈)
/// = ∂τ/∂q q̇ + ∂τ/∂q̇ q̈ (q̈ constant), from a jet.
#[test]
fn dual_derivatives_are_consistent() {
    use tvsmc_core::Jet;
    let chain = general().model::<f64>();
    let n = chain.dof();
    let mut rng = Rng(0x1234_5678_9abc_def1);
    for _ in 0..10 {
        let (q, v, a) = (rng.vec(n, 3.0), rng.vec(n, 2.0), rng.vec(n, 2.0));
        let [dq, dv] = rnea_derivatives(&chain, &q, &v, &a);
        // q(t) = q + v t + a t²/2, q̇(t) = v + a t: the first Taylor coefficient of τ(t)
        let jq: Vec<Jet<f64, 2>> = (0..n).map(|i| Jet::from_taylor(&[q[i], v[i]])).collect();
        let jv: Vec<Jet<f64, 2>> = (0..n).map(|i| Jet::from_taylor(&[v[i], a[i]])).collect();
        let ja: Vec<Jet<f64, 2>> = a.iter().map(|&x| Jet::constant(x)).collect();
        let rate: Vec<f64> = chain
            .rnea(&jq, &jv, &ja)
            .iter()
            .map(|j| j.derivative(1))
            .collect();
        let chain_rule: Vec<f64> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| dq[i * n + j] * v[j] + dv[i * n + j] * a[j])
                    .sum()
            })
            .collect();
        assert!(rel_err(&rate, &chain_rule) < 1e-12);
    }
}

/// ∂τ/∂q̇ = Ṁ + P − Pᵀ (P = ∂(M q̇)/∂q, `closed_form::inverse_dynamics_partials_along`) equals
/// the dual numbers in q̇ of the inverse dynamics on the general chain (revolute and prismatic
/// joints, oblique axes, armatures), and its ∂τ/∂q those in q; a plant that makes no
/// Lagrangian claim (the paper's arm model) gets the dual numbers in both.
#[test]
fn lagrangian_velocity_partials_equal_the_dual_ones() {
    let chain = general().model::<f64>();
    let n = chain.dof();
    let mut rng = Rng(0x0dd_ba11_cafe_f00d);
    for _ in 0..20 {
        let (q, v, a) = (rng.vec(n, 3.0), rng.vec(n, 2.0), rng.vec(n, 2.0));
        let [dq, dv] = rnea_derivatives(&chain, &q, &v, &a);
        let [ldq, ldv] = lagrangian_derivatives(&chain, &q, &v, &a);
        assert!(rel_err(&ldq, &dq) < 1e-13, "dtau/dq");
        let e = rel_err(&ldv, &dv);
        assert!(e < 1e-12, "dtau/dqd: relative {e:.2e}");
    }
    let arm = ArmParams::paper().model::<f64>();
    assert!(arm.mass_times(&[0.1, 0.2], &[0.3, 0.4]).is_none());
    let m_dot = tvsmc_core::linalg::Mat::zeros(2, 2);
    let (q, v, a) = ([0.1, 0.2], [0.3, -0.4], [0.5, 0.6]);
    let along = inverse_dynamics_partials_along(&arm, &q, &v, &a, &m_dot);
    assert_eq!(along, inverse_dynamics_partials(&arm, &q, &v, &a));
}

#[test]
fn prismatic_joint_moves_along_its_axis() {
    let params = general();
    let chain = params.model::<f64>();
    let q = [0.4, -0.3, 0.0, 0.2, 0.1];
    let mut q2 = q;
    q2[2] = 0.35;
    // body 2's frame moves by 0.35 · (its placement in body 1) · axis, in body 1's frame
    let (f1, f2) = (chain.frames(&q), chain.frames(&q2));
    let shift: Vec<f64> = (0..3).map(|k| f2[2].trans[k] - f1[2].trans[k]).collect();
    let r1 = f1[1].rot;
    let axis_root = mat_vec(
        &r1,
        &mat_vec(&params.links[2].placement.rotation, &params.links[2].axis),
    );
    let expect: Vec<f64> = axis_root.iter().map(|a| a * 0.35).collect();
    assert!(rel_err(&shift, &expect) < 1e-14);
    assert_eq!(f1[2].rot, f2[2].rot, "a prismatic joint does not rotate");
}

// ------------------------------------------------------------------ mechanical linearization

/// max |a − b| over max |b| of f64 matrices (0 when both vanish).
fn mat_rel(a: &tvsmc_core::linalg::Mat<f64>, b: &tvsmc_core::linalg::Mat<f64>) -> f64 {
    let (a, b) = (a.values(), b.values());
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let err = a
        .iter()
        .zip(&b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    if scale == 0.0 {
        err
    } else {
        err / scale
    }
}

/// The closed form A, B of a mechanical plant (`plant::linearize_mechanical`, which the
/// numeric gains use) equals dual numbers through f (`plant::linearize`) on Panda, UR5 and the
/// paper's arm at many times, and so do the gains built on either; and the closed form of the
/// whole STEP 2–5 (`closed_form::mechanical_gains`) equals the recursion (16) on the jets.
fn mechanical_equals_general<P: Mechanical<f64>, R: JointReference<f64>>(
    what: &str,
    plant: &P,
    reference: &R,
) {
    let s = analyze(plant, reference, 0.0).unwrap_or_else(|e| panic!("{what}: {e}"));
    assert_eq!(s.rows, RowsMethod::MassMatrix, "{what}");
    assert_eq!(s.jet_len, 3, "{what}");
    let design = Design::default_for(plant.dof());
    let mut worst = 0.0f64;
    for k in 0..40 {
        let t = 0.173 * k as f64;
        let q = reference.joints(Jet::<f64, 3>::variable(t));
        let (xs, us) = mechanical_reference(plant, &q);
        let (a0, b0) = linearize(plant, &xs, &us);
        let (a1, b1) = linearize_mechanical(plant, &q);
        let rows = rows_of(plant, s.rows, &q, &a0, &b0, &s.mu, &s.order);
        let p = try_place_rows(&a0, &b0, &s.mu, &design, &rows).expect("general gains");
        let new = gains_from_jets(plant, &q, &design, &s, t);
        let cf = mechanical_gains(plant, &q, &design);
        let pairs = [
            (cf.a.clone(), values(&a0)),
            (cf.b.clone(), values(&b0)),
            (cf.t.clone(), values(&p.t)),
            (cf.t_dot.clone(), rates(&p.t)),
            (cf.d.clone(), values(&p.d)),
            (cf.lambda.clone(), values(&p.lambda)),
            (values(&a1), values(&a0)),
            (values(&b1), values(&b0)),
            (new.a.clone(), values(&a0)),
            (new.b.clone(), values(&b0)),
            (new.t_mat.clone(), values(&p.t)),
            (new.t_dot.clone(), rates(&p.t)),
            (new.d.clone(), values(&p.d)),
            (new.lambda.clone(), values(&p.lambda)),
        ];
        for (i, (x, y)) in pairs.iter().enumerate() {
            let e = mat_rel(x, y);
            assert!(
                e <= 1e-12,
                "{what}: output {i} at t = {t}: relative {e:.2e}"
            );
            worst = worst.max(e);
        }
        let xs0: Vec<f64> = xs.iter().map(|j| j.re()).collect();
        let us0: Vec<f64> = us.iter().map(|j| j.re()).collect();
        assert_eq!(cf.xs, xs0, "{what}: x* of the closed form");
        let e = rel_err(&cf.us, &us0);
        assert!(
            e <= 1e-14,
            "{what}: u* of the closed form, relative {e:.2e}"
        );
        assert_eq!((new.xs, new.us), (xs0, us0), "{what}: x*, u*");
    }
    eprintln!("{what}: closed form vs dual numbers through f, largest relative {worst:.2e}");
}

#[test]
fn mechanical_linearization_equals_the_general_one() {
    for (robot, center) in [
        ("ur5", vec![0.0, -1.2, 1.4, -1.5, -1.6, 0.0]),
        ("panda", vec![0.0, -0.3, 0.0, -2.0, 0.0, 1.6, 0.8]),
    ] {
        let plant = fixture(robot).chain().model::<f64>();
        let n = plant.dof();
        let reference = JointSine {
            center,
            amplitude: (0..n).map(|i| 0.3 + 0.05 * i as f64).collect(),
            period: (0..n).map(|i| 3.0 + 0.5 * i as f64).collect(),
            phase: (0..n).map(|i| 0.7 * i as f64).collect(),
        };
        mechanical_equals_general(robot, &plant, &reference);
    }
    let arm = ArmParams::paper().model::<f64>();
    mechanical_equals_general("arm", &arm, &Circle::paper());
}

// ------------------------------------------------------------------ chains of any length

/// A spatial chain of `n` joints (every fifth prismatic), random placements and axes, masses
/// falling from 4 kg at the root to 0.3 kg at the tip, gravity along −z.
fn long_chain(n: usize, seed: u64) -> ChainParams {
    let mut rng = Rng(seed);
    let links = (0..n)
        .map(|i| {
            let kind = if i % 5 == 3 {
                JointKind::Prismatic
            } else {
                JointKind::Revolute
            };
            let placement = Placement {
                rotation: rotation(
                    [rng.next(-1.0, 1.0), rng.next(-1.0, 1.0), 1.0],
                    rng.next(-1.5, 1.5),
                ),
                translation: [rng.next(-0.1, 0.1), rng.next(-0.1, 0.1), 0.12],
            };
            let axis = [rng.next(-1.0, 1.0), rng.next(-1.0, 1.0), rng.next(0.5, 1.0)];
            let mass = 4.0 - 3.7 * i as f64 / (n - 1) as f64;
            let com = [rng.next(-0.03, 0.03), rng.next(-0.03, 0.03), 0.06];
            link(kind, placement, axis, mass, com, 0.01)
        })
        .collect();
    ChainParams {
        links,
        gravity: [0.0, 0.0, -9.81],
        tip: Placement::IDENTITY,
    }
}

fn long_sine(n: usize) -> JointSine<f64> {
    JointSine {
        center: (0..n).map(|i| 0.2 * (i as f64).sin()).collect(),
        amplitude: (0..n).map(|i| 0.15 + 0.01 * i as f64).collect(),
        period: (0..n).map(|i| 2.0 + 0.17 * i as f64).collect(),
        phase: (0..n).map(|i| 0.4 * i as f64).collect(),
    }
}

/// Chains of 12 and 20 joints, past the jets the general route of STEP 1 runs on (length
/// 4n + 1): STEP 1 and the structure from jets of length 5; the closed-form gains equal the
/// recursion (16) on jets and keep the closed form's invariants, identity (26) to round-off and
/// Λ = diag λ; the mass rows are the rows of R⁻¹ that the general elimination finds.
#[test]
fn chains_of_12_and_20_joints_run_without_long_jets() {
    use tvsmc_core::numeric::{closed_form_at, r_at};
    use tvsmc_core::placement::{elimination_order, r_inverse_rows};
    for (n, seed) in [(12, 7), (20, 11)] {
        let plant = long_chain(n, seed).model::<f64>();
        let reference = long_sine(n);
        let s = analyze(&plant, &reference, 0.0).unwrap_or_else(|e| panic!("n = {n}: {e}"));
        assert_eq!(s.mu, vec![2; n]);
        assert_eq!(s.rows, RowsMethod::MassMatrix);
        assert_eq!((s.jet_len, s.r_jet_len), (3, 5));
        assert!(
            s.margin > 1e-6 && s.margin <= 1.0,
            "n = {n}: margin {}",
            s.margin
        );
        let design = Design {
            lambda: (0..n).map(|i| 1.0 + 0.1 * i as f64).collect(),
            alpha: (0..n).map(|i| vec![100.0 + i as f64, 20.0]).collect(),
        };
        for k in 0..3 {
            let t = 0.61 * k as f64;
            let cf = closed_form_at(&plant, &reference, &design, &s, t).unwrap();
            let jets = gains_at(&plant, &reference, &design, &s, t).unwrap();
            for (what, x, y) in [
                ("A", &cf.a, &jets.a),
                ("B", &cf.b, &jets.b),
                ("T", &cf.t_mat, &jets.t_mat),
                ("Ṫ", &cf.t_dot, &jets.t_dot),
                ("D", &cf.d, &jets.d),
                ("Λ", &cf.lambda, &jets.lambda),
            ] {
                let e = mat_rel(x, y);
                assert!(e <= 1e-11, "n = {n}, t = {t}: {what} relative {e:.2e}");
            }
            let res = cf.residual(&design.alpha);
            assert!(res < 1e-10, "n = {n}, t = {t}: identity (26) {res:.2e}");
            for i in 0..n {
                for j in 0..n {
                    let l = if i == j { design.lambda[i] } else { 0.0 };
                    assert_eq!(cf.lambda.get(i, j), l, "n = {n}: Λ[{i}][{j}]");
                }
            }
            // The general route's rows of R⁻¹ (elimination on Rᵀ), values only.
            let r = r_at(&plant, &reference, &s, t).unwrap();
            assert_eq!(r.rows(), 2 * n);
            let q = reference.joints(Jet::<f64, 5>::variable(t));
            let (xs, us) = mechanical_reference(&plant, &q);
            let (a, b) = linearize(&plant, &xs, &us);
            let rm = tvsmc_core::placement::r_matrix(&a, &b, &s.mu);
            let general = r_inverse_rows(&a, &b, &s.mu, &elimination_order(&rm)).unwrap();
            let by_mass = rows_of(&plant, s.rows, &q, &a, &b, &s.mu, &s.order);
            let scale = by_mass
                .iter()
                .flatten()
                .fold(0.0f64, |m, x| m.max(x.re().abs()));
            for (g, m) in general.iter().flatten().zip(by_mass.iter().flatten()) {
                assert!(
                    (g.re() - m.re()).abs() <= 1e-9 * scale,
                    "n = {n}, t = {t}: row of R⁻¹ {} against [M_i, 0] {}",
                    g.re(),
                    m.re()
                );
            }
        }
    }
}
