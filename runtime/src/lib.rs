//! tvsmc runtime: the laws of §3 of the paper, the arm simulator of §5, scenarios, plots and
//! metrics. Every law consumes a [`gains::GainSource`], implemented by the generated and the
//! numeric path alike.

pub mod gains;
pub mod record;
