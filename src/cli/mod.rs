//! The subcommands, as library functions the binary dispatches to (and tests call).

pub mod bench;
pub mod check;
pub mod gains;
pub mod run;
pub mod serve;
pub mod setup;

use std::fmt::Write as _;

/// Which implementation computes the gains.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum PathKind {
    /// Straight-line code emitted by build.rs.
    #[default]
    Generated,
    /// tvsmc-core on dual numbers at run time.
    Numeric,
}

/// A failed command: bad input (exit 2) or a failed run (exit 1).
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    #[error("{0}")]
    Usage(String),
    #[error("{0}")]
    Run(String),
}

impl CliError {
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Usage(_) => 2,
            CliError::Run(_) => 1,
        }
    }
}

/// Shortest round-trip formatting of an f64 (Rust's `{:?}`), as written to every CSV.
pub fn fmt_f64(out: &mut String, x: f64) {
    let _ = write!(out, "{x:?}");
}

/// The time grid from..=to by step, as `from + k·step` (no accumulated rounding).
pub fn time_grid(from: f64, to: f64, step: f64) -> Result<Vec<f64>, CliError> {
    let bad = |flag: &str, why: &str| Err(CliError::Usage(format!("--{flag}: {why}")));
    if !from.is_finite() {
        return bad("from", "must be a finite number of seconds");
    }
    if !to.is_finite() {
        return bad("to", "must be a finite number of seconds");
    }
    if !(step.is_finite() && step > 0.0) {
        return bad(
            "step",
            &format!("must be a positive number of seconds, got {step}"),
        );
    }
    if from > to {
        return bad("from", &format!("{from} s is after --to {to} s"));
    }
    let count = ((to - from) / step * (1.0 + 1e-12)).floor() + 1.0;
    if count > 1e7 {
        return bad(
            "step",
            &format!("{step} s gives {count} rows (more than 10 000 000)"),
        );
    }
    Ok((0..count as usize)
        .map(|k| from + k as f64 * step)
        .collect())
}
