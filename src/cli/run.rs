//! `tvsmc simulate` (one scenario) and `tvsmc paper` (the paper's five experiments, §5):
//! trajectory.csv, plots, metrics, and the summary with the paper's claims checked.

use super::setup::{gain_source, load_run, path_of, robot_gain_source};
use super::{CliError, PathKind};
use crate::generated::GeneratedSource;
use std::path::{Path, PathBuf};
use tvsmc_runtime::atomic::write_atomic;
use tvsmc_runtime::claims::{self, Claim, Observed};
use tvsmc_runtime::config::{Config, LawKind, RobotConfig, RunConfig};
use tvsmc_runtime::gains::GainSource;
use tvsmc_runtime::law::Precision;
use tvsmc_runtime::metrics::{self, Metrics, TRANSIENT_S};
use tvsmc_runtime::output::{write_robot_run, write_run};
use tvsmc_runtime::run::arm::simulate_with;
use tvsmc_runtime::run::{simulate_config, RunError, RunResult};
use tvsmc_runtime::scenarios::SCENARIOS;
use tvsmc_runtime::{plot, summary};

/// One finished scenario.
pub struct Outcome {
    pub name: String,
    pub config: Config,
    pub run: RunResult,
    pub metrics: Metrics,
}

/// Checks that `dir` can be created and written, before any work is done.
fn prepare_dir(dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|e| {
        CliError::Usage(format!(
            "--out {}: cannot create the directory: {e}",
            dir.display()
        ))
    })?;
    let probe = dir.join(".tvsmc-write-test");
    std::fs::write(&probe, b"")
        .and_then(|_| std::fs::remove_file(&probe))
        .map_err(|e| CliError::Usage(format!("--out {}: not writable: {e}", dir.display())))
}

/// Simulates `config` (nothing is written).
pub fn simulate_one(config: &Config, path: PathKind) -> Result<Outcome, CliError> {
    simulate_in(config, path, Precision::F64)
}

/// `--precision f32` with `--path numeric`: refused.
fn numeric_f32() -> CliError {
    CliError::Usage(
        "--precision f32: single precision is the generated code's (generated/arm_f32.rs); the \
         numeric path runs in f64 only (drop --path numeric)"
            .into(),
    )
}

/// Simulates `config` with the controller (gains and law) in `precision` (nothing is written).
/// Single precision runs on the generated path only.
pub fn simulate_in(
    config: &Config,
    path: PathKind,
    precision: Precision,
) -> Result<Outcome, CliError> {
    let gains: Box<dyn GainSource> = match (precision, path) {
        (Precision::F64, _) => gain_source(config, path)?,
        (Precision::F32, PathKind::Generated) => Box::new(
            GeneratedSource::new_in(
                &config.model_params(),
                &config.circle(),
                &config.design(),
                Precision::F32,
            )
            .map_err(CliError::Design)?,
        ),
        (Precision::F32, PathKind::Numeric) => return Err(numeric_f32()),
    };
    let name = &config.scenario.name;
    let mut law = config
        .law_in(precision)
        .map_err(|e| CliError::simulation(name, RunError::from(e)))?;
    let run = simulate_with(config, gains.as_ref(), law.as_mut())
        .map_err(|e| CliError::simulation(name, e))?;
    let metrics = metrics::compute(&run.record, TRANSIENT_S);
    Ok(Outcome {
        name: config.scenario.name.clone(),
        config: config.clone(),
        run,
        metrics,
    })
}

/// Writes DIR/trajectory.csv and the plots of a finished run (each file atomically).
pub fn write_one(o: &Outcome, dir: &Path) -> Result<(), CliError> {
    prepare_dir(dir)?;
    write_run(dir, &o.run)?;
    Ok(())
}

/// The paper's claims (§5) measured on `runs` ([`claims::check`]).
pub fn claims(runs: &[Outcome]) -> Vec<Claim> {
    let observed: Vec<Observed> = runs
        .iter()
        .map(|r| Observed {
            name: &r.name,
            config: &r.config,
            record: &r.run.record,
            metrics: &r.metrics,
        })
        .collect();
    claims::check(&observed)
}

