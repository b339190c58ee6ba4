//! The pass both back ends (Rust, [`super::function`]; C, [`super::c`]) run on one function
//! before writing a line: the live nodes in creation (= topological) order, the local name of
//! each (a traced name made an identifier and unique, else `xN`), one [`Step`] per statement
//! (a read of an input, an operation, a fused sin/cos pair) with the nodes it defines and
//! reads, and its comments (the section line that heads it, the equations of what it
//! defines). The back ends differ only in how they spell a step, so the two texts have the
//! same statements in the same order under the same names.

use super::tokens::sanitize;
use super::FnSpec;
use crate::graph::{Func, Func2, Graph, NodeId, Op, OpCounts};
use crate::sym;
use std::collections::{BTreeMap, BTreeSet};

/// What a statement computes. Operands are node ids: a constant's is spelled as a literal, any
/// other's as its local name ([`Plan::names`]).
#[derive(Clone, Copy, Debug)]
pub(super) enum Expr {
    /// `inputs[arg][index]` of the function.
    Input {
        arg: usize,
        index: usize,
    },
    Add(NodeId, NodeId),
    Sub(NodeId, NodeId),
    Mul(NodeId, NodeId),
    Div(NodeId, NodeId),
    Neg(NodeId),
    Un(Func, NodeId),
    Bin(Func2, NodeId, NodeId),
    /// sin and cos of one operand: the step defines the sin node, then the cos node.
    SinCos(NodeId),
}

/// One statement of the body.
pub(super) struct Step {
    /// The nodes it defines (two for [`Expr::SinCos`]).
    pub(super) defs: Vec<NodeId>,
    /// The non-constant nodes it reads.
    pub(super) uses: Vec<NodeId>,
    pub(super) expr: Expr,
    /// The title of the section that starts with this statement (`"… (continued)"` when the
    /// section was left and entered again), without comment markers.
    pub(super) section: Option<String>,
    /// The equations of the nodes it defines, `, `-joined, without comment markers.
    pub(super) equations: Option<String>,
}

impl Step {
    /// Whether the statement reads an input argument.
    pub(super) fn is_input(&self) -> bool {
        matches!(self.expr, Expr::Input { .. })
    }
}

/// A function's body, planned.
pub(super) struct Plan {
    /// The local name of every live non-constant node.
    pub(super) names: BTreeMap<NodeId, String>,
    pub(super) steps: Vec<Step>,
    pub(super) counts: OpCounts,
}

/// Plans the body of `spec` in `g`. `names`: use the traced names (else every local is `xN`
/// and no step has a comment); `reserved`: words no local may take besides the Rust ones
/// ([`sanitize`]); `fuse_sincos`: a live sin/cos pair of one operand is one [`Expr::SinCos`]
/// step (else two steps, in creation order).
///
/// # Panics
/// On an input out of the declared ones, or handles from another arena.
pub(super) fn plan(
    g: &Graph,
    spec: &FnSpec,
    names_on: bool,
    reserved: &[&str],
    fuse_sincos: bool,
) -> Plan {
    let context = spec.name.as_str();
    let roots: Vec<NodeId> = spec
        .outputs
        .iter()
        .flat_map(|(_, v)| v.iter().map(|&s| sym::check(g, s)))
        .collect();
    let live = g.reachable(&roots);
    let pairs = match fuse_sincos {
        true => g.sincos_pairs(&live),
        false => BTreeMap::new(),
    };
    let paired_cos: BTreeSet<NodeId> = pairs.values().copied().collect();
    let counts = g.count_ops(&roots);

    // renumber live non-constant nodes in creation order; named ones take their names
    let mut names = BTreeMap::new();
    let mut taken: BTreeSet<String> = spec.inputs.iter().map(|(a, _)| a.clone()).collect();
    for (id, op) in g.ops().iter().enumerate() {
        if live[id] && !matches!(op, Op::Const(_)) {
            let k = names.len();
            let name = match g.name(id as NodeId).filter(|_| names_on) {
                Some((n, _)) => {
                    let base = sanitize(n, reserved);
                    let mut name = base.clone();
                    let mut i = 2;
                    while taken.contains(&name) {
                        name = format!("{base}_{i}");
                        i += 1;
                    }
                    taken.insert(name.clone());
                    name
                }
                None => format!("x{k}"),
            };
            names.insert(id as NodeId, name);
        }
    }
    let named = |ids: &[NodeId]| -> Vec<NodeId> {
        ids.iter()
            .copied()
            .filter(|i| names.contains_key(i))
            .collect()
    };

    let mut steps = Vec::new();
    for (id, op) in g.ops().iter().enumerate() {
        let id = id as NodeId;
        if !live[id as usize] || matches!(op, Op::Const(_)) {
            continue; // dead, or a constant: inlined
        }
        let (defs, expr) = match *op {
            Op::Const(_) => unreachable!(),
            Op::Input { arg, index } => {
                let (arg, index) = (arg as usize, index as usize);
                let (aname, len) = spec.inputs.get(arg).unwrap_or_else(|| {
                    panic!(
                        "tvsmc-codegen: `{context}` reads input argument {arg}, but only {} \
                         inputs are declared",
                        spec.inputs.len()
                    )
                });
                assert!(
                    index < *len,
                    "tvsmc-codegen: `{context}` reads {aname}[{index}], but {aname} has length \
                     {len}"
                );
                (vec![id], Expr::Input { arg, index })
            }
            Op::Add(a, b) => (vec![id], Expr::Add(a, b)),
            Op::Sub(a, b) => (vec![id], Expr::Sub(a, b)),
            Op::Mul(a, b) => (vec![id], Expr::Mul(a, b)),
            Op::Div(a, b) => (vec![id], Expr::Div(a, b)),
            Op::Neg(a) => (vec![id], Expr::Neg(a)),
            Op::Un(Func::Sin, a) if pairs.contains_key(&id) => {
                (vec![id, pairs[&id]], Expr::SinCos(a))
            }
            Op::Un(Func::Cos, _) if paired_cos.contains(&id) => continue,
            Op::Un(f, a) => (vec![id], Expr::Un(f, a)),
            Op::Bin(f, a, b) => (vec![id], Expr::Bin(f, a, b)),
        };
        let uses = match expr {
            Expr::SinCos(a) => named(&[a]),
            _ => named(&op.operands().collect::<Vec<_>>()),
        };
        steps.push(Step {
            defs,
            uses,
            expr,
            section: None,
            equations: None,
        });
    }
    if names_on {
        annotate(g, &mut steps);
    }
    Plan {
        names,
        steps,
        counts,
    }
}

/// The comments of the steps: a section line before the first statement of each run of
/// statements created in one section (`(continued)` when the section was left and entered
/// again; a computed statement starts a run, an input read only in one body), the equations
/// of the nodes a statement defines after it.
fn annotate(g: &Graph, steps: &mut [Step]) {
    let mut last: Option<&str> = None;
    let mut seen = BTreeSet::new();
    for st in steps.iter_mut() {
        let section = g.section(st.defs[0]);
        if let Some(title) = section.filter(|_| section != last) {
            let again = if seen.insert(title) {
                ""
            } else {
                " (continued)"
            };
            st.section = Some(format!("{title}{again}"));
        }
        last = section;
        let mut eqs: Vec<&str> = Vec::new();
        for &d in &st.defs {
            if let Some((_, eq)) = g.name(d) {
                if !eq.is_empty() && !eqs.contains(&eq) {
                    eqs.push(eq);
                }
            }
        }
        if !eqs.is_empty() {
            st.equations = Some(eqs.join(", "));
        }
    }
}
