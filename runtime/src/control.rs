//! One control tick, the same for the run loop (`crate::run`) and the controller process
//! (`crate::serve`): what the controller does between a measurement and a torque.
//!
//! 1. With an observer (`[estimator] kind = "eso"`), Δx̂ from the measured Δq alone
//!    ([`ControlTick::observe`]); without one, the caller's Δx as measured;
//! 2. Δu and σ from the law, given the tick's bounds on Δu when `[sliding] saturation_aware`
//!    ([`Actuation::saturation_aware`]: ±torque_limit less u*, the friction feed-forward and −d̂);
//! 3. less the observer's d̂ when it compensates (a tvsmc law; a baseline gets the state only);
//! 4. τ_i = u*_i + Δu_i (+ F̂_i sgn q̇*_i), clipped to ±torque_limit_i (each clipped joint
//!    counted, [`ControlTick::clipped`]), then moved by at most `max_torque_rate_i` times the
//!    time since the last tick when `[limits] max_torque_rate` is set;
//! 5. the observer told the input that was applied (after any delay the caller adds,
//!    [`ControlTick::applied`]).
//!
//! Buffers are allocated once ([`ControlTick::new`]): a tick allocates nothing.

use crate::gains::Gains;
use crate::law::{sgn, Law, LawOutput};
use crate::measurement::{Estimation, Observer};
use crate::run::{check_finite, RunError};
use tvsmc_controller::supervisor::rate_limited;
use tvsmc_controller::{EstimatorError, Float};

/// What is added to a law's Δu and how τ is bounded (per joint).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Actuation {
    /// Coulomb levels F̂ of the friction feed-forward F̂_i sgn q̇*_i; `None`: off.
    pub feedforward: Option<Vec<f64>>,
    /// Symmetric torque (force) limits; `None`: no limit.
    pub torque_limit: Option<Vec<f64>>,
    /// Give the law the tick's bounds on Δu (needs `torque_limit`).
    pub saturation_aware: bool,
    /// |τ_i − τ_i(previous tick)| at most this times the time between them (N·m/s or N/s,
    /// `[limits] max_torque_rate`); `None`: no rate limit.
    pub max_torque_rate: Option<Vec<f64>>,
}

impl Actuation {
    /// The controller crate's [`tvsmc_controller::Actuation`] of M joints in precision R (each
    /// value rounded to R; an entry not given is taken as 0, a limit as infinite).
    pub fn for_tracker<R: Float, const M: usize>(&self) -> tvsmc_controller::Actuation<R, M> {
        let array = |v: &[f64], missing: f64| -> [R; M] {
            core::array::from_fn(|i| R::from_f64(v.get(i).copied().unwrap_or(missing)))
        };
        tvsmc_controller::Actuation {
            feedforward: self.feedforward.as_deref().map(|f| array(f, 0.0)),
            torque_limit: self
                .torque_limit
                .as_deref()
                .map(|l| array(l, f64::INFINITY)),
            saturation_aware: self.saturation_aware,
            max_torque_rate: self
                .max_torque_rate
                .as_deref()
                .map(|r| array(r, f64::INFINITY)),
        }
    }
}

/// The friction feed-forward of joint i, F̂_i sgn q̇*_i (0 without one).
pub fn friction_feedforward(i: usize, qd_ref: &[f64], feedforward: Option<&[f64]>) -> f64 {
    feedforward.map_or(0.0, |f| f[i] * sgn(qd_ref[i]))
}

/// The controller's state between ticks (the observer) and the buffers of one tick, for n
/// joints.
#[derive(Clone, Debug)]
pub struct ControlTick {
    observer: Option<Observer>,
    out: LawOutput,
    /// Δu less d̂, when the law is compensated.
    compensated: Vec<f64>,
    /// Whether `du` is `compensated` (else the law's own Δu).
    uses_compensated: bool,
    /// F̂_i sgn q̇*_i of the tick (0 without the feed-forward), formed once per tick.
    ff: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// τ of the tick (before any delay) and whether each joint's was clipped.
    tau: Vec<f64>,
    clipped: Vec<bool>,
    /// The time of the last tick (for the torque rate limit).
    last_t: Option<f64>,
}

impl ControlTick {
    /// For `law` (n channels) with the estimation of `estimation` ticking every `period` s;
    /// the observer's rate estimate starts at `dqd0` (n values).
    pub fn new(
        law: &dyn Law,
        estimation: &Estimation,
        dqd0: &[f64],
        period: f64,
    ) -> Result<Self, EstimatorError> {
        let n = law.channels();
        Ok(ControlTick {
            observer: Observer::new(estimation, dqd0, period)?,
            out: law.output(),
            compensated: vec![0.0; n],
            uses_compensated: false,
            ff: vec![0.0; n],
            lo: vec![0.0; n],
            hi: vec![0.0; n],
            tau: vec![0.0; n],
            clipped: vec![false; n],
            last_t: None,
        })
    }

