//! The expression graph behind `Sym` ([`crate::sym`]): a thread-local, hash-consed arena of
//! nodes. It knows nothing of `Sym`: the handles, the arena check and the evaluation of traced
//! outputs ([`crate::sym::eval`], [`crate::sym::count_ops`]) are in [`crate::sym`].
//!
//! Every node of a `Sym` is made by a constructor of [`Graph`] ([`Graph::constant`],
//! [`Graph::input`], [`Graph::add`], [`Graph::sub`], [`Graph::mul`], [`Graph::div`],
//! [`Graph::neg`], [`Graph::un`], [`Graph::bin`]), which first folds constants and trivial
//! identities (x·0, x·1, x+0, x−x, −(−x), c⊕c, …) and then looks the normalized operation up
//! in a hash map, so that the same operation on the same operands always yields the same node:
//! structural sharing is common-subexpression elimination for free. Commutative operations
//! have their operands ordered by node id.
//!
//! Beside the operations the arena records what the traced code says about them (the naming
//! hook of `tvsmc_core::real::Real`): a name and an equation per node ([`Graph::name`]) and
//! the section of the derivation each node was created in ([`Graph::section`]). They are for
//! the emitter's `let`s and comments only: no fold, no lookup and no count reads them.
//!
//! Output is never produced by iterating a hash map: nodes are numbered in creation
//! order and every walk over the graph ([`Graph::reachable`], [`Graph::eval`], [`Graph::count_ops`]) goes by
//! increasing node id, which is a topological order (operands are always created before
//! the node that uses them).

use std::cell::RefCell;
use std::collections::{BTreeMap, HashMap};
use std::sync::atomic::{AtomicU32, Ordering};

/// Index of a node in the arena.
pub type NodeId = u32;

/// Unary function nodes, emitted as calls into `libm`.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, PartialOrd, Ord)]
pub enum Func {
    Sin,
    Cos,
    Tan,
    Sqrt,
    Exp,
    Ln,
    Atan,
    Asin,
    Acos,
    Abs,
    Cbrt,
    Exp2,
    ExpM1,
    Log2,
    Log10,
    Ln1p,
    Sinh,
    Cosh,
    Tanh,
    Asinh,
    Acosh,
    Atanh,
}

impl Func {
    /// The `libm` function implementing this node.
    pub fn libm_name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Sqrt => "sqrt",
            Func::Exp => "exp",
            Func::Ln => "log",
            Func::Atan => "atan",
            Func::Asin => "asin",
            Func::Acos => "acos",
            Func::Abs => "fabs",
            Func::Cbrt => "cbrt",
            Func::Exp2 => "exp2",
            Func::ExpM1 => "expm1",
            Func::Log2 => "log2",
            Func::Log10 => "log10",
            Func::Ln1p => "log1p",
            Func::Sinh => "sinh",
            Func::Cosh => "cosh",
            Func::Tanh => "tanh",
            Func::Asinh => "asinh",
            Func::Acosh => "acosh",
            Func::Atanh => "atanh",
        }
    }

    /// Evaluate with `libm` (the same functions the emitted code calls).
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Func::Sin => libm::sin(x),
            Func::Cos => libm::cos(x),
            Func::Tan => libm::tan(x),
            Func::Sqrt => libm::sqrt(x),
            Func::Exp => libm::exp(x),
            Func::Ln => libm::log(x),
            Func::Atan => libm::atan(x),
            Func::Asin => libm::asin(x),
            Func::Acos => libm::acos(x),
            Func::Abs => libm::fabs(x),
            Func::Cbrt => libm::cbrt(x),
            Func::Exp2 => libm::exp2(x),
            Func::ExpM1 => libm::expm1(x),
            Func::Log2 => libm::log2(x),
            Func::Log10 => libm::log10(x),
            Func::Ln1p => libm::log1p(x),
            Func::Sinh => libm::sinh(x),
            Func::Cosh => libm::cosh(x),
            Func::Tanh => libm::tanh(x),
            Func::Asinh => libm::asinh(x),
            Func::Acosh => libm::acosh(x),
            Func::Atanh => libm::atanh(x),
        }
    }
}

