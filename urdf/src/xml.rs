//! Reading the document: the `<link>` and `<joint>` children of `<robot>`, each value parsed and
//! checked where it stands (numbers finite, movable axes nonzero, inertials physical, limits
//! ordered), so that every error can name its element and line. Other elements (`<material>`,
//! `<transmission>`, `<gazebo>`, `<visual>`, `<collision>`, …) are ignored.

use nalgebra::{Matrix3, Vector3};
use roxmltree::{Document, Node, ParsingOptions};

use crate::error::{At, UrdfError};
use crate::inertia::Inertia;
use crate::transform::Frame;

/// The `<robot>` element.
pub(crate) struct Description {
    pub name: String,
    pub links: Vec<LinkElement>,
    pub joints: Vec<JointElement>,
}

pub(crate) struct LinkElement {
    pub name: String,
    pub line: u32,
    /// In the link frame; `None` without `<inertial>` (massless).
    pub inertial: Option<Inertia>,
    /// Where its `<inertial>` is, for messages.
    pub inertial_at: Option<At>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum JointType {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    Floating,
    Planar,
}

impl JointType {
    pub fn is_movable(self) -> bool {
        matches!(
            self,
            JointType::Revolute | JointType::Continuous | JointType::Prismatic
        )
    }
}

pub(crate) struct JointElement {
    pub name: String,
    pub line: u32,
    pub kind: JointType,
    pub parent: String,
    pub parent_line: u32,
    pub child: String,
    pub child_line: u32,
    /// The joint frame (= the child link's frame) in the parent link's frame.
    pub origin: Frame,
    /// Normalized for movable joints; default (1, 0, 0).
    pub axis: [f64; 3],
    /// `<limit lower upper>` of a revolute or prismatic joint (each 0 when omitted, as URDF
    /// says); `None` without `<limit>` and for every other type.
    pub lower: Option<f64>,
    pub upper: Option<f64>,
    pub effort: Option<f64>,
    pub velocity: Option<f64>,
    /// `<dynamics damping friction>`, 0 when omitted.
    pub damping: f64,
    pub friction: f64,
    /// The line of `<mimic>`, if any.
    pub mimic_line: Option<u32>,
}

pub(crate) fn read(text: &str) -> Result<Description, UrdfError> {
    let options = ParsingOptions {
        allow_dtd: true,
        ..ParsingOptions::default()
    };
    let doc = Document::parse_with_options(text, options)?;
    let r = Reader {
        newlines: text.match_indices('\n').map(|(i, _)| i).collect(),
    };
    let robot = doc.root_element();
    if robot.tag_name().name() != "robot" {
        return Err(UrdfError::NotRobot {
            found: robot.tag_name().name().to_string(),
            line: r.line(robot),
        });
    }
    let name = r.required(robot, "name", "<robot>")?.to_string();
    let mut links = Vec::new();
    let mut joints = Vec::new();
    for node in robot.children().filter(Node::is_element) {
        match node.tag_name().name() {
            "link" => links.push(r.link(node)?),
            "joint" => joints.push(r.joint(node)?),
            _ => {}
        }
    }
    Ok(Description {
        name,
        links,
        joints,
    })
}

/// Reads the elements; holds the byte offsets of the document's newlines, so that a line number
/// costs a binary search (roxmltree's `text_pos_at` counts from the start each time).
struct Reader {
    newlines: Vec<usize>,
}

impl Reader {
    fn link(&self, node: Node) -> Result<LinkElement, UrdfError> {
        let name = self.name_of(node)?;
        let element = format!("link \"{name}\"");
        let inertial_node = self.child(node, "inertial", &element)?;
        let inertial = inertial_node
            .map(|n| self.inertial(n, &element))
            .transpose()?;
        Ok(LinkElement {
            name,
            line: self.line(node),
            inertial,
            inertial_at: inertial_node.map(|n| self.at(&element, n)),
        })
    }

