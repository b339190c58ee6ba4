//! The generated controllers of the shipped robots (Panda, UR5) against the numeric path (the
//! closed form of `tvsmc_core::closed_form` on f64), entry by entry: along the shipped configs'
//! trajectories, at random off-trajectory jets with other inertial parameters (a payload, scaled
//! links, other armatures: inputs, no rebuild), identity (26) on the generated values alone,
//! and the controller map against the runtime's continuous law; and the generated path of the
//! CLI against the numeric one in closed loop.

use std::path::Path;
use tvsmc::generated::{panda, ur5, GeneratedRobotSource};
use tvsmc_core::chain::ChainParams;
use tvsmc_core::closed_form::{mechanical_gains, MechanicalGains};
use tvsmc_core::jet::Jet;
use tvsmc_core::layout::{self, CHAIN_JET_LEN};
use tvsmc_core::linalg::Mat;
use tvsmc_core::placement::{residual, Design};
use tvsmc_core::reference::JointReference;
use tvsmc_core::sample::{perturbed_chain, random_design, random_jets, Rng};
use tvsmc_runtime::config::{RobotConfig, RunConfig};
use tvsmc_runtime::gains::{GainSource, Gains};
use tvsmc_runtime::law::{ContinuousSmc, Law};

const L: usize = CHAIN_JET_LEN;

/// Relative difference, absolute for entries near 0.
fn close(what: &str, at: &str, gen: &[f64], num: &[f64]) {
    assert_eq!(gen.len(), num.len(), "{what}");
    for (k, (&g, &n)) in gen.iter().zip(num).enumerate() {
        let err = (g - n).abs() / n.abs().max(1.0);
        assert!(err <= 1e-10, "{what}[{k}] {at}: generated {g}, numeric {n}");
    }
}

fn config(file: &str) -> RobotConfig {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("configs")
        .join(file);
    match RunConfig::load(&path).unwrap() {
        RunConfig::Robot(c) => *c,
        RunConfig::Arm(_) => panic!("{file} is a robot config"),
    }
}

/// `(q, inertia, design)` → the outputs, each as a Vec.
type FromJets<const K: usize> = fn(&[f64], &[f64], &[f64]) -> [Vec<f64>; K];
/// `(q, inertia, design, x, sliding)` → (τ, σ).
type Control = fn(&[f64], &[f64], &[f64], &[f64], &[f64]) -> [Vec<f64>; 2];

/// One robot's generated functions behind slices.
struct Generated {
    gains: FromJets<7>,
    t_rate: FromJets<1>,
    control: Control,
}

macro_rules! generated {
    ($m:ident) => {
        Generated {
            gains: |q, i, d| {
                let g = $m::gains_from_jets(
                    q.try_into().unwrap(),
                    i.try_into().unwrap(),
                    d.try_into().unwrap(),
                );
                [
                    g.xs.to_vec(),
                    g.us.to_vec(),
                    g.a.to_vec(),
                    g.b.to_vec(),
                    g.t.to_vec(),
                    g.d.to_vec(),
                    g.lambda.to_vec(),
                ]
            },
            t_rate: |q, i, d| {
                [$m::t_rate_from_jets(
                    q.try_into().unwrap(),
                    i.try_into().unwrap(),
                    d.try_into().unwrap(),
                )
                .t_dot
                .to_vec()]
            },
            control: |q, i, d, x, s| {
                let c = $m::control_from_jets(
                    q.try_into().unwrap(),
                    i.try_into().unwrap(),
                    d.try_into().unwrap(),
                    x.try_into().unwrap(),
                    s.try_into().unwrap(),
                );
                [c.tau.to_vec(), c.sigma.to_vec()]
            },
        }
    };
}

/// Generated against numeric at the joint jets `q` for the model `chain` and `design`.
fn compare(
    gen: &Generated,
    chain: &ChainParams,
    design: &Design<f64>,
    q: &[Jet<f64, L>],
    at: &str,
) {
    let model = chain.model::<f64>();
    let num: MechanicalGains<f64> = mechanical_gains(&model, q, design);
    let (flat, inertia, d) = (
        layout::joint_jets(q),
        layout::chain_inertia(&model),
        layout::design(design),
    );
    let g = (gen.gains)(&flat, &inertia, &d);
    let names = ["xs", "us", "A", "B", "T", "D", "Λ"];
    let nums = [
        num.xs.clone(),
        num.us.clone(),
        num.a.values(),
        num.b.values(),
        num.t.values(),
        num.d.values(),
        num.lambda.values(),
    ];
    for ((name, g), n) in names.iter().zip(&g).zip(&nums) {
        close(name, at, g, n);
    }
    let [t_dot] = (gen.t_rate)(&flat, &inertia, &d);
    close("Ṫ", at, &t_dot, &num.t_dot.values());
}