/// Binary function nodes, emitted as calls into `libm`.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, PartialOrd, Ord)]
pub enum Func2 {
    /// `atan2(y, x)`
    Atan2,
    /// `pow(x, y)`
    Pow,
    /// `fmod(x, y)` (Rust's `%` on f64)
    Fmod,
    /// `copysign(x, y)` (used for `signum` as `copysign(1, x)`)
    Copysign,
    /// `fdim(x, y) = max(x − y, 0)` (used for `abs_sub`)
    Fdim,
}

impl Func2 {
    /// The `libm` function implementing this node.
    pub fn libm_name(self) -> &'static str {
        match self {
            Func2::Atan2 => "atan2",
            Func2::Pow => "pow",
            Func2::Fmod => "fmod",
            Func2::Copysign => "copysign",
            Func2::Fdim => "fdim",
        }
    }

    /// Evaluate with `libm` (the same functions the emitted code calls).
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Func2::Atan2 => libm::atan2(a, b),
            Func2::Pow => libm::pow(a, b),
            Func2::Fmod => libm::fmod(a, b),
            Func2::Copysign => libm::copysign(a, b),
            Func2::Fdim => libm::fdim(a, b),
        }
    }
}

/// One node of the graph. Operands always have smaller ids than the node itself.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum Op {
    /// `args[arg][index]` of the traced function.
    Input {
        arg: u32,
        index: u32,
    },
    /// A constant, stored as its f64 bits (−0.0 is normalized to +0.0).
    Const(u64),
    Add(NodeId, NodeId),
    Sub(NodeId, NodeId),
    Mul(NodeId, NodeId),
    Div(NodeId, NodeId),
    Neg(NodeId),
    Un(Func, NodeId),
    Bin(Func2, NodeId, NodeId),
}

impl Op {
    /// The constant value, if this is a constant node.
    pub fn as_const(&self) -> Option<f64> {
        match *self {
            Op::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    /// Operands of this node (0, 1 or 2 of them).
    pub fn operands(&self) -> impl Iterator<Item = NodeId> {
        let (a, b) = match *self {
            Op::Input { .. } | Op::Const(_) => (None, None),
            Op::Neg(a) | Op::Un(_, a) => (Some(a), None),
            Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) | Op::Bin(_, a, b) => {
                (Some(a), Some(b))
            }
        };
        a.into_iter().chain(b)
    }
}

/// The arena: nodes in creation order plus the hash-consing table.
#[derive(Clone, Debug)]
pub struct Graph {
    nodes: Vec<Op>,
    /// Sample values recorded for input nodes (to detect inconsistent re-use).
    input_samples: HashMap<NodeId, u64>,
    table: HashMap<Op, NodeId>,
    epoch: u32,
    /// Name and equation ("" for none) of the named nodes (the first name given is kept).
    names: HashMap<NodeId, (String, String)>,
    /// Section of each node (index into `sections`, +1; 0 before any section).
    section_of: Vec<u32>,
    /// Section titles, in the order they were first entered.
    sections: Vec<String>,
    /// The section new nodes are created in (as in `section_of`).
    current: u32,
}

impl Default for Graph {
    fn default() -> Self {
        Graph::new()
    }
}

static NEXT_EPOCH: AtomicU32 = AtomicU32::new(1);

thread_local! {
    static ARENA: RefCell<Graph> = RefCell::new(Graph::new());
}

fn const_bits(c: f64) -> u64 {
    // normalize −0.0 to +0.0 so that there is a single zero node
    if c == 0.0 {
        0
    } else {
        c.to_bits()
    }
}

/// Whether `1/c` is exactly representable (c = ±2^k, normal, with normal reciprocal).
fn exact_reciprocal(c: f64) -> bool {
    if !c.is_normal() {
        return false;
    }
    let r = 1.0 / c;
    r.is_normal() && c.abs().to_bits() & ((1u64 << 52) - 1) == 0
}

impl Graph {
    /// A fresh, empty graph with a new unique epoch.
    pub fn new() -> Self {
        Graph {
            nodes: Vec::new(),
            input_samples: HashMap::new(),
            table: HashMap::new(),
            epoch: NEXT_EPOCH.fetch_add(1, Ordering::Relaxed),
            names: HashMap::new(),
            section_of: Vec::new(),
            sections: Vec::new(),
            current: 0,
        }
    }

