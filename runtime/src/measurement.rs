//! The measurement chain: what a controller sees of the plant at each control tick, in one place
//! for every run and every law ([`Measurement`], applied by [`Sensor`], [`Observer`] and
//! [`Delay`] in `crate::run`).
//!
//! - **Sensing** ([`Measurement`], a study's realism): an encoder of finitely many counts per
//!   revolution on each revolute joint ([`quantize`]; a prismatic joint is measured exactly) and
//!   one control tick of delay between measurement and torque. Its defaults and why are the
//!   `[study]` table's ([`crate::config::study`]).
//! - **Estimation** ([`Estimation`], the config's `[estimator]`): the law sees either the measured
//!   angles and, with an encoder, the rate estimated from them by a backward difference
//!   ([`backward_difference`]) and a first-order filter ([`low_pass`]), both in
//!   [`VelocityEstimator`] ([`Estimation::Direct`]); or the state and the lumped disturbance the
//!   extended-state observer of `tvsmc_controller::estimator` estimates from the measured angles,
//!   the gains' A(t), B(t) and the input applied at the previous tick
//!   ([`Estimation::Observer`]), optionally with τ reduced by d̂.

use crate::gains::Gains;
use crate::plant::JointKind;
use std::f64::consts::TAU;
use tvsmc_controller::{Eso, EsoChannel, EstimatorError};

/// How the law's Δx is formed from what is measured (`[estimator]`).
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Estimation {
    /// The measured angles and their filtered backward difference (the exact state without an
    /// encoder): `kind = "none"`.
    #[default]
    Direct,
    /// The extended-state observer on the measured angles (`kind = "eso"`): bandwidth ω₀ per
    /// joint, rad/s; `compensate`: the applied input is reduced by the estimated disturbance d̂.
    Observer {
        bandwidth: Vec<f64>,
        compensate: bool,
    },
}

impl Estimation {
    /// The controller crate's [`tvsmc_controller::ObserverParams`] of M joints ticking every
    /// `period` s; `None` for [`Estimation::Direct`] or when the bandwidths are not M.
    pub fn observer_params<const M: usize>(
        &self,
        period: f64,
    ) -> Option<tvsmc_controller::ObserverParams<M>> {
        match self {
            Estimation::Direct => None,
            Estimation::Observer {
                bandwidth,
                compensate,
            } => Some(tvsmc_controller::ObserverParams {
                bandwidth: bandwidth.as_slice().try_into().ok()?,
                period,
                compensate: *compensate,
            }),
        }
    }
}

/// The observer of a run and its buffers: Δx̂ and d̂ from the measured Δq and the input applied
/// since the previous tick.
#[derive(Clone, Debug)]
pub struct Observer {
    eso: Eso<Vec<EsoChannel<f64>>, Vec<f64>>,
    compensate: bool,
    /// d̂ (N·m or N), the measured Δq, and Δu applied since the previous tick beyond the
    /// feed-forward u* (+ F̂ sgn q̇*) (n each).
    d_hat: Vec<f64>,
    dq: Vec<f64>,
    applied: Vec<f64>,
}

impl Observer {
    /// The observer of `estimation` for n joints ticking every `period` s (`None` for
    /// [`Estimation::Direct`]), its rate estimate starting at `dqd0` (n values).
    pub fn new(
        estimation: &Estimation,
        dqd0: &[f64],
        period: f64,
    ) -> Result<Option<Self>, EstimatorError> {
        let Estimation::Observer {
            bandwidth,
            compensate,
        } = estimation
        else {
            return Ok(None);
        };
        let n = bandwidth.len();
        let mut eso = Eso::from_slice(bandwidth, period)?;
        eso.reset(dqd0);
        Ok(Some(Observer {
            eso,
            compensate: *compensate,
            d_hat: vec![0.0; n],
            dq: vec![0.0; n],
            applied: vec![0.0; n],
        }))
    }

    /// One tick at t: the measured Δq is `measured(i)` for joint i; writes Δx̂ into `dx` (2n).
    pub fn update(&mut self, t: f64, g: &Gains, measured: impl Fn(usize) -> f64, dx: &mut [f64]) {
        for (i, dq) in self.dq.iter_mut().enumerate() {
            *dq = measured(i);
        }
        let model = g.model();
        self.eso
            .update(t, &model, &self.dq, &self.applied, dx, &mut self.d_hat);
    }

