//! The serial chain (`tvsmc_core::chain`) traces: its dynamics compare no value (the tracer's
//! invariant, see `tvsmc_codegen::sym`), and exact constants fold — a planar chain (axes z, links
//! along x) costs no more than the hand-written planar arm.

use tvsmc_codegen::graph;
use tvsmc_codegen::sym::{self, comparisons, Sym};
use tvsmc_core::chain::{ChainParams, JointKind, Link, Placement};
use tvsmc_core::narm::NLinkArm;
use tvsmc_core::plant::{linearize, Plant};
use tvsmc_core::Jet;

fn inputs(arg: usize, n: usize) -> Vec<Sym> {
    (0..n)
        .map(|i| Sym::input(arg, i, 0.3 + 0.1 * i as f64))
        .collect()
}

fn planar(arm: &NLinkArm<f64>) -> ChainParams {
    let n = arm.links();
    ChainParams {
        links: (0..n)
            .map(|i| Link {
                joint: format!("j{i}"),
                kind: JointKind::Revolute,
                placement: Placement {
                    translation: [if i == 0 { 0.0 } else { arm.l[i - 1] }, 0.0, 0.0],
                    ..Placement::IDENTITY
                },
                axis: [0.0, 0.0, 1.0],
                mass: arm.m[i],
                com: [arm.r[i], 0.0, 0.0],
                inertia: [[0.0; 3], [0.0; 3], [0.0, 0.0, arm.j[i]]],
                armature: 0.0,
            })
            .collect(),
        gravity: [0.0; 3],
        tip: Placement::IDENTITY,
    }
}

/// A 3D chain: oblique axes and placements, a prismatic joint, gravity.
fn spatial() -> ChainParams {
    let mut p = planar(&NLinkArm::uniform(3));
    p.links[1].axis = [0.6, 0.0, 0.8];
    p.links[1].placement.rotation = [[0.0, -1.0, 0.0], [0.6, 0.0, -0.8], [0.8, 0.0, 0.6]];
    p.links[2].kind = JointKind::Prismatic;
    p.links[2].axis = [0.0, 0.8, -0.6];
    p.links[2].armature = 0.1;
    p.gravity = [0.0, 0.0, -9.81];
    p
}

#[test]
fn tracing_the_chain_compares_no_value() {
    for params in [planar(&NLinkArm::uniform(3)), spatial()] {
        graph::reset();
        let before = comparisons();
        let chain = params.model::<Sym>();
        let (x, u) = (inputs(0, 6), inputs(1, 3));
        let (q, qd) = x.split_at(3);
        let _ = (
            chain.f(&x, &u),
            chain.rnea(q, qd, &u),
            chain.tip_position(q),
        );
        let _ = chain.mass_by_columns(q);
        // the linearization the generator traces: dual numbers over jets
        let xs: Vec<Jet<Sym, 3>> = x.iter().map(|&v| Jet::constant(v)).collect();
        let us: Vec<Jet<Sym, 3>> = u.iter().map(|&v| Jet::constant(v)).collect();
        let _ = linearize(&chain, &xs, &us);
        assert_eq!(
            comparisons() - before,
            0,
            "the chain's dynamics compared a value"
        );
    }
}

/// Flops of the traced f of a plant with 6 states and 3 inputs.
fn flops_of_f<P: Plant<Sym>>(plant: &P) -> usize {
    let out = plant.f(&inputs(0, 6), &inputs(1, 3));
    sym::count_ops(&out).flops()
}

#[test]
fn exact_constants_fold() {
    graph::reset();
    let arm = NLinkArm::uniform(3);
    let chain = flops_of_f(&planar(&arm).model::<Sym>());
    let narm = flops_of_f(&arm.lift::<Sym>());
    assert!(
        chain <= narm,
        "planar chain f: {chain} flops, n-link arm: {narm}"
    );
}