    /// The `<inertial>`'s numbers (finite); whether they are physical is checked on the bodies
    /// the dynamics use, merged ([`crate::model`]).
    fn inertial(&self, node: Node, element: &str) -> Result<Inertia, UrdfError> {
        let origin = self.origin(node, element)?;
        let mass = self.required_child(node, "mass", element)?;
        let mass = self.required_number(mass, "value", element)?;
        let tensor = self.required_child(node, "inertia", element)?;
        let value = |name| self.required_number(tensor, name, element);
        let (xx, xy, xz) = (value("ixx")?, value("ixy")?, value("ixz")?);
        let (yy, yz, zz) = (value("iyy")?, value("iyz")?, value("izz")?);
        let tensor = Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz);
        Ok(Inertia {
            mass,
            com: Vector3::zeros(),
            about_com: tensor,
        }
        .in_parent_of(&origin))
    }

    fn joint(&self, node: Node) -> Result<JointElement, UrdfError> {
        let name = self.name_of(node)?;
        let element = format!("joint \"{name}\"");
        let kind = match self.required(node, "type", &element)? {
            "revolute" => JointType::Revolute,
            "continuous" => JointType::Continuous,
            "prismatic" => JointType::Prismatic,
            "fixed" => JointType::Fixed,
            "floating" => JointType::Floating,
            "planar" => JointType::Planar,
            other => {
                return Err(invalid(
                    &self.at(&element, node),
                    "<joint type>",
                    format!("\"{other}\" is not a URDF joint type (revolute, continuous, prismatic, fixed, floating, planar)"),
                ))
            }
        };
        let parent = self.required_child(node, "parent", &element)?;
        let child = self.required_child(node, "child", &element)?;
        let axis = match self.child(node, "axis", &element)? {
            None => [1.0, 0.0, 0.0],
            Some(axis) => {
                let at = self.at(&element, axis);
                let v = vector(&at, "<axis xyz>", self.required(axis, "xyz", &element)?)?;
                if kind.is_movable() {
                    normalized(v).ok_or(UrdfError::ZeroAxis { at, axis: v })?
                } else {
                    v
                }
            }
        };

        let limit = self.child(node, "limit", &element)?;
        let value = |name, non_negative| self.number_in(limit, name, &element, non_negative);
        let (effort, velocity) = (value("effort", true)?, value("velocity", true)?);
        let (lower, upper) = (value("lower", false)?, value("upper", false)?);
        let (lower, upper) = match (kind, limit) {
            (JointType::Revolute | JointType::Prismatic, Some(limit)) => {
                let (lower, upper) = (lower.unwrap_or(0.0), upper.unwrap_or(0.0));
                if lower > upper {
                    return Err(UrdfError::Limits {
                        at: self.at(&element, limit),
                        lower,
                        upper,
                    });
                }
                (Some(lower), Some(upper))
            }
            _ => (None, None),
        };
        let dynamics = self.child(node, "dynamics", &element)?;
        let value = |name| self.number_in(dynamics, name, &element, true);
        let (damping, friction) = (value("damping")?, value("friction")?);

        Ok(JointElement {
            origin: self.origin(node, &element)?,
            line: self.line(node),
            kind,
            parent: self.required(parent, "link", &element)?.to_string(),
            parent_line: self.line(parent),
            child: self.required(child, "link", &element)?.to_string(),
            child_line: self.line(child),
            axis,
            lower,
            upper,
            effort,
            velocity,
            damping: damping.unwrap_or(0.0),
            friction: friction.unwrap_or(0.0),
            mimic_line: self.child(node, "mimic", &element)?.map(|n| self.line(n)),
            name,
        })
    }

    /// The `<origin xyz rpy>` child of `node`, each attribute 0 when omitted; the identity without
    /// `<origin>`.
    fn origin(&self, node: Node, element: &str) -> Result<Frame, UrdfError> {
        let Some(origin) = self.child(node, "origin", element)? else {
            return Ok(Frame::IDENTITY);
        };
        let at = self.at(element, origin);
        let value = |name: &str| match origin.attribute(name) {
            None => Ok([0.0; 3]),
            Some(text) => vector(&at, &format!("<origin {name}>"), text),
        };
        Ok(Frame::from_xyz_rpy(value("xyz")?, value("rpy")?))
    }

    /// The `name` of a `<link>` or `<joint>`: present and not empty.
    fn name_of(&self, node: Node) -> Result<String, UrdfError> {
        let tag = node.tag_name().name();
        let name = self.required(node, "name", &format!("<{tag}>"))?;
        if name.is_empty() {
            let at = self.at(&format!("<{tag}>"), node);
            return Err(invalid(&at, &format!("<{tag} name>"), "empty"));
        }
        Ok(name.to_string())
    }

