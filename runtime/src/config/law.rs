//! From the `[sliding]` and `[pole_placement]` sections to the law object that runs: the one
//! place that knows both the TOML schema and the laws' constructors.

use super::{Config, LawKind};
use crate::law::{ContinuousSmc, DiscreteSmc, Law, LawError, PolePlacement};

impl Config {
    /// The law this config asks for (`[sliding] law`, with `[pole_placement] alpha` for A*),
    /// one channel per entry of `alpha`.
    pub fn law(&self) -> Result<Box<dyn Law>, LawError> {
        let s = &self.sliding;
        let alpha = &self.pole_placement.alpha;
        Ok(match s.law {
            LawKind::None => Box::new(PolePlacement::new(alpha.len())),
            LawKind::Continuous => Box::new(ContinuousSmc::new(
                alpha,
                &s.s0,
                &s.q,
                &s.k,
                &s.boundary_layer,
            )),
            LawKind::Discrete => {
                Box::new(DiscreteSmc::new(alpha, &s.xi0, &s.eta, s.sample_period)?)
            }
        })
    }
}
