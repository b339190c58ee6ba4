//! From the checked tree to the chain: the movable joints root → tip, every other link merged
//! rigidly (at q = 0) into the body it hangs from, the tip frame.

use tvsmc_core::chain::{ChainParams, JointKind, Link};

use crate::error::{At, UrdfError};
use crate::inertia::{self, Inertia};
use crate::transform::Frame;
use crate::tree::Tree;
use crate::xml::{Description, JointType};
use crate::{InertiaRule, JointInfo, Options, Repair, Robot};

pub(crate) fn build(
    d: &Description,
    tree: &Tree,
    tip_name: &str,
    options: &Options,
) -> Result<Robot, UrdfError> {
    let tip = tree.link(tip_name).ok_or_else(|| UrdfError::TipNotFound {
        tip: tip_name.to_string(),
        links: d.links.iter().map(|l| l.name.clone()).collect(),
    })?;
    let path = tree.path_to(tip);
    let mut on_chain = vec![false; d.joints.len()];
    for &j in &path {
        on_chain[j] = true;
    }
    // The link before the first mimic joint of the chain: a tip that works, if the chain to it
    // has a movable joint.
    let before_mimic = path
        .iter()
        .position(|&j| d.joints[j].mimic_line.is_some())
        .filter(|&p| path[..p].iter().any(|&j| d.joints[j].kind.is_movable()))
        .map(|p| d.links[tree.ends[path[p]].0].name.clone());
    for (j, joint) in d.joints.iter().enumerate() {
        let (what, line) = match (joint.kind, joint.mimic_line) {
            (JointType::Floating, _) => ("floating", joint.line),
            (JointType::Planar, _) => ("planar", joint.line),
            (_, Some(line)) if on_chain[j] => ("mimic", line),
            _ => continue,
        };
        return Err(UrdfError::Unsupported {
            at: At {
                element: format!("joint \"{}\"", joint.name),
                line,
            },
            what,
            scope: if on_chain[j] {
                "on the chain root → tip"
            } else {
                "anywhere, not even off the chain (locked at 0, it would weld a free body to the arm)"
            },
            hint: match (&before_mimic, what) {
                (Some(link), "mimic") => format!(
                    "; the chain to link \"{link}\", before the first mimic joint, has none \
                     (tip \"{link}\")"
                ),
                _ => String::new(),
            },
        });
    }

    // Per joint, its index among the movable joints of the chain.
    let mut index = vec![None; d.joints.len()];
    let movable: Vec<usize> = path
        .iter()
        .copied()
        .filter(|&j| d.joints[j].kind.is_movable())
        .collect();
    for (k, &j) in movable.iter().enumerate() {
        index[j] = Some(k);
    }
    let n = movable.len();
    let root_name = &d.links[tree.root].name;
    if n == 0 {
        return Err(UrdfError::NoMovableJoint {
            root: root_name.clone(),
            tip: tip_name.to_string(),
        });
    }
    let armature = armature(options, &movable, d)?;
    for (i, g) in options.gravity.iter().enumerate() {
        if !g.is_finite() {
            return Err(UrdfError::Option {
                field: format!("gravity[{i}]"),
                reason: format!("{g} is not finite"),
            });
        }
    }

    // Every link's body (None: fixed to the root) and its frame in that body's joint frame.
    let mut body = vec![None; d.links.len()];
    let mut frame = vec![Frame::IDENTITY; d.links.len()];
    let mut placement = vec![Frame::IDENTITY; n];
    let mut stack = vec![tree.root];
    while let Some(link) = stack.pop() {
        for &j in &tree.child_joints[link] {
            let child = tree.ends[j].1;
            let in_body = frame[link].then(&d.joints[j].origin);
            match index[j] {
                Some(k) => {
                    placement[k] = in_body;
                    body[child] = Some(k);
                }
                None => {
                    body[child] = body[link];
                    frame[child] = in_body;
                }
            }
            stack.push(child);
        }
    }
    let mut parts = vec![Vec::new(); n];
    // Which links each body is made of (those with an `<inertial>`), and the links welded to
    // the root whose inertials the dynamics do not use.
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut welded = Vec::new();
    let mut repaired = Vec::new();
    for (l, link) in d.links.iter().enumerate() {
        match (body[l], &link.inertial) {
            (Some(k), Some(inertial)) => {
                parts[k].push(inertial.in_parent_of(&frame[l]));
                members[k].push(l);
            }
            (None, Some(_)) => welded.push(link.name.clone()),
            _ => {}
        }
    }

    let mut links = Vec::with_capacity(n);
    let mut joints = Vec::with_capacity(n);
    for (k, &j) in movable.iter().enumerate() {
        let joint = &d.joints[j];
        let body = checked_body(d, &members[k], &parts[k], options.inertia, &mut repaired)?;
        if !body.is_finite() || !is_finite(&placement[k]) {
            return Err(UrdfError::Invalid {
                at: At {
                    element: format!("joint \"{}\"", joint.name),
                    line: joint.line,
                },
                field: "its frame and body".to_string(),
                reason: "the frame or the merged inertia overflows f64 (values too large)"
                    .to_string(),
            });
        }
        let kind = match joint.kind {
            JointType::Prismatic => JointKind::Prismatic,
            _ => JointKind::Revolute,
        };
        links.push(Link {
            joint: joint.name.clone(),
            kind,
            placement: placement[k].to_placement(),
            axis: joint.axis,
            mass: body.mass,
            com: body.com.into(),
            inertia: std::array::from_fn(|r| std::array::from_fn(|c| body.about_com[(r, c)])),
            armature: armature[k],
        });
        joints.push(JointInfo {
            name: joint.name.clone(),
            kind,
            lower: joint.lower,
            upper: joint.upper,
            velocity: joint.velocity,
            effort: joint.effort,
            damping: joint.damping,
            friction: joint.friction,
        });
    }
    if !is_finite(&frame[tip]) {
        return Err(UrdfError::Invalid {
            at: At {
                element: format!("link \"{tip_name}\""),
                line: d.links[tip].line,
            },
            field: "its frame".to_string(),
            reason: "the tip frame overflows f64 (values too large)".to_string(),
        });
    }
    Ok(Robot {
        name: d.name.clone(),
        root: root_name.clone(),
        tip: tip_name.to_string(),
        chain: ChainParams {
            links,
            gravity: options.gravity,
            tip: frame[tip].to_placement(),
        },
        joints,
        welded,
        repaired,
    })
}