/// Along the config's trajectory at 24 times, and at 24 random off-trajectory jets with a
/// perturbed model (a payload, links scaled by up to ±30 %, other armatures).
fn check_robot(file: &str, gen: &Generated) {
    let c = config(file);
    let design = c.design();
    let n = c.dof();
    for k in 0..24 {
        let t = k as f64 * c.horizon() / 23.0;
        let q = c.reference().joints(Jet::<f64, L>::variable(t));
        compare(
            gen,
            &c.run.design,
            &design,
            &q,
            &format!("{file} at t = {t}"),
        );
    }
    let mut rng = Rng(0x5eed ^ n as u64);
    for k in 0..24 {
        let chain = perturbed_chain(&c.run.design, &mut rng);
        let q = random_jets(n, &mut rng);
        let design = random_design(n, &mut rng);
        compare(
            gen,
            &chain,
            &design,
            &q,
            &format!("{file}, random state {k}"),
        );
    }
}

#[test]
fn panda_generated_equals_numeric() {
    check_robot("panda-joint-sine.toml", &generated!(panda));
}

#[test]
fn ur5_generated_equals_numeric() {
    check_robot("ur5-joint-sine.toml", &generated!(ur5));
}

/// Identity (26) from the generated values alone (Ṫ from `t_rate_from_jets`), along Panda's
/// trajectory.
#[test]
fn identity_26_on_panda_generated() {
    let c = config("panda-joint-sine.toml");
    let gen = generated!(panda);
    let (n, design) = (c.dof(), c.design());
    let inertia = layout::chain_inertia(&c.model());
    let d = layout::design(&design);
    let mut worst = 0.0f64;
    for k in 0..50 {
        let t = k as f64 * c.horizon() / 49.0;
        let q = layout::joint_jets(&c.reference().joints(Jet::<f64, L>::variable(t)));
        let g = (gen.gains)(&q, &inertia, &d);
        let [t_dot] = (gen.t_rate)(&q, &inertia, &d);
        let mat = |r: usize, cols: usize, v: &[f64]| Mat::from_fn(r, cols, |i, j| v[i * cols + j]);
        worst = worst.max(residual(
            &mat(2 * n, 2 * n, &g[2]),
            &mat(2 * n, n, &g[3]),
            &mat(2 * n, 2 * n, &g[4]),
            &mat(2 * n, 2 * n, &t_dot),
            &mat(n, 2 * n, &g[5]),
            &mat(n, n, &g[6]),
            &vec![2; n],
            &design.alpha,
        ));
    }
    assert!(
        worst <= 1e-9,
        "identity (26) on Panda's generated path: {worst:e}"
    );
}

/// `control_from_jets` equals the numeric gains + the runtime's continuous law, off the
/// reference.
#[test]
fn panda_control_map_matches_numeric_gains_and_runtime_law() {
    let c = config("panda-joint-sine.toml");
    let gen = generated!(panda);
    let n = c.dof();
    let source = c.gain_source().unwrap();
    let (s0, q, k) = (vec![10.0; n], vec![0.5; n], vec![5.0; n]);
    let sliding: Vec<f64> = [s0.clone(), q.clone(), k.clone()].concat();
    let mut law = ContinuousSmc::from_slices(&c.alpha, &s0, &q, &k, &vec![0.0; n]);
    let mut out = law.output();
    let inertia = layout::chain_inertia(&c.model());
    let d = layout::design(&c.design());
    let mut rng = Rng(91);
    let mut g = Gains::zeros(2 * n, n);
    for step in 0..30 {
        let t = step as f64 * 0.61;
        source.gains_into(t, &mut g).unwrap();
        let xs = g.xs().to_vec();
        let x: Vec<f64> = xs.iter().map(|v| v + 0.05 * rng.next()).collect();
        let dx: Vec<f64> = x.iter().zip(&xs).map(|(a, b)| a - b).collect();
        law.control(t, &g, &dx, &mut out);
        let jets = layout::joint_jets(&c.reference().joints(Jet::<f64, L>::variable(t)));
        let [tau, sigma] = (gen.control)(&jets, &inertia, &d, &x, &sliding);
        let expected: Vec<f64> = g.us().iter().zip(&out.du).map(|(u, du)| u + du).collect();
        let at = format!("at t = {t}");
        close("tau", &at, &tau, &expected);
        close("sigma", &at, &sigma, &out.sigma);
    }
}

