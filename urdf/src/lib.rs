//! tvsmc-urdf: a robot's URDF text → the serial chain tvsmc controls,
//! [`tvsmc_core::chain::ChainParams`], plus each joint's URDF limits.
//!
//! **The model** is the chain from the URDF root link to a chosen `tip` link, in Pinocchio's
//! conventions (those of [`tvsmc_core::chain`]: each joint frame placed in the previous movable
//! joint's frame, each body's inertia in its joint frame about its centre of mass):
//! - `revolute`, `continuous` and `prismatic` joints on the chain move, in order root → tip;
//! - `fixed` joints merge their child link into the body they hang from;
//! - every joint off the chain (fingers, grippers, side branches, `mimic` joints included) is
//!   locked at q = 0 and its links merged rigidly into the body they hang from, so a gripper's
//!   mass counts; merging is the parallel-axis theorem, with each tensor rotated into the joint
//!   frame;
//! - the root link, and everything fixed to it or hanging from it off the chain, does not move:
//!   it is dropped;
//! - [`ChainParams::tip`](tvsmc_core::chain::ChainParams::tip) is the tip link's frame in the last
//!   movable joint's frame.
//!
//! **Refused** (an [`UrdfError`] naming the element, its line and the reason; no input panics):
//! malformed XML, no `<robot>`, an unknown tip, a link with two parents, a cycle, several roots,
//! a joint naming a missing link, duplicate names, `floating` and `planar` joints anywhere (even
//! off the chain: locked, they would weld a free body to the arm), `mimic` joints on the chain,
//! unparsable or non-finite numbers, a zero axis on a movable joint, `<limit lower>` above
//! `upper`, negative effort, velocity, damping or friction, no movable joint, an `armature` of
//! the wrong length or negative; and, **for the bodies the dynamics use** (a movable joint's
//! child link with every link fixed to it, side branches locked at 0 included, merged), a
//! negative mass of any of its links, a massless body with a nonzero inertia (massless frames
//! with a zero tensor are fine, and a massless frame with a tiny tensor merged into a massive
//! link is part of a valid body), a merged inertia tensor that is not positive semi-definite or
//! violates the triangle inequality of the principal moments (tolerance 1e-9 of the largest
//! moment, for rounding). Links welded to the root carry no joint torque: their inertials are
//! parsed but neither validated nor used ([`Robot::welded`] lists them).
//!
//! **URDF rules honoured**: `<origin xyz rpy>` (each 0 when omitted), with rpy the fixed-axis
//! roll about x, then pitch about y, then yaw about z, R = Rz(yaw)·Ry(pitch)·Rx(roll); `<axis xyz>`
//! any nonzero vector, normalized, default (1, 0, 0); `<inertial>` with its `<origin>`, `<mass>`
//! and full `<inertia>` tensor about the inertial frame; a link without `<inertial>` is massless.
//! A revolute or prismatic `<limit>` without `lower` or `upper` has 0 there, as URDF says.
//! Units are SI: m, rad, kg, kg·m², N·m (N), rad/s (m/s).
//!
//! ```
//! use tvsmc_urdf::{parse, Options};
//!
//! let urdf = r#"<robot name="pendulum">
//!   <link name="base"/>
//!   <link name="rod">
//!     <inertial>
//!       <origin xyz="0 0 -0.5"/>
//!       <mass value="2"/>
//!       <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.01"/>
//!     </inertial>
//!   </link>
//!   <link name="end"/>
//!   <joint name="hinge" type="revolute">
//!     <parent link="base"/> <child link="rod"/>
//!     <origin xyz="0 0 1"/> <axis xyz="0 2 0"/>
//!     <limit lower="-1.5" upper="1.5" effort="10" velocity="3"/>
//!   </joint>
//!   <joint name="end_joint" type="fixed">
//!     <parent link="rod"/> <child link="end"/> <origin xyz="0 0 -1"/>
//!   </joint>
//! </robot>"#;
//! let robot = parse(urdf, "end", &Options::default())?;
//! let hinge = &robot.chain.links[0];
//! assert_eq!(robot.chain.dof(), 1);
//! assert_eq!(hinge.placement.translation, [0.0, 0.0, 1.0]);
//! assert_eq!(hinge.axis, [0.0, 1.0, 0.0]);
//! assert_eq!((hinge.mass, hinge.com), (2.0, [0.0, 0.0, -0.5]));
//! assert_eq!(robot.chain.tip.translation, [0.0, 0.0, -1.0]);
//! assert_eq!(robot.joints[0].upper, Some(1.5));
//!
//! let err = parse(urdf, "hand", &Options::default()).unwrap_err();
//! assert!(err.to_string().starts_with("tip link \"hand\" is not defined"));
//! # Ok::<(), tvsmc_urdf::UrdfError>(())
//! ```

