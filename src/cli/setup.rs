//! What a command needs from the config: the controller's design model, the reference, the
//! pole-placement design; and the gain source for the chosen path.

use super::{CliError, PathKind};
use crate::generated::GeneratedSource;
use std::path::Path;
use tvsmc_core::arm::ArmParams;
use tvsmc_core::placement::Design;
use tvsmc_core::reference::Circle;
use tvsmc_runtime::gains::GainSource;
use tvsmc_runtime::numeric::NumericSource;

/// The controller side of a config.
#[derive(Clone, Debug)]
pub struct Setup {
    pub model: ArmParams,
    pub circle: Circle<f64>,
    pub design: Design<f64>,
}

impl Setup {
    /// The paper's setup (DESIGN.md §1 defaults).
    pub fn paper() -> Self {
        Self {
            model: ArmParams::paper(),
            circle: Circle::paper(),
            design: Design::default_for(2),
        }
    }

    /// From a config file, or the embedded default.
    pub fn load(config: Option<&Path>) -> Result<Self, CliError> {
        match config {
            None => Ok(Self::paper()),
            Some(p) => Err(CliError::Usage(format!(
                "--config {}: config files are not supported yet",
                p.display()
            ))),
        }
    }
}

/// The gain source for `path`.
pub fn gain_source(setup: &Setup, path: PathKind) -> Result<Box<dyn GainSource>, CliError> {
    match path {
        PathKind::Numeric => Ok(Box::new(
            NumericSource::new(&setup.model, &setup.circle, &setup.design)
                .map_err(|e| CliError::Usage(e.to_string()))?,
        )),
        PathKind::Generated => Ok(Box::new(
            GeneratedSource::new(&setup.model, &setup.circle, &setup.design)
                .map_err(|e| CliError::Usage(e.to_string()))?,
        )),
    }
}