    /// Whether an observer forms Δx (then positions alone are enough).
    pub fn observes(&self) -> bool {
        self.observer.is_some()
    }

    /// With an observer, writes Δx̂ into `dx` from the measured Δq_i = `measured(i)`; without
    /// one, does nothing (`dx` is the caller's).
    pub fn observe(&mut self, t: f64, g: &Gains, measured: impl Fn(usize) -> f64, dx: &mut [f64]) {
        if let Some(o) = &mut self.observer {
            o.update(t, g, measured, dx);
        }
    }

    /// Steps 2–4 at t on `dx`: the law's Δu and σ, less d̂, and τ.
    ///
    /// # Errors
    /// [`RunError::NonFinite`] naming Δu, σ or τ (`du2`, `sigma1`, `tau3`).
    pub fn control(
        &mut self,
        t: f64,
        g: &Gains,
        dx: &[f64],
        law: &mut dyn Law,
        act: &Actuation,
    ) -> Result<(), RunError> {
        let n = self.tau.len();
        let (xs, us) = (g.xs(), g.us());
        for (i, f) in self.ff.iter_mut().enumerate() {
            *f = friction_feedforward(i, &xs[n..], act.feedforward.as_deref());
        }
        let d_hat = self
            .observer
            .as_ref()
            .and_then(Observer::compensation)
            .filter(|_| law.compensated());
        match act.torque_limit.as_deref().filter(|_| act.saturation_aware) {
            Some(limit) => {
                for i in 0..n {
                    let rest = us[i] + self.ff[i] - d_hat.map_or(0.0, |d| d[i]);
                    (self.lo[i], self.hi[i]) = (-limit[i] - rest, limit[i] - rest);
                }
                law.control_within(t, g, dx, (&self.lo, &self.hi), &mut self.out);
            }
            None => law.control(t, g, dx, &mut self.out),
        }
        check_finite(t, &self.out.du, "du", "")?;
        check_finite(t, &self.out.sigma, "sigma", "")?;
        self.uses_compensated = d_hat.is_some();
        if let Some(d_hat) = d_hat {
            for ((c, du), d) in self.compensated.iter_mut().zip(&self.out.du).zip(d_hat) {
                *c = du - d;
            }
            check_finite(t, &self.compensated, "du", "")?;
        }
        let du = if self.uses_compensated {
            &self.compensated
        } else {
            &self.out.du
        };
        let rate = act.max_torque_rate.as_deref().zip(self.last_t);
        for i in 0..n {
            let raw = us[i] + du[i] + self.ff[i];
            let mut tau = act
                .torque_limit
                .as_deref()
                .map_or(raw, |l| raw.clamp(-l[i], l[i]));
            let clipped = tau != raw;
            if let Some((r, last)) = rate {
                tau = rate_limited(tau, self.tau[i], r[i], t - last);
            }
            (self.tau[i], self.clipped[i]) = (tau, clipped);
        }
        check_finite(t, &self.tau, "tau", "")?;
        self.last_t = Some(t);
        Ok(())
    }

    /// Starts over (`serve`'s `reset`): the observer's state (its rate estimate from `dqd0`), the
    /// last τ and tick time. The law is the caller's to reset.
    pub fn reset(&mut self, dqd0: &[f64]) {
        if let Some(o) = &mut self.observer {
            o.reset(dqd0);
        }
        self.tau.fill(0.0);
        self.last_t = None;
    }

    /// τ of the last [`ControlTick::control`] (before any delay).
    pub fn tau(&self) -> &[f64] {
        &self.tau
    }

    /// Whether joint i's τ was clipped to its limit.
    pub fn clipped(&self) -> &[bool] {
        &self.clipped
    }

    /// The Δu that went into τ: the law's, less d̂ when compensated.
    pub fn du(&self) -> &[f64] {
        if self.uses_compensated {
            &self.compensated
        } else {
            &self.out.du
        }
    }

    /// σ of the last tick.
    pub fn sigma(&self) -> &[f64] {
        &self.out.sigma
    }

    /// Step 5: the observer told that `tau` (n values, after any delay) is applied over the
    /// coming period, less the feed-forward of the last [`ControlTick::control`] (u* of `g`, its
    /// tick's gains, and F̂ sgn q̇*).
    pub fn applied(&mut self, tau: &[f64], g: &Gains) {
        if let Some(o) = &mut self.observer {
            let (us, ff) = (g.us(), &self.ff);
            o.applied(|i| tau[i] - us[i] - ff[i]);
        }
    }
}
