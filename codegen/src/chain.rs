//! The generated controller of a serial chain (a URDF robot): the closed form of STEP 2–5 for a
//! mechanical plant ([`tvsmc_core::closed_form`]) traced on [`Sym`], with the chain's kinematics
//! (joint placements, axes, gravity) folded in as constants.
//!
//! Three functions are emitted; the trajectory stays outside, so one build serves every one:
//! - `gains_from_jets(q, inertia, design)`: x*, u*, A, B, T, D, Λ (row-major) from the joint
//!   jets, by M, Ṁ, M̈ along the reference (CRBA on jets), ∂τ/∂q and P = ∂(M q̇*)/∂q (RNEA on
//!   vector dual numbers in q) and ∂τ/∂q̇ = Ṁ + P − Pᵀ: c̃_i⁰ = λ_i [M_i, 0], c̃_i¹ = λ_i [Ṁ_i, M_i],
//!   c̃_i² = λ_i [M̈_i − (∂τ/∂q)_i, 2Ṁ_i − (∂τ/∂q̇)_i] (16), D_i (15), Λ = diag λ (13);
//! - `control_from_jets(q, inertia, design, x, sliding)`: (τ, σ) of the continuous law
//!   (33)–(41) on those gains;
//! - `t_rate_from_jets(q, inertia, design)`: Ṫ, for identity (26).
//!
//! Input layouts (f64, SI): `q[3i + k]` = k-th time derivative of joint i (k = 0, 1, 2);
//! `inertia` = [`tvsmc_core::layout::chain_inertia`] (ten parameters per link, then the n
//! armatures; absent when the parameters are baked in, [`Inertials::Baked`]);
//! `design = [λ_1 … λ_n, α^1_0, α^1_1, …, α^n_0, α^n_1]`; `x = (q, q̇)`;
//! `sliding = [s0_1 … s0_n, q_1 … q_n, k_1 … k_n]`.

use crate::emit::{EmitOptions, Emitted, FnSpec, TracedModule};
use crate::graph;
use crate::sym::Sym;
use crate::trace::{default_sliding, design_inputs, jets_input, sample_state, traced_law};
use tvsmc_core::chain::{ChainParams, SerialChain};
use tvsmc_core::closed_form::{mechanical_gains, MechanicalGains};
use tvsmc_core::jet::Jet;
use tvsmc_core::layout::{chain_inertia, CHAIN_JET_LEN, CHAIN_LINK_PARAMETERS};
use tvsmc_core::linalg::Mat;
use tvsmc_core::placement::Design;
use tvsmc_core::plant::Plant;
use tvsmc_core::spatial::Inertia;

/// Where the inertial parameters (ten per link, and the armatures) live in the generated code.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Inertials {
    /// An input array `inertia` (the default): a payload or re-identified parameters need no
    /// rebuild.
    #[default]
    Input,
    /// Constants of the model, folded into the code like the kinematics.
    Baked,
}

/// What to emit for one robot.
#[derive(Clone, Debug)]
pub struct RobotTarget<'a> {
    /// The model (kinematics and inertials), e.g. from `tvsmc_urdf::parse_file`.
    pub chain: &'a ChainParams,
    /// One paragraph for the module doc (the robot's name, its source, the tip).
    pub description: String,
    pub inertials: Inertials,
    /// Also emit `forward_dynamics(x, u, inertia)`: the chain's q̈ = M⁻¹(u − h(q, q̇)), for a
    /// simulator of the robot (the shipped robots' plants in `tvsmc study`).
    pub forward_dynamics: bool,
}

/// The sample point of the trace (only sample values depend on it; nothing branches on them).
fn sample_jets(n: usize) -> Vec<Jet<f64, CHAIN_JET_LEN>> {
    (0..n)
        .map(|i| {
            let k = i as f64;
            Jet::from_derivatives(&[0.3 + 0.1 * k, 0.2 - 0.05 * k, -0.4 + 0.07 * k])
        })
        .collect()
}

