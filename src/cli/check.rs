//! `tvsmc check`: STEP 1 along the reference, the residual of identity (26), the conditioning of
//! M, R and T, each with the time where it is worst (measured by [`tvsmc_runtime::check`]): over one
//! period of the arm's circle, over the simulated duration of a robot's trajectory.

use super::setup::load_any;
use super::CliError;
use std::path::Path;
use tvsmc_runtime::check::{
    measure_at, measure_robot_at, CheckError, Report, COND_LIMIT, IDENTITY_TOL, ROBOT_SAMPLES,
    SAMPLES,
};
use tvsmc_runtime::config::RunConfig;

impl From<CheckError> for CliError {
    fn from(e: CheckError) -> Self {
        match e {
            CheckError::Source(e) => CliError::Source(e),
            CheckError::Method(e) => CliError::Method(e),
            e @ CheckError::StructureChanges { .. } => CliError::Check(e.to_string()),
        }
    }
}

/// `tvsmc check [--config C] [--samples N]` (default N: [`SAMPLES`] over the arm's period,
/// [`ROBOT_SAMPLES`] over a robot's horizon).
pub fn run(config: Option<&Path>, samples: Option<usize>) -> Result<(), CliError> {
    let config = load_any(config)?;
    let least = if matches!(config, RunConfig::Robot(_)) {
        2
    } else {
        1
    };
    if let Some(n) = samples.filter(|n| *n < least) {
        return Err(CliError::Usage(format!(
            "--samples: {n} is too few, at least {least} (a robot's horizon is sampled at both ends)"
        )));
    }
    let (r, over) = match config {
        RunConfig::Arm(c) => (
            measure_at(&c, samples.unwrap_or(SAMPLES))?,
            format!("over one period ({} s)", c.trajectory.period),
        ),
        RunConfig::Robot(c) => (
            measure_robot_at(&c, samples.unwrap_or(ROBOT_SAMPLES))?,
            format!(
                "over the horizon [0, {} s] (simulation.duration), both ends included",
                c.horizon()
            ),
        ),
    };
    report(&r, &over)
}

/// Prints `r` and fails past a bound.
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
    // Conditioning first: an ill-conditioned R or T is the cause of a large residual of (26);
    // R (whose blocks are M⁻¹) is named before M, which it inherits.
    for (name, w) in [("R", r.cond_r), ("T", r.cond_t), ("M", r.cond_m)] {
        if w.value.is_nan() || w.value > COND_LIMIT {
            let singular = if w.value.is_infinite() {
                " (numerically singular)"
            } else {
                ""
            };
            return Err(CliError::Check(format!(
                "cond({name}) = {:.3e}{singular} at t = {} s exceeds {COND_LIMIT:e}: controllability is numerically lost",
                w.value, w.t
            )));
        }
    }
    if r.residual.value.is_nan() || r.residual.value > IDENTITY_TOL {
        return Err(CliError::Check(format!(
            "identity (26) residual {:.3e} at t = {} s exceeds {IDENTITY_TOL:e}",
            r.residual.value, r.residual.t
        )));
    }
    println!("ok");
    Ok(())
}
