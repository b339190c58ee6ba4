//! State and disturbance estimation from measured positions only: a linear extended-state
//! observer (Han; Gao's bandwidth parametrization) per joint, on the linearized error dynamics of
//! a mechanical plant (μ = (2, …, 2), x = (q, q̇), n = 2m) that the gains give at every tick:
//!
//! Δq̈ = A₂₁ Δq + A₂₂ Δq̇ + B₂ (Δu + d),
//!
//! A₂₁, A₂₂ (m × m) the lower blocks of A(t) and B₂ = M̂⁻¹(q*) (m × m) the lower block of B(t)
//! (54)–(55) ([`ModelView`]), Δu = τ − u*(t) the input applied beyond the feed-forward and d the
//! lumped matched disturbance, N·m per joint (friction the design model leaves out, payload
//! gravity, an input disturbance, the linearization's error). The observer carries, per joint i,
//! Δq̂_i, Δq̂̇_i and ŵ_i, the acceleration the model does not explain (w = B₂ d); at each tick, h
//! the time since the previous one, Δu the input applied over it and y = the measured Δq:
//!
//! - predict: Δq̂⁻ = Δq̂ + h Δq̂̇, Δq̂̇⁻ = Δq̂̇ + h (A₂₁ Δq̂ + A₂₂ Δq̂̇ + B₂ Δu + ŵ);
//! - correct with r = y − Δq̂⁻: Δq̂ = Δq̂⁻ + h β₁ r, Δq̂̇ = Δq̂̇⁻ + h β₂ r, ŵ ← ŵ + h β₃ r;
//! - d̂ = B₂⁻¹ ŵ (N·m), by Gaussian elimination with partial pivoting.
//!
//! β = (3ω₀, 3ω₀², ω₀³): in continuous time the estimation error of a channel has its three poles
//! at −ω₀ (ω₀ the bandwidth, rad/s, per joint); the explicit discretization keeps them near
//! z = 1 − hω₀, stable for hω₀ < 1 ([`EstimatorError::Bandwidth`] refuses hω₀ ≥ 0.5 for the
//! design period). The model enters only through A(t), B(t): the same observer serves the arm
//! and any URDF chain, in f32 and f64, allocation-free at every tick.
//!
//! A law given (Δq̂, Δq̂̇) in place of Δx and whose input is reduced by d̂ (τ = u* + Δu − d̂)
//! rejects a constant disturbance without a steady error; its switching gain then covers only the
//! estimation error.

use crate::float::Float;
use crate::pole_placement::{solve_pivoted, Square};
use core::fmt;

/// The lower blocks of A(t) (n × n) and B(t) (n × m), row-major, n = 2m: how Δq̈ depends on Δx
/// and Δu.
#[derive(Clone, Copy, Debug)]
pub struct ModelView<'a, R> {
    m: usize,
    a: &'a [R],
    b: &'a [R],
}

impl<'a, R: Copy> ModelView<'a, R> {
    /// A view of A (n² values) and B (n·m values), n = 2m.
    ///
    /// # Panics
    /// When a slice does not have n² or n·m values.
    pub fn new(m: usize, a: &'a [R], b: &'a [R]) -> Self {
        let n = 2 * m;
        assert_eq!(a.len(), n * n, "A: {} values for n = {n}", a.len());
        assert_eq!(
            b.len(),
            n * m,
            "B: {} values for (n, m) = ({n}, {m})",
            b.len()
        );
        ModelView { m, a, b }
    }

    /// Row m + i of A (n values): Δq̈_i's dependence on Δx.
    pub fn a_row(&self, i: usize) -> &'a [R] {
        let n = 2 * self.m;
        &self.a[(self.m + i) * n..(self.m + i + 1) * n]
    }

    /// Row m + i of B (m values): row i of B₂ = M̂⁻¹.
    pub fn b_row(&self, i: usize) -> &'a [R] {
        &self.b[(self.m + i) * self.m..(self.m + i + 1) * self.m]
    }
}

