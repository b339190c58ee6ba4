//! `tvsmc`: the command line. See the README for the subcommands and exit codes
//! (0 ok, 1 run failed, 2 bad input).

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use tvsmc::cli::{self, CliError};

#[derive(Parser)]
#[command(
    name = "tvsmc",
    version,
    about = "Time-varying sliding-mode trajectory tracking: generated controller, numeric reference, simulator"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print x*, u*, A, B, T, D, Λ along the reference as CSV.
    Gains {
        /// TOML config (default: the embedded paper setup).
        #[arg(long)]
        config: Option<PathBuf>,
        /// Which implementation computes the gains.
        #[arg(long, value_enum, default_value_t = cli::PathKind::default())]
        path: cli::PathKind,
        /// First time, s.
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
        from: f64,
        /// Last time, s (inclusive when on the grid).
        #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
        to: f64,
        /// Time step, s.
        #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
        step: f64,
    },
    /// STEP 1 along the reference, identity (26), conditioning of R and T.
    Check {
        #[arg(long)]
        config: Option<PathBuf>,
        #[arg(long, value_enum, default_value_t = cli::PathKind::default())]
        path: cli::PathKind,
    },
}

fn main() -> ExitCode {
    let args = Cli::parse();
    let result: Result<(), CliError> = match args.command {
        Command::Gains {
            config,
            path,
            from,
            to,
            step,
        } => cli::gains::run(config.as_deref(), path, from, to, step),
        Command::Check { config, path } => cli::check::run(config.as_deref(), path),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