    /// The only child element `tag` of `node`, if any; two are an error (which one counts?).
    fn child<'a, 'i>(
        &self,
        node: Node<'a, 'i>,
        tag: &str,
        element: &str,
    ) -> Result<Option<Node<'a, 'i>>, UrdfError> {
        let mut found = node.children().filter(|n| n.has_tag_name(tag));
        let first = found.next();
        if let Some(second) = found.next() {
            let first_line = first.map_or(0, |n| self.line(n));
            return Err(invalid(
                &self.at(element, second),
                &format!("<{tag}>"),
                format!("a second <{tag}> (the first is at line {first_line})"),
            ));
        }
        Ok(first)
    }

    fn required_child<'a, 'i>(
        &self,
        node: Node<'a, 'i>,
        tag: &str,
        element: &str,
    ) -> Result<Node<'a, 'i>, UrdfError> {
        self.child(node, tag, element)?
            .ok_or_else(|| invalid(&self.at(element, node), &format!("<{tag}>"), "missing"))
    }

    fn required<'a>(
        &self,
        node: Node<'a, '_>,
        attribute: &str,
        element: &str,
    ) -> Result<&'a str, UrdfError> {
        node.attribute(attribute).ok_or_else(|| {
            let field = format!("<{} {attribute}>", node.tag_name().name());
            invalid(&self.at(element, node), &field, "missing")
        })
    }

    fn required_number(
        &self,
        node: Node,
        attribute: &str,
        element: &str,
    ) -> Result<f64, UrdfError> {
        let text = self.required(node, attribute, element)?;
        let field = format!("<{} {attribute}>", node.tag_name().name());
        number(&self.at(element, node), &field, text)
    }

    /// The number in the attribute `name` of `node` (`<limit>`, `<dynamics>`), if both are there;
    /// `non_negative` refuses a value below 0.
    fn number_in(
        &self,
        node: Option<Node>,
        name: &str,
        element: &str,
        non_negative: bool,
    ) -> Result<Option<f64>, UrdfError> {
        let Some((node, text)) = node.and_then(|n| Some((n, n.attribute(name)?))) else {
            return Ok(None);
        };
        let at = self.at(element, node);
        let field = format!("<{} {name}>", node.tag_name().name());
        let value = number(&at, &field, text)?;
        if non_negative && value < 0.0 {
            return Err(invalid(&at, &field, format!("{value} is negative")));
        }
        Ok(Some(value))
    }

    fn at(&self, element: &str, node: Node) -> At {
        At {
            element: element.to_string(),
            line: self.line(node),
        }
    }

    /// The 1-based line where `node` starts.
    fn line(&self, node: Node) -> u32 {
        let before = self.newlines.partition_point(|&at| at < node.range().start);
        u32::try_from(before + 1).unwrap_or(u32::MAX)
    }
}

fn number(at: &At, field: &str, text: &str) -> Result<f64, UrdfError> {
    let value: f64 = text
        .trim()
        .parse()
        .map_err(|_| invalid(at, field, format!("\"{text}\" is not a number")))?;
    if !value.is_finite() {
        return Err(invalid(at, field, format!("\"{text}\" is not finite")));
    }
    Ok(value)
}

/// Three numbers separated by white space.
fn vector(at: &At, field: &str, text: &str) -> Result<[f64; 3], UrdfError> {
    let words: Vec<&str> = text.split_whitespace().collect();
    let [x, y, z] = words[..] else {
        return Err(invalid(
            at,
            field,
            format!("\"{text}\" has {} numbers, expected 3", words.len()),
        ));
    };
    Ok([
        number(at, field, x)?,
        number(at, field, y)?,
        number(at, field, z)?,
    ])
}

/// `v / |v|`, `None` for the zero vector (scaled first, so that no finite v overflows).
fn normalized(v: [f64; 3]) -> Option<[f64; 3]> {
    let v = Vector3::from(v);
    let scale = v.abs().max();
    (scale > 0.0).then(|| (v / scale).normalize().into())
}

fn invalid(at: &At, field: &str, reason: impl Into<String>) -> UrdfError {
    UrdfError::Invalid {
        at: at.clone(),
        field: field.to_string(),
        reason: reason.into(),
    }
}