/// A moving body, merged from the links `members` (`parts`, in one frame), checked by the
/// inertial rules (`crate::inertia::check`): no link with a negative mass, and the merged body
/// physical; under [`InertiaRule::Balance`] a tensor that fails is repaired
/// ([`inertia::balance`]) and recorded. A body of one link is named by it; a merged one by every
/// link in it.
fn checked_body(
    d: &Description,
    members: &[usize],
    parts: &[Inertia],
    rule: InertiaRule,
    repaired: &mut Vec<Repair>,
) -> Result<Inertia, UrdfError> {
    let at = |l: usize| {
        d.links[l].inertial_at.clone().unwrap_or(At {
            element: format!("link \"{}\"", d.links[l].name),
            line: d.links[l].line,
        })
    };
    for (&l, p) in members.iter().zip(parts) {
        if p.mass < 0.0 {
            return Err(UrdfError::Inertia {
                at: at(l),
                reason: format!("negative mass {} kg", p.mass),
                repairable: false,
            });
        }
    }
    let mut merged = Inertia::merge(parts);
    let Some(&first) = members.first() else {
        return Ok(merged);
    };
    if !merged.is_finite() {
        return Ok(merged); // reported with the joint's frame by the caller
    }
    let names = || {
        members
            .iter()
            .map(|&l| d.links[l].name.clone())
            .collect::<Vec<_>>()
    };
    let Err(reason) = inertia::check(merged.mass, &merged.about_com) else {
        return Ok(merged);
    };
    let repair = match rule {
        InertiaRule::Balance if merged.mass > 0.0 => inertia::balance(&merged.about_com),
        _ => None,
    };
    if let Some((tensor, before, after)) = repair {
        merged.about_com = tensor;
        repaired.push(Repair {
            links: names(),
            before,
            after,
        });
        return Ok(merged);
    }
    let repairable = rule == InertiaRule::Strict && merged.mass > 0.0;
    let option = match repairable {
        true => {
            "; `[robot] inertia = \"balance\"` repairs it (the least change that makes it \
             physical), with a warning"
        }
        false => "",
    };
    Err(UrdfError::Inertia {
        at: at(first),
        repairable,
        reason: match members.len() {
            1 => format!("{reason}{option}"),
            _ => format!(
                "the body of links {} merged by fixed joints: {reason}{option}",
                names()
                    .iter()
                    .map(|n| format!("\"{n}\""))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        },
    })
}

/// `options.armature`, n finite values ≥ 0, or zeros.
fn armature(options: &Options, movable: &[usize], d: &Description) -> Result<Vec<f64>, UrdfError> {
    let Some(values) = &options.armature else {
        return Ok(vec![0.0; movable.len()]);
    };
    if values.len() != movable.len() {
        let names: Vec<&str> = movable.iter().map(|&j| d.joints[j].name.as_str()).collect();
        return Err(UrdfError::Option {
            field: "armature".to_string(),
            reason: format!(
                "{} values, but the chain has {} movable joints ({})",
                values.len(),
                movable.len(),
                names.join(", ")
            ),
        });
    }
    for (i, (&v, &j)) in values.iter().zip(movable).enumerate() {
        if !(v.is_finite() && v >= 0.0) {
            return Err(UrdfError::Option {
                field: format!("armature[{i}]"),
                reason: format!(
                    "{v} for joint \"{}\": must be finite and ≥ 0",
                    d.joints[j].name
                ),
            });
        }
    }
    Ok(values.clone())
}

fn is_finite(frame: &Frame) -> bool {
    frame
        .rotation
        .iter()
        .chain(frame.translation.iter())
        .all(|v| v.is_finite())
}
