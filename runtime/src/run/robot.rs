//! A serial robot read from a URDF as a run of the one loop ([`super::simulate`]): what a run
//! needs once its `[robot]` config is resolved ([`RobotRun`], built by `config::robot`), the
//! joint-space reference ([`JointTrajectory`]), the simulated chain as the plant
//! ([`crate::plant::chain`]) and the design model's tip at q* as the target.
//!
//! Conventions (docs/conventions.md §4): x = (q_1 … q_n, q̇_1 … q̇_n) in chain order root → tip,
//! u = joint torques (N·m) or forces (N), SI units.

use super::{RunError, RunResult, RunSpec, Target};
use crate::gains::GainSource;
use crate::law::Law;
use crate::measurement::Measurement;
use crate::plant::chain::{Chain, ChainSpec};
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

/// A robot run, resolved and validated from a `[robot]` config: the design model, the
/// simulated robot, the reference, and the rest of the run ([`RunSpec`]).
#[derive(Clone, Debug, PartialEq)]
pub struct RobotRun {
    /// The controller's design model (what the gains come from).
    pub design: ChainParams,
    /// The simulated robot.
    pub plant: ChainSpec,
    pub reference: JointTrajectory,
    /// Name, joints, limits, timing, initial state, bounds, disturbance.
    pub spec: RunSpec,
}

/// Runs `run` with the gains from `gains` and the law `law` (reset first); every tick's row and
/// the saturation counts.
///
/// # Panics
/// When `gains` is not sized (2n, n) or `law` not for n channels, n the plant's joints, or when
/// the design and the plant do not have the same number of joints (programming errors of the
/// caller: a `RobotRun` from the config is consistent).
pub fn simulate(
    run: &RobotRun,
    gains: &dyn GainSource,
    law: &mut dyn Law,
) -> Result<RunResult, RunError> {
    simulate_measured(run, gains, law, None)
}

/// [`simulate`] with the law seeing the state through a study's [`Measurement`] (encoder,
/// estimated rates, one tick of delay); the divergence bounds and the recording are of the
/// true state.
///
/// # Panics
/// As [`simulate`].
pub fn simulate_measured(
    run: &RobotRun,
    gains: &dyn GainSource,
    law: &mut dyn Law,
    measurement: Option<&Measurement>,
) -> Result<RunResult, RunError> {
    assert_eq!(
        run.design.dof(),
        run.plant.chain.dof(),
        "design and plant joints"
    );
    super::simulate(
        &run.spec,
        &mut Chain::with_compiled(&run.plant, gains.compiled_dynamics()),
        &Target::Tip(run.design.model::<f64>()),
        gains,
        law,
        measurement,
    )
}