    /// Names node `id` `name`, tagged with equation `eq` ("" for none), unless it is a
    /// constant (inlined as a literal) or already named.
    pub fn set_name(&mut self, id: NodeId, name: &str, eq: &str) {
        if name.is_empty() || matches!(self.op(id), Op::Const(_)) {
            return;
        }
        self.names
            .entry(id)
            .or_insert_with(|| (name.to_string(), eq.to_string()));
    }

    /// The name and equation ("" for none) of node `id`, if it was named.
    pub fn name(&self, id: NodeId) -> Option<(&str, &str)> {
        self.names.get(&id).map(|(n, e)| (n.as_str(), e.as_str()))
    }

    /// Nodes created from now on belong to section `title` (entering a section again returns
    /// to it).
    pub fn enter_section(&mut self, title: &str) {
        let k = match self.sections.iter().position(|s| s == title) {
            Some(k) => k,
            None => {
                self.sections.push(title.to_string());
                self.sections.len() - 1
            }
        };
        self.current = u32::try_from(k + 1).expect("tvsmc-codegen: too many sections");
    }

    /// The title of the section node `id` was created in (`None` before any section).
    pub fn section(&self, id: NodeId) -> Option<&str> {
        match self.section_of[id as usize] {
            0 => None,
            k => Some(self.sections[k as usize - 1].as_str()),
        }
    }

    /// Number of nodes created so far (reachable or not).
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether no node has been created.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The epoch identifying this arena (handles from another arena are rejected).
    pub fn epoch(&self) -> u32 {
        self.epoch
    }

    /// The operation of node `id`.
    pub fn op(&self, id: NodeId) -> Op {
        self.nodes[id as usize]
    }

    /// All nodes in creation (= topological) order.
    pub fn ops(&self) -> &[Op] {
        &self.nodes
    }

    fn raw(&mut self, op: Op) -> NodeId {
        if let Some(&id) = self.table.get(&op) {
            return id;
        }
        let id = NodeId::try_from(self.nodes.len()).expect("tvsmc-codegen: more than 2^32 nodes");
        self.nodes.push(op);
        self.section_of.push(self.current);
        self.table.insert(op, id);
        id
    }

    /// The node for constant `c`.
    pub fn constant(&mut self, c: f64) -> NodeId {
        self.raw(Op::Const(const_bits(c)))
    }

    /// The node for input `args[arg][index]`; `sample` must be the same on every call.
    pub fn input(&mut self, arg: usize, index: usize, sample: f64) -> NodeId {
        let op = Op::Input {
            arg: u32::try_from(arg).expect("input arg index too large"),
            index: u32::try_from(index).expect("input element index too large"),
        };
        let id = self.raw(op);
        let bits = sample.to_bits();
        let prev = *self.input_samples.entry(id).or_insert(bits);
        assert!(
            prev == bits,
            "tvsmc-codegen: input ({arg}, {index}) created twice with different samples \
             ({} then {sample})",
            f64::from_bits(prev)
        );
        id
    }

    fn cst(&self, id: NodeId) -> Option<f64> {
        self.nodes[id as usize].as_const()
    }

