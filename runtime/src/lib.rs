//! tvsmc runtime: the laws of §3 of the paper, the arm simulator of §5, scenarios, plots and
//! metrics. Every law consumes a [`gains::GainSource`], implemented by the generated and the
//! numeric path alike.

pub mod config;
pub mod disturbance;
pub mod gains;
pub mod law;
pub mod metrics;
pub mod numeric;
pub mod output;
pub mod plant;
pub mod plot;
pub mod pole;
pub mod record;
pub mod scenario;
pub mod scenarios;
pub mod serve;
pub mod sliding;
pub mod summary;
pub mod validate;
