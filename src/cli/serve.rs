//! `tvsmc serve`: the controller as a process (line protocol on stdin/stdout, see README).

use super::setup::{gain_source, load_lap, path_of};
use super::{CliError, PathKind};
use std::path::Path;

pub fn run(config: Option<&Path>, path: Option<PathKind>) -> Result<(), CliError> {
    let config = load_lap(config)?;
    let gains = gain_source(&config, path_of(&config, path))?;
    let stdin = std::io::stdin();
    tvsmc_runtime::serve::serve(
        &config,
        gains.as_ref(),
        stdin.lock(),
        std::io::stdout(),
        std::io::stderr(),
    )
    .map_err(CliError::from)
}