    /// Starts over: the next update takes the measurement as it is, the rate estimate from
    /// `dqd0`, ŵ = 0, and nothing applied.
    pub fn reset(&mut self, dqd0: &[f64]) {
        self.eso.reset(dqd0);
        self.applied.fill(0.0);
        self.d_hat.fill(0.0);
    }

    /// The compensation subtracted from the law's Δu: d̂ when `compensate`, else `None`.
    pub fn compensation(&self) -> Option<&[f64]> {
        self.compensate.then_some(&self.d_hat[..])
    }

    /// Records Δu_i = `beyond(i)` as applied over the coming period: τ_i (after the limit and the
    /// delay) less the feed-forward, u*_i and the friction feed-forward F̂_i sgn q̇*_i, so that d̂
    /// estimates what the feed-forward leaves.
    pub fn applied(&mut self, beyond: impl Fn(usize) -> f64) {
        for (i, a) in self.applied.iter_mut().enumerate() {
            *a = beyond(i);
        }
    }
}

/// How a run's controller sees the plant (a robustness study's realism; `None` in a run: the
/// exact state, at once).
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

/// The encoder and the rate estimators of one run: Δx as the law sees it.
#[derive(Clone, Debug)]
pub struct Sensor {
    counts: u64,
    revolute: Vec<bool>,
    rates: Vec<VelocityEstimator>,
}

impl Sensor {
    /// The sensor of `m` for joints of `kinds` at the initial state x0 = (q, q̇) (the estimates
    /// start at q̇(0)), ticking every `period` s; `None` when the law sees the exact state.
    pub fn new(
        m: Option<&Measurement>,
        kinds: &[JointKind],
        x0: &[f64],
        period: f64,
    ) -> Option<Self> {
        let m = m.filter(|m| m.encoder_counts > 0)?;
        let n = kinds.len();
        let revolute: Vec<bool> = kinds.iter().map(|k| *k == JointKind::Revolute).collect();
        let mut s = Sensor {
            counts: m.encoder_counts,
            revolute,
            rates: Vec::with_capacity(n),
        };
        for i in 0..n {
            let q = s.position(i, x0[i]);
            s.rates.push(VelocityEstimator::new(
                period,
                m.velocity_filter,
                q,
                x0[n + i],
            ));
        }
        Some(s)
    }

    /// Joint i's position as measured.
    pub fn position(&self, i: usize, q: f64) -> f64 {
        if self.revolute[i] {
            quantize(q, self.counts)
        } else {
            q
        }
    }

    /// Writes Δx = (q̂ − q*, q̂̇ − q̇*) into `dx` for the true state x and the reference xs (2n
    /// values each); call once per control tick.
    pub fn error(&mut self, x: &[f64], xs: &[f64], dx: &mut [f64]) {
        let n = self.rates.len();
        for i in 0..n {
            let q = self.position(i, x[i]);
            dx[i] = q - xs[i];
            dx[n + i] = self.rates[i].update(q) - xs[n + i];
        }
    }
}

/// One control tick of delay: the torque computed at tick k is applied from tick k + 1 (at tick
/// 0, at once).
#[derive(Clone, Debug, Default)]
pub struct Delay {
    held: Option<Vec<f64>>,
}

impl Delay {
    /// Replaces `tau` (this tick's torque) by the previous tick's (at the first tick, keeps it),
    /// and keeps this tick's for the next.
    pub fn apply(&mut self, tau: &mut Vec<f64>) {
        match &mut self.held {
            None => self.held = Some(tau.clone()),
            Some(prev) => std::mem::swap(prev, tau),
        }
    }
}

/// An angle as an encoder of `counts` counts per revolution reports it: the nearest multiple of
/// 2π/counts (halves rounded away from zero), rad. `counts` = 0 is an ideal encoder (the angle
/// itself). Angles of several turns keep their turns (an absolute multi-turn encoder).
pub fn quantize(angle: f64, counts: u64) -> f64 {
    if counts == 0 {
        return angle;
    }
    let step = TAU / counts as f64;
    (angle / step).round() * step
}

/// The backward-difference velocity (q − q_prev)/h over one control period `period` = h > 0,
/// rad/s, from angles in rad.
pub fn backward_difference(q: f64, q_prev: f64, period: f64) -> f64 {
    (q - q_prev) / period
}

