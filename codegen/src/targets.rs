//! What the generator traces: the plants of the project, run through the very code of the
//! numeric path (`tvsmc-core`) on [`Sym`], specialized to the μ and the elimination order that
//! STEP 1 finds at a sample point.
//!
//! For each plant four functions are emitted:
//! - `gains(t, reference, model, design)`: the reference jets (60)–(61) and everything after
//!   them in one straight-line function, t → x*, u*, A, B, T, D, Λ;
//! - `control(t, reference, model, design, x, sliding)`: the whole controller map
//!   (t, x) → (τ, σ) of the continuous sliding law (33)–(41) on those gains;
//! - `gains_from_jets(q, model, design)`: the same from given joint jets q*(t) (any trajectory);
//! - `t_rate_from_jets(q, model, design)`: Ṫ, for checking identity (26) on the generated path.
//!
//! The inputs are named as the model names them (`j1`, `h`, `radius`, `lambda1`, `alpha1_0`,
//! `th1`, `s0_1`, …), the quantities by the core's code that forms them (see
//! [`crate::emit`], *Names*).
//!
//! Input layouts (all f64, SI): `q[i·L + k]` = k-th time derivative of joint i (L = jet length);
//! `design = [λ_1 … λ_m, α^1_0 … α^1_(μ1−1), …, α^m_0 …]`; the model and reference layouts are
//! given per plant below.

use crate::emit::{EmitOptions, Emitted, FnSpec, Precision, TracedModule};
use crate::graph;
use crate::shipped::shipped;
pub use crate::shipped::{panda, ur5, Shipped, PANDA, UR5};
use crate::sym::Sym;
pub use crate::trace::default_sliding;
use crate::trace::{build_rs, design_inputs, jets_input, sample_state, traced_law};
use tvsmc_core::arm::{ArmModel, ArmParams};
use tvsmc_core::jet::Jet;
use tvsmc_core::layout::{self, ARM_JET_LEN};
use tvsmc_core::linalg::Mat;
use tvsmc_core::narm::NLinkArm;
use tvsmc_core::numeric::{analyze, rows_of, Structure};
use tvsmc_core::placement::{try_place_rows, Design};
use tvsmc_core::plant::{linearize, mechanical_reference, Mechanical};
use tvsmc_core::real::Real;
use tvsmc_core::reference::{Circle, JointReference, JointSine};

/// Traced outputs, each row-major.
struct Traced {
    law: Law,
    xs: Vec<Sym>,
    us: Vec<Sym>,
    a: Vec<Sym>,
    b: Vec<Sym>,
    t: Vec<Sym>,
    t_dot: Vec<Sym>,
    d: Vec<Sym>,
    lambda: Vec<Sym>,
}

fn flat<const N: usize>(m: &Mat<Jet<Sym, N>>, f: impl Fn(&Jet<Sym, N>) -> Sym) -> Vec<Sym> {
    (0..m.rows())
        .flat_map(|i| (0..m.cols()).map(move |j| (i, j)))
        .map(|(i, j)| f(&m.get(i, j)))
        .collect()
}

/// The values the continuous law needs, kept as matrices.
struct Law {
    t: Mat<Sym>,
    d: Mat<Sym>,
    lambda: Mat<Sym>,
}

fn trace<P: Mechanical<Sym>, const N: usize>(
    plant: &P,
    q: &[Jet<Sym, N>],
    design: &Design<Sym>,
    s: &Structure,
) -> Traced {
    let (xs, us) = mechanical_reference(plant, q);
    let (a, b) = linearize(plant, &xs, &us);
    let rows = rows_of(plant, s.rows, q, &a, &b, &s.mu, &s.order);
    let p = try_place_rows(&a, &b, &s.mu, design, &rows).expect("jet length chosen by analyze");
    let re = |j: &Jet<Sym, N>| j.re();
    Traced {
        law: Law {
            t: p.t.map(|j| j.re()),
            d: p.d.map(|j| j.re()),
            lambda: p.lambda.map(|j| j.re()),
        },
        xs: xs.iter().map(re).collect(),
        us: us.iter().map(re).collect(),
        a: flat(&a, re),
        b: flat(&b, re),
        t: flat(&p.t, re),
        t_dot: flat(&p.t, |j| j.deriv().re()),
        d: flat(&p.d, re),
        lambda: flat(&p.lambda, re),
    }
}