    fn is_c(&self, id: NodeId, c: f64) -> bool {
        self.cst(id) == Some(c)
    }

    /// `a + b`
    pub fn add(&mut self, a: NodeId, b: NodeId) -> NodeId {
        if let (Some(x), Some(y)) = (self.cst(a), self.cst(b)) {
            return self.constant(x + y);
        }
        if self.is_c(a, 0.0) {
            return b;
        }
        if self.is_c(b, 0.0) {
            return a;
        }
        // a + (−y) → a − y ; (−x) + b → b − x
        if let Op::Neg(y) = self.op(b) {
            return self.sub(a, y);
        }
        if let Op::Neg(x) = self.op(a) {
            return self.sub(b, x);
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.raw(Op::Add(a, b))
    }

    /// `a − b`
    pub fn sub(&mut self, a: NodeId, b: NodeId) -> NodeId {
        if let (Some(x), Some(y)) = (self.cst(a), self.cst(b)) {
            return self.constant(x - y);
        }
        if a == b {
            return self.constant(0.0);
        }
        if self.is_c(b, 0.0) {
            return a;
        }
        if self.is_c(a, 0.0) {
            return self.neg(b);
        }
        // a − (−y) → a + y
        if let Op::Neg(y) = self.op(b) {
            return self.add(a, y);
        }
        self.raw(Op::Sub(a, b))
    }

    /// `a · b`
    pub fn mul(&mut self, a: NodeId, b: NodeId) -> NodeId {
        if let (Some(x), Some(y)) = (self.cst(a), self.cst(b)) {
            return self.constant(x * y);
        }
        if self.is_c(a, 0.0) || self.is_c(b, 0.0) {
            return self.constant(0.0);
        }
        if self.is_c(a, 1.0) {
            return b;
        }
        if self.is_c(b, 1.0) {
            return a;
        }
        if self.is_c(a, -1.0) {
            return self.neg(b);
        }
        if self.is_c(b, -1.0) {
            return self.neg(a);
        }
        // (−x)·(−y) → x·y
        if let (Op::Neg(x), Op::Neg(y)) = (self.op(a), self.op(b)) {
            return self.mul(x, y);
        }
        // Constant reassociation: (x·c1)·c2 → x·(c1·c2), (−x)·c → x·(−c). Jets convert between
        // raw derivatives and Taylor coefficients by factorials (x·½ then ·2): this folds them.
        // Changes the result by at most an ulp or two, never its meaning.
        let (c, other) = match (self.cst(a), self.cst(b)) {
            (Some(c), None) => (Some(c), b),
            (None, Some(c)) => (Some(c), a),
            _ => (None, a),
        };
        if let Some(c2) = c {
            match self.op(other) {
                Op::Mul(p, q) => {
                    if let Some(c1) = self.cst(p).or(self.cst(q)) {
                        let x = if self.cst(p).is_some() { q } else { p };
                        let k = self.constant(c1 * c2);
                        return self.mul(x, k);
                    }
                }
                Op::Neg(x) => {
                    let k = self.constant(-c2);
                    return self.mul(x, k);
                }
                _ => {}
            }
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.raw(Op::Mul(a, b))
    }

    /// `a / b`
    pub fn div(&mut self, a: NodeId, b: NodeId) -> NodeId {
        if let (Some(x), Some(y)) = (self.cst(a), self.cst(b)) {
            return self.constant(x / y);
        }
        if self.is_c(a, 0.0) {
            return self.constant(0.0);
        }
        if self.is_c(b, 1.0) {
            return a;
        }
        if self.is_c(b, -1.0) {
            return self.neg(a);
        }
        if let Some(c) = self.cst(b) {
            if exact_reciprocal(c) {
                let r = self.constant(1.0 / c);
                return self.mul(a, r);
            }
        }
        self.raw(Op::Div(a, b))
    }

    /// `−a`
    pub fn neg(&mut self, a: NodeId) -> NodeId {
        if let Some(x) = self.cst(a) {
            return self.constant(-x);
        }
        match self.op(a) {
            Op::Neg(x) => x,
            Op::Sub(x, y) => self.sub(y, x),
            _ => self.raw(Op::Neg(a)),
        }
    }

    /// `f(a)`
    pub fn un(&mut self, f: Func, a: NodeId) -> NodeId {
        if let Some(x) = self.cst(a) {
            return self.constant(f.apply(x));
        }
        // cos(acos u) → u and sin(acos u) → √(1 − u²), exact on acos's domain [−1, 1]; the
        // root is built as the acos derivative builds it, so the two share one sqrt. Inverse
        // kinematics then costs no sin/cos of θ2.
        if let Op::Un(Func::Acos, u) = self.op(a) {
            match f {
                Func::Cos => return u,
                Func::Sin => {
                    let uu = self.mul(u, u);
                    let one = self.constant(1.0);
                    let r = self.sub(one, uu);
                    return self.un(Func::Sqrt, r);
                }
                _ => {}
            }
        }
        self.raw(Op::Un(f, a))
    }

    /// `f(a, b)`
    pub fn bin(&mut self, f: Func2, a: NodeId, b: NodeId) -> NodeId {
        if let (Some(x), Some(y)) = (self.cst(a), self.cst(b)) {
            return self.constant(f.apply(x, y));
        }
        self.raw(Op::Bin(f, a, b))
    }

    /// Mark of the nodes reachable from `roots` (indexed by node id).
    pub fn reachable(&self, roots: &[NodeId]) -> Vec<bool> {
        let mut live = vec![false; self.nodes.len()];
        for &r in roots {
            live[r as usize] = true;
        }
        // operands have smaller ids: one backward sweep suffices
        for id in (0..self.nodes.len()).rev() {
            if live[id] {
                for o in self.nodes[id].operands() {
                    live[o as usize] = true;
                }
            }
        }
        live
    }

    /// Evaluate the nodes reachable from `roots` on `inputs` and return the root values.
    ///
    /// # Panics
    /// If a reachable input `(arg, index)` is missing from `inputs`.
    pub fn eval(&self, roots: &[NodeId], inputs: &[&[f64]]) -> Vec<f64> {
        let live = self.reachable(roots);
        let mut val = vec![0.0; self.nodes.len()];
        for (id, op) in self.nodes.iter().enumerate() {
            if !live[id] {
                continue;
            }
            let v = |n: NodeId| val[n as usize];
            val[id] = match *op {
                Op::Input { arg, index } => {
                    let (arg, index) = (arg as usize, index as usize);
                    let a = inputs.get(arg).unwrap_or_else(|| {
                        panic!(
                            "eval: input argument {arg} missing ({} given)",
                            inputs.len()
                        )
                    });
                    *a.get(index).unwrap_or_else(|| {
                        panic!(
                            "eval: input argument {arg} has {} elements, element {index} needed",
                            a.len()
                        )
                    })
                }
                Op::Const(bits) => f64::from_bits(bits),
                Op::Add(a, b) => v(a) + v(b),
                Op::Sub(a, b) => v(a) - v(b),
                Op::Mul(a, b) => v(a) * v(b),
                Op::Div(a, b) => v(a) / v(b),
                Op::Neg(a) => -v(a),
                Op::Un(f, a) => f.apply(v(a)),
                Op::Bin(f, a, b) => f.apply(v(a), v(b)),
            };
        }
        roots.iter().map(|&r| val[r as usize]).collect()
    }

    /// For every live `Sin(a)` whose `Cos(a)` is live too: map sin id → cos id.
    /// Both are emitted as one `libm::sincos(a)` call.
    pub fn sincos_pairs(&self, live: &[bool]) -> BTreeMap<NodeId, NodeId> {
        let mut pairs = BTreeMap::new();
        for (id, op) in self.nodes.iter().enumerate() {
            if !live[id] {
                continue;
            }
            if let Op::Un(Func::Sin, a) = *op {
                if let Some(&c) = self.table.get(&Op::Un(Func::Cos, a)) {
                    if live[c as usize] {
                        pairs.insert(id as NodeId, c);
                    }
                }
            }
        }
        pairs
    }

    /// Operation counts over the nodes reachable from `roots`.
    pub fn count_ops(&self, roots: &[NodeId]) -> OpCounts {
        let live = self.reachable(roots);
        let pairs = self.sincos_pairs(&live);
        let paired_cos: std::collections::BTreeSet<NodeId> = pairs.values().copied().collect();
        let mut c = OpCounts::default();
        for (id, op) in self.nodes.iter().enumerate() {
            if !live[id] {
                continue;
            }
            match op {
                Op::Const(_) => continue,
                Op::Input { .. } => c.inputs += 1,
                Op::Add(..) | Op::Sub(..) | Op::Neg(_) => c.adds += 1,
                Op::Mul(..) => c.muls += 1,
                Op::Div(..) => c.divs += 1,
                Op::Un(f, _) => {
                    let id = id as NodeId;
                    if pairs.contains_key(&id) {
                        *c.calls.entry("sincos").or_default() += 1;
                    } else if !paired_cos.contains(&id) {
                        *c.calls.entry(f.libm_name()).or_default() += 1;
                    }
                }
                Op::Bin(f, ..) => *c.calls.entry(f.libm_name()).or_default() += 1,
            }
            c.nodes += 1;
        }
        c
    }
}

/// Operation counts of a set of outputs (reachable nodes only, constants excluded).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct OpCounts {
    /// Reachable non-constant nodes (inputs included; a sincos pair counts as two nodes).
    pub nodes: usize,
    /// Distinct inputs read.
    pub inputs: usize,
    /// Additions, subtractions and negations.
    pub adds: usize,
    /// Multiplications.
    pub muls: usize,
    /// Divisions.
    pub divs: usize,
    /// Calls into libm by function name (`sincos` for a fused sin/cos pair).
    pub calls: BTreeMap<&'static str, usize>,
}

impl OpCounts {
    /// Total number of libm calls.
    pub fn transcendental(&self) -> usize {
        self.calls.values().sum()
    }

