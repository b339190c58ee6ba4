//! One simulated run of a URDF robot ([`RobotRun`]) under a law: the loop of the arm's
//! [`crate::scenario`], for n joints.
//!
//! x(0) = x*(0) + `initial_offset`. At every control tick t_k = k·Tc: the gains at t_k
//! ([`GainSource::gains_into`]), Δx = x − x*(t_k), Δu from the law, the applied input
//! τ_i = u*_i + Δu_i (+ F̂_i sgn q̇*_i with the friction feed-forward), clipped to ±`torque_limit`_i
//! if configured (each clipped tick and joint is counted), one row recorded
//! ([`super::record`]), then `control_period / step` RK4 steps of the simulated robot
//! ([`super::simulator`]) with τ held and the disturbance d(t) evaluated at every stage time. Δu
//! is recorded as the law computed it (before clipping), τ as applied (after).
//!
//! The disturbance is the sum of the [`JointDisturbance`] components, each zero outside
//! [start, end): a step or pulse is its amplitude, a sine amplitude · sin(2π f (t − start) + φ).
//!
//! **Divergence.** The run stops with a [`RunError`] naming the time and the quantity (`q3`,
//! `qd7`, `tau2`, `q1_ref`, …, joints counted from 1) when a state, a reference, Δu, σ or τ is
//! NaN or infinite, or when |q_i − q*_i| > `max_angle_error` or |q̇_i| > `max_rate`. No rows are
//! returned then (no partial result).

use super::record::{Recording, Row};
use super::simulator::Robot;
use super::{JointDisturbance, RobotRun};
use crate::disturbance::shape;
use crate::gains::{GainSource, Gains};
use crate::law::sgn;
use crate::law::Law;
use crate::measurement::{quantize, VelocityEstimator};
use crate::scenario::{tick_time, Measurement, RunError};
use tvsmc_core::chain::JointKind;

/// A finished robot run.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotResult {
    /// The run's name (`RobotRun::name`).
    pub name: String,
    /// URDF joint names, chain order.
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

/// The input applied to joint i, τ_i = u*_i + Δu_i (+ F̂_i sgn q̇*_i with the friction
/// feed-forward), clipped to ±limit_i when there is a limit; and whether it was clipped. The
/// simulator's run loop and the controller process (`serve`) both apply this.
pub fn applied_input(
    i: usize,
    (us, du): (&[f64], &[f64]),
    qd_ref: &[f64],
    feedforward: Option<&[f64]>,
    limit: Option<&[f64]>,
) -> (f64, bool) {
    let ff = feedforward.map_or(0.0, |f| f[i] * sgn(qd_ref[i]));
    let raw = us[i] + du[i] + ff;
    let tau = limit.map_or(raw, |l| raw.clamp(-l[i], l[i]));
    (tau, tau != raw)
}

/// d(t): the sum of the components at t, written into `out` (n values).
pub fn disturbance_into(components: &[JointDisturbance], t: f64, out: &mut [f64]) {
    out.fill(0.0);
    for c in components.iter().filter(|c| c.start <= t && t < c.end) {
        let s = shape(c.kind, c.frequency, c.phase, t - c.start);
        for (o, a) in out.iter_mut().zip(&c.amplitude) {
            *o += a * s;
        }
    }
}

/// The first non-finite value of `v`, named `prefix{i}{suffix}` (i from 1).
fn check_finite(t: f64, v: &[f64], prefix: &str, suffix: &str) -> Result<(), RunError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(RunError::NonFinite {
            t,
            quantity: format!("{prefix}{}{suffix}", i + 1),
        }),
        None => Ok(()),
    }
}

/// x = (q, q̇): a non-finite entry named `q3` or `qd3`.
fn check_state(t: f64, x: &[f64], suffix: &str) -> Result<(), RunError> {
    let (q, qd) = x.split_at(x.len() / 2);
    check_finite(t, q, "q", suffix)?;
    check_finite(t, qd, "qd", suffix)
}

