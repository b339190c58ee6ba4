//! Loading a config (or the embedded default) and choosing the gain source.

use super::{CliError, PathKind};
use crate::generated::GeneratedSource;
use std::path::Path;
use tvsmc_runtime::config::{Config, GainPath};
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
    let config = load(path)?;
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
    flag.unwrap_or(match config.scenario.path {
        GainPath::Generated => PathKind::Generated,
        GainPath::Numeric => PathKind::Numeric,
    })
}

/// The gain source for the controller side of `config`.
pub fn gain_source(config: &Config, path: PathKind) -> Result<Box<dyn GainSource>, CliError> {
    let (model, circle, design) = (config.model_params(), config.circle(), config.design());
    Ok(match path {
        PathKind::Numeric => {
            Box::new(NumericSource::new(&model, &circle, &design).map_err(CliError::Design)?)
        }
        PathKind::Generated => {
            Box::new(GeneratedSource::new(&model, &circle, &design).map_err(CliError::Design)?)
        }
    })
}
