//! The control laws of the simulator and the command line: those of `tvsmc-controller` (the
//! crate that runs on the target, one implementation of each law), on f64 with the number of
//! channels m chosen at run time, behind the object-safe [`Law`] trait on the runtime's
//! [`Gains`]:
//!
//! - [`PolePlacement`]: pole placement only, v = 0 (18);
//! - [`ContinuousSmc`]: continuous sliding mode (33)–(41);
//! - [`DiscreteSmc`]: discrete sliding mode (42)–(52) with its zero-order hold and sample clock;
//! - [`SuperTwisting`]: super-twisting sliding mode on the discrete law's sampled surface;
//! - [`SinglePrecision`]: any of them run in f32 on gains rounded to f32 (what a target running
//!   the f32 generated code computes), inside the f64 simulator.
//!
//! A law is given, at each control tick, the time, the [`Gains`] at that time (n = 2m, m) and
//! Δx = x − x*(t) (n values); it writes Δu, its v and σ (m values each) into a [`LawOutput`]
//! the caller allocated once ([`Law::output`]): a tick allocates nothing. Which law a config
//! asks for is decided by the config ([`Config::law`](crate::config::Config::law)), not here.

use crate::gains::Gains;
pub use tvsmc_controller::{
    continuous, discrete, pole_placement, sat, sgn, super_twisting, Discretization, LawError,
    Reaching,
};
use tvsmc_controller::{
    ContinuousChannel, DiscreteChannel, GainsView, Limits, Output, SuperTwistingChannel,
};

/// Continuous sliding mode for m channels chosen at run time (built with `from_slices`).
pub type ContinuousSmc = tvsmc_controller::ContinuousSmc<Vec<ContinuousChannel<f64>>, Vec<f64>>;
/// Discrete sliding mode for m channels chosen at run time (built with `from_slices`).
pub type DiscreteSmc = tvsmc_controller::DiscreteSmc<Vec<DiscreteChannel<f64>>, Vec<f64>>;
/// Super-twisting sliding mode for m channels chosen at run time (built with `from_slices`).
pub type SuperTwisting = tvsmc_controller::SuperTwisting<Vec<SuperTwistingChannel<f64>>, Vec<f64>>;
/// Pole placement only for m channels chosen at run time (built with `with_channels`).
pub type PolePlacement = tvsmc_controller::PolePlacement<Vec<f64>>;

/// The precision a law runs in (the simulator itself is always f64).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Precision {
    /// Double precision (the default; every recorded result).
    #[default]
    F64,
    /// Single precision, as on a target without a double-precision FPU ([`SinglePrecision`]).
    F32,
}

/// What a law computes at one tick, m values each.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LawOutput {
    /// Δu = Λ⁻¹(−D Δx + v), in the units of u (N·m for a revolute joint).
    pub du: Vec<f64>,
    /// The sliding input v (0 for pole placement only).
    pub v: Vec<f64>,
    /// σ_i at this tick (0 for pole placement only).
    pub sigma: Vec<f64>,
}

impl LawOutput {
    /// Zeros for m channels.
    pub fn new(m: usize) -> Self {
        LawOutput {
            du: vec![0.0; m],
            v: vec![0.0; m],
            sigma: vec![0.0; m],
        }
    }

    /// The buffers as the controller crate's [`Output`].
    pub fn as_output(&mut self) -> Output<'_, f64> {
        Output {
            du: &mut self.du,
            v: &mut self.v,
            sigma: &mut self.sigma,
        }
    }
}

/// A control law acting on Δx given the gains at t (object-safe; every law of
/// `tvsmc-controller` on f64 is one).
pub trait Law {
    /// m, the number of input channels the law was built for.
    fn channels(&self) -> usize;
    /// Δu, v and σ at time `t` (s) for `dx` = x − x*(t), written into `out`.
    ///
    /// # Panics
    /// When `g` is not (2m, m), `dx` not 2m long or `out` not sized for m.
    fn control(&mut self, t: f64, g: &Gains, dx: &[f64], out: &mut LawOutput);
    /// [`Law::control`] with bounds `(lo, hi)` on this tick's Δu (m values each: the torque
    /// limits less the rest of the applied torque): a saturation-aware law shortens its reaching
    /// step to stay within them (`tvsmc_controller::Law::control_within`); the others ignore
    /// them.
    fn control_within(
        &mut self,
        t: f64,
        g: &Gains,
        dx: &[f64],
        limits: (&[f64], &[f64]),
        out: &mut LawOutput,
    ) {
        let _ = limits;
        self.control(t, g, dx, out);
    }
    /// Forgets any state (held v, sample clock, integrator).
    fn reset(&mut self);
    /// Short name for reports.
    fn name(&self) -> &'static str;
    /// A zeroed output sized for this law (allocates: call it once, before the loop).
    fn output(&self) -> LawOutput {
        LawOutput::new(self.channels())
    }
    /// Whether the run subtracts an observer's disturbance estimate d̂ from this law's Δu
    /// (`[estimator] compensate`): the tvsmc laws do; a baseline is run as engineers run it, on
    /// the observer's state but without d̂.
    fn compensated(&self) -> bool {
        true
    }
}

