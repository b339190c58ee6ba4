//! A serial kinematic chain of rigid bodies, as read from a URDF (root link → tip link): the
//! f64 description [`ChainParams`] that `tvsmc-urdf` produces and the dynamics are built from.
//!
//! Conventions (those of Pinocchio's `Model`, so that its values can be compared one to one):
//! - Joint i has a frame. Its [`Placement`] is given in the frame of joint i − 1 (the root link's
//!   frame for i = 0) at q_{i−1} = 0: fixed joints between two movable ones are folded into it.
//! - The joint moves its frame about (revolute, `continuous` included) or along (prismatic) its
//!   unit `axis`, expressed in the joint frame: at q_i the child frame is the joint frame
//!   rotated by R(axis, q_i), or translated by q_i · axis.
//! - Body i is everything rigidly attached to joint i's frame: its child link, the links hanging
//!   from it by fixed joints, and side branches locked at 0. Its inertia is given in joint i's
//!   frame: `mass` (kg), `com` (m), `inertia` about the centre of mass with the axes of the
//!   joint frame (kg·m²).
//! - x = (q_1 … q_n, q̇_1 … q̇_n) in chain order; u = joint torques (N·m) or forces (N).
//! - `gravity` is the acceleration of gravity in the root frame (m/s², default (0, 0, −9.81)).
//! - `armature` is the reflected rotor inertia added to M_ii (kg·m², or kg for prismatic joints),
//!   as MuJoCo's joint `armature`.

/// A rigid transform: a point with coordinates x in the child frame has coordinates
/// `rotation · x + translation` in the parent frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    /// Row-major rotation matrix (orthonormal, det 1).
    pub rotation: [[f64; 3]; 3],
    /// m.
    pub translation: [f64; 3],
}

impl Placement {
    /// The identity.
    pub const IDENTITY: Placement = Placement {
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        translation: [0.0; 3],
    };
}

/// How a joint moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis (URDF `revolute` and `continuous`), q in rad.
    Revolute,
    /// Translation along the axis, q in m.
    Prismatic,
}

/// One movable joint and the body it moves.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// The joint's name (URDF `<joint name>`).
    pub joint: String,
    pub kind: JointKind,
    /// The joint frame in the frame of the previous joint (the root frame for the first).
    pub placement: Placement,
    /// Unit axis in the joint frame.
    pub axis: [f64; 3],
    /// Mass of the body, kg.
    pub mass: f64,
    /// Centre of mass in the joint frame, m.
    pub com: [f64; 3],
    /// Inertia about the centre of mass, joint-frame axes, kg·m² (symmetric).
    pub inertia: [[f64; 3]; 3],
    /// Reflected rotor inertia added to M_ii.
    pub armature: f64,
}

/// A serial chain: the movable joints root → tip, gravity, and the tip frame.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainParams {
    pub links: Vec<Link>,
    /// Gravity in the root frame, m/s².
    pub gravity: [f64; 3],
    /// The tip link's frame in the frame of the last joint.
    pub tip: Placement,
}

impl ChainParams {
    /// Number of movable joints n (x has 2n entries).
    pub fn dof(&self) -> usize {
        self.links.len()
    }
}
