//! One simulated run of any mechanical plant (`crate::plant`: the paper's arm or a URDF robot)
//! under a law: the one run loop, reference → measurement → law → torque limit → delay → plant.
//!
//! x(0) = `initial_state`, or x*(0) + `initial_offset`. At every control tick t_k = k·Tc:
//! 1. the gains at t_k ([`GainSource::gains_into`]): x*(t_k), u*(t_k), …;
//! 2. Δx = x − x*(t_k), or as measured ([`Sensor`]: quantized angles, estimated rates), or as
//!    the observer estimates it from the measured angles (`[estimator]`; steps 2–4 are
//!    [`ControlTick`]'s, shared with `serve`);
//! 3. Δu and σ from the law, less the observer's d̂ when it compensates (a tvsmc law; a
//!    baseline gets the observer's state only);
//! 4. the applied input τ_i = u*_i + Δu_i (+ F̂_i sgn q̇*_i with the friction feed-forward),
//!    clipped to ±`torque_limit`_i if configured (each clipped tick and joint is counted), and
//!    with a [`Delay`] the previous tick's τ applied instead;
//! 5. one row recorded ([`Recording`]): the true state, the reference, the task points (the
//!    plant's at q, the [`Target`]'s), τ as applied, Δu as the law computed it less d̂ (before
//!    clipping), σ and d(t);
//! 6. `control_period / step` RK4 steps of the plant ([`Rk4`]) with τ held and the disturbance
//!    d(t) ([`disturbance_into`]) evaluated at every stage time.
//!
//! **Divergence.** The run stops with a [`RunError`] naming the time and the quantity (`q3`,
//! `qd7`, `tau2`, `q1_ref`, `u1_ref`, …, the arm's `th1`, `thd2`, joints counted from 1) when a
//! state, a reference, Δu, σ or τ is NaN or infinite, or when |q_i − q*_i| > `max_angle_error`
//! or |q̇_i| > `max_rate`; the bounds are of the true state. No rows are returned then (no
//! partial result).

pub mod arm;
pub mod robot;

use crate::config::ConfigError;
use crate::control::{Actuation, ControlTick};
use crate::disturbance::{disturbance_into, JointDisturbance};
use crate::gains::{GainError, GainSource, Gains};
use crate::law::{Law, LawError};
use crate::measurement::{Delay, Estimation, Measurement, Sensor};
use crate::plant::rk4::Rk4;
use crate::plant::{JointKind, Plant};
use crate::recording::{Columns, Recording, Row};
use tvsmc_core::chain::SerialChain;
use tvsmc_core::reference::Circle;

