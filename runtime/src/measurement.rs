//! The measurement model: what a controller sees of the plant at each control tick, in one place
//! for every run ([`Measurement`], applied by [`Sensor`] and [`Delay`] in `crate::run`). An
//! encoder of finitely many counts per revolution on each revolute joint ([`quantize`]; a
//! prismatic joint is measured exactly), the rate estimated from the quantized angles by a
//! backward difference ([`backward_difference`]) and a first-order filter ([`low_pass`]), both in
//! [`VelocityEstimator`], and one control tick of delay between measurement and torque. Its
//! defaults and why are the `[study]` table's ([`crate::config::study`]).

use crate::plant::JointKind;
use std::f64::consts::TAU;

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
    fn position(&self, i: usize, q: f64) -> f64 {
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
