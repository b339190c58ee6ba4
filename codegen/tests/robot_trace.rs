//! What the robot target's trace leaves in the code (`tvsmc_codegen::chain`): the structure of
//! the model shows in the counts. A joint axis along gravity at the root leaves no sin/cos,
//! quarter turns and zero offsets leave no near-zero literal and no multiplication by 0 or 1,
//! baked inertials fold further than inputs, and tracing compares no value.

use tvsmc_codegen::chain::{robot, Inertials, RobotTarget};
use tvsmc_codegen::sym::comparisons;
use tvsmc_codegen::{EmitOptions, Emitted};
use tvsmc_core::chain::{ChainParams, JointKind, Link, Placement};

fn shipped(file: &str, tip: &str, inertials: Inertials) -> Emitted {
    let path = format!("{}/../robots/{file}", env!("CARGO_MANIFEST_DIR"));
    let parsed = tvsmc_urdf::parse_file(path, tip, &tvsmc_urdf::Options::default()).unwrap();
    emit(&parsed.chain, inertials)
}

fn emit(chain: &ChainParams, inertials: Inertials) -> Emitted {
    robot(
        &RobotTarget {
            chain,
            description: "test".into(),
            inertials,
            forward_dynamics: false,
        },
        &EmitOptions::default(),
    )
}

fn flops(e: &Emitted, name: &str) -> usize {
    let f = e.fns.iter().find(|f| f.name == name).unwrap();
    f.counts.adds + f.counts.muls + f.counts.divs
}

/// Every numeric literal of the code.
fn literals(code: &str) -> Vec<f64> {
    code.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-'))
        .filter(|w| w.contains('.') && w.chars().next().is_some_and(|c| c.is_ascii_digit()))
        .filter_map(|w| w.parse().ok())
        .collect()
}

#[test]
fn shipped_robots_leave_the_structure_in_the_counts() {
    for (file, tip, joints) in [("panda.urdf", "panda_link8", 7), ("ur5.urdf", "tool0", 6)] {
        let before = comparisons();
        let e = shipped(file, tip, Inertials::Input);
        assert_eq!(comparisons(), before, "{file}: the trace compared values");
        // The first joint turns about the gravity axis: M and τ do not depend on q_1.
        for f in &e.fns {
            assert_eq!(
                f.counts.calls.get("sincos"),
                Some(&(joints - 1)),
                "{file}: {}",
                f.name
            );
        }
        // cos(π/2) = 6e-17 of a quarter-turn rpy must not reach the code.
        let tiny: Vec<f64> = literals(&e.code)
            .into_iter()
            .filter(|x| *x != 0.0 && x.abs() < 1e-12)
            .collect();
        assert!(
            tiny.is_empty(),
            "{file}: {} near-zero literals, such as {:?}",
            tiny.len(),
            &tiny[..tiny.len().min(3)]
        );
        // Baked inertials fold into the kinematic constants.
        let baked = shipped(file, tip, Inertials::Baked);
        for name in ["gains_from_jets", "control_from_jets"] {
            assert!(
                flops(&baked, name) < flops(&e, name),
                "{file} {name}: baked {} against input {}",
                flops(&baked, name),
                flops(&e, name)
            );
        }
        assert!(
            !baked.code.contains("inertia:"),
            "{file}: baked code reads no inertia input"
        );
    }
}

/// A planar chain: axes along z, placements that are pure translations along x. No `* 1.0`,
/// `* 0.0`, `+ 0.0` survive, and its code is much smaller than that of the same chain with
/// tilted axes and rotated placements.
#[test]
fn aligned_axes_and_zero_offsets_leave_no_trace() {
    let chain = |tilt: f64| ChainParams {
        links: (0..3)
            .map(|i| Link {
                joint: format!("j{i}"),
                kind: JointKind::Revolute,
                placement: Placement {
                    rotation: [
                        [tilt.cos(), -tilt.sin(), 0.0],
                        [tilt.sin(), tilt.cos(), 0.0],
                        [0.0, 0.0, 1.0],
                    ],
                    translation: [if i == 0 { 0.0 } else { 0.5 }, 0.0, 0.0],
                },
                axis: {
                    let a = [tilt.sin(), 0.0, tilt.cos()];
                    let n = (a[0] * a[0] + a[2] * a[2]).sqrt();
                    [a[0] / n, 0.0, a[2] / n]
                },
                mass: 1.0,
                com: [0.25, 0.0, 0.0],
                inertia: [[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.02]],
                armature: 0.0,
            })
            .collect(),
        gravity: [0.0, -9.81, 0.0],
        tip: Placement {
            rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            translation: [0.5, 0.0, 0.0],
        },
    };
    let aligned = emit(&chain(0.0), Inertials::Input);
    for pattern in ["* 1.0;", "* 0.0;", "+ 0.0;", "1.0 *", "0.0 *", "- 0.0;"] {
        assert!(
            !aligned.code.contains(pattern),
            "`{pattern}` in the aligned chain's code"
        );
    }
    let tilted = emit(&chain(0.3), Inertials::Input);
    let (a, t) = (
        flops(&aligned, "gains_from_jets"),
        flops(&tilted, "gains_from_jets"),
    );
    assert!(
        2 * a < t,
        "aligned {a} flops against tilted {t}: the zeros did not fold"
    );
}