    /// add + mul + div.
    pub fn flops(&self) -> usize {
        self.adds + self.muls + self.divs
    }

    /// e.g. `120 add, 210 mul, 3 div, 4 transcendental (2 sincos, 1 sqrt, 1 atan2)`.
    pub fn summary(&self) -> String {
        let mut s = format!(
            "{} add, {} mul, {} div, {} transcendental",
            self.adds,
            self.muls,
            self.divs,
            self.transcendental()
        );
        if !self.calls.is_empty() {
            let mut calls: Vec<(&&str, &usize)> = self.calls.iter().collect();
            // most frequent first, ties by name (deterministic)
            calls.sort_by(|a, b| b.1.cmp(a.1).then(a.0.cmp(b.0)));
            let parts: Vec<String> = calls.iter().map(|(n, k)| format!("{k} {n}")).collect();
            s.push_str(&format!(" ({})", parts.join(", ")));
        }
        s
    }
}

/// Run `f` on the current thread's arena.
pub fn with<R>(f: impl FnOnce(&mut Graph) -> R) -> R {
    ARENA.with(|g| f(&mut g.borrow_mut()))
}

/// Start a fresh arena on this thread. `Sym`s created before are invalidated
/// (using one afterwards panics with a clear message).
pub fn reset() {
    with(|g| *g = Graph::new());
}

/// Take the finished graph out of this thread's arena, leaving a fresh one.
/// `Sym`s created before are invalidated for further tracing, but their ids (`Sym::id`) index
/// into the returned graph.
pub fn take() -> Graph {
    with(std::mem::take)
}
