//! `tvsmc`: the command line. See the README for the subcommands and docs/errors.md for the exit
//! codes (0 ok, 1 run failed, 2 bad input).

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use tvsmc::cli::{self, CliError, InertiaArg, PathKind};

#[derive(Parser)]
#[command(
    name = "tvsmc",
    version,
    about = "Time-varying sliding-mode trajectory tracking (Mutoh pole placement + SMC): generated controller, numeric reference, simulator"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run the paper's five experiments (§5) and write trajectories, plots and a summary.
    #[command(after_help = "Example: tvsmc paper --out out/paper")]
    Paper {
        /// Output directory (created if missing; one subdirectory per scenario).
        #[arg(long, default_value = "out/paper")]
        out: PathBuf,
        /// Which implementation computes the gains (default: generated).
        #[arg(long, value_enum)]
        path: Option<PathKind>,
    },
    /// Run one scenario from a config file.
    #[command(
        after_help = "Example: tvsmc simulate --config configs/s2-pp-dsmc.toml --out out/s2"
    )]
    Simulate {
        /// TOML config of the run (see `tvsmc config` for every key).
        #[arg(long)]
        config: PathBuf,
        /// Output directory: trajectory.csv, plots, summary.csv.
        #[arg(long)]
        out: PathBuf,
        /// Which implementation computes the gains (default: the config's `[scenario] path`).
        #[arg(long, value_enum)]
        path: Option<PathKind>,
        /// Precision of the controller, gains and law (the simulated plant is always f64); f32
        /// runs the paper's arm on `generated/arm_f32.rs` (generated path only).
        #[arg(long, value_enum, default_value_t)]
        precision: cli::PrecisionArg,
    },
    /// Print the full default config, commented with units (itself a valid config); with
    /// `--robot` and `--tip`, the default config of that URDF robot.
    #[command(
        after_help = "Examples: tvsmc config > my-run.toml\n          tvsmc config --robot robots/panda.urdf --tip panda_link8 > panda.toml"
    )]
    Config {
        /// A URDF file: print the default config of a run on this robot.
        #[arg(long, requires = "tip")]
        robot: Option<PathBuf>,
        /// The link the robot's chain ends at (with --robot).
        #[arg(long, requires = "robot")]
        tip: Option<String>,
        /// With --robot: refuse a moving body whose merged inertia is not physical (`strict`,
        /// the default) or repair it with a warning (`balance`; the config says so).
        #[arg(long, value_enum, requires = "robot", default_value = "strict")]
        inertia: InertiaArg,
    },
    /// Print x*, u*, A, B, T, D, Λ along the reference as CSV.
    #[command(after_help = "Example: tvsmc gains --from 0 --to 1 --step 0.1 > gains.csv")]
    Gains {
        /// TOML config (default: the embedded paper setup).
        #[arg(long)]
        config: Option<PathBuf>,
        /// Which implementation computes the gains (default: the config's, generated).
        #[arg(long, value_enum)]
        path: Option<PathKind>,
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
    #[command(after_help = "Example: tvsmc check --config configs/s1-pp-csmc.toml")]
    Check {
        /// TOML config (default: the embedded paper setup).
        #[arg(long)]
        config: Option<PathBuf>,
        /// Sample times (default 1000 over the arm's period, 101 over a robot's horizon).
        #[arg(long)]
        samples: Option<usize>,
    },
    /// Measure ns per evaluation (generated and numeric), simulator speed, `paper` wall time.
    #[command(after_help = "Example: tvsmc bench --kv")]
    Bench {
        /// Print `key=value` lines instead of a table.
        #[arg(long)]
        kv: bool,
    },
    /// Write a config's generated controller as a standalone #![no_std] crate.
    ///
    /// A URDF robot config (a [robot] table) or one of the paper's arm (configs/s*.toml).
    /// DIR/Cargo.toml (libm only), src/lib.rs (the code in f64 or f32, its input layouts; the
    /// arm: gains, control, gains_from_jets, t_rate_from_jets and the config's inputs as
    /// constants), REPORT.md (operation counts, the structure, the model or the config's
    /// parameters) and tests/selfcheck.rs (the numeric path's values at 24 points, to 1e-10
    /// relative in f64, 1e-4 in f32: `cargo test` in DIR).
    #[command(
        after_help = "Examples: tvsmc generate --config configs/panda-joint-sine.toml --out panda-controller\n          tvsmc generate --config configs/s2-pp-dsmc.toml --precision f32 --out arm-controller"
    )]
    Generate {
        /// TOML config: a URDF robot's (a [robot] table) or the paper's arm.
        #[arg(long)]
        config: PathBuf,
        /// Directory of the crate: missing, empty, or a crate an earlier `tvsmc generate` wrote
        /// (replaced whole).
        #[arg(long)]
        out: PathBuf,
        /// The floating-point type of the code: every input, output and literal, and libm's
        /// functions of that type.
        #[arg(long, value_enum, default_value_t)]
        precision: cli::PrecisionArg,
        /// Where a robot's inertial parameters live: an input array (default), or constants of
        /// the code. The arm's model is always an input.
        #[arg(long, value_enum)]
        inertials: Option<cli::generate::InertialsArg>,
        /// The languages of the stateless maps: `rust` (src/lib.rs), or `c`: also the same
        /// functions in C99 with CasADi's calling convention in DIR/c/, with a C self-check
        /// (c/selfcheck.c; double precision only).
        #[arg(long, value_enum, default_value_t)]
        lang: cli::generate::LangArg,
    },
    /// Monte Carlo robustness study: every law and baseline on the same perturbed arms.
    ///
    /// DIR/runs.csv (one row per run and law), summary.csv, winners.csv, summary.md and box
    /// plots of error and chattering (PNG + SVG). Ranges: the config's [study] table.
    #[command(
        after_help = "Example: tvsmc study --config configs/s3-pp-dsmc-dist.toml --runs 500 --out out/study"
    )]
    Study {
        /// TOML config of the paper's arm (the base run; its [study] table gives the ranges).
        #[arg(long)]
        config: PathBuf,
        /// Number of runs (each runs every law).
        #[arg(long, default_value_t = cli::study::DEFAULT_RUNS)]
        runs: usize,
        /// Seed of the samples (run i draws from the seed and i).
        #[arg(long, default_value_t = cli::study::DEFAULT_SEED)]
        seed: u64,
        /// Output directory: missing, empty, or an earlier study's (replaced whole).
        #[arg(long, default_value = "out/study")]
        out: PathBuf,
    },
    /// The controller as a process: lines `t th1 th2 thd1 thd2` in, `tau1 tau2 sigma1 sigma2` out
    /// (a robot config: `t q_1..q_n qd_1..qd_n` in, `tau_1..tau_n sigma_1..sigma_n` out).
    #[command(after_help = "Example: echo '0 -0.16 0.58 0.19 -0.11' | tvsmc serve")]
    Serve {
        /// TOML config (default: the embedded paper setup).
        #[arg(long)]
        config: Option<PathBuf>,
        /// Which implementation computes the gains (default: the config's, generated).
        #[arg(long, value_enum)]
        path: Option<PathKind>,
        /// End every answer with a status word: `ok`, or the fault's name (`[limits]`).
        #[arg(long)]
        status: bool,
    },
}