/// Why an estimator cannot be built.
#[derive(Clone, Debug, PartialEq)]
pub enum EstimatorError {
    /// Joint `joint`'s bandwidth ω₀ (rad/s) is not finite and positive, or ω₀ · `period` ≥ 0.5.
    Bandwidth {
        /// From 0.
        joint: usize,
        /// rad/s.
        bandwidth: f64,
        /// The control period the observer is designed for, s.
        period: f64,
    },
}

impl fmt::Display for EstimatorError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EstimatorError::Bandwidth {
                joint,
                bandwidth,
                period,
            } => write!(
                f,
                "estimator.bandwidth[{joint}]: {bandwidth} rad/s must be finite, > 0 and below \
                 0.5 / control_period = {} rad/s (the explicit observer is stable for ω₀·h < 1)",
                0.5 / period
            ),
        }
    }
}

impl core::error::Error for EstimatorError {}

/// One joint's observer: its gains and states.
#[derive(Clone, Copy, Debug)]
pub struct EsoChannel<R> {
    /// (β₁, β₂, β₃) = (3ω₀, 3ω₀², ω₀³): 1/s, 1/s², 1/s³.
    beta: [R; 3],
    /// Δq̂_i (rad or m), Δq̂̇_i (rad/s or m/s), ŵ_i (rad/s² or m/s²).
    e: R,
    ed: R,
    w: R,
    /// The predicted acceleration of this tick (scratch).
    acc: R,
}

impl<R: Float> EsoChannel<R> {
    /// The channel of bandwidth ω₀ (rad/s), at rest.
    pub fn new(bandwidth: f64) -> Self {
        let w0 = bandwidth;
        EsoChannel {
            beta: [3.0 * w0, 3.0 * w0 * w0, w0 * w0 * w0].map(R::from_f64),
            e: R::ZERO,
            ed: R::ZERO,
            w: R::ZERO,
            acc: R::ZERO,
        }
    }

    const ZERO: Self = EsoChannel {
        beta: [R::ZERO; 3],
        e: R::ZERO,
        ed: R::ZERO,
        w: R::ZERO,
        acc: R::ZERO,
    };

    /// (β₁, β₂, β₃).
    pub fn gains(&self) -> [R; 3] {
        self.beta
    }

    /// The acceleration the model does not explain, ŵ_i.
    pub fn unexplained(&self) -> R {
        self.w
    }
}

/// The extended-state observer of m joints (module docs): channel storage `C` (an array for a
/// const m, a `Vec` with the `alloc` feature) and the m² workspace `W` of the solve for d̂.
#[derive(Clone, Debug)]
pub struct Eso<C, W> {
    channels: C,
    lu: W,
    /// The time of the last update, s (`None` before the first).
    last: Option<f64>,
}

fn check(bandwidth: &[f64], period: f64) -> Result<(), EstimatorError> {
    for (joint, &b) in bandwidth.iter().enumerate() {
        if !(b.is_finite() && b > 0.0 && b * period < 0.5) {
            return Err(EstimatorError::Bandwidth {
                joint,
                bandwidth: b,
                period,
            });
        }
    }
    Ok(())
}

impl<R: Float, const M: usize> Eso<[EsoChannel<R>; M], Square<R, M>> {
    /// The observer of bandwidths ω₀ (rad/s, per joint) for a control period `period` (s).
    pub fn new(bandwidth: &[f64; M], period: f64) -> Result<Self, EstimatorError> {
        check(bandwidth, period)?;
        let mut channels = [EsoChannel::ZERO; M];
        for (c, &b) in channels.iter_mut().zip(bandwidth) {
            *c = EsoChannel::new(b);
        }
        Ok(Eso {
            channels,
            lu: Square::default(),
            last: None,
        })
    }
}