/// The CLI's generated source serves the shipped configs and agrees with the numeric path.
#[test]
fn generated_robot_source_agrees_with_numeric() {
    for file in ["panda-joint-sine.toml", "ur5-joint-sine.toml"] {
        let c = config(file);
        let generated = GeneratedRobotSource::new(&c).unwrap();
        let numeric = c.gain_source().unwrap();
        let (n, m) = numeric.dims();
        assert_eq!(generated.dims(), (n, m));
        let (mut a, mut b) = (Gains::zeros(n, m), Gains::zeros(n, m));
        for k in 0..20 {
            let t = k as f64 * 0.77;
            numeric.gains_into(t, &mut a).unwrap();
            generated.gains_into(t, &mut b).unwrap();
            let e = b.relative_difference(&a);
            assert!(e <= 1e-12, "{file} at t = {t}: relative {e:e}");
        }
    }
}

/// The shipped robots' generated `forward_dynamics` (the study's plant on the generated path)
/// against the chain's generic forward dynamics, at random states and inputs with perturbed
/// inertial parameters (a payload, scaled links, armatures: the study's plants); and the
/// generated gain source offers it for a plant of its kinematics only.
#[test]
fn generated_forward_dynamics_equals_the_chains() {
    use tvsmc_core::plant::Plant as _;
    use tvsmc_runtime::plant::chain::{Chain, ChainSpec};
    for (file, f) in [
        (
            "panda-joint-sine.toml",
            panda_dynamics as fn(&[f64], &[f64], &[f64]) -> Vec<f64>,
        ),
        ("ur5-joint-sine.toml", ur5_dynamics),
    ] {
        let c = config(file);
        let n = c.dof();
        let mut rng = Rng(0x5eed ^ n as u64);
        for k in 0..20 {
            let chain = perturbed_chain(&c.run.design, &mut rng);
            let model = chain.model::<f64>();
            let inertia = layout::chain_inertia(&model);
            let x: Vec<f64> = (0..2 * n).map(|_| 2.0 * rng.next()).collect();
            let u: Vec<f64> = (0..n).map(|_| 20.0 * rng.next()).collect();
            let numeric = model.f(&x, &u)[n..].to_vec();
            let generated = f(&x, &u, &inertia);
            let scale = numeric.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            for (i, (g, e)) in generated.iter().zip(&numeric).enumerate() {
                assert!(
                    (g - e).abs() <= 1e-11 * scale,
                    "{file}, draw {k}, q̈_{i}: {g} vs {e}"
                );
            }
        }
        let source = GeneratedRobotSource::new(&c).unwrap();
        let compiled = source.compiled_dynamics();
        let spec = |chain: ChainParams| ChainSpec {
            chain,
            coulomb: vec![0.0; n],
            viscous: vec![0.0; n],
            stick_velocity: 1e-4,
        };
        assert!(Chain::with_compiled(&spec(c.run.plant.chain.clone()), compiled).is_compiled());
        let mut moved = c.run.plant.chain.clone();
        moved.links[1].placement.translation[0] += 0.01;
        assert!(!Chain::with_compiled(&spec(moved), compiled).is_compiled());
    }
}

fn panda_dynamics(x: &[f64], u: &[f64], inertia: &[f64]) -> Vec<f64> {
    panda::forward_dynamics(
        x.try_into().unwrap(),
        u.try_into().unwrap(),
        inertia.try_into().unwrap(),
    )
    .qdd
    .to_vec()
}

fn ur5_dynamics(x: &[f64], u: &[f64], inertia: &[f64]) -> Vec<f64> {
    ur5::forward_dynamics(
        x.try_into().unwrap(),
        u.try_into().unwrap(),
        inertia.try_into().unwrap(),
    )
    .qdd
    .to_vec()
}
