//! One simulated run: the arm (56)–(57) under τ = u*(t) + Δu (+ D̂(θ̇*)), Δu from the configured
//! law (18), (38) or (49), and the recorded trajectory.
//!
//! At every control tick t_k = k·Tc: gains at t_k, Δx = x − x*(t_k), Δu from the law, the applied
//! torque τ = u* + Δu (+ the model's Coulomb friction D̂(θ̇*) = F̂ sgn θ̇* when
//! `[feedforward] friction`), clipped to `torque_limit` if configured (each clipped tick and joint
//! is counted), one [`Sample`] recorded, then `control_period / step` RK4 steps with τ held and
//! the disturbance d(t) evaluated at every stage. Δu is recorded as the law computed it (before
//! clipping); τ as applied (after).
//!
//! **Divergence.** A run stops with a [`RunError`] naming the time and the quantity when a state,
//! torque or gain is NaN or infinite, or when |θ_i − θ*_i| > `max_angle_error` (default 1 rad) or
//! |θ̇_i| > `max_rate` (default 50 rad/s). No samples are returned then (no partial result).

use crate::config::{Config, ConfigError};
use crate::disturbance;
use crate::gains::{GainError, GainSource, Gains};
use crate::law::{Law, LawError};
use crate::measurement::{quantize, VelocityEstimator};
use crate::record::Sample;
use crate::simulator::{coulomb, Arm};
use tvsmc_core::arm::forward_kinematics;

/// Why a run failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    #[error("invalid config: {0}")]
    Config(#[from] ConfigError),
    #[error("{0}")]
    Law(#[from] LawError),
    #[error("gains failed at t = {t} s: {source}")]
    Gains { t: f64, source: GainError },
    #[error("simulation produced a non-finite {quantity} at t = {t} s")]
    NonFinite { t: f64, quantity: String },
    #[error("simulation diverged at t = {t} s: |{quantity}| = {value} exceeds the bound {bound}")]
    Diverged {
        t: f64,
        quantity: String,
        value: f64,
        bound: f64,
    },
}

impl RunError {
    /// The simulated time of the failure, if it happened during the run.
    pub fn time(&self) -> Option<f64> {
        match self {
            RunError::Gains { t, .. }
            | RunError::NonFinite { t, .. }
            | RunError::Diverged { t, .. } => Some(*t),
            _ => None,
        }
    }
}

/// A finished run.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// One sample per control tick, t = 0 … duration.
    pub samples: Vec<Sample>,
    /// Control ticks at which joint i's torque was clipped to the limit.
    pub saturations: [usize; 2],
    /// The law's name and the gain path's name.
    pub law: &'static str,
    pub gains: &'static str,
}

/// Runs `config` (validated first) with the gains from `gains`; the samples of every tick.
pub fn run(config: &Config, gains: &dyn GainSource) -> Result<Vec<Sample>, RunError> {
    simulate(config, gains).map(|r| r.samples)
}

/// The time of control tick k: k / rate when the control rate is a whole number per second
/// (so the recorded times are the decimal ones), else k·Tc.
pub(crate) fn tick_time(k: usize, tc: f64) -> f64 {
    let rate = (1.0 / tc).round();
    if rate >= 1.0 && ((1.0 / tc) - rate).abs() <= 1e-9 * rate {
        k as f64 / rate
    } else {
        k as f64 * tc
    }
}

/// The friction feed-forward D̂(θ̇*) = F̂ sgn θ̇* of the design model.
pub fn friction_feedforward(config: &Config, thd_ref: [f64; 2]) -> [f64; 2] {
    if config.feedforward.friction {
        coulomb(config.model.friction, thd_ref)
    } else {
        [0.0; 2]
    }
}

/// Clips τ to the configured limit; reports which joints were clipped.
pub fn limit_torque(config: &Config, tau: [f64; 2]) -> ([f64; 2], [bool; 2]) {
    match config.simulation.torque_limit {
        Some(l) => {
            let c = [tau[0].clamp(-l[0], l[0]), tau[1].clamp(-l[1], l[1])];
            (c, [c[0] != tau[0], c[1] != tau[1]])
        }
        None => (tau, [false; 2]),
    }
}

