//! Why a URDF was refused: [`UrdfError`], each message naming the element, its line and the
//! reason.

use std::fmt;
use std::path::PathBuf;

/// Where an error is: an element of the file (`joint "elbow"`, `link "base"`, `<robot>`) and the
/// line of the XML element at fault (1-based).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct At {
    /// `joint "name"`, `link "name"`, or `<tag>` for an element without a usable name.
    pub element: String,
    pub line: u32,
}

impl fmt::Display for At {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} (line {})", self.element, self.line)
    }
}

/// A refused URDF or option. Parsing never panics: every input gives a model or one of these.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum UrdfError {
    /// `parse_file` could not read the file.
    #[error("cannot read {}: {reason}", path.display())]
    Read { path: PathBuf, reason: String },
    /// Any other error, in the file `path`.
    #[error("{}: {error}", path.display())]
    File {
        path: PathBuf,
        error: Box<UrdfError>,
    },
    /// Not well-formed XML (the message carries roxmltree's line:column).
    #[error("malformed XML: {0}")]
    Xml(#[from] roxmltree::Error),
    /// The document element is not `<robot>`.
    #[error("line {line}: the document element is <{found}>, expected <robot>")]
    NotRobot { found: String, line: u32 },
    /// A missing, unparsable, non-finite or out-of-range value, or an unknown joint type.
    #[error("{at}: {field}: {reason}")]
    Invalid {
        at: At,
        /// The attribute or element, as `<origin xyz>`.
        field: String,
        reason: String,
    },
    /// Two links, or two joints, with one name.
    #[error("{at}: the name is already used at line {first_line}")]
    Duplicate { at: At, first_line: u32 },
    /// A joint names a link that is not defined.
    #[error("{at}: its {role} link \"{link}\" is not defined")]
    MissingLink {
        at: At,
        /// `parent` or `child`.
        role: &'static str,
        link: String,
    },
    /// A link is the child of two joints.
    #[error("{at}: is the child of two joints, \"{first}\" and \"{second}\" (the links must form a tree)")]
    TwoParents {
        at: At,
        first: String,
        second: String,
    },
    /// The joints form a cycle (no root above the link).
    #[error("{at}: lies on a cycle of joints (it is its own ancestor)")]
    Cycle { at: At },
    /// More than one link is no joint's child.
    #[error("several root links (no joint's child): {}; the links must form a single tree", roots.join(", "))]
    SeveralRoots { roots: Vec<String> },
    /// The tip link is not defined.
    #[error("tip link \"{tip}\" is not defined; the links are: {}", links.join(", "))]
    TipNotFound { tip: String, links: Vec<String> },
    /// A floating or planar joint anywhere, or a mimic joint on the root → tip chain.
    #[error("{at}: {what} joints are not supported {scope}{hint}")]
    Unsupported {
        at: At,
        /// `floating`, `planar` or `mimic`.
        what: &'static str,
        /// "on the chain root → tip", or why not even off it.
        scope: &'static str,
        /// For a mimic joint on the chain: the tip that ends the chain before the first one
        /// (`; the chain to link "x" has none: --tip x`), when that chain has a movable joint.
        hint: String,
    },
    /// An `<inertial>` that is not physical.
    #[error("{at}: <inertial>: {reason}")]
    Inertia {
        at: At,
        reason: String,
        /// Whether [`crate::InertiaRule::Balance`] would repair it (the reason then says so).
        repairable: bool,
    },
    /// A movable joint's axis is zero.
    #[error("{at}: <axis xyz>: the axis ({}, {}, {}) is zero, it cannot be normalized", axis[0], axis[1], axis[2])]
    ZeroAxis { at: At, axis: [f64; 3] },
    /// `<limit lower>` exceeds `<limit upper>`.
    #[error("{at}: <limit>: lower {lower} > upper {upper}")]
    Limits { at: At, lower: f64, upper: f64 },
    /// The chain root → tip has no revolute, continuous or prismatic joint.
    #[error("the chain from the root link \"{root}\" to the tip link \"{tip}\" has no movable joint (revolute, continuous or prismatic)")]
    NoMovableJoint { root: String, tip: String },
    /// A parse option is wrong (`armature`, `gravity`).
    #[error("option {field}: {reason}")]
    Option { field: String, reason: String },
}
