//! The whole controller of a robot crate: `src/controller.rs` (the config's reference, design,
//! law, estimator and actuation as constants, and a `Controller` that runs
//! [`tvsmc_controller::Tracker`] on the crate's `gains_from_jets`), the copy of tvsmc-controller
//! it runs on (`vendor/tvsmc-controller/`, the files of this repository's `controller/` as they
//! are: one implementation of the laws for the simulator, `serve`, firmware and generated crates).
//! `tvsmc generate` writes both; a build script ([`crate::ControllerBuilder`]) writes the module
//! and depends on tvsmc-controller instead of a copy. The self-check's ticks (`tvsmc serve`'s
//! answers, which the crate's `Controller` must reproduce) are recorded by the CLI.
//!
//! A config whose law is a baseline (computed torque, Slotine–Li, PID) gets no controller
//! module: those laws need the model, not the gains, and are not part of tvsmc-controller.

use crate::text::{literal, literals_in};
use crate::{Route, REPORT_MARK};
use std::fmt::Write as _;
use tvsmc_codegen::builder::GenerationInfo;
use tvsmc_codegen::chain::Inertials;
use tvsmc_codegen::emit::comment_lines;
use tvsmc_codegen::Precision;
use tvsmc_core::layout;
use tvsmc_runtime::config::{DiscretizationKind, LawKind, ReachingKind, RobotConfig};
use tvsmc_runtime::measurement::Estimation;
use tvsmc_runtime::run::robot::JointTrajectory;

/// The vendored crate's directory, relative to the generated crate.
pub const VENDOR_DIR: &str = "vendor/tvsmc-controller";

/// tvsmc-controller's sources, as `controller/src/` holds them (a test checks the list is the
/// directory's).
pub const CONTROLLER_SOURCES: [(&str, &str); 12] = [
    (
        "continuous.rs",
        include_str!("../../controller/src/continuous.rs"),
    ),
    (
        "discrete.rs",
        include_str!("../../controller/src/discrete.rs"),
    ),
    (
        "estimator.rs",
        include_str!("../../controller/src/estimator.rs"),
    ),
    ("float.rs", include_str!("../../controller/src/float.rs")),
    ("gains.rs", include_str!("../../controller/src/gains.rs")),
    ("law.rs", include_str!("../../controller/src/law.rs")),
    ("lib.rs", include_str!("../../controller/src/lib.rs")),
    (
        "pole_placement.rs",
        include_str!("../../controller/src/pole_placement.rs"),
    ),
    (
        "reference.rs",
        include_str!("../../controller/src/reference.rs"),
    ),
    (
        "super_twisting.rs",
        include_str!("../../controller/src/super_twisting.rs"),
    ),
    (
        "supervisor.rs",
        include_str!("../../controller/src/supervisor.rs"),
    ),
    (
        "tracker.rs",
        include_str!("../../controller/src/tracker.rs"),
    ),
];

/// The workspace values controller/Cargo.toml inherits, written out for a standalone copy.
const INHERITED: [(&str, &str); 4] = [
    ("version.workspace = true", "version = \"0.1.0\""),
    ("edition.workspace = true", "edition = \"2021\""),
    (
        "license.workspace = true",
        "license = \"MIT OR Apache-2.0\"\npublish = false",
    ),
    ("libm.workspace = true", "libm = \"0.2\""),
];

/// The vendored crate's files (paths relative to the generated crate): its Cargo.toml (this
/// repository's, with the workspace values written out) and its sources.
pub fn vendored() -> Vec<(String, String)> {
    let mut toml = format!(
        "# {REPORT_MARK}\n# A copy of tvsmc-controller {}, the laws the generated controller runs.\n",
        env!("CARGO_PKG_VERSION")
    );
    for line in include_str!("../../controller/Cargo.toml").lines() {
        let line = INHERITED
            .iter()
            .find(|(from, _)| line == *from)
            .map_or(line, |(_, to)| to);
        toml.push_str(line);
        toml.push('\n');
    }
    let mut files = vec![(format!("{VENDOR_DIR}/Cargo.toml"), toml)];
    for (name, text) in CONTROLLER_SOURCES {
        files.push((format!("{VENDOR_DIR}/src/{name}"), text.to_string()));
    }
    files
}

