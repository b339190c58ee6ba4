//! `tvsmc check`: STEP 1 along the reference, the residual of identity (26), the conditioning of
//! R and T, each with the time where it is worst: over one period of the arm's circle, over the
//! simulated duration of a robot's trajectory.

use super::setup::load_any;
use super::CliError;
use std::path::Path;
use tvsmc_core::linalg::condition_number;
use tvsmc_core::numeric::controllability_at;
use tvsmc_core::plant::Mechanical;
use tvsmc_core::reference::JointReference;
use tvsmc_runtime::config::{Config, RobotConfig, RunConfig};
use tvsmc_runtime::numeric_source::NumericSource;

/// Largest accepted relative residual of (26), Ṫ + T(A − BΛ⁻¹D) − A*T, relative to the largest
/// entry of Ṫ and TA.
pub const IDENTITY_TOL: f64 = 1e-9;
/// Condition number of R or T past which controllability counts as lost.
pub const COND_LIMIT: f64 = 1e8;
/// Samples per period of the reference (the arm).
pub const SAMPLES: usize = 1000;
/// Samples over the horizon of a robot config: STEP 1, the gains and R of a 7-joint robot take
/// about 75 ms per sample (Panda, release build: 101 samples in 7.7 s).
pub const ROBOT_SAMPLES: usize = 101;

/// The worst value of a quantity and where it occurs.
#[derive(Clone, Copy, Debug, Default)]
pub struct Worst {
    pub value: f64,
    pub t: f64,
}

impl Worst {
    fn update(&mut self, value: f64, t: f64) {
        if value > self.value || value.is_nan() {
            *self = Worst { value, t };
        }
    }
}

/// What `check` measures.
#[derive(Clone, Debug)]
pub struct Report {
    pub mu: Vec<usize>,
    pub residual: Worst,
    pub cond_r: Worst,
    pub cond_t: Worst,
    /// Smallest STEP-1 margin (relative residual of a kept column of U_c).
    pub margin: Worst,
    pub samples: usize,
}

/// Runs the checks on the numeric path (which carries R and Ṫ) over one period.
pub fn measure(config: &Config) -> Result<Report, CliError> {
    let (model, circle, design) = (config.model_params(), config.circle(), config.design());
    // The config is validated (design included): what fails here is STEP 1 at t = 0, i.e.
    // controllability, which is what `check` reports (exit 1).
    let source = NumericSource::new(&model, &circle, &design).map_err(CliError::Source)?;
    let times = (0..SAMPLES).map(|k| circle.period * k as f64 / SAMPLES as f64);
    measure_source(&source, &design.alpha, times)
}

/// The checks on a robot config over [0, duration], at [`ROBOT_SAMPLES`] times (both ends
/// included).
pub fn measure_robot(config: &RobotConfig) -> Result<Report, CliError> {
    let source = config.gain_source().map_err(CliError::Source)?;
    let d = config.horizon();
    let times = (0..ROBOT_SAMPLES).map(|k| d * k as f64 / (ROBOT_SAMPLES - 1) as f64);
    measure_source(&source, &config.design().alpha, times)
}

/// STEP 1, identity (26) and the conditioning of R and T of `source` at `times`.
fn measure_source<P: Mechanical<f64>, R: JointReference<f64>>(
    source: &NumericSource<P, R>,
    alpha: &[Vec<f64>],
    times: impl Iterator<Item = f64>,
) -> Result<Report, CliError> {
    let mu = source.structure().mu.clone();
    let mut r = Report {
        mu: mu.clone(),
        residual: Worst::default(),
        cond_r: Worst::default(),
        cond_t: Worst::default(),
        margin: Worst {
            value: f64::INFINITY,
            t: 0.0,
        },
        samples: 0,
    };
    for t in times {
        let idx = controllability_at(source.plant(), source.reference(), t)?;
        if idx.mu != mu {
            return Err(CliError::Check(format!(
                "at t = {t} s STEP 1 gives μ = {:?}, but μ = {mu:?} at t = 0: the structure changes",
                idx.mu
            )));
        }
        if idx.margin < r.margin.value {
            r.margin = Worst {
                value: idx.margin,
                t,
            };
        }
        let g = source.detail(t)?;
        let rt = source.r_at(t)?;
        r.residual.update(g.residual(alpha), t);
        r.cond_r.update(condition_number(&rt), t);
        r.cond_t.update(condition_number(&g.t_mat), t);
        r.samples += 1;
    }
    Ok(r)
}

pub fn run(config: Option<&Path>) -> Result<(), CliError> {
    let (r, over) = match load_any(config)? {
        RunConfig::Arm(c) => (
            measure(&c)?,
            format!("over one period ({} s)", c.trajectory.period),
        ),
        RunConfig::Robot(c) => (
            measure_robot(&c)?,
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
        "cond(R)            {:.3e} (largest, at t = {} s)",
        r.cond_r.value, r.cond_r.t
    );
    println!(
        "cond(T)            {:.3e} (largest, at t = {} s)",
        r.cond_t.value, r.cond_t.t
    );
    // Conditioning first: an ill-conditioned R or T is the cause of a large residual of (26).
    for (name, w) in [("R", r.cond_r), ("T", r.cond_t)] {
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