fn gains_outputs(t: &Traced) -> Vec<(String, Vec<Sym>)> {
    vec![
        ("xs".into(), t.xs.clone()),
        ("us".into(), t.us.clone()),
        ("a".into(), t.a.clone()),
        ("b".into(), t.b.clone()),
        ("t".into(), t.t.clone()),
        ("d".into(), t.d.clone()),
        ("lambda".into(), t.lambda.clone()),
    ]
}

const GAINS_DOC: &str =
    "The linearization (54)–(55) along the reference and the time-varying pole placement \
(7)–(25): x*, u*, A(t), B(t), T(t), D(t), Λ(t), each row-major.";
const CONTROL_DOC: &str =
    "The whole controller map (t, x) → (τ, σ) for the continuous sliding-mode law (33)–(41): \
reference jets, linearization, pole placement and the law in one function. τ = u*(t) + Δu, \
Δu = Λ⁻¹(−D Δx + v), v_i = −(S_iᵀA_i*ω_i + q_i sgn σ_i + k_i σ_i), ω = T Δx, Δx = x − x*(t); \
no boundary layer, no friction feed-forward, sgn as `signum` (sgn(±0) = ±1).";
const RATE_DOC: &str =
    "Ṫ(t), the time derivative of T(t) of (25), row-major, for checking identity (26): \
Ṫ + T(A − BΛ⁻¹D) − A*T = 0.";

/// The `control` function: the continuous law on the traced gains; inputs 4 (x) and 5
/// (sliding = [s0_1 … s0_m, q_1 … q_m, k_1 … k_m]) follow those of `gains`.
#[allow(clippy::too_many_arguments)]
fn control_spec(
    tr: &Traced,
    dsym: &Design<Sym>,
    s: &Structure,
    reference_len: usize,
    model_len: usize,
    dlen: usize,
    x_sample: &[f64],
    sliding: &[f64],
    coordinate: &str,
) -> FnSpec {
    let (n, m) = (x_sample.len(), s.mu.len());
    let law = &tr.law;
    let (tau, sigma) = traced_law(
        (&law.t, &law.d, &law.lambda),
        &s.mu,
        &dsym.alpha,
        (&tr.xs, &tr.us),
        (4, coordinate),
        x_sample,
        sliding,
    );
    FnSpec {
        name: "control".into(),
        doc: CONTROL_DOC.into(),
        inputs: vec![
            ("t".into(), 1),
            ("reference".into(), reference_len),
            ("model".into(), model_len),
            ("design".into(), dlen),
            ("x".into(), n),
            ("sliding".into(), 3 * m),
        ],
        out_struct: "Control".into(),
        outputs: vec![("tau".into(), tau), ("sigma".into(), sigma)],
    }
}

