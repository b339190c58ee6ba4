//! The controller `build.rs` generated against tvsmc's numeric path (the closed form of
//! `tvsmc_core::closed_form` on f64, and the continuous law of `tvsmc_core::sliding` on its
//! gains), entry by entry to 1e-10 relative: at 12 times along a joint sine, and at 12 random
//! off-trajectory jets with other inertial parameters (masses and inertias scaled by up to
//! ±30 %, a payload, other armatures) and another design.

use panda_controller::panda;
use tvsmc_core::chain::ChainParams;
use tvsmc_core::closed_form::mechanical_gains;
use tvsmc_core::jet::Jet;
use tvsmc_core::layout::{self, CHAIN_JET_LEN};
use tvsmc_core::placement::Design;
use tvsmc_core::reference::{JointReference, JointSine};
use tvsmc_core::sample::{perturbed_chain, random_design, random_jets, Rng};
use tvsmc_core::sliding::{continuous, Channel};

const N: usize = 7;

/// |g − e| ≤ 1e-10 · max(|e|, 1) for every entry.
fn close(what: &str, at: &str, got: &[f64], expected: &[f64]) {
    assert_eq!(got.len(), expected.len(), "{what}");
    for (k, (&g, &e)) in got.iter().zip(expected).enumerate() {
        assert!(
            (g - e).abs() <= 1e-10 * e.abs().max(1.0),
            "{what}[{k}] {at}: generated {g:?}, numeric {e:?}"
        );
    }
}

/// The model build.rs generated from: the Panda to `panda_link8`, default gravity.
fn panda_chain() -> ChainParams {
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/panda.urdf");
    tvsmc_urdf::parse_file(urdf, "panda_link8", &tvsmc_urdf::Options::default())
        .unwrap()
        .chain
}

/// Generated against numeric at the jets `q`, model `chain`, `design`, state `x`.
fn compare(
    chain: &ChainParams,
    design: &Design<f64>,
    q: &[Jet<f64, CHAIN_JET_LEN>],
    x: &[f64],
    at: &str,
) {
    let model = chain.model::<f64>();
    let num = mechanical_gains(&model, q, design);
    let qf: [f64; 3 * N] = layout::joint_jets(q).try_into().unwrap();
    let inertia: [f64; 11 * N] = layout::chain_inertia(&model).try_into().unwrap();
    let d: [f64; 3 * N] = layout::design(design).try_into().unwrap();
    let g = panda::gains_from_jets(&qf, &inertia, &d);
    for (name, got, expected) in [
        ("xs", &g.xs[..], num.xs.clone()),
        ("us", &g.us[..], num.us.clone()),
        ("a", &g.a[..], num.a.values()),
        ("b", &g.b[..], num.b.values()),
        ("t", &g.t[..], num.t.values()),
        ("d", &g.d[..], num.d.values()),
        ("lambda", &g.lambda[..], num.lambda.values()),
    ] {
        close(&format!("gains_from_jets: {name}"), at, got, &expected);
    }
    let (s0, qs, k) = ([10.0; N], [0.5; N], [5.0; N]);
    let sliding: [f64; 3 * N] = [s0, qs, k].concat().try_into().unwrap();
    let channels: Vec<Channel<f64>> = (0..N)
        .map(|i| Channel {
            s: vec![s0[i]],
            q: qs[i],
            k: k[i],
        })
        .collect();
    let dx: Vec<f64> = x.iter().zip(&num.xs).map(|(a, b)| a - b).collect();
    let (du, sigma) = continuous(
        &num.t,
        &num.d,
        &num.lambda,
        &[2; N],
        &design.alpha,
        &channels,
        &dx,
    );
    let tau: Vec<f64> = num.us.iter().zip(&du).map(|(u, d)| u + d).collect();
    let c = panda::control_from_jets(&qf, &inertia, &d, &x.try_into().unwrap(), &sliding);
    close("control_from_jets: tau", at, &c.tau, &tau);
    close("control_from_jets: sigma", at, &c.sigma, &sigma);
}