/// `[a, b, c]` in `precision` (f64 design values stay f64 when `precision` is f64 only).
pub fn array(precision: Precision, v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|&x| literal(precision, x)).collect();
    format!("[{}]", items.join(", "))
}

/// An f64 array literal.
pub fn f64s(v: &[f64]) -> String {
    array(Precision::F64, v)
}

/// The `LawParams` literal of the config's law; `None` for a baseline.
fn law_params(config: &RobotConfig) -> Option<String> {
    let s = &config.sliding;
    Some(match s.law {
        LawKind::None => "LawParams::PolePlacement".into(),
        LawKind::Continuous => format!(
            "LawParams::Continuous {{\n        s0: {},\n        q: {},\n        k: {},\n        \
             boundary_layer: {},\n    }}",
            f64s(&s.s0),
            f64s(&s.q),
            f64s(&s.k),
            f64s(&s.boundary_layer)
        ),
        LawKind::Discrete => format!(
            "LawParams::Discrete {{\n        xi0: {},\n        eta: {},\n        sample_period: \
             {:?},\n    }}",
            f64s(&s.xi0),
            f64s(&s.eta),
            s.sample_period
        ),
        LawKind::SuperTwisting => {
            let (k1, k2) = s.twisting_gains();
            format!(
                "LawParams::SuperTwisting {{\n        xi0: {},\n        k1: {},\n        k2: {},\n        \
                 sample_period: {:?},\n        residual_gain: {:?},\n        discretization: \
                 Discretization::{},\n        reaching: Reaching::{},\n    }}",
                f64s(&s.xi0),
                f64s(&k1),
                f64s(&k2),
                s.sample_period,
                s.residual_gain,
                match s.discretization {
                    DiscretizationKind::Implicit => "Implicit",
                    DiscretizationKind::Explicit => "Explicit",
                },
                match s.reaching {
                    ReachingKind::Integral => "Integral",
                    ReachingKind::Direct => "Direct",
                }
            )
        }
        LawKind::ComputedTorque | LawKind::SlotineLi | LawKind::Pid => return None,
    })
}

/// The config's reference as constants and `reference_jets`.
fn reference(config: &RobotConfig) -> String {
    match config.reference() {
        JointTrajectory::Sine(s) => format!(
            "/// The config's reference, `[trajectory] kind = \"joint_sine\"`: q*_i(t) = c_i + a_i \
             sin(2πt/P_i + φ_i)\n/// (rad or m, s, rad).\n\
             pub const REFERENCE: JointSine<N> = JointSine {{\n    center: {},\n    amplitude: \
             {},\n    period: {},\n    phase: {},\n}};\n\n\
             /// (q*_i, q̇*_i, q̈*_i) of the config's reference at t (s), in f64.\n\
             pub fn reference_jets(t: f64) -> [[f64; 3]; N] {{\n    REFERENCE.jets(t)\n}}\n",
            f64s(&s.center),
            f64s(&s.amplitude),
            f64s(&s.period),
            f64s(&s.phase)
        ),
        JointTrajectory::Waypoints(w) => {
            let rows = |v: &[Vec<f64>]| -> String {
                v.iter()
                    .map(|r| format!("    {},\n", f64s(r)))
                    .collect::<String>()
            };
            let k = w.times().len();
            format!(
                "/// The config's waypoint times, `[trajectory] kind = \"waypoints\"` (s).\n\
                 pub const WAYPOINT_TIMES: [f64; {k}] = {};\n\
                 /// The positions at [`WAYPOINT_TIMES`], one row per time (rad or m).\n\
                 pub const WAYPOINT_POSITIONS: [[f64; N]; {k}] = [\n{}];\n\
                 /// The rates the quintics pass the waypoints with (rad/s or m/s).\n\
                 pub const WAYPOINT_VELOCITIES: [[f64; N]; {k}] = [\n{}];\n\n\
                 /// (q*_i, q̇*_i, q̈*_i) of the config's reference at t (s), in f64.\n\
                 pub fn reference_jets(t: f64) -> [[f64; 3]; N] {{\n    Waypoints {{\n        \
                 times: &WAYPOINT_TIMES,\n        positions: &WAYPOINT_POSITIONS,\n        \
                 velocities: &WAYPOINT_VELOCITIES,\n    }}\n    .jets(t)\n}}\n",
                f64s(w.times()),
                rows(w.positions()),
                rows(w.velocities()),
            )
        }
    }
}

