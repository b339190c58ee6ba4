//! The kinematic tree: names resolved, every link the child of at most one joint, no cycle, a
//! single root; and the path from the root to a link.

use std::collections::HashMap;

use crate::error::{At, UrdfError};
use crate::xml::Description;

pub(crate) struct Tree {
    /// Index of the root link.
    pub root: usize,
    /// Per link, the joint whose child it is (`None` for the root).
    parent_joint: Vec<Option<usize>>,
    /// Per joint, (parent link, child link).
    pub ends: Vec<(usize, usize)>,
    /// Per link, the joints whose parent it is, in file order.
    pub child_joints: Vec<Vec<usize>>,
    names: HashMap<String, usize>,
}

impl Tree {
    pub fn new(d: &Description) -> Result<Tree, UrdfError> {
        let mut names: HashMap<String, usize> = HashMap::new();
        for (i, link) in d.links.iter().enumerate() {
            if let Some(&first) = names.get(&link.name) {
                return Err(UrdfError::Duplicate {
                    at: link_at(d, i),
                    first_line: d.links[first].line,
                });
            }
            names.insert(link.name.clone(), i);
        }
        let mut joint_names = HashMap::new();
        let mut parent_joint: Vec<Option<usize>> = vec![None; d.links.len()];
        let mut child_joints = vec![Vec::new(); d.links.len()];
        let mut ends = Vec::with_capacity(d.joints.len());
        for (j, joint) in d.joints.iter().enumerate() {
            let at = At {
                element: format!("joint \"{}\"", joint.name),
                line: joint.line,
            };
            if let Some(first) = joint_names.insert(joint.name.as_str(), joint.line) {
                return Err(UrdfError::Duplicate {
                    at,
                    first_line: first,
                });
            }
            let find = |role: &'static str, link: &str, line: u32| {
                names
                    .get(link)
                    .copied()
                    .ok_or_else(|| UrdfError::MissingLink {
                        at: At { line, ..at.clone() },
                        role,
                        link: link.to_string(),
                    })
            };
            let parent = find("parent", &joint.parent, joint.parent_line)?;
            let child = find("child", &joint.child, joint.child_line)?;
            if let Some(first) = parent_joint[child] {
                return Err(UrdfError::TwoParents {
                    at: link_at(d, child),
                    first: d.joints[first].name.clone(),
                    second: joint.name.clone(),
                });
            }
            parent_joint[child] = Some(j);
            child_joints[parent].push(j);
            ends.push((parent, child));
        }
        // With at most one parent each, walking up from any link reaches a root, or comes back
        // to a link of the same walk: a cycle. Links known to reach a root end a walk early.
        let n = d.links.len();
        let mut reaches_root = vec![false; n];
        let mut on_walk = vec![false; n];
        for start in 0..n {
            let mut walk = Vec::new();
            let mut link = start;
            while !reaches_root[link] {
                if on_walk[link] {
                    return Err(UrdfError::Cycle {
                        at: link_at(d, link),
                    });
                }
                on_walk[link] = true;
                walk.push(link);
                match parent_joint[link] {
                    Some(j) => link = ends[j].0,
                    None => break,
                }
            }
            for link in walk {
                reaches_root[link] = true;
            }
        }
        let roots: Vec<usize> = (0..n).filter(|&l| parent_joint[l].is_none()).collect();
        if roots.len() > 1 {
            return Err(UrdfError::SeveralRoots {
                roots: roots.iter().map(|&l| d.links[l].name.clone()).collect(),
            });
        }
        Ok(Tree {
            // No link at all: the tip is not found below.
            root: roots.first().copied().unwrap_or(0),
            parent_joint,
            ends,
            child_joints,
            names,
        })
    }

    pub fn link(&self, name: &str) -> Option<usize> {
        self.names.get(name).copied()
    }

    /// The joints from the root to `link`, in order.
    pub fn path_to(&self, link: usize) -> Vec<usize> {
        let mut path = Vec::new();
        let mut link = link;
        while let Some(j) = self.parent_joint[link] {
            path.push(j);
            link = self.ends[j].0;
        }
        path.reverse();
        path
    }
}

fn link_at(d: &Description, link: usize) -> At {
    At {
        element: format!("link \"{}\"", d.links[link].name),
        line: d.links[link].line,
    }
}