/// The chain over [`Sym`]: kinematics as constants, inertials as inputs of argument `arg` in
/// the layout of [`chain_inertia`] (or constants).
fn traced_chain(chain: &ChainParams, inertials: Inertials, arg: usize) -> SerialChain<Sym> {
    let values = chain.model::<f64>();
    let mut traced = chain.model::<Sym>();
    if inertials == Inertials::Input {
        let params = chain_inertia(&values);
        let n = values.dof();
        let input = |k: usize| Sym::input(arg, k, params[k]);
        for (i, joint) in traced.joints.iter_mut().enumerate() {
            let base = CHAIN_LINK_PARAMETERS * i;
            joint.inertia = Inertia::from_parameters(&core::array::from_fn(|k| input(base + k)));
            joint.armature = input(CHAIN_LINK_PARAMETERS * n + i);
        }
    }
    traced
}

fn flat(m: &Mat<Sym>) -> Vec<Sym> {
    (0..m.rows())
        .flat_map(|i| (0..m.cols()).map(move |j| m.get(i, j)))
        .collect()
}

const GAINS_DOC: &str =
    "The linearization (54)–(55) along the reference and the time-varying pole \
placement (7)–(25) in closed form for a mechanical plant: x*, u*, A(t), B(t), T(t), D(t), Λ(t), \
each row-major, from joint jets: `q[3i + k]` is the k-th time derivative of joint i.";
const CONTROL_DOC: &str = "The controller map x → (τ, σ) of the continuous sliding-mode law \
(33)–(41) on the gains of [`gains_from_jets`]: τ = u* + Δu, Δu = Λ⁻¹(−D Δx + v), \
v_i = −(S_iᵀA_i*ω_i + q_i sgn σ_i + k_i σ_i), ω = T Δx, Δx = x − x*; no boundary layer, no \
friction feed-forward, sgn as `signum` (sgn(±0) = ±1). `x` = (q, q̇); `sliding` = [s0_1 … s0_n, \
q_1 … q_n, k_1 … k_n].";
const DYNAMICS_DOC: &str = "The chain's forward dynamics q̈ = M(q)⁻¹(u − h(q, q̇)) at the state \
`x` = (q, q̇) under the joint input `u` (N·m, N): M by CRBA with the armatures on its diagonal, \
h = RNEA(q, q̇, 0) (Coriolis, centrifugal and gravity forces), M⁻¹ by LDLᵀ \
(`tvsmc_core::plant::Plant::f` of `SerialChain`, traced). No friction: the simulator adds it.";
const RATE_DOC: &str = "Ṫ(t), the time derivative of T(t) of (25), row-major, for checking \
identity (26): Ṫ + T(A − BΛ⁻¹D) − A*T = 0. Inputs as for [`gains_from_jets`].";

/// The module for one robot.
pub fn robot(target: &RobotTarget, opts: &EmitOptions) -> Emitted {
    robot_traced(target).emit(opts)
}