/// Why a run failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    #[error("invalid config: {0}")]
    Config(#[from] ConfigError),
    #[error("{0}")]
    Law(#[from] LawError),
    #[error("{0}")]
    Estimator(#[from] tvsmc_controller::EstimatorError),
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

/// Everything a run needs besides the plant, the gains and the law (every vector has one entry
/// per joint unless it says otherwise).
#[derive(Clone, Debug, PartialEq)]
pub struct RunSpec {
    /// Scenario name (output directory name).
    pub name: String,
    /// Joint names, chain order.
    pub joints: Vec<String>,
    /// What is added to the law's Δu and how τ is bounded: the design model's Coulomb levels as
    /// F̂ sgn q̇* (`[feedforward] friction`), the symmetric torque (force) limits applied and
    /// counted, and whether the law sees them (`[sliding] saturation_aware`).
    pub actuation: Actuation,
    /// Simulated time, s.
    pub duration: f64,
    /// RK4 step, s.
    pub step: f64,
    /// Control period (τ held in between), s; a whole multiple of `step`.
    pub control_period: f64,
    /// x(0), 2n values (overrides `initial_offset`).
    pub initial_state: Option<Vec<f64>>,
    /// x(0) − x*(0), 2n values.
    pub initial_offset: Vec<f64>,
    /// Stop when |q_i − q*_i| exceeds this (rad or m); a fault for `serve` (`[limits]`).
    pub max_angle_error: f64,
    /// Stop when |q̇_i| exceeds this (rad/s or m/s); a fault for `serve` (`[limits]`).
    pub max_rate: f64,
    /// The most control periods between two accepted ticks of `serve` (`[limits] max_gap`).
    pub max_gap: u32,
    /// What a fault answers (`[limits] on_fault`).
    pub on_fault: tvsmc_controller::OnFault,
    pub disturbance: Vec<JointDisturbance>,
    /// How the law's Δx is formed from what is measured (`[estimator]`).
    pub estimator: Estimation,
}

impl RunSpec {
    /// The supervisor's bounds of this run (`[limits]`).
    pub fn bounds(&self) -> tvsmc_controller::Bounds {
        tvsmc_controller::Bounds {
            max_angle_error: self.max_angle_error,
            max_rate: self.max_rate,
            max_gap: self.max_gap,
            control_period: self.control_period,
            on_fault: self.on_fault,
        }
    }

    /// RK4 steps per control period, ≥ 1.
    pub fn substeps(&self) -> usize {
        ((self.control_period / self.step).round() as usize).max(1)
    }
}

/// The desired task-space point of a run, recorded beside the plant's.
#[derive(Clone, Debug)]
pub enum Target {
    /// The arm's reference circle (60)–(61) at t.
    Circle(Circle<f64>),
    /// The design model's tip at q*(t).
    Tip(SerialChain<f64>),
}

impl Target {
    fn point(&self, t: f64, q_ref: &[f64], out: &mut [f64]) {
        match self {
            Target::Circle(c) => out.copy_from_slice(&c.point(t)),
            Target::Tip(chain) => out.copy_from_slice(&chain.tip_position(q_ref)),
        }
    }
}

/// A finished run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunResult {
    /// The run's name ([`RunSpec::name`]).
    pub name: String,
    /// Joint names, chain order.
    pub joints: Vec<String>,
    /// Their kinds (revolute: rad, N·m; prismatic: m, N).
    pub kinds: Vec<JointKind>,
    /// One row per control tick, t = 0 … duration.
    pub record: Recording,
    /// Per joint, the control ticks at which its input was clipped to the limit.
    pub saturations: Vec<usize>,
    /// The law's name and the gain path's name.
    pub law: &'static str,
    pub gains: &'static str,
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

pub use crate::control::friction_feedforward;

/// The run of a config of either kind with its own law (f64) and the gains from `gains`: what
/// `tvsmc simulate --config C` simulates (the arm validated first, [`arm::simulate_with`]; a
/// robot by [`robot::simulate`]), and what the Python package's `simulate` calls.
///
/// # Panics
/// When `gains` is not sized for the config's plant (2n, n).
pub fn simulate_config(
    config: &crate::config::RunConfig,
    gains: &dyn GainSource,
) -> Result<RunResult, RunError> {
    use crate::config::RunConfig;
    match config {
        RunConfig::Arm(c) => arm::simulate_with(c, gains, c.law()?.as_mut()),
        RunConfig::Robot(c) => robot::simulate(&c.run, gains, c.law()?.as_mut()),
    }
}

/// The first non-finite value of `v`, named `prefix{i}{suffix}` with i from 1.
pub(crate) fn check_finite(t: f64, v: &[f64], prefix: &str, suffix: &str) -> Result<(), RunError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(RunError::NonFinite {
            t,
            quantity: format!("{prefix}{}{suffix}", i + 1),
        }),
        None => Ok(()),
    }
}

/// x = (q, q̇): a non-finite entry named by the columns (`q3`, `qd3`, `th1`, `thd2`).
fn check_state(t: f64, x: &[f64], columns: Columns, suffix: &str) -> Result<(), RunError> {
    match x.iter().position(|x| !x.is_finite()) {
        Some(i) => {
            let n = x.len() / 2;
            let name = if i < n {
                columns.position_name(i)
            } else {
                columns.rate_name(i - n)
            };
            Err(RunError::NonFinite {
                t,
                quantity: format!("{name}{suffix}"),
            })
        }
        None => Ok(()),
    }
}

/// Runs `spec` on `plant` with the gains from `gains` and the law `law` (reset first, so a run
/// does not depend on what the law did before), the law seeing the state through
/// `measurement` (`None`: exactly, at once); every tick's row and the saturation counts.
///
/// # Panics
/// When `gains` is not sized (2n, n), `law` not for n channels, or a vector of `spec` not for
/// the plant's n joints (programming errors of the caller: a spec from a config is consistent).
pub fn simulate<P: Plant>(
    spec: &RunSpec,
    plant: &mut P,
    target: &Target,
    gains: &dyn GainSource,
    law: &mut dyn Law,
    measurement: Option<&Measurement>,
) -> Result<RunResult, RunError> {
    let n = plant.dof();
    assert_eq!(gains.dims(), (2 * n, n), "gains for {n} joints");
    assert_eq!(law.channels(), n, "a law of {n} channels");
    assert_eq!(
        spec.initial_offset.len(),
        2 * n,
        "initial_offset: 2n values"
    );
    let columns = plant.columns();
    let kinds: Vec<JointKind> = (0..n).map(|i| plant.kind(i)).collect();
    let units = |i: usize| match kinds[i] {
        JointKind::Revolute => ("rad", "rad/s"),
        JointKind::Prismatic => ("m", "m/s"),
    };
    let tc = spec.control_period;
    let substeps = spec.substeps();
    let h = tc / substeps as f64;
    let ticks = (spec.duration / tc).round() as usize;
    let gain_at = |t: f64, g: &mut Gains| {
        gains
            .gains_into(t, g)
            .map_err(|source| RunError::Gains { t, source })
    };

    // Buffers of the loop, allocated once.
    law.reset();
    let mut g = Gains::zeros(2 * n, n);
    let (mut dx, mut tau, mut dist) = (vec![0.0; 2 * n], vec![0.0; n], vec![0.0; n]);
    let d = columns.point_dim();
    let (mut point, mut point_ref) = (vec![0.0; d], vec![0.0; d]);
    let mut record = Recording::with_capacity(n, columns, ticks + 1);
    let mut saturations = vec![0usize; n];
    let mut rk4 = Rk4::new(n);
    gain_at(0.0, &mut g)?;
    let mut x: Vec<f64> = match &spec.initial_state {
        Some(x0) => x0.clone(),
        None => g
            .xs()
            .iter()
            .zip(&spec.initial_offset)
            .map(|(a, b)| a + b)
            .collect(),
    };
    assert_eq!(x.len(), 2 * n, "initial_state: 2n values");
    let mut sensor = Sensor::new(measurement, &kinds, &x, tc);
    let dqd0: Vec<f64> = (n..2 * n).map(|i| x[i] - g.xs()[i]).collect();
    let mut control = ControlTick::new(law, &spec.estimator, &dqd0, tc)?;
    let mut delay = measurement.is_some_and(|m| m.delay).then(Delay::default);
    for k in 0..=ticks {
        let t = tick_time(k, tc);
        if k > 0 {
            gain_at(t, &mut g)?;
        }
        let (xs, us) = (g.xs(), g.us());
        check_state(t, xs, columns, "_ref")?;
        check_finite(t, us, "u", "_ref")?;
        if k == 0 {
            // later ticks start from the state the last substep already checked
            check_state(t, &x, columns, "")?;
        }
        for i in 0..2 * n {
            dx[i] = x[i] - xs[i];
        }
        for i in 0..n {
            if dx[i].abs() > spec.max_angle_error {
                let (pos, _) = units(i);
                let q = columns.position_name(i);
                return Err(RunError::Diverged {
                    t,
                    quantity: format!("{q} - {q}_ref ({pos})"),
                    value: dx[i].abs(),
                    bound: spec.max_angle_error,
                });
            }
            if x[n + i].abs() > spec.max_rate {
                let (_, rate) = units(i);
                return Err(RunError::Diverged {
                    t,
                    quantity: format!("{} ({rate})", columns.rate_name(i)),
                    value: x[n + i].abs(),
                    bound: spec.max_rate,
                });
            }
        }
        match (control.observes(), &mut sensor) {
            (true, Some(s)) => control.observe(t, &g, |i| s.position(i, x[i]) - xs[i], &mut dx),
            (true, None) => control.observe(t, &g, |i| x[i] - xs[i], &mut dx),
            (false, Some(s)) => s.error(&x, xs, &mut dx),
            (false, None) => {}
        }
        control.control(t, &g, &dx, law, &spec.actuation)?;
        tau.copy_from_slice(control.tau());
        for (s, c) in saturations.iter_mut().zip(control.clipped()) {
            *s += usize::from(*c);
        }
        if let Some(delay) = &mut delay {
            delay.apply(&mut tau);
        }
        control.applied(&tau, &g);
        disturbance_into(&spec.disturbance, t, &mut dist);
        let (q, qd) = x.split_at(n);
        let (q_ref, qd_ref) = xs.split_at(n);
        plant.point(q, &mut point);
        target.point(t, q_ref, &mut point_ref);
        record.push(&Row {
            t,
            q,
            qd,
            q_ref,
            qd_ref,
            point: &point,
            point_ref: &point_ref,
            tau: &tau,
            du: control.du(),
            sigma: control.sigma(),
            dist: &dist,
        });
        if k == ticks {
            break;
        }
        plant.begin_tick(&x);
        for j in 0..substeps {
            let ts = t + j as f64 * h;
            rk4.step(plant, &mut x, ts, h, |s, u| {
                disturbance_into(&spec.disturbance, s, u);
                for (u, tau) in u.iter_mut().zip(&tau) {
                    *u += tau;
                }
            });
            check_state(ts + h, &x, columns, "")?;
        }
    }
    Ok(RunResult {
        name: spec.name.clone(),
        joints: spec.joints.clone(),
        kinds,
        record,
        saturations,
        law: law.name(),
        gains: gains.name(),
    })
}
