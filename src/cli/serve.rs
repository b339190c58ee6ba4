//! `tvsmc serve`: the controller as a process (line protocol on stdin/stdout, see README).

use super::setup::{gain_source, load_any, path_of, robot_gain_source};
use super::{CliError, PathKind};
use std::path::Path;
use tvsmc_runtime::config::RunConfig;
use tvsmc_runtime::serve::{serve, serve_robot, Options};

pub fn run(config: Option<&Path>, path: Option<PathKind>, status: bool) -> Result<(), CliError> {
    let options = Options { status };
    let (stdin, stdout, stderr) = (std::io::stdin(), std::io::stdout(), std::io::stderr());
    match load_any(config)? {
        RunConfig::Arm(c) => {
            let gains = gain_source(&c, path_of(&c, path))?;
            serve(&c, gains.as_ref(), options, stdin.lock(), stdout, stderr)
        }
        RunConfig::Robot(c) => {
            let gains = robot_gain_source(&c, path)?;
            serve_robot(&c, gains.as_ref(), options, stdin.lock(), stdout, stderr)
        }
    }
    .map_err(CliError::from)
}