/// The module for one robot, traced and not yet written ([`TracedModule::emit`] is [`robot`]).
pub fn robot_traced(target: &RobotTarget) -> TracedModule {
    let chain = target.chain;
    let n = chain.dof();
    graph::reset();
    let q_sample = sample_jets(n);
    let q = jets_input(0, &q_sample);
    let mut args: Vec<(String, usize)> = vec![("q".into(), CHAIN_JET_LEN * n)];
    let plant = traced_chain(chain, target.inertials, 1);
    if target.inertials == Inertials::Input {
        args.push(("inertia".into(), (CHAIN_LINK_PARAMETERS + 1) * n));
    }
    let design_arg = args.len();
    let (design, dlen) = design_inputs(design_arg, &Design::default_for(n));
    args.push(("design".into(), dlen));
    let g: MechanicalGains<Sym> = mechanical_gains(&plant, &q, &design);
    let control = control_outputs(&g, &design, args.len(), &q_sample);
    let control_args = [
        args.clone(),
        vec![("x".into(), 2 * n), ("sliding".into(), 3 * n)],
    ]
    .concat();
    let fns = vec![
        FnSpec {
            name: "gains_from_jets".into(),
            doc: GAINS_DOC.into(),
            inputs: args.clone(),
            out_struct: "Gains".into(),
            outputs: vec![
                ("xs".into(), g.xs.clone()),
                ("us".into(), g.us.clone()),
                ("a".into(), flat(&g.a)),
                ("b".into(), flat(&g.b)),
                ("t".into(), flat(&g.t)),
                ("d".into(), flat(&g.d)),
                ("lambda".into(), flat(&g.lambda)),
            ],
        },
        FnSpec {
            name: "control_from_jets".into(),
            doc: CONTROL_DOC.into(),
            inputs: control_args,
            out_struct: "Control".into(),
            outputs: control,
        },
        FnSpec {
            name: "t_rate_from_jets".into(),
            doc: RATE_DOC.into(),
            inputs: args,
            out_struct: "TRate".into(),
            outputs: vec![("t_dot".into(), flat(&g.t_dot))],
        },
    ];
    // The forward dynamics' inputs take the positions of the gains' (x first): its own arena.
    let groups = match target.forward_dynamics {
        true => {
            let gains = graph::take();
            let dynamics = forward_dynamics(target, &q_sample);
            vec![(gains, fns), (graph::take(), vec![dynamics])]
        }
        false => vec![(graph::take(), fns)],
    };
    let inertia_doc = match target.inertials {
        Inertials::Input => format!(
            "inertia = [m, m c_x, m c_y, m c_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz] per link (joint frame, I about its origin; kg, kg·m, kg·m²), then the {n} armatures (kg·m²)."
        ),
        Inertials::Baked => "The inertial parameters and armatures are constants of this build.".into(),
    };
    let doc = format!(
        "{}\n\
         {n} joints, μ = (2, …, 2) (a mechanical plant; the rows of R⁻¹ are [M_i, 0]), jets of length {CHAIN_JET_LEN}.\n\
         Kinematics (joint placements, axes) and gravity are constants of this build.\n\
         {inertia_doc}\n\
         design = [λ_1..{n}, then α^i_0, α^i_1 per joint].",
        target.description
    );
    TracedModule { doc, groups }
}

/// `forward_dynamics(x, u, inertia)`: the chain's `f` traced at a sample state (x = the sample
/// jets' values and rates, u = gravity-ish torques; nothing branches on them).
fn forward_dynamics(target: &RobotTarget, q_sample: &[Jet<f64, CHAIN_JET_LEN>]) -> FnSpec {
    let n = q_sample.len();
    let x_sample: Vec<f64> = (0..2 * n)
        .map(|i| q_sample[i % n].derivative(i / n))
        .collect();
    let x: Vec<Sym> = (0..2 * n).map(|k| Sym::input(0, k, x_sample[k])).collect();
    let u: Vec<Sym> = (0..n).map(|k| Sym::input(1, k, 1.0 + k as f64)).collect();
    let plant = traced_chain(target.chain, target.inertials, 2);
    let qdd = plant.f(&x, &u)[n..].to_vec();
    let mut inputs = vec![("x".to_string(), 2 * n), ("u".to_string(), n)];
    if target.inertials == Inertials::Input {
        inputs.push(("inertia".into(), (CHAIN_LINK_PARAMETERS + 1) * n));
    }
    FnSpec {
        name: "forward_dynamics".into(),
        doc: DYNAMICS_DOC.into(),
        inputs,
        out_struct: "Dynamics".into(),
        outputs: vec![("qdd".into(), qdd)],
    }
}

/// (τ, σ) of the continuous law on the traced gains: x and sliding are the two arguments after
/// the gains' own.
fn control_outputs(
    g: &MechanicalGains<Sym>,
    design: &Design<Sym>,
    first_arg: usize,
    q_sample: &[Jet<f64, CHAIN_JET_LEN>],
) -> Vec<(String, Vec<Sym>)> {
    let n = q_sample.len();
    let (tau, sigma) = traced_law(
        (&g.t, &g.d, &g.lambda),
        &vec![2; n],
        &design.alpha,
        (&g.xs, &g.us),
        (first_arg, "q"),
        &sample_state(q_sample),
        &default_sliding(n),
    );
    vec![("tau".into(), tau), ("sigma".into(), sigma)]
}