/// Emits the three functions for one plant, given closures that build the traced inputs.
#[allow(clippy::too_many_arguments)]
fn emit_plant<P: Mechanical<Sym>, R: JointReference<Sym>, const N: usize>(
    doc: &str,
    s: &Structure,
    model_len: usize,
    reference_len: usize,
    build_plant: impl Fn(usize) -> P,
    build_reference: impl Fn(usize) -> R,
    t_sample: f64,
    q_sample: &[Jet<f64, N>],
    design: &Design<f64>,
    x_sample: &[f64],
    sliding: &[f64],
) -> TracedModule {
    let dof = q_sample.len();
    // gains(t, reference, model, design), in its own arena
    graph::reset();
    let t = Jet::<Sym, N>::variable(Sym::input(0, 0, t_sample).named("time"));
    let reference = build_reference(1);
    let plant = build_plant(2);
    let (dsym, dlen) = design_inputs(3, design);
    let q = reference.joints(t);
    let tr = trace(&plant, &q, &dsym, s);
    let control = control_spec(
        &tr,
        &dsym,
        s,
        reference_len,
        model_len,
        dlen,
        x_sample,
        sliding,
        plant.coordinate(),
    );
    let timed = vec![
        FnSpec {
            name: "gains".into(),
            doc: format!(
            "{GAINS_DOC}\n\nFrom the time t (s): the reference jets are traced into the same code."
        ),
            inputs: vec![
                ("t".into(), 1),
                ("reference".into(), reference_len),
                ("model".into(), model_len),
                ("design".into(), dlen),
            ],
            out_struct: "Gains".into(),
            outputs: gains_outputs(&tr),
        },
        control,
    ];
    let timed_graph = graph::take();
    // gains_from_jets(q, model, design) and t_rate_from_jets, sharing a second arena
    let q = jets_input(0, q_sample);
    let plant = build_plant(1);
    let (dsym, _) = design_inputs(2, design);
    let tr = trace(&plant, &q, &dsym, s);
    let q_in = vec![
        ("q".into(), dof * N),
        ("model".into(), model_len),
        ("design".into(), dlen),
    ];
    let from_jets = vec![FnSpec {
        name: "gains_from_jets".into(),
        doc: format!("{GAINS_DOC}\n\nFrom joint jets: `q[i*{N} + k]` is the k-th time derivative of joint i."),
        inputs: q_in.clone(),
        out_struct: "Gains".into(),
        outputs: gains_outputs(&tr),
    },
    FnSpec {
        name: "t_rate_from_jets".into(),
        doc: format!("{RATE_DOC}\n\nInputs as for [`gains_from_jets`]."),
        inputs: q_in,
        out_struct: "TRate".into(),
        outputs: vec![("t_dot".into(), tr.t_dot)],
    }];
    TracedModule {
        doc: doc.to_string(),
        groups: vec![(timed_graph, timed), (graph::take(), from_jets)],
    }
}

/// The paper's 2-link arm along the paper's circle (μ = (2, 2) from STEP 1).
pub fn arm() -> Emitted {
    arm_with(&build_rs())
}

/// [`arm`] in single precision (`generated/arm_f32.rs`): the same trace, f32 text.
pub fn arm_f32() -> Emitted {
    arm_with(&EmitOptions {
        precision: Precision::F32,
        ..build_rs()
    })
}

/// The structure the arm's code is specialized to: STEP 1 at t = 0 on the paper's arm and
/// circle (μ, the rows method, the elimination order, the jet length). A config whose own
/// STEP 1 gives another structure cannot use the arm's code.
pub fn arm_structure() -> Structure {
    analyze(&ArmParams::paper().model::<f64>(), &Circle::paper(), 0.0)
        .expect("STEP 1 on the paper arm")
}

/// [`arm`] with explicit [`EmitOptions`] (`tvsmc generate` heads the file with its own name and
/// chooses the precision; a test compares the code with and without names): the same trace.
pub fn arm_with(opts: &EmitOptions) -> Emitted {
    arm_traced(opts.precision).emit(opts)
}

/// The arm's trace, not yet written ([`TracedModule::emit`] with `precision` is [`arm_with`]; the
/// precision only changes the module doc's last line).
pub fn arm_traced(precision: Precision) -> TracedModule {
    let params = ArmParams::paper();
    let circle = Circle::paper();
    let design = Design::default_for(2);
    let s = arm_structure();
    assert_eq!(
        s.jet_len, ARM_JET_LEN,
        "the arm's jet length changed: update ARM_JET_LEN"
    );
    let t0 = 0.5;
    let q_sample = circle.joints(Jet::<f64, ARM_JET_LEN>::variable(t0));
    let mv = layout::arm_model(&params);
    let cv = layout::circle(&circle);
    let doc = format!(
        "The 2-link arm of the paper (56)–(59), design model friction-free, tracking the circle (60)–(61).\n\
         Specialized by STEP 1 to μ = {:?}, elimination order of Rᵀ {:?}, jets of length {ARM_JET_LEN}.\n\
         model = [J1 + m1 r1², J2 + m2 r2², m2 r2 l1, extra M11 term] (kg·m²);\n\
         reference = [cx, cy, radius, period, l1, l2] (m, m, m, s, m, m);\n\
         design = [λ1, λ2, α¹0, α¹1, α²0, α²1].{}",
        s.mu,
        s.order,
        match precision {
            Precision::F64 => "",
            Precision::F32 =>
                "\nSingle precision: every input, output and constant is f32 (libm's f32 functions).",
        }
    );
    emit_plant::<_, _, ARM_JET_LEN>(
        &doc,
        &s,
        4,
        6,
        |arg| ArmModel {
            j1: Sym::input(arg, 0, mv[0]).named("j1"),
            j2: Sym::input(arg, 1, mv[1]).named("j2"),
            h: Sym::input(arg, 2, mv[2]).named("h"),
            m11_extra: Sym::input(arg, 3, mv[3]).named("m11_extra"),
        },
        |arg| Circle {
            center: [
                Sym::input(arg, 0, cv[0]).named("cx"),
                Sym::input(arg, 1, cv[1]).named("cy"),
            ],
            radius: Sym::input(arg, 2, cv[2]).named("radius"),
            period: Sym::input(arg, 3, cv[3]).named("period"),
            links: [
                Sym::input(arg, 4, cv[4]).named("l1"),
                Sym::input(arg, 5, cv[5]).named("l2"),
            ],
        },
        t0,
        &q_sample,
        &design,
        &sample_state(&q_sample),
        &default_sliding(2),
    )
}