/// `tvsmc simulate --config FILE --out DIR`: the arm's config or a robot's (a `[robot]` table).
pub fn simulate_cmd(
    config: &Path,
    out: &Path,
    path: Option<PathKind>,
    precision: Precision,
) -> Result<(), CliError> {
    let run = load_run(config)?;
    let config = match &run {
        RunConfig::Arm(c) => c.as_ref().clone(),
        RunConfig::Robot(_) if precision == Precision::F32 => {
            return Err(CliError::Usage(
                "--precision f32: single precision is compiled in for the paper's arm only \
                 (generated/arm_f32.rs); run this robot in f64"
                    .into(),
            ))
        }
        RunConfig::Robot(c) => return simulate_robot_cmd(&run, c, out, path),
    };
    let path = path_of(&config, path);
    if (precision, path) == (Precision::F32, PathKind::Numeric) {
        return Err(numeric_f32());
    }
    if precision == Precision::F32 && config.sliding.law.baseline().is_some() {
        return Err(CliError::Usage(
            "--precision f32: the baselines ([sliding] law = computed_torque, slotine_li, pid) \
             run in f64 only"
                .into(),
        ));
    }
    prepare_dir(out)?;
    let o = simulate_in(&config, path, precision)?;
    write_one(&o, out)?;
    let rows = vec![(o.name.clone(), o.metrics.clone())];
    write_atomic(
        &out.join("summary.csv"),
        summary::summary_csv(&rows).as_bytes(),
    )?;
    print!("{}", summary::table(&rows));
    if o.run.saturations.iter().any(|&k| k > 0) {
        println!(
            "torque limit reached on {:?} control ticks (joint 1, joint 2)",
            o.run.saturations
        );
    }
    println!("wrote {}", out.display());
    Ok(())
}

/// `tvsmc simulate` for a URDF robot (`run` is `config`): DIR/trajectory.csv, summary.csv,
/// summary.md and the figures ([`write_robot_run`]), the summary printed.
fn simulate_robot_cmd(
    run: &RunConfig,
    config: &RobotConfig,
    out: &Path,
    path: Option<PathKind>,
) -> Result<(), CliError> {
    let name = &config.run.spec.name;
    let gains = robot_gain_source(config, path)?;
    prepare_dir(out)?;
    let result = simulate_config(run, gains.as_ref()).map_err(|e| CliError::simulation(name, e))?;
    let metrics = write_robot_run(out, &result)?;
    print!("{}", summary::run_text(&result, &metrics));
    println!("wrote {}", out.display());
    Ok(())
}

/// The shipped scenario configs, parsed and validated.
pub fn paper_configs() -> Result<Vec<Config>, CliError> {
    SCENARIOS
        .iter()
        .map(|(name, text)| {
            Config::parse_and_validate(text).map_err(|source| CliError::Embedded {
                name: name.to_string(),
                source: Box::new(source),
            })
        })
        .collect()
}

/// What `paper` measured: the runs and the paper's claims.
pub type PaperResult = (Vec<Outcome>, Vec<Claim>);

/// Runs every scenario, then (only when all succeeded) writes their outputs and the summary;
/// returns the outcomes and the claims. A failed run leaves earlier results untouched.
pub fn paper(out: &Path, path: Option<PathKind>) -> Result<PaperResult, CliError> {
    prepare_dir(out)?;
    let runs = paper_configs()?
        .iter()
        .map(|c| simulate_one(c, path_of(c, path)))
        .collect::<Result<Vec<_>, _>>()?;
    for r in &runs {
        let dir: PathBuf = out.join(&r.name);
        write_one(r, &dir)?;
    }
    if let (Some(s3), Some(s4)) = (
        runs.iter().find(|r| r.name.starts_with("s3-")),
        runs.iter().find(|r| r.name.starts_with("s4-")),
    ) {
        plot::overlay_error(
            &out.join("s3-vs-s4-error"),
            &[
                (s3.name.as_str(), &s3.run.record),
                (s4.name.as_str(), &s4.run.record),
            ],
        )?;
    }
    let claims = claims(&runs);
    let rows: Vec<(String, Metrics)> = runs
        .iter()
        .map(|r| (r.name.clone(), r.metrics.clone()))
        .collect();
    let mut notes: Vec<String> = claims.iter().map(Claim::to_string).collect();
    notes.push(format!(
        "laws: {}",
        runs.iter()
            .map(|r| format!(
                "{} = {}",
                r.name,
                match r.config.sliding.law {
                    LawKind::None => "pole placement only",
                    LawKind::Continuous => "PP + continuous SMC",
                    LawKind::Discrete => "PP + discrete SMC",
                    LawKind::SuperTwisting => "PP + super-twisting SMC",
                    LawKind::ComputedTorque => "computed torque (baseline)",
                    LawKind::SlotineLi => "Slotine-Li (baseline)",
                    LawKind::Pid => "PID + gravity compensation (baseline)",
                }
            ))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    write_atomic(
        &out.join("summary.csv"),
        summary::summary_csv(&rows).as_bytes(),
    )?;
    write_atomic(
        &out.join("summary.md"),
        summary::summary_md(&rows, &notes).as_bytes(),
    )?;
    Ok((runs, claims))
}

/// `tvsmc paper [--out DIR]`.
pub fn paper_cmd(out: &Path, path: Option<PathKind>) -> Result<(), CliError> {
    let (runs, claims) = paper(out, path)?;
    let rows: Vec<(String, Metrics)> = runs
        .iter()
        .map(|r| (r.name.clone(), r.metrics.clone()))
        .collect();
    print!("{}", summary::table(&rows));
    println!();
    for c in &claims {
        println!("{c}");
    }
    println!(
        "\nwrote {} (summary.md, summary.csv, one directory per scenario)",
        out.display()
    );
    Ok(())
}