/// Runs `run` with the gains from `gains` and the law `law` (reset first, so a run does not
/// depend on what the law did before); every tick's row and the saturation counts.
///
/// # Panics
/// When `gains` is not sized (2n, n) or `law` not for n channels, n the plant's joints, or when
/// the design and the plant do not have the same number of joints (programming errors of the
/// caller: a `RobotRun` from the config is consistent).
pub fn simulate(
    run: &RobotRun,
    gains: &dyn GainSource,
    law: &mut dyn Law,
) -> Result<RobotResult, RunError> {
    simulate_measured(run, gains, law, None)
}

/// [`simulate`] with the law seeing the state through a study's [`Measurement`] (encoder,
/// estimated rates, one tick of delay); the divergence bounds and the recording are of the
/// true state.
///
/// # Panics
/// As [`simulate`].
pub fn simulate_measured(
    run: &RobotRun,
    gains: &dyn GainSource,
    law: &mut dyn Law,
    measurement: Option<&Measurement>,
) -> Result<RobotResult, RunError> {
    let n = run.plant.chain.dof();
    assert_eq!(run.design.dof(), n, "design and plant joints");
    assert_eq!(gains.dims(), (2 * n, n), "gains for {n} joints");
    assert_eq!(law.channels(), n, "a law of {n} channels");
    assert_eq!(run.initial_offset.len(), 2 * n, "initial_offset: 2n values");
    let units = |i: usize| match run.plant.chain.links[i].kind {
        JointKind::Revolute => ("rad", "rad/s"),
        JointKind::Prismatic => ("m", "m/s"),
    };
    let mut robot = Robot::new(&run.plant);
    let design = run.design.model::<f64>();
    let tc = run.control_period;
    let substeps = ((tc / run.step).round() as usize).max(1);
    let h = tc / substeps as f64;
    let ticks = (run.duration / tc).round() as usize;
    let gain_at = |t: f64, g: &mut Gains| {
        gains
            .gains_into(t, g)
            .map_err(|source| RunError::Gains { t, source })
    };

    // Buffers of the loop, allocated once.
    law.reset();
    let mut g = Gains::zeros(2 * n, n);
    let mut out = law.output();
    let (mut dx, mut tau, mut dist) = (vec![0.0; 2 * n], vec![0.0; n], vec![0.0; n]);
    let mut record = Recording::with_capacity(n, ticks + 1);
    let mut saturations = vec![0usize; n];
    gain_at(0.0, &mut g)?;
    let mut x: Vec<f64> = g
        .xs()
        .iter()
        .zip(&run.initial_offset)
        .map(|(a, b)| a + b)
        .collect();
    let revolute = |i: usize| run.plant.chain.links[i].kind == JointKind::Revolute;
    let mut encoder = measurement.filter(|m| m.encoder_counts > 0).map(|m| {
        let est: Vec<VelocityEstimator> = (0..n)
            .map(|i| {
                let q = if revolute(i) {
                    quantize(x[i], m.encoder_counts)
                } else {
                    x[i]
                };
                VelocityEstimator::new(tc, m.velocity_filter, q, x[n + i])
            })
            .collect();
        (m.encoder_counts, est)
    });
    let delay = measurement.is_some_and(|m| m.delay);
    let mut held: Option<Vec<f64>> = None;
    for k in 0..=ticks {
        let t = tick_time(k, tc);
        if k > 0 {
            gain_at(t, &mut g)?;
        }
        let (xs, us) = (g.xs(), g.us());
        check_state(t, xs, "_ref")?;
        check_finite(t, us, "u", "_ref")?;
        if k == 0 {
            // later ticks start from the state the last substep already checked
            check_state(t, &x, "")?;
        }
        for i in 0..2 * n {
            dx[i] = x[i] - xs[i];
        }
        for i in 0..n {
            if dx[i].abs() > run.max_angle_error {
                let (pos, _) = units(i);
                return Err(RunError::Diverged {
                    t,
                    quantity: format!("q{} - q{}_ref ({pos})", i + 1, i + 1),
                    value: dx[i].abs(),
                    bound: run.max_angle_error,
                });
            }
            if x[n + i].abs() > run.max_rate {
                let (_, rate) = units(i);
                return Err(RunError::Diverged {
                    t,
                    quantity: format!("qd{} ({rate})", i + 1),
                    value: x[n + i].abs(),
                    bound: run.max_rate,
                });
            }
        }
        if let Some((counts, est)) = &mut encoder {
            for i in 0..n {
                let q = if revolute(i) {
                    quantize(x[i], *counts)
                } else {
                    x[i]
                };
                dx[i] = q - xs[i];
                dx[n + i] = est[i].update(q) - xs[n + i];
            }
        }
        law.control(t, &g, &dx, &mut out);
        check_finite(t, &out.du, "du", "")?;
        check_finite(t, &out.sigma, "sigma", "")?;
        for i in 0..n {
            let clipped;
            (tau[i], clipped) = applied_input(
                i,
                (us, &out.du),
                &xs[n..],
                run.friction_feedforward.as_deref(),
                run.torque_limit.as_deref(),
            );
            saturations[i] += usize::from(clipped);
        }
        check_finite(t, &tau, "tau", "")?;
        if delay {
            // Apply the previous tick's torque (tick 0: its own); keep this one for the next.
            match &mut held {
                None => held = Some(tau.clone()),
                Some(prev) => std::mem::swap(prev, &mut tau),
            }
        }
        disturbance_into(&run.disturbance, t, &mut dist);
        let (q, qd) = x.split_at(n);
        let (q_ref, qd_ref) = xs.split_at(n);
        record.push(&Row {
            t,
            q,
            qd,
            q_ref,
            qd_ref,
            tip: robot.model().tip_position(q),
            tip_ref: design.tip_position(q_ref),
            tau: &tau,
            du: &out.du,
            sigma: &out.sigma,
            dist: &dist,
        });
        if k == ticks {
            break;
        }
        for j in 0..substeps {
            let ts = t + j as f64 * h;
            robot.rk4_step(&mut x, ts, h, |s, u| {
                disturbance_into(&run.disturbance, s, u);
                for (u, tau) in u.iter_mut().zip(&tau) {
                    *u += tau;
                }
            });
            check_state(ts + h, &x, "")?;
        }
    }
    Ok(RobotResult {
        name: run.name.clone(),
        joints: run.joints.clone(),
        kinds: run.plant.chain.links.iter().map(|l| l.kind).collect(),
        record,
        saturations,
        law: law.name(),
        gains: gains.name(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::DisturbanceKind;

    #[test]
    fn disturbance_shapes_sum_per_joint() {
        let c = |kind, start, end| JointDisturbance {
            kind,
            amplitude: vec![2.0, -1.0, 0.5],
            start,
            end,
            frequency: 0.5,
            phase: 0.0,
        };
        let all = [
            c(DisturbanceKind::Step, 1.0, f64::INFINITY),
            c(DisturbanceKind::Pulse, 2.0, 3.0),
            c(DisturbanceKind::Sine, 0.0, f64::INFINITY),
        ];
        let mut d = [0.0; 3];
        disturbance_into(&all[..1], 0.5, &mut d);
        assert_eq!(d, [0.0; 3]);
        disturbance_into(&all[1..2], 3.0, &mut d);
        assert_eq!(d, [0.0; 3], "a pulse ends before `end`");
        disturbance_into(&all, 2.5, &mut d);
        let s = (2.0 * std::f64::consts::PI * 0.5 * 2.5f64).sin();
        for (i, a) in [2.0, -1.0, 0.5].into_iter().enumerate() {
            assert!((d[i] - a * (2.0 + s)).abs() < 1e-12, "{d:?}");
        }
    }
}
