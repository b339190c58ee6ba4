//! `tvsmc check`: STEP 1 along the reference, the residual of identity (26), the conditioning of
//! M, R and T, each with the time where it is worst (measured by [`tvsmc_runtime::check`]): over one
//! period of the arm's circle, over the simulated duration of a robot's trajectory.

use super::setup::load_any;
use super::CliError;
use std::path::Path;
use tvsmc_runtime::check::{measure_config, CheckError, Report, IDENTITY_TOL};

impl From<CheckError> for CliError {
    fn from(e: CheckError) -> Self {
        match e {
            CheckError::Source(e) => CliError::Source(e),
            CheckError::Method(e) => CliError::Method(e),
            e @ CheckError::Samples { .. } => CliError::Usage(e.to_string()),
            e @ CheckError::StructureChanges { .. } => CliError::Check(e.to_string()),
        }
    }
}

/// `tvsmc check [--config C] [--samples N]` (default N:
/// [`SAMPLES`](tvsmc_runtime::check::SAMPLES) over the arm's period,
/// [`ROBOT_SAMPLES`](tvsmc_runtime::check::ROBOT_SAMPLES) over a robot's horizon).
pub fn run(config: Option<&Path>, samples: Option<usize>) -> Result<(), CliError> {
    let config = load_any(config)?;
    let (r, over) = measure_config(&config, samples)?;
    report(&r, &over)
}

/// Prints `r` and fails past a bound ([`Report::verdict`]).
fn report(r: &Report, over: &str) -> Result<(), CliError> {
    println!("samples            {} {over}", r.samples);
    println!("mu                 {:?}", r.mu);
    println!(
        "STEP 1 margin      {:.3e} (smallest, at t = {} s)",
        r.margin.value, r.margin.t
    );
    println!("identity (26)      {:.3e} (largest relative residual, at t = {} s; tolerance {IDENTITY_TOL:e})", r.residual.value, r.residual.t);
    println!(
        "cond(M)            {:.3e} (largest, at t = {} s)",
        r.cond_m.value, r.cond_m.t
    );
    println!(
        "cond(R)            {:.3e} (largest, at t = {} s)",
        r.cond_r.value, r.cond_r.t
    );
    println!(
        "cond(T)            {:.3e} (largest, at t = {} s)",
        r.cond_t.value, r.cond_t.t
    );
    r.verdict().map_err(CliError::Check)?;
    println!("ok");
    Ok(())
}
