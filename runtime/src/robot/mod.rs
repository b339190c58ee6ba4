//! Runs on a serial robot read from a URDF (issue 11): what a run needs once its `[robot]`
//! config is resolved ([`RobotRun`], built by `config::robot`), the joint-space reference
//! ([`JointTrajectory`]), and — in the submodules — the simulated robot, the run loop and what it
//! records.
//!
//! Conventions (docs/conventions.md §4): x = (q_1 … q_n, q̇_1 … q̇_n) in chain order root → tip,
//! u = joint torques (N·m) or forces (N), SI units.

pub mod metrics;
pub mod output;
pub mod plot;
pub mod record;
pub mod run;
pub mod simulator;

use crate::config::DisturbanceKind;
use tvsmc_core::chain::ChainParams;
use tvsmc_core::jet::Jet;
use tvsmc_core::reference::{JointReference, JointSine};
use tvsmc_core::waypoints::Waypoints;

/// The joint reference q*(t) of a robot run.
#[derive(Clone, Debug, PartialEq)]
pub enum JointTrajectory {
    /// `kind = "joint_sine"`.
    Sine(JointSine<f64>),
    /// `kind = "waypoints"`.
    Waypoints(Waypoints),
}

impl JointReference<f64> for JointTrajectory {
    fn dof(&self) -> usize {
        match self {
            JointTrajectory::Sine(s) => s.dof(),
            JointTrajectory::Waypoints(w) => w.dof(),
        }
    }
    fn joints<const N: usize>(&self, t: Jet<f64, N>) -> Vec<Jet<f64, N>> {
        match self {
            JointTrajectory::Sine(s) => s.joints(t),
            JointTrajectory::Waypoints(w) => w.joints(t),
        }
    }
}

/// The simulated robot: its chain (the URDF's, with the `[plant]` mismatch applied: payload,
/// mass scale, armature) and its joint friction.
#[derive(Clone, Debug, PartialEq)]
pub struct PlantSpec {
    pub chain: ChainParams,
    /// Coulomb friction level per joint (N·m or N), Karnopp stick–slip below `stick_velocity`.
    pub coulomb: Vec<f64>,
    /// Viscous friction per joint (N·m·s/rad or N·s/m).
    pub viscous: Vec<f64>,
    /// Karnopp zero-velocity band, rad/s or m/s.
    pub stick_velocity: f64,
}

/// One input-disturbance component, n amplitudes (N·m or N per joint); the shapes of
/// `[[disturbance]]` (`crate::disturbance`).
#[derive(Clone, Debug, PartialEq)]
pub struct JointDisturbance {
    pub kind: DisturbanceKind,
    pub amplitude: Vec<f64>,
    /// s.
    pub start: f64,
    /// s (`inf`: never ends).
    pub end: f64,
    /// Hz (sines).
    pub frequency: f64,
    /// rad (sines).
    pub phase: f64,
}

/// Everything a simulated robot run needs besides the gains and the law, resolved and
/// validated from a `[robot]` config (every vector has one entry per joint unless it says
/// otherwise).
#[derive(Clone, Debug, PartialEq)]
pub struct RobotRun {
    /// Scenario name (output directory name).
    pub name: String,
    /// URDF joint names, chain order.
    pub joints: Vec<String>,
    /// The controller's design model (what the gains come from).
    pub design: ChainParams,
    /// The simulated robot.
    pub plant: PlantSpec,
    pub reference: JointTrajectory,
    /// Coulomb levels of the design model added to τ as F̂ sgn q̇* (`[feedforward] friction`);
    /// `None`: no feed-forward.
    pub friction_feedforward: Option<Vec<f64>>,
    /// Symmetric torque (force) limits applied and counted; `None`: no limit.
    pub torque_limit: Option<Vec<f64>>,
    /// Simulated time, s.
    pub duration: f64,
    /// RK4 step, s.
    pub step: f64,
    /// Control period (τ held in between), s; a whole multiple of `step`.
    pub control_period: f64,
    /// x(0) − x*(0), 2n values.
    pub initial_offset: Vec<f64>,
    /// Stop when |q_i − q*_i| exceeds this (rad or m).
    pub max_angle_error: f64,
    /// Stop when |q̇_i| exceeds this (rad/s or m/s).
    pub max_rate: f64,
    pub disturbance: Vec<JointDisturbance>,
}