#[cfg(feature = "alloc")]
impl<R: Float> Eso<alloc::vec::Vec<EsoChannel<R>>, alloc::vec::Vec<R>> {
    /// [`Eso::new`] for a number of joints chosen at run time (one bandwidth per joint).
    pub fn from_slice(bandwidth: &[f64], period: f64) -> Result<Self, EstimatorError> {
        check(bandwidth, period)?;
        let m = bandwidth.len();
        Ok(Eso {
            channels: bandwidth.iter().map(|&b| EsoChannel::new(b)).collect(),
            lu: alloc::vec![R::ZERO; m * m],
            last: None,
        })
    }
}

impl<C, W> Eso<C, W> {
    /// The channels (gains and states); m = their number.
    pub fn channel_list<R>(&self) -> &[EsoChannel<R>]
    where
        C: AsRef<[EsoChannel<R>]>,
    {
        self.channels.as_ref()
    }

    /// Starts over: the next [`update`](Self::update) takes its Δq̂ from the measurement, Δq̂̇
    /// from `dqd0` (m values, e.g. the rate error the run starts with) and ŵ = 0.
    pub fn reset<R: Float>(&mut self, dqd0: &[R])
    where
        C: AsMut<[EsoChannel<R>]>,
    {
        for (c, &v) in self.channels.as_mut().iter_mut().zip(dqd0) {
            (c.e, c.ed, c.w) = (R::ZERO, v, R::ZERO);
        }
        self.last = None;
    }