/// A planar n-link rigid arm (recursive Newton–Euler) along a joint-space sine reference.
pub fn nlink(n: usize) -> Emitted {
    nlink_with(n, &build_rs())
}

/// The jet length the n-link arm's generated code is specialized to: `gains_from_jets` reads
/// `q[i·NLINK_JET_LEN + k]`.
pub const NLINK_JET_LEN: usize = 3;

/// [`nlink`] with explicit [`EmitOptions`] (the scale study compares split and unsplit bodies).
pub fn nlink_with(n: usize, opts: &EmitOptions) -> Emitted {
    const L: usize = NLINK_JET_LEN;
    let arm = NLinkArm::uniform(n);
    let reference = layout::nlink_default_reference(n);
    let design = Design::default_for(n);
    let s = analyze(&arm, &reference, 0.0).expect("STEP 1 on the n-link arm");
    assert_eq!(s.jet_len, L, "the n-link arm's jet length changed");
    let t0 = 0.5;
    let q_sample = reference.joints(Jet::<f64, L>::variable(t0));
    let mv = layout::nlink_model(&arm);
    let rv = layout::nlink_reference(&reference);
    let doc = format!(
        "A planar {n}-link rigid arm (recursive Newton–Euler, no gravity) along a joint-space sine reference.\n\
         Specialized by STEP 1 to μ = {:?}, elimination order of Rᵀ {:?}, jets of length {L}.\n\
         model = [m_1..{n}, l_1..{n}, r_1..{n}, J_1..{n}] (kg, m, m, kg·m², J about the centre);\n\
         reference = [center_1..{n}, amplitude_1..{n}, phase_1..{n}, period] (rad, rad, rad, s);\n\
         design = [λ_1..{n}, then α^i_0, α^i_1 per joint].",
        s.mu, s.order
    );
    let input = |arg: usize, base: usize, count: usize, vals: &[f64], name: &str| -> Vec<Sym> {
        (0..count)
            .map(|k| Sym::input(arg, base + k, vals[base + k]).named(&format!("{name}{}", k + 1)))
            .collect()
    };
    emit_plant::<_, _, L>(
        &doc,
        &s,
        4 * n,
        3 * n + 1,
        |arg| NLinkArm {
            m: input(arg, 0, n, &mv, "mass"),
            l: input(arg, n, n, &mv, "l"),
            r: input(arg, 2 * n, n, &mv, "r"),
            j: input(arg, 3 * n, n, &mv, "j"),
        },
        |arg| JointSine {
            center: input(arg, 0, n, &rv, "center"),
            amplitude: input(arg, n, n, &rv, "amplitude"),
            phase: input(arg, 2 * n, n, &rv, "phase"),
            // One period input shared by every joint (the same node: 2π/period is formed once).
            period: vec![Sym::input(arg, 3 * n, rv[3 * n]).named("period"); n],
        },
        t0,
        &q_sample,
        &design,
        &sample_state(&q_sample),
        &default_sliding(n),
    )
    .emit(opts)
}