impl<L: tvsmc_controller::Law<f64>> Law for L {
    fn channels(&self) -> usize {
        tvsmc_controller::Law::channels(self)
    }
    fn control(&mut self, t: f64, g: &Gains, dx: &[f64], out: &mut LawOutput) {
        tvsmc_controller::Law::control(self, t, &g.view(), dx, out.as_output());
    }
    fn control_within(
        &mut self,
        t: f64,
        g: &Gains,
        dx: &[f64],
        (lo, hi): (&[f64], &[f64]),
        out: &mut LawOutput,
    ) {
        let limits = Limits { lo, hi };
        tvsmc_controller::Law::control_within(self, t, &g.view(), dx, &limits, out.as_output());
    }
    fn reset(&mut self) {
        tvsmc_controller::Law::reset(self);
    }
    fn name(&self) -> &'static str {
        tvsmc_controller::Law::name(self)
    }
}

/// A law of `tvsmc-controller` run in f32 inside the f64 simulator: at each tick T, D, Λ and
/// Δx are rounded to f32 (Δx as the difference of the rounded x and x*, as a target holding
/// x* from the f32 generated code computes it), the law runs in f32, and Δu, v, σ are widened
/// back. Feed it gains from the f32 generated code (already f32 values: their rounding is
/// exact) for the whole controller in single precision. Buffers are allocated once.
#[derive(Clone, Debug)]
pub struct SinglePrecision<L> {
    law: L,
    t: Vec<f32>,
    d: Vec<f32>,
    lambda: Vec<f32>,
    dx: Vec<f32>,
    du: Vec<f32>,
    v: Vec<f32>,
    sigma: Vec<f32>,
    lo: Vec<f32>,
    hi: Vec<f32>,
}

impl<L: tvsmc_controller::Law<f32>> SinglePrecision<L> {
    /// `law` (m channels) for n = 2m states.
    pub fn new(law: L) -> Self {
        let m = law.channels();
        let n = 2 * m;
        SinglePrecision {
            law,
            t: vec![0.0; n * n],
            d: vec![0.0; m * n],
            lambda: vec![0.0; m * m],
            dx: vec![0.0; n],
            du: vec![0.0; m],
            v: vec![0.0; m],
            sigma: vec![0.0; m],
            lo: vec![0.0; m],
            hi: vec![0.0; m],
        }
    }

    /// The f32 law on the rounded gains and Δx, with rounded bounds on Δu when given; Δu, v
    /// and σ widened into `out`.
    fn run(
        &mut self,
        t: f64,
        g: &Gains,
        dx: &[f64],
        limits: Option<(&[f64], &[f64])>,
        out: &mut LawOutput,
    ) {
        let (n, m) = g.dims();
        assert_eq!((n, m), (self.dx.len(), self.du.len()), "gains for this law");
        narrow(&mut self.t, g.t_values());
        narrow(&mut self.d, g.d_values());
        narrow(&mut self.lambda, g.lambda_values());
        for (i, d) in self.dx.iter_mut().enumerate() {
            let xs = g.xs()[i];
            *d = ((dx[i] + xs) as f32) - (xs as f32);
        }
        let view = GainsView::new(n, m, &self.t, &self.d, &self.lambda);
        let o = Output {
            du: &mut self.du,
            v: &mut self.v,
            sigma: &mut self.sigma,
        };
        match limits {
            Some((lo, hi)) => {
                narrow(&mut self.lo, lo);
                narrow(&mut self.hi, hi);
                let limits = Limits {
                    lo: &self.lo,
                    hi: &self.hi,
                };
                self.law.control_within(t, &view, &self.dx, &limits, o);
            }
            None => self.law.control(t, &view, &self.dx, o),
        }
        for (dst, src) in [
            (&mut out.du, &self.du),
            (&mut out.v, &self.v),
            (&mut out.sigma, &self.sigma),
        ] {
            for (d, s) in dst.iter_mut().zip(src.iter()) {
                *d = f64::from(*s);
            }
        }
    }
}

/// Rounds every value of `src` into `dst` (same length).
fn narrow(dst: &mut [f32], src: &[f64]) {
    for (d, s) in dst.iter_mut().zip(src) {
        *d = *s as f32;
    }
}

impl<L: tvsmc_controller::Law<f32>> Law for SinglePrecision<L> {
    fn channels(&self) -> usize {
        self.law.channels()
    }
    fn control(&mut self, t: f64, g: &Gains, dx: &[f64], out: &mut LawOutput) {
        self.run(t, g, dx, None, out);
    }
    fn control_within(
        &mut self,
        t: f64,
        g: &Gains,
        dx: &[f64],
        limits: (&[f64], &[f64]),
        out: &mut LawOutput,
    ) {
        self.run(t, g, dx, Some(limits), out);
    }
    fn reset(&mut self) {
        self.law.reset();
    }
    fn name(&self) -> &'static str {
        self.law.name()
    }
}
