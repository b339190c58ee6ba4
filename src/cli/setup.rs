//! Loading a config (or the embedded default) and choosing the gain source.

use super::{CliError, PathKind};
use crate::generated::GeneratedSource;
use std::path::Path;
use tvsmc_runtime::config::{Config, GainPath};
use tvsmc_runtime::gains::GainSource;
use tvsmc_runtime::numeric::NumericSource;

/// A validated config from `path`, or the embedded default. Errors are bad input (exit 2).
pub fn load(path: Option<&Path>) -> Result<Config, CliError> {
    let Some(path) = path else {
        return Ok(Config::default());
    };
    let text = std::fs::read_to_string(path).map_err(|e| {
        CliError::Usage(format!(
            "--config {}: cannot read the file: {e}",
            path.display()
        ))
    })?;
    Config::parse_and_validate(&text)
        .map_err(|e| CliError::Usage(format!("{}: {e}", path.display())))
}

/// [`load`], then the trajectory over one whole lap: for the commands that evaluate the reference
/// at any time (`gains`, `check`, `serve`), not only over the simulated duration.
pub fn load_lap(path: Option<&Path>) -> Result<Config, CliError> {
    let config = load(path)?;
    config
        .check_trajectory(config.trajectory.period)
        .map_err(|e| match path {
            Some(p) => CliError::Usage(format!("{}: {e}", p.display())),
            None => CliError::Usage(e.to_string()),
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
    let bad = |e: tvsmc_runtime::gains::GainError| CliError::Usage(format!("config: {e}"));
    Ok(match path {
        PathKind::Numeric => Box::new(NumericSource::new(&model, &circle, &design).map_err(bad)?),
        PathKind::Generated => {
            Box::new(GeneratedSource::new(&model, &circle, &design).map_err(bad)?)
        }
    })
}
