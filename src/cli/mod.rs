//! The subcommands, as library functions the binary dispatches to (and tests call).

pub mod bench;
pub mod check;
pub mod gains;
pub mod generate;
pub mod run;
pub mod serve;
pub mod setup;
pub mod study;

use std::fmt::Write as _;
use std::path::PathBuf;
use tvsmc_core::numeric::MethodError;
use tvsmc_runtime::atomic::OutputError;
use tvsmc_runtime::config::{ConfigError, GainPath};
use tvsmc_runtime::gains::GainError;
use tvsmc_runtime::plot::PlotError;
use tvsmc_runtime::run::RunError;
use tvsmc_runtime::serve::ServeError;

/// Which implementation computes the gains.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum PathKind {
    /// Straight-line code emitted by build.rs.
    #[default]
    Generated,
    /// tvsmc-core on dual numbers at run time.
    Numeric,
}

impl From<GainPath> for PathKind {
    /// A config's `[scenario] path`.
    fn from(path: GainPath) -> Self {
        match path {
            GainPath::Generated => PathKind::Generated,
            GainPath::Numeric => PathKind::Numeric,
        }
    }
}

/// `tvsmc config --inertia`: what a moving body whose merged inertia is not physical gets.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum InertiaArg {
    /// Refused, naming the link and the moments.
    #[default]
    Strict,
    /// Repaired (the two smaller principal moments raised to the triangle inequality), with a
    /// warning and a line in the config's header.
    Balance,
}

impl From<InertiaArg> for tvsmc_urdf::InertiaRule {
    fn from(a: InertiaArg) -> Self {
        match a {
            InertiaArg::Strict => tvsmc_urdf::InertiaRule::Strict,
            InertiaArg::Balance => tvsmc_urdf::InertiaRule::Balance,
        }
    }
}

/// `--precision`: the precision of the controller (gains and law; the simulator stays f64), or
/// of the code `tvsmc generate` writes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum PrecisionArg {
    /// Double precision.
    #[default]
    F64,
    /// Single precision: f32 generated code (simulate: and the laws in f32).
    F32,
}

impl From<PrecisionArg> for tvsmc_runtime::law::Precision {
    fn from(p: PrecisionArg) -> Self {
        match p {
            PrecisionArg::F64 => tvsmc_runtime::law::Precision::F64,
            PrecisionArg::F32 => tvsmc_runtime::law::Precision::F32,
        }
    }
}

/// A failed command: bad input (exit 2) or a failed run (exit 1), with its typed cause.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// A bad flag or argument value (exit 2).
    #[error("{0}")]
    Usage(String),
    /// The `--config` file cannot be read (exit 2).
    #[error("--config {}: cannot read the file: {source}", path.display())]
    ReadConfig {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A config that does not parse or validate (exit 2); `path` is its file, `None` for the
    /// embedded default.
    #[error("{}{source}", path.as_ref().map(|p| format!("{}: ", p.display())).unwrap_or_default())]
    Config {
        path: Option<PathBuf>,
        source: Box<ConfigError>,
    },
    /// The config asks for gains the method cannot give (its μ, its design) (exit 2).
    #[error("config: {0}")]
    Design(#[source] GainError),
    /// One of the embedded scenario configs does not validate: a bug (exit 1).
    #[error("embedded scenario {name}: {source}")]
    Embedded {
        name: String,
        source: Box<ConfigError>,
    },
    /// A simulated run failed (exit 1).
    #[error("{scenario}: {source}")]
    Simulation {
        scenario: String,
        source: Box<RunError>,
    },
    /// The gains failed at time `t` (exit 1).
    #[error("gains at t = {t} s: {source}")]
    Gains { t: f64, source: GainError },
    /// STEP 1 or the numeric path failed (exit 1).
    #[error(transparent)]
    Method(#[from] MethodError),
    /// A gain source could not be built for a check or a measurement (exit 1).
    #[error(transparent)]
    Source(#[from] GainError),
    /// An output file could not be written (exit 1).
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A figure could not be drawn or written (exit 1).
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// The controller process failed (exit 1).
    #[error(transparent)]
    Serve(#[from] ServeError),
    /// Writing to standard output failed (exit 1).
    #[error("writing to stdout: {0}")]
    Stdout(#[source] std::io::Error),
    /// A check past its bound (exit 1).
    #[error("{0}")]
    Check(String),
}

impl CliError {
    /// A failed run of `scenario`.
    pub fn simulation(scenario: &str, source: RunError) -> Self {
        CliError::Simulation {
            scenario: scenario.to_string(),
            source: Box::new(source),
        }
    }

    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Usage(_)
            | CliError::ReadConfig { .. }
            | CliError::Config { .. }
            | CliError::Design(_) => 2,
            _ => 1,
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