/// A bug must still end in a clear message and exit code 1, not a raw panic report.
fn install_panic_hook() {
    std::panic::set_hook(Box::new(|info| {
        let msg = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown cause".into());
        let at = info
            .location()
            .map(|l| format!(" ({}:{})", l.file(), l.line()))
            .unwrap_or_default();
        eprintln!("error: internal error{at}: {msg}. This is a bug in tvsmc; please report it.");
    }));
}

fn main() -> ExitCode {
    install_panic_hook();
    let args = Cli::parse();
    let result = std::panic::catch_unwind(|| run(args));
    match result {
        Ok(Ok(())) => ExitCode::SUCCESS,
        Ok(Err(e)) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
        Err(_) => ExitCode::from(1),
    }
}

fn run(args: Cli) -> Result<(), CliError> {
    match args.command {
        Command::Paper { out, path } => cli::run::paper_cmd(&out, path),
        Command::Simulate {
            config,
            out,
            path,
            precision,
        } => cli::run::simulate_cmd(&config, &out, path, precision.into()),
        Command::Config {
            robot,
            tip,
            inertia,
        } => {
            let text = match (robot, tip) {
                (Some(urdf), Some(tip)) => cli::setup::robot_config(&urdf, &tip, inertia.into())?,
                _ => tvsmc_runtime::config::default_config_text().to_string(),
            };
            print!("{text}");
            Ok(())
        }
        Command::Gains {
            config,
            path,
            from,
            to,
            step,
        } => cli::gains::run(config.as_deref(), path, from, to, step),
        Command::Check { config, samples } => cli::check::run(config.as_deref(), samples),
        Command::Bench { kv } => cli::bench::run(kv),
        Command::Study {
            config,
            runs,
            seed,
            out,
        } => cli::study::run(&config, runs, seed, &out),
        Command::Serve {
            config,
            path,
            status,
        } => cli::serve::run(config.as_deref(), path, status),
        Command::Generate {
            config,
            out,
            precision,
            inertials,
            lang,
        } => cli::generate::run(&config, &out, inertials, precision, lang),
    }
}