    /// One tick at time t (s): `dq` the measured Δq = q − q*(t) (m values), `du` the input
    /// applied since the previous tick beyond u* (Δu = τ − u*, m values, N·m or N), `model` the
    /// lower blocks of A(t), B(t). Writes Δx̂ = (Δq̂, Δq̂̇) (2m values) and d̂ (m values, N·m or
    /// N). The first tick after a reset takes the measurement as it is. A tick whose time does
    /// not advance (h ≤ 0 or not finite) predicts nothing.
    ///
    /// # Panics
    /// When a slice is not sized for the observer's m.
    pub fn update<R: Float>(
        &mut self,
        t: f64,
        model: &ModelView<'_, R>,
        dq: &[R],
        du: &[R],
        dx_hat: &mut [R],
        d_hat: &mut [R],
    ) where
        C: AsMut<[EsoChannel<R>]>,
        W: AsMut<[R]>,
    {
        let m = self.channels.as_mut().len();
        assert!(
            model.m == m
                && dq.len() == m
                && du.len() == m
                && dx_hat.len() == 2 * m
                && d_hat.len() == m,
            "estimator sized for {m} joints"
        );
        let h = match self.last {
            None => None,
            Some(last) if t - last > 0.0 && (t - last).is_finite() => Some(R::from_f64(t - last)),
            Some(_) => Some(R::ZERO),
        };
        self.last = Some(t);
        let channels = self.channels.as_mut();
        match h {
            None => {
                for (c, &y) in channels.iter_mut().zip(dq) {
                    c.e = y;
                }
            }
            Some(h) => {
                // The model's acceleration at the current estimate, every joint before any moves.
                for (i, x) in dx_hat.iter_mut().enumerate() {
                    let c = &channels[i % m];
                    *x = if i < m { c.e } else { c.ed };
                }
                for (i, c) in channels.iter_mut().enumerate() {
                    let a: R = model
                        .a_row(i)
                        .iter()
                        .zip(&*dx_hat)
                        .map(|(a, x)| *a * *x)
                        .sum();
                    let b: R = model.b_row(i).iter().zip(du).map(|(b, u)| *b * *u).sum();
                    c.acc = a + b + c.w;
                }
                for (c, &y) in channels.iter_mut().zip(dq) {
                    let e = c.e + h * c.ed;
                    let ed = c.ed + h * c.acc;
                    let r = y - e;
                    c.e = e + h * c.beta[0] * r;
                    c.ed = ed + h * c.beta[1] * r;
                    c.w = c.w + h * c.beta[2] * r;
                }
            }
        }
        for (i, c) in channels.iter().enumerate() {
            (dx_hat[i], dx_hat[m + i]) = (c.e, c.ed);
            d_hat[i] = c.w;
        }
        // d̂ = B₂⁻¹ ŵ.
        let lu = self.lu.as_mut();
        for i in 0..m {
            lu[i * m..(i + 1) * m].copy_from_slice(model.b_row(i));
        }
        solve_pivoted(lu, d_hat);
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::string::ToString;

    /// A double integrator per joint, q̈ = u/J + d/J (A₂ = 0, B₂ = diag 1/J), in error coordinates.
    struct Plant {
        j: [f64; 2],
        x: [f64; 4],
    }

    impl Plant {
        fn step(&mut self, h: f64, u: [f64; 2], d: [f64; 2]) {
            // Exact for a constant input over h.
            for i in 0..2 {
                let a = (u[i] + d[i]) / self.j[i];
                self.x[i] += h * self.x[2 + i] + 0.5 * h * h * a;
                self.x[2 + i] += h * a;
            }
        }
    }

    fn model(j: [f64; 2]) -> ([f64; 16], [f64; 8]) {
        let mut b = [0.0; 8];
        (b[4], b[7]) = (1.0 / j[0], 1.0 / j[1]);
        ([0.0; 16], b)
    }

    #[test]
    fn tracks_the_rate_and_a_step_disturbance() {
        let (h, w0) = (1e-3, 60.0);
        let j = [0.5, 0.05];
        let (a, b) = model(j);
        let view = ModelView::new(2, &a, &b);
        let mut eso = Eso::<[EsoChannel<f64>; 2], _>::new(&[w0; 2], h).unwrap();
        let mut p = Plant {
            j,
            x: [0.01, -0.02, 0.0, 0.0],
        };
        eso.reset(&[0.0, 0.0]);
        let (mut xh, mut dh) = ([0.0; 4], [0.0; 2]);
        let d = [0.8, -0.1];
        let mut u = [0.0; 2];
        for k in 0..3000 {
            let t = k as f64 * h;
            eso.update(t, &view, &[p.x[0], p.x[1]], &u, &mut xh, &mut dh);
            // A PD loop on the estimate, the disturbance from t = 0.5 s.
            u = core::array::from_fn(|i| -j[i] * (100.0 * xh[i] + 20.0 * xh[2 + i]));
            let di = if t >= 0.5 { d } else { [0.0; 2] };
            p.step(h, u, di);
        }
        // 2.5 s after the step, d̂ is the step and the rate estimate the rate, to a few
        // ulps of the transient: (s + ω₀)³ decays as e^(−ω₀ t) t², gone by 2.5 s.
        for i in 0..2 {
            assert!((dh[i] - d[i]).abs() < 1e-6 * d[i].abs(), "{dh:?}");
            assert!((xh[2 + i] - p.x[2 + i]).abs() < 1e-9, "{xh:?} {:?}", p.x);
        }
    }

    #[test]
    fn refuses_a_bandwidth_the_period_cannot_carry() {
        let e = Eso::<[EsoChannel<f64>; 2], Square<f64, 2>>::new(&[50.0, 600.0], 1e-3).unwrap_err();
        assert_eq!(
            e,
            EstimatorError::Bandwidth {
                joint: 1,
                bandwidth: 600.0,
                period: 1e-3
            }
        );
        assert!(
            e.to_string()
                .starts_with("estimator.bandwidth[1]: 600 rad/s"),
            "{e}"
        );
        assert!(Eso::<[EsoChannel<f32>; 1], Square<f32, 1>>::new(&[f64::NAN], 1e-3).is_err());
        assert!(Eso::<[EsoChannel<f32>; 1], Square<f32, 1>>::new(&[0.0], 1e-3).is_err());
    }
}