/// One step of the first-order low-pass τ_f v̇ + v = raw, discretized by backward Euler over
/// `period` = h: v_k = v_(k−1) + h/(τ_f + h) (raw − v_(k−1)). `tau` = τ_f = 0 passes `raw`
/// through; the DC gain is 1 for any τ_f. Units of `prev` and `raw` (here rad/s), `period` and
/// `tau` in s.
pub fn low_pass(prev: f64, raw: f64, period: f64, tau: f64) -> f64 {
    prev + period / (tau + period) * (raw - prev)
}

/// The velocity a controller estimates from quantized angles of one joint: the backward
/// difference over the control period ([`backward_difference`]), filtered by [`low_pass`] with
/// time constant `tau` (0: unfiltered). Call [`update`](Self::update) once per control tick.
#[derive(Clone, Debug, PartialEq)]
pub struct VelocityEstimator {
    /// Control period h, s.
    pub period: f64,
    /// Filter time constant τ_f, s.
    pub tau: f64,
    last: f64,
    estimate: f64,
}

impl VelocityEstimator {
    /// An estimator whose previous measured angle is `q0` (rad) and whose estimate starts at
    /// `v0` (rad/s, e.g. the reference velocity the run starts at).
    pub fn new(period: f64, tau: f64, q0: f64, v0: f64) -> Self {
        VelocityEstimator {
            period,
            tau,
            last: q0,
            estimate: v0,
        }
    }

    /// Takes the angle measured at this tick (rad, already quantized) and returns the new
    /// velocity estimate, rad/s.
    pub fn update(&mut self, q: f64) -> f64 {
        let raw = backward_difference(q, self.last, self.period);
        self.last = q;
        self.estimate = low_pass(self.estimate, raw, self.period, self.tau);
        self.estimate
    }

    /// The current estimate, rad/s.
    pub fn estimate(&self) -> f64 {
        self.estimate
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantization_rounds_to_the_nearest_count() {
        let step = TAU / 4096.0;
        assert_eq!(quantize(0.0, 4096), 0.0);
        assert_eq!(quantize(0.4 * step, 4096), 0.0);
        assert_eq!(quantize(0.6 * step, 4096), step);
        assert_eq!(quantize(-0.6 * step, 4096), -step);
        assert_eq!(quantize(10.0 * step + 1e-9, 4096), 10.0 * step);
        assert_eq!(quantize(0.123, 0), 0.123);
        // The error is at most half a count, also past one turn.
        for k in 0..1000 {
            let a = -10.0 + 0.0213 * k as f64;
            assert!((quantize(a, 16384) - a).abs() <= 0.5 * TAU / 16384.0 + 1e-15);
        }
    }

    #[test]
    fn velocity_estimator() {
        assert!((backward_difference(0.3, 0.1, 0.1) - 2.0).abs() < 1e-12);
        assert_eq!(low_pass(1.0, 3.0, 0.001, 0.0), 3.0);
        assert_eq!(low_pass(0.0, 3.0, 0.001, 0.002), 1.0);
        // Unfiltered: the backward difference itself.
        let mut e = VelocityEstimator::new(0.001, 0.0, 0.0, 0.0);
        assert!((e.update(0.002) - 2.0).abs() < 1e-12);
        assert!((e.update(0.002)).abs() < 1e-12);
        // Filtered, a ramp of 1 rad/s: converges to 1 rad/s geometrically (ratio 2/3 per tick).
        let mut e = VelocityEstimator::new(0.001, 0.002, 0.0, 0.0);
        let v: Vec<f64> = (1..=40).map(|k| e.update(0.001 * k as f64)).collect();
        assert!((v[0] - 1.0 / 3.0).abs() < 1e-12);
        assert!((v[1] - 5.0 / 9.0).abs() < 1e-12);
        assert!((v[39] - 1.0).abs() < 1e-6);
        assert_eq!(e.estimate(), v[39]);
        // A quantized ramp slower than one count per tick averages to its true rate.
        let counts = 4096;
        let mut e = VelocityEstimator::new(0.001, 0.002, 0.0, 0.0);
        let n = 20_000;
        let sum: f64 = (1..=n)
            .map(|k| e.update(quantize(0.2 * 0.001 * k as f64, counts)))
            .sum();
        assert!((sum / n as f64 - 0.2).abs() < 0.01, "{}", sum / n as f64);
    }
}