mod error;
mod inertia;
mod model;
pub mod synthetic;
mod transform;
mod tree;
mod xml;

use std::path::Path;

pub use error::{At, UrdfError};
use tvsmc_core::chain::{ChainParams, JointKind};

/// What the URDF does not say.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Gravity in the root frame, m/s². Default (0, 0, −9.81).
    pub gravity: [f64; 3],
    /// Reflected rotor inertia per movable joint, root → tip (kg·m², kg for prismatic), each
    /// finite and ≥ 0; `None`: all 0.
    pub armature: Option<Vec<f64>>,
    /// What a moving body whose merged inertia is not physical gets: refused (the default) or
    /// repaired ([`InertiaRule::Balance`], listed in [`Robot::repaired`]).
    pub inertia: InertiaRule,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            gravity: [0.0, 0.0, -9.81],
            armature: None,
            inertia: InertiaRule::Strict,
        }
    }
}

/// How a moving body's inertia that violates the rules is handled (a tvsmc config's `[robot]
/// inertia`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum InertiaRule {
    /// Refused, naming the link, the moments and this option.
    #[default]
    Strict,
    /// Repaired, never silently: principal moments below 0 set to 0, then the two smaller
    /// raised by the same amount until they sum to the largest (the triangle inequality, the
    /// rule of MuJoCo's `balanceinertia` in spirit: the least change that makes it physical),
    /// about the same principal axes. A massless body with a nonzero tensor, or a negative mass,
    /// is still refused.
    Balance,
}

/// A moving body whose inertia [`InertiaRule::Balance`] repaired.
#[derive(Clone, Debug, PartialEq)]
pub struct Repair {
    /// The links of the body (the movable joint's child first).
    pub links: Vec<String>,
    /// Its principal moments before and after, ascending, kg·m².
    pub before: [f64; 3],
    pub after: [f64; 3],
}

/// A movable joint's URDF data that the dynamics do not use: `<limit>` and `<dynamics>`.
#[derive(Clone, Debug, PartialEq)]
pub struct JointInfo {
    pub name: String,
    pub kind: JointKind,
    /// `<limit lower upper>`, rad or m: `None` for a continuous joint and a joint without
    /// `<limit>`; lower ≤ upper.
    pub lower: Option<f64>,
    pub upper: Option<f64>,
    /// `<limit velocity>`, rad/s or m/s, ≥ 0.
    pub velocity: Option<f64>,
    /// `<limit effort>`, N·m or N, ≥ 0.
    pub effort: Option<f64>,
    /// `<dynamics damping>` (N·m·s/rad or N·s/m) and `friction` (N·m or N), ≥ 0, default 0.
    pub damping: f64,
    pub friction: f64,
}

/// A parsed robot: the chain root → tip and its joints' limits.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// `<robot name>`.
    pub name: String,
    /// The root link's name.
    pub root: String,
    /// The tip link's name.
    pub tip: String,
    pub chain: ChainParams,
    /// One per movable joint, in chain order (as `chain.links`).
    pub joints: Vec<JointInfo>,
    /// The links with an `<inertial>` that are welded to the root (no movable joint between
    /// them and it): they carry no joint torque, so their inertials are parsed (a bad number is
    /// still an error) but neither validated nor used.
    pub welded: Vec<String>,
    /// The moving bodies [`InertiaRule::Balance`] repaired (empty with `Strict`).
    pub repaired: Vec<Repair>,
}

/// Parses URDF text into the chain from its root link to the link `tip`.
pub fn parse(text: &str, tip: &str, options: &Options) -> Result<Robot, UrdfError> {
    let description = xml::read(text)?;
    let tree = tree::Tree::new(&description)?;
    model::build(&description, &tree, tip, options)
}

/// [`parse`] on the contents of a file; every error names the file.
pub fn parse_file(
    path: impl AsRef<Path>,
    tip: &str,
    options: &Options,
) -> Result<Robot, UrdfError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| UrdfError::Read {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })?;
    parse(&text, tip, options).map_err(|e| UrdfError::File {
        path: path.to_path_buf(),
        error: Box::new(e),
    })
}