fn check_finite(t: f64, what: &str, v: &[f64]) -> Result<(), RunError> {
    const STATE: [&str; 4] = ["th1", "th2", "thd1", "thd2"];
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(RunError::NonFinite {
            t,
            quantity: if what == "x" && i < 4 {
                STATE[i].to_string()
            } else {
                format!("{what}{}", i + 1)
            },
        }),
        None => Ok(()),
    }
}

/// The first two values of a per-joint slice (the simulator and the samples are 2-joint).
fn pair(v: &[f64]) -> [f64; 2] {
    [v[0], v[1]]
}

/// Runs `config` and reports the samples and the saturation counts.
///
/// # Panics
/// When `gains` is not sized for the arm (n = 4, m = 2): the simulator is the paper's arm.
pub fn simulate(config: &Config, gains: &dyn GainSource) -> Result<Run, RunError> {
    config.validate()?;
    run_loop(config, gains, config.law()?.as_mut(), None)
}

/// [`simulate`] with the law given (the config's `[sliding]` is not read): e.g. the config's
/// law in another precision ([`Config::law_in`]).
///
/// # Panics
/// When `gains` is not sized for the arm (n = 4, m = 2) or `law` not for m = 2.
pub fn simulate_with(
    config: &Config,
    gains: &dyn GainSource,
    law: &mut dyn Law,
) -> Result<Run, RunError> {
    config.validate()?;
    run_loop(config, gains, law, None)
}

/// How a robustness study's controller sees the plant (`crate::study`), for the arm and a
/// robot alike.
#[derive(Clone, Debug, PartialEq)]
pub struct Measurement {
    /// Encoder counts per revolution: the law sees the quantized angles of the revolute joints
    /// and the rates estimated from them ([`VelocityEstimator`]); 0 = exact angles and rates.
    /// A prismatic joint is measured exactly.
    pub encoder_counts: u64,
    /// Time constant of the rate estimate's first-order filter, s (0: none).
    pub velocity_filter: f64,
    /// The torque computed at tick k is applied from tick k + 1 (at tick 0, at once).
    pub delay: bool,
}

/// What a robustness study adds to an arm run: viscous friction in the plant and the
/// [`Measurement`].
#[derive(Clone, Debug, PartialEq)]
pub struct Realism {
    /// Viscous friction b_i θ̇_i of the plant, N·m·s/rad per joint.
    pub viscous: [f64; 2],
    /// How the law sees the state.
    pub measurement: Measurement,
}

/// [`simulate_with`] with the plant and the measurement of `realism`. The divergence bounds
/// and the recorded samples are of the true state.
pub fn simulate_realistic(
    config: &Config,
    gains: &dyn GainSource,
    law: &mut dyn Law,
    realism: &Realism,
) -> Result<Run, RunError> {
    config.validate()?;
    run_loop(config, gains, law, Some(realism))
}

