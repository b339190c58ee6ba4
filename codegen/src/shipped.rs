//! The robots shipped in `robots/` whose controllers the generator emits for this repository
//! (Panda and UR5, in `generated/`, and compiled into `tvsmc` with its `shipped-robots`
//! feature): their URDFs, tips and sources, and the emission of each.

use crate::chain;
use crate::emit::{EmitOptions, Emitted, Precision};
use crate::trace::build_rs;

/// A robot shipped in `robots/` whose controller is emitted into `generated/` (and, with the
/// `shipped-robots` feature, by build.rs into the `tvsmc` binary).
pub struct Shipped {
    /// File stem of its module (`generated/{name}.rs`) and of its URDF.
    pub name: &'static str,
    /// The URDF's text.
    pub urdf: &'static str,
    /// The chain's tip link.
    pub tip: &'static str,
    /// Where it comes from, for the module doc.
    pub source: &'static str,
}

impl Shipped {
    /// The chain its code was generated for (default gravity, no armature).
    pub fn chain(&self) -> tvsmc_core::chain::ChainParams {
        tvsmc_urdf::parse(self.urdf, self.tip, &tvsmc_urdf::Options::default())
            .unwrap_or_else(|e| panic!("robots/{}.urdf: {e}", self.name))
            .chain
    }
}

/// The Franka Panda, to `panda_link8`.
pub const PANDA: Shipped = Shipped {
    name: "panda",
    urdf: include_str!("../../robots/panda.urdf"),
    tip: "panda_link8",
    source: "Franka Emika Panda, robots/panda.urdf (example-robot-data)",
};

/// The UR5, to `tool0`.
pub const UR5: Shipped = Shipped {
    name: "ur5",
    urdf: include_str!("../../robots/ur5.urdf"),
    tip: "tool0",
    source: "Universal Robots UR5, robots/ur5.urdf (example-robot-data)",
};

/// A shipped robot's controller: the chain to its tip, default gravity, no armature in the
/// model (the armatures are inputs, with the inertials).
pub(crate) fn shipped(shipped: &Shipped, precision: Precision) -> Emitted {
    let parsed = tvsmc_urdf::parse(shipped.urdf, shipped.tip, &tvsmc_urdf::Options::default())
        .unwrap_or_else(|e| panic!("robots/{}.urdf: {e}", shipped.name));
    chain::robot(
        &chain::RobotTarget {
            chain: &parsed.chain,
            description: format!(
                "{}, the chain from `{}` to `{}`; gravity (0, 0, −9.81) m/s² in the root frame.{}",
                shipped.source,
                parsed.root,
                parsed.tip,
                match precision {
                    Precision::F64 => "",
                    Precision::F32 =>
                        "\nSingle precision: every input, output and constant is f32 (libm's f32 functions).",
                }
            ),
            inertials: chain::Inertials::Input,
            forward_dynamics: true,
        },
        &EmitOptions {
            precision,
            ..build_rs()
        },
    )
}

/// Panda's controller (`generated/panda.rs`).
pub fn panda() -> Emitted {
    shipped(&PANDA, Precision::F64)
}

/// UR5's controller (`generated/ur5.rs`).
pub fn ur5() -> Emitted {
    shipped(&UR5, Precision::F64)
}