/// Where a [`Target`]'s code is compiled besides the checked-in `generated/` crate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Compiled {
    /// Always, into the `tvsmc` crate: the paper's path.
    Always,
    /// Into the `tvsmc` crate with its `shipped-robots` feature (`--path generated` for a
    /// shipped robot, its bench keys).
    ShippedRobots,
    /// Only in `generated/` (the f32 robots: `tvsmc generate` writes them for a crate).
    CheckedIn,
}

/// One module the generator emits for this repository: `generated/{name}.rs`, and, as
/// [`Target::compiled`] says, the same text in the `tvsmc` crate (through its build.rs).
/// [`TARGETS`] is the one list that build.rs, `src/generated.rs`, `generated/lib.rs` and the
/// freshness test read.
#[derive(Clone, Copy)]
pub struct Target {
    /// The module's file stem.
    pub name: &'static str,
    /// The module's doc line in the crates that compile it.
    pub doc: &'static str,
    pub precision: Precision,
    pub compiled: Compiled,
    /// The shipped robot it is the controller of, if any.
    pub robot: Option<&'static Shipped>,
    emit: fn() -> Emitted,
}

impl Target {
    /// Traces and emits the module.
    pub fn emit(&self) -> Emitted {
        (self.emit)()
    }
}

/// The targets of [`TARGETS`] the `tvsmc` crate compiles (build.rs emits them into OUT_DIR),
/// with their index in [`TARGETS`]: [`Compiled::Always`], and [`Compiled::ShippedRobots`] when
/// `shipped_robots` (its feature) is on.
pub fn compiled_targets(shipped_robots: bool) -> impl Iterator<Item = (usize, &'static Target)> {
    TARGETS
        .iter()
        .enumerate()
        .filter(move |(_, t)| match t.compiled {
            Compiled::Always => true,
            Compiled::ShippedRobots => shipped_robots,
            Compiled::CheckedIn => false,
        })
}

impl std::fmt::Debug for Target {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Target")
            .field("name", &self.name)
            .field("compiled", &self.compiled)
            .finish_non_exhaustive()
    }
}

/// Every module the generator emits for this repository, in `generated/lib.rs` order: the
/// paper's arm (f64 and f32) and the 3-link arm, compiled into `tvsmc` always; the shipped
/// robots in f64 (compiled in with the `shipped-robots` feature) and in f32 (checked in only).
pub const TARGETS: [Target; 7] = [
    Target {
        name: "arm",
        doc: "The paper's 2-link arm: `gains(t, reference, model, design)`, `control`, `gains_from_jets`, `t_rate_from_jets`.",
        precision: Precision::F64,
        compiled: Compiled::Always,
        robot: None,
        emit: arm,
    },
    Target {
        name: "arm_f32",
        doc: "The paper's 2-link arm in single precision: the functions of `arm` on f32.",
        precision: Precision::F32,
        compiled: Compiled::Always,
        robot: None,
        emit: arm_f32,
    },
    Target {
        name: "arm3",
        doc: "A planar 3-link rigid arm (μ = (2, 2, 2)), the generator's second plant.",
        precision: Precision::F64,
        compiled: Compiled::Always,
        robot: None,
        emit: || nlink(3),
    },
    Target {
        name: "panda",
        doc: "The Franka Panda (7 joints, `robots/panda.urdf` to `panda_link8`): `gains_from_jets(q, inertia, design)`, `control_from_jets`, `t_rate_from_jets`.",
        precision: Precision::F64,
        compiled: Compiled::ShippedRobots,
        robot: Some(&PANDA),
        emit: panda,
    },
    Target {
        name: "ur5",
        doc: "The UR5 (6 joints, `robots/ur5.urdf` to `tool0`): the same functions as `panda`.",
        precision: Precision::F64,
        compiled: Compiled::ShippedRobots,
        robot: Some(&UR5),
        emit: ur5,
    },
    Target {
        name: "panda_f32",
        doc: "The Franka Panda in single precision.",
        precision: Precision::F32,
        compiled: Compiled::CheckedIn,
        robot: Some(&PANDA),
        emit: || shipped(&PANDA, Precision::F32),
    },
    Target {
        name: "ur5_f32",
        doc: "The UR5 in single precision.",
        precision: Precision::F32,
        compiled: Compiled::CheckedIn,
        robot: Some(&UR5),
        emit: || shipped(&UR5, Precision::F32),
    },
];

