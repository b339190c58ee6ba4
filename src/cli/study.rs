//! `tvsmc study --config C [--runs N] [--seed S] [--out DIR]`: the Monte Carlo robustness study
//! of issue 14 on the paper's arm or a URDF robot. Every run draws a [`Draw`](tvsmc_runtime::study::draw::Draw) (seeded by
//! `--seed` and the run index, so the results do not depend on the thread count) and simulates
//! every law of [`entries`] on it ([`Base::run`]); the runs are spread over the cores (rayon), a progress bar
//! shows on a terminal, and Ctrl-C stops starting new runs: the finished ones are written.
//! DIR gets `runs.csv`, `summary.csv`, `winners.csv`, `summary.md` and the box plots
//! (`tvsmc_runtime::study::report`), all at once or not at all.

use super::setup::load_run;
use super::CliError;
use crate::generated::{GeneratedRobotSource, GeneratedSource};
use std::io::IsTerminal;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use tvsmc_runtime::config::{Config, GainPath, RobotConfig, RunConfig};
use tvsmc_runtime::gains::GainSource;
use tvsmc_runtime::numeric_source::NumericSource;
use tvsmc_runtime::study::report::{check_out, write_study, ReportError, Study, StudyRun};
use tvsmc_runtime::study::run::{self as run, entries, law_names, Base};

/// Default `--runs`.
pub const DEFAULT_RUNS: usize = 100;
/// Default `--seed`.
pub const DEFAULT_SEED: u64 = 1;

impl From<ReportError> for CliError {
    fn from(e: ReportError) -> Self {
        match e {
            ReportError::OutDir { .. } => CliError::Usage(format!("--out {e}")),
            ReportError::Output(o) => CliError::Output(o),
            ReportError::Plot(p) => CliError::Plot(p),
            e @ ReportError::Invalid(_) => CliError::Check(e.to_string()),
        }
    }
}

/// [`tvsmc_runtime::study::run::study_runs`] with the CLI's error (naming the scenario).
pub fn study_runs(
    target: Base<'_>,
    gains: &(dyn GainSource + Sync),
    runs: usize,
    seed: u64,
    stop: &AtomicBool,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<StudyRun>, CliError> {
    run::study_runs(target, gains, runs, seed, stop, progress)
        .map_err(|e| CliError::simulation(target.name(), e))
}

/// The study as a [`Study`] (N runs of every law), without writing anything.
pub fn study(
    target: Base<'_>,
    gains: &(dyn GainSource + Sync),
    runs: usize,
    seed: u64,
    stop: &AtomicBool,
) -> Result<Study, CliError> {
    let bar = if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(runs as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    let finished = study_runs(target, gains, runs, seed, stop, &|| bar.inc(1))?;
    bar.finish_and_clear();
    Ok(Study::new(
        seed,
        runs,
        target.ranges().clone(),
        law_names(target),
        finished,
    )?)
}

/// The arm config's gain path for the tvsmc laws (the design model's gains, the same every run).
pub fn arm_gains(config: &Config) -> Result<Box<dyn GainSource + Sync>, CliError> {
    let (model, circle, design) = (config.model_params(), config.circle(), config.design());
    Ok(match config.scenario.path {
        GainPath::Generated => {
            Box::new(GeneratedSource::new(&model, &circle, &design).map_err(CliError::Design)?)
        }
        GainPath::Numeric => {
            NumericSource::boxed(&model, &circle, &design).map_err(CliError::Design)?
        }
    })
}

/// A robot config's gain path: the compiled-in generated controller when the config asks for
/// it, else the numeric path.
fn robot_gains(config: &RobotConfig) -> Result<Box<dyn GainSource + Sync>, CliError> {
    Ok(match config.path {
        GainPath::Numeric => config.boxed_gain_source().map_err(CliError::Design)?,
        GainPath::Generated => Box::new(
            GeneratedRobotSource::new(config)
                .map_err(|e| CliError::Usage(format!("[scenario] path = \"generated\": {e}")))?,
        ),
    })
}

/// `tvsmc study`.
pub fn run(config_path: &Path, runs: usize, seed: u64, out: &Path) -> Result<(), CliError> {
    if runs == 0 {
        return Err(CliError::Usage("--runs: must be at least 1".into()));
    }
    let config = load_run(config_path)?;
    check_out(out)?;
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = Arc::clone(&stop);
        // A second handler cannot be installed (tests call this twice): then Ctrl-C just kills.
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::Relaxed));
    }
    let start = std::time::Instant::now();
    let (target, gains) = match &config {
        RunConfig::Arm(c) => (Base::Arm(c), arm_gains(c)?),
        RunConfig::Robot(c) => (Base::Robot(c), robot_gains(c)?),
    };
    let study = study(target, gains.as_ref(), runs, seed, &stop)?;
    let files = write_study(out, &study)?;
    let done = study.runs().len();
    if done < runs {
        println!("interrupted: {done} of {runs} runs finished");
    }
    println!(
        "{done} runs × {} laws in {:.1} s; wrote {} files to {}",
        entries(target).len(),
        start.elapsed().as_secs_f64(),
        files.len(),
        out.display()
    );
    print!(
        "{}",
        std::fs::read_to_string(out.join("summary.md")).unwrap_or_default()
    );
    Ok(())
}
