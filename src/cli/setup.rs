//! Loading a config (or the embedded default) and choosing the gain source.

use super::{CliError, PathKind};
use crate::generated::{GeneratedRobotSource, GeneratedSource, GenerationError};
use std::path::Path;
use tvsmc_runtime::config::robot::robot_config_for;
use tvsmc_runtime::config::{Config, LoadError, RobotConfig, RunConfig};
use tvsmc_runtime::gains::GainSource;
use tvsmc_runtime::numeric_source::NumericSource;

/// A validated config from `path`, or the embedded default. Errors are bad input (exit 2).
pub fn load(path: Option<&Path>) -> Result<Config, CliError> {
    let Some(path) = path else {
        return Ok(Config::default());
    };
    let text = std::fs::read_to_string(path).map_err(|source| CliError::ReadConfig {
        path: path.to_path_buf(),
        source,
    })?;
    Config::parse_and_validate(&text).map_err(|source| CliError::Config {
        path: Some(path.to_path_buf()),
        source: Box::new(source),
    })
}

/// [`load`], then the trajectory over one whole lap: for the commands that evaluate the reference
/// at any time (`gains`, `check`, `serve`), not only over the simulated duration.
pub fn load_lap(path: Option<&Path>) -> Result<Config, CliError> {
    lap_checked(load(path)?, path)
}

/// `config` (read from `path`) with its trajectory checked over one whole lap.
fn lap_checked(config: Config, path: Option<&Path>) -> Result<Config, CliError> {
    config
        .check_trajectory(config.trajectory.period)
        .map_err(|source| CliError::Config {
            path: path.map(Path::to_path_buf),
            source: Box::new(source),
        })?;
    Ok(config)
}

/// The path to use: the flag if given, else the config's `[scenario] path`.
pub fn path_of(config: &Config, flag: Option<PathKind>) -> PathKind {
    flag.unwrap_or(config.scenario.path.into())
}

/// The gain source for the controller side of `config`.
pub fn gain_source(config: &Config, path: PathKind) -> Result<Box<dyn GainSource>, CliError> {
    let (model, circle, design) = (config.model_params(), config.circle(), config.design());
    Ok(match path {
        PathKind::Numeric => {
            NumericSource::boxed(&model, &circle, &design).map_err(CliError::Design)?
        }
        PathKind::Generated => {
            Box::new(GeneratedSource::new(&model, &circle, &design).map_err(CliError::Design)?)
        }
    })
}

/// A validated config of either kind from `path` (a robot config has a `[robot]` table; its
/// relative paths are from the file's directory). Errors are bad input (exit 2).
pub fn load_run(path: &Path) -> Result<RunConfig, CliError> {
    let config = RunConfig::load(path).map_err(|e| match e {
        LoadError::Read(source) => CliError::ReadConfig {
            path: path.to_path_buf(),
            source,
        },
        LoadError::Config(source) => CliError::Config {
            path: Some(path.to_path_buf()),
            source: Box::new(source),
        },
    })?;
    if let RunConfig::Robot(c) = &config {
        for r in &c.repaired {
            eprintln!("warning: {}: {}", path.display(), repair_line(r));
        }
        if let Some(e) = reference_torque_excess(&c.run) {
            let line = torque_excess_line(&e, &c.joints);
            eprintln!("warning: {}: {line}", path.display());
        }
    }
    Ok(config)
}

use tvsmc_runtime::config::robot::{reference_torque_excess, repair_line, torque_excess_line};

/// For the commands that evaluate the reference at any time (`gains`, `check`, `serve`): the
/// config of either kind from `path`, or the embedded default (the arm). An arm's trajectory is
/// checked over a whole lap ([`load_lap`]); a robot's over its duration, by [`load_run`].
pub fn load_any(path: Option<&Path>) -> Result<RunConfig, CliError> {
    match path.map(load_run).transpose()? {
        None => Ok(RunConfig::Arm(Box::new(load_lap(None)?))),
        Some(RunConfig::Arm(c)) => Ok(RunConfig::Arm(Box::new(lap_checked(*c, path)?))),
        Some(robot) => Ok(robot),
    }
}

/// The gain source of a robot config: the numeric path by default (`--path`, else `[scenario]
/// path`), or on the generated path the compiled-in controller of a robot with the same kinematics
/// ([`crate::generated::GeneratedRobotSource`]; for any other robot that is bad input, exit 2,
/// with a message that says how to compile one in).
pub fn robot_gain_source(
    config: &RobotConfig,
    flag: Option<PathKind>,
) -> Result<Box<dyn GainSource>, CliError> {
    Ok(match flag.unwrap_or(config.path.into()) {
        PathKind::Numeric => config.boxed_gain_source().map_err(CliError::Design)?,
        PathKind::Generated => {
            Box::new(GeneratedRobotSource::new(config).map_err(|e| match e {
                GenerationError::NotCompiled(e) => {
                    CliError::Usage(format!("--path generated: {e}"))
                }
                GenerationError::Gains(e) => CliError::Design(e),
                e @ GenerationError::Disagrees { .. } => CliError::Check(e.to_string()),
            })?)
        }
    })
}

/// `tvsmc config --robot URDF --tip LINK`: the default config of that robot, commented
/// ([`robot_config_for`]), warning on stderr of each repaired body.
pub fn robot_config(
    urdf: &Path,
    tip: &str,
    inertia: tvsmc_urdf::InertiaRule,
) -> Result<String, CliError> {
    robot_config_for(urdf, tip, inertia, |r| {
        eprintln!("warning: {}: {}", urdf.display(), repair_line(r));
    })
    .map_err(CliError::Usage)
}
