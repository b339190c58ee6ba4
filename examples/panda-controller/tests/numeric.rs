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