#[test]
fn generated_equals_numeric_along_a_trajectory_and_off_it() {
    let chain = panda_chain();
    let mut rng = Rng(0x9a4da);
    // 12 times along a joint sine inside Panda's limits, the default design.
    let sine = JointSine {
        center: vec![0.0, 0.2, 0.0, -1.8, 0.0, 1.9, 0.8],
        amplitude: vec![0.5, 0.3, 0.5, 0.4, 0.6, 0.4, 0.7],
        period: vec![8.0, 7.2, 6.4, 5.6, 4.8, 4.0, 3.6],
        phase: vec![0.0; N],
    };
    let design = Design::default_for(N);
    for k in 0..12 {
        let t = k as f64 * 10.0 / 11.0;
        let q = sine.joints(Jet::<f64, CHAIN_JET_LEN>::variable(t));
        let x: Vec<f64> = (0..2 * N)
            .map(|i| {
                if i < N {
                    q[i].re() + 0.02 * rng.next()
                } else {
                    q[i - N].derivative(1) + 0.05 * rng.next()
                }
            })
            .collect();
        compare(&chain, &design, &q, &x, &format!("at t = {t} s"));
    }
    // 12 random jets, a perturbed model (inputs of the code: no rebuild) and another design.
    for k in 0..12 {
        let model = perturbed_chain(&chain, &mut rng);
        let q = random_jets(N, &mut rng);
        let design = random_design(N, &mut rng);
        let x: Vec<f64> = (0..2 * N).map(|_| 2.0 * rng.next()).collect();
        compare(&model, &design, &q, &x, &format!("at random state {k}"));
    }
}

/// What single precision costs on Panda: `panda_f32::control_from_jets` against the f64 code on
/// the same (f32-representable) inputs, along the joint sine with the state off the reference by
/// up to 0.01 and 0.1 (rad, rad/s); the error is ‖τ₃₂ − τ₆₄‖∞ / ‖τ₆₄‖∞, the largest over 200
/// points (`cargo test -p panda-controller -- --nocapture` prints it). Points with |σ_i| < 1e-4,
/// where sgn σ_i may differ, are left out.
#[test]
fn single_precision_error_of_tau() {
    use panda_controller::panda_f32;
    let model = panda_chain().model::<f64>();
    let round = |v: &[f64]| -> Vec<f64> { v.iter().map(|&x| x as f32 as f64).collect() };
    let inertia: [f64; 11 * N] = round(&layout::chain_inertia(&model)).try_into().unwrap();
    let d: [f64; 3 * N] = round(&layout::design(&Design::default_for(N)))
        .try_into()
        .unwrap();
    let sliding: [f64; 3 * N] = [[10.0; N], [0.5; N], [5.0; N]].concat().try_into().unwrap();
    let single = |v: &[f64]| -> Vec<f32> { v.iter().map(|&x| x as f32).collect() };
    let sine = JointSine {
        center: vec![0.0, 0.2, 0.0, -1.8, 0.0, 1.9, 0.8],
        amplitude: vec![0.5, 0.3, 0.5, 0.4, 0.6, 0.4, 0.7],
        period: vec![8.0, 7.2, 6.4, 5.6, 4.8, 4.0, 3.6],
        phase: vec![0.0; N],
    };
    let mut rng = Rng(0xf32f);
    for offset in [0.01, 0.1] {
        let mut worst = 0.0f64;
        for k in 0..200 {
            let t = k as f64 * 0.05;
            let q = sine.joints(Jet::<f64, CHAIN_JET_LEN>::variable(t));
            let qf: [f64; 3 * N] = round(&layout::joint_jets(&q)).try_into().unwrap();
            let xs = panda::gains_from_jets(&qf, &inertia, &d).xs;
            let x: [f64; 2 * N] = round(&xs.map(|v| v + offset * rng.next()))
                .try_into()
                .unwrap();
            let c64 = panda::control_from_jets(&qf, &inertia, &d, &x, &sliding);
            if c64.sigma.iter().any(|s| s.abs() < 1e-4) {
                continue;
            }
            let c32 = panda_f32::control_from_jets(
                &single(&qf).try_into().unwrap(),
                &single(&inertia).try_into().unwrap(),
                &single(&d).try_into().unwrap(),
                &single(&x).try_into().unwrap(),
                &single(&sliding).try_into().unwrap(),
            );
            let scale = c64.tau.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let err = c32
                .tau
                .iter()
                .zip(&c64.tau)
                .fold(0.0f64, |m, (&a, &b)| m.max((a as f64 - b).abs()));
            worst = worst.max(err / scale);
        }
        eprintln!("Panda f32, offset {offset}: τ relative error {worst:.2e}");
        // The goal issue 13 sets for the paper's arm, 1e-5, holds here too.
        assert!(worst <= 1e-5, "offset {offset}: {worst:e}");
    }
}