/// The text of the robot crate's `src/controller.rs` (`route` [`Route::Generate`]), or of the
/// `controller` module a build script writes ([`Route::BuildScript`]: the same text, but the
/// gains come from `super::` and the doc points to `tvsmc generate`'s self-check); `None` for a
/// baseline law. Not yet formatted ([`tvsmc_codegen::emit::format_file`]).
pub fn controller_rs(
    config: &RobotConfig,
    info: &GenerationInfo,
    precision: Precision,
    route: Route,
) -> Option<String> {
    let law = law_params(config)?;
    let n = info.n;
    let ty = precision.type_name();
    let spec = &config.run.spec;
    let model = info.chain.model::<f64>();
    let design = layout::design(&config.design());
    let observer = match &spec.estimator {
        Estimation::Direct => "None".to_string(),
        Estimation::Observer {
            bandwidth,
            compensate,
        } => format!(
            "Some(ObserverParams {{\n        bandwidth: {},\n        period: {:?},\n        \
             compensate: {compensate},\n    }})",
            f64s(bandwidth),
            spec.control_period
        ),
    };
    let act = &spec.actuation;
    let option = |v: &Option<Vec<f64>>| match v {
        Some(v) => format!("Some({})", array(precision, v)),
        None => "None".into(),
    };
    let (inertia_field, inertia_value, gains_args) = match info.inertials {
        Inertials::Input => (
            format!(
                "    /// The `inertia` input of [`gains_from_jets`] ({} values: ten per link, then \
                 the armatures;\n    /// the crate doc gives the layout).\n    pub inertia: \
                 [{ty}; {}],\n",
                11 * n,
                11 * n
            ),
            format!(
                "    inertia: [\n{}    ],\n",
                literals_in(precision, &layout::chain_inertia(&model), "        ")
            ),
            "reference, &self.params.inertia, &self.params.design",
        ),
        Inertials::Baked => (
            String::new(),
            String::new(),
            "reference, &self.params.design",
        ),
    };
    let names: Vec<String> = config
        .joints
        .iter()
        .map(|j| format!("{:?}", j.name))
        .collect();
    let estimator = match &spec.estimator {
        Estimation::Direct => "none (the measured rates)",
        Estimation::Observer { .. } => "the extended-state observer (positions alone suffice)",
    };
    let round = match precision {
        Precision::F64 => "jets[k / 3][k % 3]",
        Precision::F32 => "jets[k / 3][k % 3] as f32",
    };
    let alpha = match precision {
        Precision::F64 => "[d[N + 2 * i], d[N + 2 * i + 1]]",
        Precision::F32 => "[f64::from(d[N + 2 * i]), f64::from(d[N + 2 * i + 1])]",
    };
    let mut s = String::new();
    let _ = write!(
        s,
        "{doc}\
         #![allow(clippy::approx_constant)] // the config's values, not approximations of π\n\
         \n\
         use {root}::{{gains_from_jets, Gains}};\n\
         use tvsmc_controller::reference::{reference_type};\n\
         pub use tvsmc_controller::{{\n    \
         Actuation, AnyLaw, At, Bounds, Discretization, Fault, GainsView, LawParams, ModelView, \
         ObserverParams,\n    OnFault, Reaching, Tick, Tracker, TrackerError,\n}};\n\
         \n\
         /// Number of joints.\n\
         pub const N: usize = {n};\n\
         \n\
         /// The joints, root → tip.\n\
         pub const JOINT_NAMES: [&str; N] = [{names}];\n\
         \n\
         {reference}\
         \n\
         /// The constant inputs of a [`Controller`] (SI units; the law's constants in f64, \
         rounded once).\n\
         #[derive(Clone, Copy, Debug, PartialEq)]\n\
         pub struct Params {{\n\
         {inertia_field}\
         \x20   /// The `design` input: λ_1 … λ_N, then α^i_0, α^i_1 per joint (1/s², 1/s).\n\
         \x20   pub design: [{ty}; {nd}],\n\
         \x20   /// `[sliding]`: the law on the pole placement.\n\
         \x20   pub law: LawParams<N>,\n\
         \x20   /// `[estimator]`: the extended-state observer, or `None` (rates measured).\n\
         \x20   pub observer: Option<ObserverParams<N>>,\n\
         \x20   /// `[feedforward]`, `[simulation] torque_limit`, `[sliding] saturation_aware` and \
         `[limits] max_torque_rate` (N·m, N).\n\
         \x20   pub actuation: Actuation<{ty}, N>,\n\
         \x20   /// `[limits]`: the supervisor's bounds and what a fault answers.\n\
         \x20   pub bounds: Bounds,\n\
         }}\n\
         \n\
         /// The config's values.\n\
         pub const DEFAULT_PARAMS: Params = Params {{\n\
         {inertia_value}\
         \x20   design: {design},\n\
         \x20   law: {law},\n\
         \x20   observer: {observer},\n\
         \x20   actuation: Actuation {{\n\
         \x20       feedforward: {feedforward},\n\
         \x20       torque_limit: {torque_limit},\n\
         \x20       saturation_aware: {aware},\n\
         \x20       max_torque_rate: {torque_rate},\n\
         \x20   }},\n\
         \x20   bounds: Bounds {{\n\
         \x20       max_angle_error: {max_angle:?},\n\
         \x20       max_rate: {max_rate:?},\n\
         \x20       max_gap: {max_gap},\n\
         \x20       control_period: {period:?},\n\
         \x20       on_fault: OnFault::{on_fault},\n\
         \x20   }},\n\
         }};\n\
         \n\
         /// The controller: its [`Params`] and the [`Tracker`] (the law's held v, sample clock \
         and\n\
         /// integrator, the observer, the last tick, the latched fault).\n\
         #[derive(Clone, Debug)]\n\
         pub struct Controller {{\n\
         \x20   params: Params,\n\
         \x20   tracker: Tracker<{ty}, AnyLaw<{ty}, N>, N>,\n\
         }}\n\
         \n\
         impl Controller {{\n\
         \x20   /// The controller of `params`; an error names what the law or the observer \
         refuses.\n\
         \x20   pub fn new(params: Params) -> Result<Self, TrackerError> {{\n\
         \x20       let d = &params.design;\n\
         \x20       let alpha: [[f64; 2]; N] = core::array::from_fn(|i| {alpha});\n\
         \x20       let law = AnyLaw::new(&params.law, &alpha)?;\n\
         \x20       let tracker =\n\
         \x20           Tracker::new(law, params.observer, params.actuation)?.with_bounds(params.bounds);\n\
         \x20       Ok(Controller {{ params, tracker }})\n\
         \x20   }}\n\
         \n\
         \x20   /// One tick at `t` (s, since the start of the reference) for the measured \
         positions `q` and\n\
         \x20   /// rates `qd` (`None` with an observer): τ (N·m, N); on a fault (latched until \
         [`Controller::reset`])\n\
         \x20   /// zero torque, or the last good τ with `on_fault = Hold`.\n\
         \x20   pub fn step(&mut self, t: f64, q: &[{ty}; N], qd: Option<&[{ty}; N]>) -> [{ty}; N] \
         {{\n\
         \x20       let g = self.gains_at(&reference_at(t));\n\
         \x20       self.tracker.step(t, &at(&g), q, qd)\n\
         \x20   }}\n\
         \n\
         \x20   /// [`Controller::step`] returning the whole tick, or the fault (found now, or \
         latched).\n\
         \x20   pub fn try_step(\n\
         \x20       &mut self,\n\
         \x20       t: f64,\n\
         \x20       q: &[{ty}; N],\n\
         \x20       qd: Option<&[{ty}; N]>,\n\
         \x20   ) -> Result<&Tick<{ty}, N>, Fault> {{\n\
         \x20       self.try_step_on(t, &reference_at(t), q, qd)\n\
         \x20   }}\n\
         \n\
         \x20   /// [`Controller::try_step`] along another reference: its joint jets `reference` in \
         the layout\n\
         \x20   /// of [`gains_from_jets`]'s `q` (q*, q̇*, q̈* per joint).\n\
         \x20   pub fn try_step_on(\n\
         \x20       &mut self,\n\
         \x20       t: f64,\n\
         \x20       reference: &[{ty}; {nq}],\n\
         \x20       q: &[{ty}; N],\n\
         \x20       qd: Option<&[{ty}; N]>,\n\
         \x20   ) -> Result<&Tick<{ty}, N>, Fault> {{\n\
         \x20       let g = self.gains_at(reference);\n\
         \x20       self.tracker.try_step(t, &at(&g), q, qd)\n\
         \x20   }}\n\
         \n\
         \x20   /// The gains along the joint jets `reference`.\n\
         \x20   pub fn gains_at(&self, reference: &[{ty}; {nq}]) -> Gains {{\n\
         \x20       gains_from_jets({gains_args})\n\
         \x20   }}\n\
         \n\
         \x20   /// The constant inputs.\n\
         \x20   pub fn params(&self) -> &Params {{\n\
         \x20       &self.params\n\
         \x20   }}\n\
         \n\
         \x20   /// The last successful tick.\n\
         \x20   pub fn last(&self) -> &Tick<{ty}, N> {{\n\
         \x20       self.tracker.last()\n\
         \x20   }}\n\
         \n\
         \x20   /// The latched fault: the first since the controller was built or reset.\n\
         \x20   pub fn fault(&self) -> Option<Fault> {{\n\
         \x20       self.tracker.fault()\n\
         \x20   }}\n\
         \n\
         \x20   /// Starts over: the law's and the observer's state (the observer's rate error \
         from 0), the\n\
         \x20   /// supervisor (the latched fault, the last accepted time) and the last tick.\n\
         \x20   pub fn reset(&mut self) {{\n\
         \x20       self.tracker.reset(&[0.0; N]);\n\
         \x20   }}\n\
         \n\
         \x20   /// [`Controller::reset`] with the observer's rate error starting from `dqd0` \
         (rad/s or m/s).\n\
         \x20   pub fn reset_from(&mut self, dqd0: &[{ty}; N]) {{\n\
         \x20       self.tracker.reset(dqd0);\n\
         \x20   }}\n\
         }}\n\
         \n\
         /// The reference's joint jets at t, in {ty}.\n\
         fn reference_at(t: f64) -> [{ty}; {nq}] {{\n\
         \x20   let jets = reference_jets(t);\n\
         \x20   core::array::from_fn(|k| {round})\n\
         }}\n\
         \n\
         /// The tick's view of the gains.\n\
         fn at(g: &Gains) -> At<'_, {ty}> {{\n\
         \x20   At {{\n\
         \x20       xs: &g.xs,\n\
         \x20       us: &g.us,\n\
         \x20       gains: GainsView::new(2 * N, N, &g.t, &g.d, &g.lambda),\n\
         \x20       model: ModelView::new(N, &g.a, &g.b),\n\
         \x20   }}\n\
         }}\n",
        root = route.root(),
        doc = comment_lines(
            "//!",
            &format!(
                "The config's whole controller: [`Controller`] runs tvsmc-controller's \
                 [`Tracker`] (the law, the estimator, the friction feed-forward and the torque \
                 limits of [`DEFAULT_PARAMS`]) on this crate's [`gains_from_jets`] along the \
                 config's reference ([`reference_jets`]): one tick from measured positions (and \
                 rates) to a clipped torque, the same numbers as `tvsmc serve` for the same lines \
                 ({checked}). `[sliding] law = \"{}\"`, estimator: {estimator}. No \
                 heap, no panic: bad input gives zero torque and a latched [`Fault`].",
                config.sliding.law.name(),
                checked = match route {
                    Route::Generate => "`tests/selfcheck.rs`",
                    Route::BuildScript { .. } =>
                        "the `tests/selfcheck.rs` of `tvsmc generate`'s crate for the same config",
                }
            )
        ),
        reference_type = match config.reference() {
            JointTrajectory::Sine(_) => "JointSine",
            JointTrajectory::Waypoints(_) => "Waypoints",
        },
        names = names.join(", "),
        reference = reference(config),
        nd = design.len(),
        nq = 3 * n,
        design = array(precision, &design),
        feedforward = option(&act.feedforward),
        torque_limit = option(&act.torque_limit),
        aware = act.saturation_aware,
        torque_rate = option(&act.max_torque_rate),
        max_angle = spec.max_angle_error,
        max_rate = spec.max_rate,
        max_gap = spec.max_gap,
        period = spec.control_period,
        on_fault = match spec.on_fault {
            tvsmc_controller::OnFault::Reject => "Reject",
            tvsmc_controller::OnFault::Zero => "Zero",
            tvsmc_controller::OnFault::Hold => "Hold",
        },
    );
    Some(s)
}