/// The run loop on a validated config, with a study's [`Realism`] or without.
fn run_loop(
    config: &Config,
    gains: &dyn GainSource,
    law: &mut dyn Law,
    realism: Option<&Realism>,
) -> Result<Run, RunError> {
    assert_eq!(gains.dims(), (4, 2), "the simulator is the 2-link arm");
    assert_eq!(law.channels(), 2, "the simulator is the 2-link arm");
    let sim = &config.simulation;
    let arm = Arm::new(config.plant_params(), sim.stick_velocity)
        .with_viscous(realism.map_or([0.0; 2], |r| r.viscous));
    let tc = sim.control_period;
    let substeps = config.substeps();
    let h = tc / substeps as f64;
    let ticks = (sim.duration / tc).round() as usize;
    let circle = config.circle();
    let links = config.plant.l;
    let gain_at = |t: f64, g: &mut Gains| {
        gains
            .gains_into(t, g)
            .map_err(|source| RunError::Gains { t, source })
    };

    // Buffers of the loop, allocated once.
    let mut g = Gains::zeros(4, 2);
    let mut out = law.output();
    gain_at(0.0, &mut g)?;
    let mut x = match sim.initial_state {
        Some(x0) => x0,
        None => std::array::from_fn(|i| g.xs()[i] + sim.initial_offset[i]),
    };
    let mut samples = Vec::with_capacity(ticks + 1);
    let mut saturations = [0usize; 2];
    let measurement = realism.map(|r| &r.measurement);
    let mut encoder = measurement.filter(|m| m.encoder_counts > 0).map(|m| {
        let q = |i: usize| quantize(x[i], m.encoder_counts);
        let est = |i| VelocityEstimator::new(tc, m.velocity_filter, q(i), x[2 + i]);
        (m.encoder_counts, [est(0), est(1)])
    });
    let delay = measurement.is_some_and(|m| m.delay);
    let mut held: Option<[f64; 2]> = None;
    for k in 0..=ticks {
        let t = tick_time(k, tc);
        if k > 0 {
            gain_at(t, &mut g)?;
        }
        let (xs, us) = (g.xs(), g.us());
        check_finite(t, "x*", xs)?;
        check_finite(t, "u*", us)?;
        check_finite(t, "x", &x)?;
        let err: [f64; 4] = std::array::from_fn(|i| x[i] - xs[i]);
        for i in 0..2 {
            if err[i].abs() > sim.max_angle_error {
                return Err(RunError::Diverged {
                    t,
                    quantity: format!("th{} - th{}_ref (rad)", i + 1, i + 1),
                    value: err[i].abs(),
                    bound: sim.max_angle_error,
                });
            }
            if x[2 + i].abs() > sim.max_rate {
                return Err(RunError::Diverged {
                    t,
                    quantity: format!("thd{} (rad/s)", i + 1),
                    value: x[2 + i].abs(),
                    bound: sim.max_rate,
                });
            }
        }
        let dx = match &mut encoder {
            None => err,
            Some((counts, est)) => {
                let q = [quantize(x[0], *counts), quantize(x[1], *counts)];
                let v = [est[0].update(q[0]), est[1].update(q[1])];
                [q[0] - xs[0], q[1] - xs[1], v[0] - xs[2], v[1] - xs[3]]
            }
        };
        law.control(t, &g, &dx, &mut out);
        let (du, sigma) = (pair(&out.du), pair(&out.sigma));
        check_finite(t, "du", &du)?;
        check_finite(t, "sigma", &sigma)?;
        let ff = friction_feedforward(config, [xs[2], xs[3]]);
        let (tau, clipped) = limit_torque(config, [us[0] + du[0] + ff[0], us[1] + du[1] + ff[1]]);
        check_finite(t, "tau", &tau)?;
        let tau = if delay {
            held.replace(tau).unwrap_or(tau)
        } else {
            tau
        };
        for i in 0..2 {
            saturations[i] += usize::from(clipped[i]);
        }
        samples.push(Sample {
            t,
            th: [x[0], x[1]],
            thd: [x[2], x[3]],
            th_ref: [xs[0], xs[1]],
            thd_ref: [xs[2], xs[3]],
            xy: forward_kinematics(links, [x[0], x[1]]),
            xy_ref: circle.point(t),
            tau,
            du,
            sigma,
            dist: disturbance::total(&config.disturbance, t),
        });
        if k == ticks {
            break;
        }
        // (sin, cos) θ2 once per tick; each step hands them on to the next by rotation.
        let mut sc = x[1].sin_cos();
        for j in 0..substeps {
            let ts = t + j as f64 * h;
            (x, sc) = arm.rk4_step_sc(&x, sc, ts, h, |s| {
                let d = disturbance::total(&config.disturbance, s);
                [tau[0] + d[0], tau[1] + d[1]]
            });
            check_finite(ts + h, "x", &x)?;
        }
    }
    Ok(Run {
        samples,
        saturations,
        law: law.name(),
        gains: gains.name(),
    })
}

/// `trajectory.csv`: the header of [`Sample::HEADER`], then one row per sample, every value in
/// Rust's shortest round-trip `{}` formatting. Same samples, same bytes.
pub fn write_csv(samples: &[Sample]) -> String {
    use std::fmt::Write;
    let mut s = Sample::HEADER.join(",");
    s.push('\n');
    for sample in samples {
        for (i, v) in sample.values().iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            write!(s, "{v}").expect("writing to a String");
        }
        s.push('\n');
    }
    s
}
