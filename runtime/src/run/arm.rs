//! The paper's arm as a run of the one loop ([`super::simulate`]): its config's
//! `[simulation]`, `[plant]`, `[feedforward]` and `[[disturbance]]` as a [`RunSpec`], the
//! simulated arm (56)–(57) as the plant and the reference circle as the target.

use super::{RunError, RunResult, RunSpec, Target};
use crate::config::Config;
use crate::control::Actuation;
use crate::disturbance::JointDisturbance;
use crate::gains::GainSource;
use crate::law::Law;
use crate::measurement::Measurement;
use crate::plant::arm::Arm;
use crate::recording::Recording;

/// What a robustness study adds to an arm run: viscous friction in the plant and the
/// [`Measurement`].
#[derive(Clone, Debug, PartialEq)]
pub struct Realism {
    /// Viscous friction b_i θ̇_i of the plant, N·m·s/rad per joint.
    pub viscous: [f64; 2],
    /// How the law sees the state.
    pub measurement: Measurement,
}

/// The run of `config` (validated first for its `[estimator]`).
pub fn spec(config: &Config) -> Result<RunSpec, RunError> {
    let sim = &config.simulation;
    let limits = config.limits()?;
    Ok(RunSpec {
        name: config.scenario.name.clone(),
        joints: vec!["joint1".into(), "joint2".into()],
        actuation: Actuation {
            feedforward: config
                .feedforward
                .friction
                .then(|| config.model.friction.to_vec()),
            torque_limit: sim.torque_limit.map(|l| l.to_vec()),
            saturation_aware: config.sliding.saturation_aware,
            max_torque_rate: limits.max_torque_rate,
        },
        duration: sim.duration,
        step: sim.step,
        control_period: sim.control_period,
        initial_state: sim.initial_state.map(|x| x.to_vec()),
        initial_offset: sim.initial_offset.to_vec(),
        max_angle_error: limits.max_angle_error,
        max_rate: limits.max_rate,
        max_gap: limits.max_gap,
        on_fault: limits.on_fault,
        disturbance: config
            .disturbance
            .iter()
            .map(JointDisturbance::from)
            .collect(),
        estimator: config.estimation()?,
    })
}

/// Runs `config` (validated first) with the gains from `gains`; the rows of every tick.
pub fn run(config: &Config, gains: &dyn GainSource) -> Result<Recording, RunError> {
    simulate(config, gains).map(|r| r.record)
}

/// Runs `config` (validated first) with its law and the gains from `gains`.
///
/// # Panics
/// When `gains` is not sized for the arm (n = 4, m = 2): the plant is the paper's arm.
pub fn simulate(config: &Config, gains: &dyn GainSource) -> Result<RunResult, RunError> {
    config.validate()?;
    simulate_in(config, gains, config.law()?.as_mut(), None)
}

/// [`simulate`] with the law given (the config's `[sliding]` is not read): e.g. the config's
/// law in another precision ([`Config::law_in`]).
///
/// # Panics
/// When `gains` is not sized for the arm (n = 4, m = 2) or `law` not for m = 2.
pub fn simulate_with(
    config: &Config,
    gains: &dyn GainSource,
    law: &mut dyn Law,
) -> Result<RunResult, RunError> {
    config.validate()?;
    simulate_in(config, gains, law, None)
}

/// [`simulate_with`] with the plant and the measurement of `realism`. The divergence bounds
/// and the recorded rows are of the true state.
pub fn simulate_realistic(
    config: &Config,
    gains: &dyn GainSource,
    law: &mut dyn Law,
    realism: &Realism,
) -> Result<RunResult, RunError> {
    config.validate()?;
    simulate_in(config, gains, law, Some(realism))
}

fn simulate_in(
    config: &Config,
    gains: &dyn GainSource,
    law: &mut dyn Law,
    realism: Option<&Realism>,
) -> Result<RunResult, RunError> {
    let mut arm = Arm::new(config.plant_params(), config.simulation.stick_velocity)
        .with_viscous(realism.map_or([0.0; 2], |r| r.viscous));
    super::simulate(
        &spec(config)?,
        &mut arm,
        &Target::Circle(config.circle()),
        gains,
        law,
        realism.map(|r| &r.measurement),
    )
}