/// Every target of [`TARGETS`] emitted, by file stem (what `generated/` holds).
pub fn all() -> Vec<(&'static str, Emitted)> {
    TARGETS.iter().map(|t| (t.name, t.emit())).collect()
}

/// `generated/lib.rs`: the checked-in text compiled as a `#![no_std]` crate, one module per
/// target.
pub fn generated_lib_rs() -> String {
    let mut s = String::from(
        "//! The generated controller code, checked in, compiled as a `#![no_std]` crate without an\n\
         //! allocator: the proof that what `build.rs` emits runs on an embedded target. Copy `arm.rs`\n\
         //! (and a `libm` dependency) into a firmware crate to use it there.\n\
         //!\n\
         //! @generated from `tvsmc_codegen::targets::TARGETS` — do not edit (the freshness test\n\
         //! `tests/generated_fresh.rs` rewrites it).\n\
         #![no_std]\n\
         #![forbid(unsafe_code)]\n",
    );
    for t in &TARGETS {
        s.push_str(&format!(
            "\n/// {}\npub mod {} {{\n    include!(\"{}.rs\");\n}}\n",
            t.doc, t.name, t.name
        ));
    }
    s
}

/// The module wrappers `src/generated.rs` includes from OUT_DIR, for the targets of
/// [`compiled_targets`]`(shipped_robots)`: each module with `libm` backed by std (`stdmath` or
/// `stdmath_f32`), `SOURCES` (the emitted code, by file name) and `COMPILED_ROBOTS` (the shipped
/// robots among them, each through `compiled_robot!` with its module and its index in
/// [`TARGETS`]).
pub fn compiled_modules_rs(shipped_robots: bool) -> String {
    let mut s =
        String::from("// @generated by tvsmc build.rs from tvsmc_codegen::targets::TARGETS.\n");
    for (_, t) in compiled_targets(shipped_robots) {
        let math = match t.precision {
            Precision::F64 => "stdmath",
            Precision::F32 => "stdmath_f32",
        };
        s.push_str(&format!(
            "\n/// {}\npub mod {} {{\n    use super::{math} as libm;\n    include!(concat!(env!(\"OUT_DIR\"), \"/{}.rs\"));\n}}\n",
            t.doc, t.name, t.name
        ));
    }
    s.push_str("\n/// The emitted code, by file name, as build.rs wrote it (for the freshness test).\npub const SOURCES: &[(&str, &str)] = &[\n");
    for (_, t) in compiled_targets(shipped_robots) {
        s.push_str(&format!(
            "    (\"{0}.rs\", include_str!(concat!(env!(\"OUT_DIR\"), \"/{0}.rs\"))),\n",
            t.name
        ));
    }
    s.push_str("];\n\n/// The robots whose generated code is compiled into this binary.\npub static COMPILED_ROBOTS: &[CompiledRobot] = &[\n");
    for (i, t) in compiled_targets(shipped_robots) {
        if t.compiled == Compiled::ShippedRobots {
            s.push_str(&format!("    compiled_robot!({}, {i}),\n", t.name));
        }
    }
    s.push_str("];\n");
    s
}

/// The human-readable report of every emitted module (generated/REPORT.md).
pub fn report(emitted: &[(&str, Emitted)]) -> String {
    let mut s = String::from(
        "# Generated code report\n\n@generated by tvsmc build.rs — do not edit. Operation counts of each \
         emitted function (flops = add + mul + div; transcendental calls are counted apart).\n",
    );
    for (name, e) in emitted {
        s.push_str(&format!("\n## `{name}.rs`\n\n{}", e.report));
    }
    s
}

#[cfg(test)]
mod tests {
    use crate::sym::comparisons;

    /// The tracer's invariant (see [`crate::sym`]): no traced code compares values.
    #[test]
    fn tracing_every_target_compares_no_value() {
        let before = comparisons();
        let all = super::all();
        assert!(!all.is_empty());
        assert_eq!(
            comparisons() - before,
            0,
            "tracing {:?} compared sample values: a branch frozen at the sample point",
            all.iter().map(|(name, _)| name).collect::<Vec<_>>()
        );
    }
}
