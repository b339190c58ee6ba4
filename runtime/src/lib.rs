//! tvsmc runtime: the laws of §3 of the paper, the arm simulator of §5, scenarios, plots and
//! metrics. Every law consumes a [`gains::GainSource`], implemented by the generated and the
//! numeric path alike.

pub mod baseline;
pub mod check;
pub mod claims;
pub mod config;
pub mod disturbance;
pub mod gains;
pub mod law;
pub mod measurement;
pub mod metrics;
pub mod numeric_source;
pub mod output;
pub mod plot;
pub mod record;
pub mod robot;
pub mod scenario;
pub mod scenarios;
pub mod serve;
pub mod simulator;
pub mod study;
pub mod summary;
