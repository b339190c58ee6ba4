//! What `tvsmc check` measures: STEP 1 along the reference, the residual of identity (26), the
//! conditioning of M (positive definite at every sample), R and T, each with the time where it is worst, over one period of the arm's
//! circle or the simulated horizon of a robot's trajectory, on the numeric path (which carries R
//! and Ṫ). The CLI prints the [`Report`] and judges it against [`IDENTITY_TOL`] and
//! [`COND_LIMIT`].

use crate::config::{Config, RobotConfig, RunConfig};
use crate::gains::GainError;
use crate::numeric_source::NumericSource;
use tvsmc_core::linalg::condition_number;
use tvsmc_core::numeric::{check_mass_matrix, controllability_at, MethodError};
use tvsmc_core::plant::Mechanical;
use tvsmc_core::reference::JointReference;

/// Why a check could not be measured (the CLI exits 1 on each).
#[derive(Debug, thiserror::Error)]
pub enum CheckError {
    /// The numeric path could not be built (STEP 1 at t = 0, the design).
    #[error(transparent)]
    Source(#[from] GainError),
    /// STEP 1 or the gains failed at a sample.
    #[error(transparent)]
    Method(#[from] MethodError),
    /// Too few samples for the config (`tvsmc check --samples`; the CLI exits 2).
    #[error("--samples: {samples} is too few, at least {least} (a robot's horizon is sampled at both ends)")]
    Samples { samples: usize, least: usize },
    /// STEP 1 gives another μ at a later sample.
    #[error(
        "at t = {t} s STEP 1 gives μ = {mu:?}, but μ = {at0:?} at t = 0: the structure changes"
    )]
    StructureChanges {
        t: f64,
        mu: Vec<usize>,
        at0: Vec<usize>,
    },
}

/// Largest accepted relative residual of (26), Ṫ + T(A − BΛ⁻¹D) − A*T, relative to the largest
/// entry of Ṫ and TA.
pub const IDENTITY_TOL: f64 = 1e-9;
/// Condition number of M, R or T past which controllability counts as lost.
pub const COND_LIMIT: f64 = 1e8;
/// Samples per period of the reference (the arm).
pub const SAMPLES: usize = 1000;
/// Samples over the horizon of a robot config: STEP 1, the gains and R of a 7-joint robot take
/// about 50 ms per sample (Panda, release build: 101 samples in 5.3 s).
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
    /// Condition number of the mass matrix M(q*).
    pub cond_m: Worst,
    pub cond_r: Worst,
    pub cond_t: Worst,
    /// Smallest STEP-1 margin (relative residual of a kept column of U_c).
    pub margin: Worst,
    pub samples: usize,
}

impl Report {
    /// `tvsmc check`'s verdict: the message of the first bound exceeded (conditioning of R, T,
    /// then M, past [`COND_LIMIT`]; then the residual of (26) past [`IDENTITY_TOL`]), or `Ok`.
    pub fn verdict(&self) -> Result<(), String> {
        // Conditioning first: an ill-conditioned R or T is the cause of a large residual of
        // (26); R (whose blocks are M⁻¹) is named before M, which it inherits.
        for (name, w) in [("R", self.cond_r), ("T", self.cond_t), ("M", self.cond_m)] {
            if w.value.is_nan() || w.value > COND_LIMIT {
                let singular = if w.value.is_infinite() {
                    " (numerically singular)"
                } else {
                    ""
                };
                return Err(format!(
                    "cond({name}) = {:.3e}{singular} at t = {} s exceeds {COND_LIMIT:e}: controllability is numerically lost",
                    w.value, w.t
                ));
            }
        }
        if self.residual.value.is_nan() || self.residual.value > IDENTITY_TOL {
            return Err(format!(
                "identity (26) residual {:.3e} at t = {} s exceeds {IDENTITY_TOL:e}",
                self.residual.value, self.residual.t
            ));
        }
        Ok(())
    }
}

/// What `tvsmc check --config C [--samples N]` measures, on a config of either kind: the arm at
/// `samples` (default [`SAMPLES`], ≥ 1) times over one period of its circle, a robot at
/// `samples` (default [`ROBOT_SAMPLES`], ≥ 2) times over its horizon; with the text of what was
/// sampled (`over one period (2 s)`). The arm's trajectory is expected checked over a lap.
pub fn measure_config(
    config: &RunConfig,
    samples: Option<usize>,
) -> Result<(Report, String), CheckError> {
    let least = if matches!(config, RunConfig::Robot(_)) {
        2
    } else {
        1
    };
    if let Some(n) = samples.filter(|n| *n < least) {
        return Err(CheckError::Samples { samples: n, least });
    }
    Ok(match config {
        RunConfig::Arm(c) => (
            measure_at(c, samples.unwrap_or(SAMPLES))?,
            format!("over one period ({} s)", c.trajectory.period),
        ),
        RunConfig::Robot(c) => (
            measure_robot_at(c, samples.unwrap_or(ROBOT_SAMPLES))?,
            format!(
                "over the horizon [0, {} s] (simulation.duration), both ends included",
                c.horizon()
            ),
        ),
    })
}

/// Runs the checks on the numeric path (which carries R and Ṫ) over one period, at
/// [`SAMPLES`] times.
pub fn measure(config: &Config) -> Result<Report, CheckError> {
    measure_at(config, SAMPLES)
}

/// [`measure`] at `samples` times (≥ 1) over the period.
pub fn measure_at(config: &Config, samples: usize) -> Result<Report, CheckError> {
    let (model, circle, design) = (config.model_params(), config.circle(), config.design());
    // The config is validated (design included): what fails here is STEP 1 at t = 0, i.e.
    // controllability, which is what `check` reports (exit 1).
    let source = NumericSource::new(&model, &circle, &design)?;
    let times = (0..samples).map(|k| circle.period * k as f64 / samples as f64);
    measure_source(&source, &design.alpha, times)
}

/// The checks on a robot config over [0, duration], at [`ROBOT_SAMPLES`] times (both ends
/// included).
pub fn measure_robot(config: &RobotConfig) -> Result<Report, CheckError> {
    measure_robot_at(config, ROBOT_SAMPLES)
}

/// [`measure_robot`] at `samples` times (≥ 2, both ends included).
pub fn measure_robot_at(config: &RobotConfig, samples: usize) -> Result<Report, CheckError> {
    let source = config.gain_source()?;
    let d = config.horizon();
    let last = samples.max(2) - 1;
    let times = (0..=last).map(|k| d * k as f64 / last as f64);
    measure_source(&source, &config.design().alpha, times)
}

/// M positive definite, STEP 1, identity (26) and the conditioning of M, R and T of `source` at
/// `times`.
fn measure_source<P: Mechanical<f64>, R: JointReference<f64>>(
    source: &NumericSource<P, R>,
    alpha: &[Vec<f64>],
    times: impl Iterator<Item = f64>,
) -> Result<Report, CheckError> {
    let mu = source.structure().mu.clone();
    let mut r = Report {
        mu: mu.clone(),
        residual: Worst::default(),
        cond_m: Worst::default(),
        cond_r: Worst::default(),
        cond_t: Worst::default(),
        margin: Worst {
            value: f64::INFINITY,
            t: 0.0,
        },
        samples: 0,
    };
    for t in times {
        let m = check_mass_matrix(source.plant(), source.reference(), t)?;
        r.cond_m.update(condition_number(&m), t);
        let idx = controllability_at(source.plant(), source.reference(), t)?;
        if idx.mu != mu {
            return Err(CheckError::StructureChanges {
                t,
                mu: idx.mu,
                at0: mu,
            });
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
