//! [`Tracker`]: a whole trajectory-tracking controller on the target, from a measurement to a
//! torque, for a mechanical plant of M joints (μ = (2, …, 2), x = (q, q̇)) in f32 or f64: the
//! law ([`AnyLaw`], built from [`LawParams`]), the optional extended-state observer
//! ([`ObserverParams`]), the friction feed-forward and the torque limits ([`Actuation`]), the
//! input the observer is told was applied, and a latched [`Fault`]. A generated controller crate
//! and a firmware wrap it around their generated gains; it holds no gains itself.
//!
//! One tick ([`Tracker::try_step`]), given the gains at t ([`At`]: x*, u*, T, D, Λ, A, B), runs
//! the steps of the simulator's and `tvsmc serve`'s control tick (tvsmc-runtime's `control`
//! module), in the same order, so that the same inputs give the same τ:
//!
//! 1. the [`Supervisor`]'s checks: t finite and after the last accepted tick by at most
//!    `max_gap` periods, the measurement finite and plausible (|q − q*|, |q̇|), the gains finite;
//! 2. with an observer, Δx̂ and d̂ from the measured Δq = q − q*(t) alone (the rates, if given,
//!    are not read); without one, Δx = x − x*(t) from the measured q and q̇;
//! 3. the law's Δu, v and σ (27), given bounds on Δu when [`Actuation::saturation_aware`]
//!    (±τ̄_i less u*_i, F̂_i sgn q̇*_i and −d̂_i; [`Law::control_within`]);
//! 4. less d̂ when the observer compensates (τ = u* + Δu − d̂);
//! 5. τ_i = u*_i + Δu_i + F̂_i sgn q̇*_i, clipped to ±τ̄_i ([`Tick::clipped`]);
//! 6. the observer told the input applied over the coming period beyond the feed-forward,
//!    τ − u* − F̂ sgn q̇* (the clipped τ).
//!
//! A tick that fails returns its [`Fault`] ([`Tracker::try_step`]), or [`Tracker::step`] answers
//! as [`Bounds::on_fault`] says (zero torque, or the last good τ for at most `max_gap` ticks);
//! the first fault is latched ([`Tracker::fault`]) until [`Tracker::reset`], and while latched
//! no torque is computed. A failed tick changes no state, except a non-finite output, which
//! resets the law (its held v and integrator). With `max_torque_rate`, τ_i moves by at most
//! that rate times the time since the last accepted tick.

use crate::continuous::{ContinuousChannel, ContinuousSmc};
use crate::discrete::{DiscreteChannel, DiscreteSmc};
use crate::estimator::{Eso, EsoChannel, EstimatorError, ModelView};
use crate::float::Float;
use crate::gains::GainsView;
use crate::law::{sgn, Law, LawError, Limits, Output};
use crate::pole_placement::{PolePlacement, Square};
use crate::super_twisting::{Discretization, Reaching, SuperTwisting, SuperTwistingChannel};
use crate::supervisor::limit_torque_rate;
pub use crate::supervisor::{Bounds, Fault, FaultKind, OnFault, Supervisor};

/// The law of a [`Tracker`] and its parameters, M channels (`[sliding]` of a config).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LawParams<const M: usize> {
    /// Pole placement only, Δu = −Λ⁻¹DΔx (18).
    PolePlacement,
    /// The continuous law (33)–(41): surface p + s0_i, gains q_i, k_i, boundary layer φ_i
    /// (0: sgn).
    Continuous {
        /// s0_i, 1/s.
        s0: [f64; M],
        /// q_i.
        q: [f64; M],
        /// k_i.
        k: [f64; M],
        /// φ_i.
        boundary_layer: [f64; M],
    },
    /// The discrete law (42)–(52): ξ0_i of (44), η_i of (46), sampled every `sample_period` s.
    Discrete {
        /// ξ0_i, |ξ0_i| < 1.
        xi0: [f64; M],
        /// η_i ∈ (0, 2).
        eta: [f64; M],
        /// Ts, s.
        sample_period: f64,
    },
    /// Super-twisting on the discrete law's surface ([`SuperTwisting`]).
    SuperTwisting {
        /// ξ0_i, |ξ0_i| < 1.
        xi0: [f64; M],
        /// k1_i (N·m·s^½ for λ = 1).
        k1: [f64; M],
        /// k2_i (N·m/s).
        k2: [f64; M],
        /// Ts, s.
        sample_period: f64,
        /// β ∈ (0, 1], the filter of the cancelled prediction residual.
        residual_gain: f64,
        /// Implicit (the default of a config) or explicit.
        discretization: Discretization,
        /// Integral (the default of a config) or direct.
        reaching: Reaching,
    },
}

/// The law of a [`Tracker`] with M channels in precision R: one of the crate's four laws.
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)]
pub enum AnyLaw<R, const M: usize> {
    /// [`PolePlacement`].
    PolePlacement(PolePlacement<Square<R, M>>),
    /// [`ContinuousSmc`].
    Continuous(ContinuousSmc<[ContinuousChannel<R>; M], Square<R, M>>),
    /// [`DiscreteSmc`].
    Discrete(DiscreteSmc<[DiscreteChannel<R>; M], Square<R, M>>),
    /// [`SuperTwisting`].
    SuperTwisting(SuperTwisting<[SuperTwistingChannel<R>; M], Square<R, M>>),
}

impl<R: Float, const M: usize> AnyLaw<R, M> {
    /// The law of `params` on the pole placement α^i(p) = p² + α1_i p + α0_i
    /// (`alpha[i] = [α0_i, α1_i]`, 1/s², 1/s).
    ///
    /// # Errors
    /// What the law's constructor refuses (Ts, a gain, a degenerate channel).
    pub fn new(params: &LawParams<M>, alpha: &[[f64; 2]; M]) -> Result<Self, LawError> {
        Ok(match *params {
            LawParams::PolePlacement => AnyLaw::PolePlacement(PolePlacement::new()),
            LawParams::Continuous {
                s0,
                q,
                k,
                boundary_layer,
            } => AnyLaw::Continuous(ContinuousSmc::new(alpha, &s0, &q, &k, &boundary_layer)),
            LawParams::Discrete {
                xi0,
                eta,
                sample_period,
            } => AnyLaw::Discrete(DiscreteSmc::new(alpha, &xi0, &eta, sample_period)?),
            LawParams::SuperTwisting {
                xi0,
                k1,
                k2,
                sample_period,
                residual_gain,
                discretization,
                reaching,
            } => AnyLaw::SuperTwisting(
                SuperTwisting::new(alpha, &xi0, &k1, &k2, sample_period, discretization)?
                    .with_residual_gain(residual_gain)?
                    .with_reaching(reaching),
            ),
        })
    }

    fn law(&mut self) -> &mut dyn Law<R> {
        match self {
            AnyLaw::PolePlacement(l) => l,
            AnyLaw::Continuous(l) => l,
            AnyLaw::Discrete(l) => l,
            AnyLaw::SuperTwisting(l) => l,
        }
    }
}

impl<R: Float, const M: usize> Law<R> for AnyLaw<R, M> {
    fn channels(&self) -> usize {
        M
    }
    fn control(&mut self, t: f64, g: &GainsView<'_, R>, dx: &[R], out: Output<'_, R>) {
        self.law().control(t, g, dx, out);
    }
    fn control_within(
        &mut self,
        t: f64,
        g: &GainsView<'_, R>,
        dx: &[R],
        limits: &Limits<'_, R>,
        out: Output<'_, R>,
    ) {
        self.law().control_within(t, g, dx, limits, out);
    }
    fn reset(&mut self) {
        self.law().reset();
    }
    fn name(&self) -> &'static str {
        match self {
            AnyLaw::PolePlacement(l) => Law::<R>::name(l),
            AnyLaw::Continuous(l) => Law::<R>::name(l),
            AnyLaw::Discrete(l) => Law::<R>::name(l),
            AnyLaw::SuperTwisting(l) => Law::<R>::name(l),
        }
    }
}

/// The extended-state observer of a [`Tracker`] (`[estimator] kind = "eso"`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObserverParams<const M: usize> {
    /// ω₀ per joint, rad/s (gains 3ω₀, 3ω₀², ω₀³); ω₀ · `period` < 0.5.
    pub bandwidth: [f64; M],
    /// The period the ticks come at, s.
    pub period: f64,
    /// Whether d̂ is subtracted from the law's Δu.
    pub compensate: bool,
}

/// What is added to the law's Δu and how τ is bounded, per joint (in the tracker's precision).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Actuation<R, const M: usize> {
    /// Coulomb levels F̂_i of the feed-forward F̂_i sgn q̇*_i (N·m or N); `None`: off.
    pub feedforward: Option<[R; M]>,
    /// Symmetric limits τ̄_i (N·m or N); `None`: no limit.
    pub torque_limit: Option<[R; M]>,
    /// Give the law the tick's bounds on Δu (needs `torque_limit`).
    pub saturation_aware: bool,
    /// |τ_i − τ_i(previous tick)| at most this times the time between them (N·m/s or N/s);
    /// `None`: no rate limit (`[limits] max_torque_rate`).
    pub max_torque_rate: Option<[R; M]>,
}

impl<R, const M: usize> Default for Actuation<R, M> {
    fn default() -> Self {
        Actuation {
            feedforward: None,
            torque_limit: None,
            saturation_aware: false,
            max_torque_rate: None,
        }
    }
}

/// The gains at the tick's time, as the generated code gives them: x* (2M values), u* (M), the
/// law's T, D, Λ and the observer's A, B.
#[derive(Clone, Copy, Debug)]
pub struct At<'a, R> {
    /// x*(t) = (q*, q̇*).
    pub xs: &'a [R],
    /// u*(t).
    pub us: &'a [R],
    /// T(t), D(t), Λ(t).
    pub gains: GainsView<'a, R>,
    /// The lower blocks of A(t), B(t).
    pub model: ModelView<'a, R>,
}

/// Why a [`Tracker`] cannot be built.
#[derive(Clone, Debug, PartialEq)]
pub enum TrackerError {
    /// The law ([`AnyLaw::new`]).
    Law(LawError),
    /// The observer's bandwidth against its period.
    Observer(EstimatorError),
}

impl From<LawError> for TrackerError {
    fn from(e: LawError) -> Self {
        TrackerError::Law(e)
    }
}

impl From<EstimatorError> for TrackerError {
    fn from(e: EstimatorError) -> Self {
        TrackerError::Observer(e)
    }
}

impl core::fmt::Display for TrackerError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            TrackerError::Law(e) => e.fmt(f),
            TrackerError::Observer(e) => e.fmt(f),
        }
    }
}

impl core::error::Error for TrackerError {}

/// What one tick computed, M values each (zeros before the first tick).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tick<R, const M: usize> {
    /// τ after clipping (N·m or N).
    pub tau: [R; M],
    /// The Δu that went into τ: the law's, less d̂ when the observer compensates.
    pub du: [R; M],
    /// The law's sliding input v.
    pub v: [R; M],
    /// σ_i.
    pub sigma: [R; M],
    /// d̂ of the observer (0 without one), N·m or N.
    pub d_hat: [R; M],
    /// Whether τ_i was clipped to its limit.
    pub clipped: [bool; M],
}

impl<R: Float, const M: usize> Default for Tick<R, M> {
    fn default() -> Self {
        Tick {
            tau: [R::ZERO; M],
            du: [R::ZERO; M],
            v: [R::ZERO; M],
            sigma: [R::ZERO; M],
            d_hat: [R::ZERO; M],
            clipped: [false; M],
        }
    }
}

#[derive(Clone, Debug)]
struct Observer<R, const M: usize> {
    eso: Eso<[EsoChannel<R>; M], Square<R, M>>,
    compensate: bool,
    /// Δu applied over the period since the last tick beyond the feed-forward.
    applied: [R; M],
}

/// The controller of M joints: law, observer, actuation, the supervisor with the latched fault
/// and the last good tick (module docs). No heap; its size is fixed by M and R.
#[derive(Clone, Debug)]
pub struct Tracker<R, L, const M: usize> {
    law: L,
    observer: Option<Observer<R, M>>,
    actuation: Actuation<R, M>,
    supervisor: Supervisor,
    last: Tick<R, M>,
}

impl<R: Float, L: Law<R>, const M: usize> Tracker<R, L, M> {
    /// The controller running `law`, with the observer of `observer` (its rate estimate
    /// starting at 0), `actuation`, and the supervisor's default [`Bounds`] (see
    /// [`Tracker::with_bounds`]).
    ///
    /// # Errors
    /// The observer's bandwidth out of range for its period.
    ///
    /// # Panics
    /// When `law` does not have M channels.
    pub fn new(
        law: L,
        observer: Option<ObserverParams<M>>,
        actuation: Actuation<R, M>,
    ) -> Result<Self, EstimatorError> {
        assert_eq!(law.channels(), M, "a law of {M} channels");
        let observer = match observer {
            Some(o) => {
                let mut eso = Eso::new(&o.bandwidth, o.period)?;
                eso.reset(&[R::ZERO; M]);
                Some(Observer {
                    eso,
                    compensate: o.compensate,
                    applied: [R::ZERO; M],
                })
            }
            None => None,
        };
        Ok(Tracker {
            law,
            observer,
            actuation,
            supervisor: Supervisor::new(Bounds::default()),
            last: Tick::default(),
        })
    }

    /// The tracker with the supervisor's `bounds` (`[limits]`).
    pub fn with_bounds(mut self, bounds: Bounds) -> Self {
        self.supervisor = Supervisor::new(bounds);
        self
    }

    /// The supervisor (its bounds, the latched fault).
    pub fn supervisor(&self) -> &Supervisor {
        &self.supervisor
    }

    /// Whether an observer forms Δx (then positions alone are enough).
    pub fn observes(&self) -> bool {
        self.observer.is_some()
    }

    /// The law.
    pub fn law(&self) -> &L {
        &self.law
    }

    /// The actuation.
    pub fn actuation(&self) -> &Actuation<R, M> {
        &self.actuation
    }

    /// One tick at `t` (s) for the measured positions `q` and rates `qd` (rad, rad/s or m,
    /// m/s; `qd` may be `None` with an observer, and is not read then): τ, or, when
    /// [`Tracker::try_step`] fails or a fault is latched, the answer of [`Bounds::on_fault`]:
    /// zero torque (`reject`, `zero`) or the last good τ (`hold`, for at most `max_gap` ticks).
    pub fn step(&mut self, t: f64, at: &At<'_, R>, q: &[R; M], qd: Option<&[R; M]>) -> [R; M] {
        match self.try_step(t, at, q, qd) {
            Ok(tick) => tick.tau,
            Err(_) => match self.supervisor.answer() {
                OnFault::Hold => self.last.tau,
                OnFault::Reject | OnFault::Zero => [R::ZERO; M],
            },
        }
    }

    /// One tick (module docs), returning what it computed or why it could not: a fault found
    /// at this tick (then latched) or the latched one (then nothing is computed). The tick
    /// answered by [`Tracker::step`] is counted there, not here.
    ///
    /// # Panics
    /// When `at` is not sized for M joints.
    pub fn try_step(
        &mut self,
        t: f64,
        at: &At<'_, R>,
        q: &[R; M],
        qd: Option<&[R; M]>,
    ) -> Result<&Tick<R, M>, Fault> {
        assert!(
            at.xs.len() == 2 * M && at.us.len() == M && at.gains.dims() == (2 * M, M),
            "gains sized for {M} joints"
        );
        if let Some(f) = self.supervisor.latched() {
            return Err(*f);
        }
        match self.tick(t, at, q, qd) {
            Ok(()) => {
                self.supervisor.accept(t);
                Ok(&self.last)
            }
            Err(f) => {
                self.supervisor.latch(f);
                Err(f)
            }
        }
    }

    /// The tick of [`Tracker::try_step`] without the latch.
    fn tick(
        &mut self,
        t: f64,
        at: &At<'_, R>,
        q: &[R; M],
        qd: Option<&[R; M]>,
    ) -> Result<(), Fault> {
        let qd = qd.map(|qd| &qd[..]);
        self.supervisor.check_input(t, q, qd)?;
        let g = &at.gains;
        let rows = (0..2 * M).all(|i| finite(g.t_row(i)))
            && (0..M).all(|i| finite(g.d_row(i)))
            && finite(g.lambda_values())
            && finite(at.xs)
            && finite(at.us);
        let model = (0..M).all(|i| finite(at.model.a_row(i)) && finite(at.model.b_row(i)));
        if !(rows && (self.observer.is_none() || model)) {
            return Err(Fault::of(FaultKind::Gains));
        }
        let (xs, us) = (at.xs, at.us);
        self.supervisor.check_measurement(q, qd, &xs[..M])?;
        // Step 2: Δx, measured or estimated.
        let mut dx = [[R::ZERO; M]; 2];
        let mut d_hat = [R::ZERO; M];
        match (&mut self.observer, qd) {
            (Some(o), _) => {
                let dq: [R; M] = core::array::from_fn(|i| q[i] - xs[i]);
                o.eso.update(
                    t,
                    &at.model,
                    &dq,
                    &o.applied,
                    dx.as_flattened_mut(),
                    &mut d_hat,
                );
            }
            (None, Some(qd)) => {
                for i in 0..M {
                    (dx[0][i], dx[1][i]) = (q[i] - xs[i], qd[i] - xs[M + i]);
                }
            }
            (None, None) => return Err(Fault::of(FaultKind::NoRates)),
        }
        let compensation = self
            .observer
            .as_ref()
            .is_some_and(|o| o.compensate)
            .then_some(d_hat);
        // Step 3: the law, within the tick's bounds when saturation-aware.
        let act = &self.actuation;
        let ff: [R; M] =
            core::array::from_fn(|i| act.feedforward.map_or(R::ZERO, |f| f[i] * sgn(xs[M + i])));
        let (mut du, mut v, mut sigma) = ([R::ZERO; M], [R::ZERO; M], [R::ZERO; M]);
        let out = Output {
            du: &mut du,
            v: &mut v,
            sigma: &mut sigma,
        };
        let dx = dx.as_flattened();
        match act.torque_limit.filter(|_| act.saturation_aware) {
            Some(limit) => {
                let rest: [R; M] = core::array::from_fn(|i| {
                    us[i] + ff[i] - compensation.map_or(R::ZERO, |d| d[i])
                });
                let lo: [R; M] = core::array::from_fn(|i| -limit[i] - rest[i]);
                let hi: [R; M] = core::array::from_fn(|i| limit[i] - rest[i]);
                let limits = Limits { lo: &lo, hi: &hi };
                self.law.control_within(t, g, dx, &limits, out);
            }
            None => self.law.control(t, g, dx, out),
        }
        // Step 4: less d̂.
        if let Some(d) = compensation {
            for i in 0..M {
                du[i] = du[i] - d[i];
            }
        }
        // Step 5: τ, clipped.
        let mut tick = Tick {
            du,
            v,
            sigma,
            d_hat,
            ..Tick::default()
        };
        for i in 0..M {
            let raw = us[i] + du[i] + ff[i];
            let tau = act.torque_limit.map_or(raw, |l| raw.clamp(-l[i], l[i]));
            (tick.tau[i], tick.clipped[i]) = (tau, tau != raw);
        }
        if !(finite(&tick.du) && finite(&tick.sigma) && finite(&tick.tau)) {
            self.law.reset();
            return Err(Fault::of(FaultKind::Output));
        }
        // The torque rate limit, from the last accepted tick's τ.
        if let (Some(rate), Some(last)) = (act.max_torque_rate, self.supervisor.last()) {
            let h = R::from_f64(t - last);
            limit_torque_rate(&mut tick.tau, &self.last.tau, &rate, h);
        }
        // Step 6: what the observer is told was applied.
        if let Some(o) = &mut self.observer {
            o.applied = core::array::from_fn(|i| tick.tau[i] - us[i] - ff[i]);
        }
        self.last = tick;
        Ok(())
    }

    /// The last successful tick.
    pub fn last(&self) -> &Tick<R, M> {
        &self.last
    }

    /// The latched fault: the first since the tracker was built or reset.
    pub fn fault(&self) -> Option<Fault> {
        self.supervisor.latched().copied()
    }

    /// Starts over: the law's held v, sample clock and integrator, the observer (its next tick
    /// takes the measurement as it is, its rate estimate from `dqd0`, the rate error to start
    /// from, e.g. zeros), the supervisor (the latched fault, the last accepted time) and the
    /// last tick.
    pub fn reset(&mut self, dqd0: &[R; M]) {
        self.law.reset();
        if let Some(o) = &mut self.observer {
            o.eso.reset(dqd0);
            o.applied = [R::ZERO; M];
        }
        self.supervisor.reset();
        self.last = Tick::default();
    }
}

/// True when every value is finite.
fn finite<R: Float>(v: &[R]) -> bool {
    v.iter().all(|x| x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two decoupled double integrators, J = (0.5, 0.05) kg·m²: T takes x = (q, q̇) to the
    /// channels' (Δq_i, Δq̇_i), Λ = B₂ = diag(1/J) and D = Λ(α0, α1) on each channel (Δu =
    /// −J(α0 Δq + α1 Δq̇) for v = 0), A = 0.
    struct Gains {
        xs: [f64; 4],
        us: [f64; 2],
        t: [f64; 16],
        d: [f64; 8],
        lambda: [f64; 4],
        a: [f64; 16],
        b: [f64; 8],
    }

    const J: [f64; 2] = [0.5, 0.05];
    const ALPHA: [[f64; 2]; 2] = [[100.0, 20.0], [100.0, 20.0]];

    fn gains() -> Gains {
        let mut t = [0.0; 16];
        for (row, col) in [(0, 0), (1, 2), (2, 1), (3, 3)] {
            t[row * 4 + col] = 1.0;
        }
        let mut d = [0.0; 8];
        let mut b = [0.0; 8];
        for i in 0..2 {
            // Λ = J⁻¹ (λ = 1 over B₂ = J⁻¹) and D = Λ(α0, α1) on channel i's (q, q̇).
            (d[i * 4 + i], d[i * 4 + 2 + i]) = (ALPHA[i][0] / J[i], ALPHA[i][1] / J[i]);
            b[(2 + i) * 2 + i] = 1.0 / J[i];
        }
        Gains {
            xs: [0.1, -0.2, 0.3, 0.0],
            us: [1.0, -0.5],
            t,
            d,
            lambda: [1.0 / J[0], 0.0, 0.0, 1.0 / J[1]],
            a: [0.0; 16],
            b,
        }
    }

    impl Gains {
        fn at(&self) -> At<'_, f64> {
            At {
                xs: &self.xs,
                us: &self.us,
                gains: GainsView::new(4, 2, &self.t, &self.d, &self.lambda),
                model: ModelView::new(2, &self.a, &self.b),
            }
        }
    }

    fn tracker(
        law: LawParams<2>,
        observer: Option<ObserverParams<2>>,
        actuation: Actuation<f64, 2>,
    ) -> Tracker<f64, AnyLaw<f64, 2>, 2> {
        Tracker::new(AnyLaw::new(&law, &ALPHA).unwrap(), observer, actuation).unwrap()
    }

    const ST: LawParams<2> = LawParams::SuperTwisting {
        xi0: [-0.9; 2],
        k1: [4.7; 2],
        k2: [11.0; 2],
        sample_period: 0.01,
        residual_gain: 0.25,
        discretization: Discretization::Implicit,
        reaching: Reaching::Integral,
    };

    #[test]
    fn on_the_reference_tau_is_the_feedforward() {
        let g = gains();
        let ff = Actuation {
            feedforward: Some([2.0, 0.25]),
            ..Actuation::default()
        };
        let mut tr = tracker(ST, None, ff);
        let tau = tr.step(0.0, &g.at(), &[0.1, -0.2], Some(&[0.3, 0.0]));
        // F̂ sgn q̇*: joint 2's reference rate is 0, so sgn = 0.
        assert_eq!(tau, [1.0 + 2.0, -0.5]);
        assert_eq!(tr.last().du, [0.0; 2]);
        assert_eq!(tr.fault(), None);
    }

    #[test]
    fn pole_placement_is_minus_lambda_inverse_d_dx() {
        let g = gains();
        let mut tr = tracker(LawParams::PolePlacement, None, Actuation::default());
        let tau = tr.step(0.0, &g.at(), &[0.11, -0.2], Some(&[0.3, 0.02]));
        let du = [-(100.0 * 0.01), -(20.0 * 0.02)];
        for i in 0..2 {
            assert!((tau[i] - g.us[i] - du[i]).abs() < 1e-12, "{tau:?}");
        }
    }

    #[test]
    fn clips_and_bounds_the_law_when_saturation_aware() {
        let g = gains();
        let limit = Actuation {
            torque_limit: Some([1.5, 1.5]),
            saturation_aware: true,
            ..Actuation::default()
        };
        let discrete = LawParams::Discrete {
            xi0: [-0.9; 2],
            eta: [1.0; 2],
            sample_period: 0.01,
        };
        for law in [discrete, ST] {
            let mut tr = tracker(law, None, limit);
            let tau = tr.step(0.0, &g.at(), &[0.2, -0.2], Some(&[0.3, 0.0]));
            assert_eq!(tau[0], -1.5, "{law:?}");
            assert!(tr.last().clipped[0] && !tr.last().clipped[1]);
        }
        let mut plain = tracker(
            discrete,
            None,
            Actuation {
                saturation_aware: false,
                ..limit
            },
        );
        plain.step(0.0, &g.at(), &[0.2, -0.2], Some(&[0.3, 0.0]));
        let mut aware = tracker(discrete, None, limit);
        aware.step(0.0, &g.at(), &[0.2, -0.2], Some(&[0.3, 0.0]));
        // The aware law's v is the reaching step shortened to the bound; the plain one's is not.
        assert!(aware.last().v[0].abs() < plain.last().v[0].abs());
        assert_eq!(aware.last().tau, plain.last().tau);
    }

    #[test]
    fn faults_give_zero_torque_latch_and_change_nothing() {
        let g = gains();
        let x = ([0.12, -0.2], [0.3, 0.0]);
        type Case = (f64, [f64; 2], Option<[f64; 2]>, FaultKind);
        let cases: [Case; 8] = [
            (f64::NAN, x.0, Some(x.1), FaultKind::NotFinite),
            (0.001, [f64::NAN, 0.0], Some(x.1), FaultKind::NotFinite),
            (0.001, x.0, Some([0.0, f64::INFINITY]), FaultKind::NotFinite),
            (0.001, x.0, None, FaultKind::NoRates),
            (-5.0, x.0, Some(x.1), FaultKind::TimeBackwards),
            (0.0, x.0, Some(x.1), FaultKind::TimeRepeated),
            (0.5, x.0, Some(x.1), FaultKind::Gap),
            (0.001, [1e308, -0.2], Some(x.1), FaultKind::AngleError),
        ];
        for on_fault in [OnFault::Reject, OnFault::Zero, OnFault::Hold] {
            let bounds = Bounds {
                on_fault,
                ..Bounds::default()
            };
            for (t, q, qd, kind) in cases {
                let mut tr = tracker(ST, None, Actuation::default()).with_bounds(bounds);
                let ok = *tr.try_step(0.0, &g.at(), &x.0, Some(&x.1)).unwrap();
                let at = (kind, on_fault);
                assert_eq!(
                    tr.try_step(t, &g.at(), &q, qd.as_ref()).unwrap_err().kind,
                    kind
                );
                assert_eq!(tr.last(), &ok, "{at:?}: a failed tick changes nothing");
                // Latched: valid input computes nothing until reset; step answers by on_fault.
                assert_eq!(tr.fault().map(|f| f.kind), Some(kind));
                let e = tr.try_step(0.001, &g.at(), &x.0, Some(&x.1)).unwrap_err();
                assert_eq!(e.kind, kind, "{at:?}");
                let answer = tr.step(0.001, &g.at(), &x.0, Some(&x.1));
                let expected = match on_fault {
                    OnFault::Hold => ok.tau,
                    OnFault::Reject | OnFault::Zero => [0.0; 2],
                };
                assert_eq!(answer, expected, "{at:?}");
                tr.reset(&[0.0; 2]);
                assert_eq!(tr.fault(), None);
                assert_eq!(*tr.try_step(0.0, &g.at(), &x.0, Some(&x.1)).unwrap(), ok);
            }
        }
        let mut tr = tracker(ST, None, Actuation::default());
        let mut bad = gains();
        bad.lambda[3] = f64::NAN;
        let e = tr.try_step(0.0, &bad.at(), &x.0, Some(&x.1)).unwrap_err();
        assert_eq!(e.kind, FaultKind::Gains);
        // A singular Λ: Δu is not finite.
        let mut tr = tracker(ST, None, Actuation::default());
        bad.lambda = [0.0; 4];
        let e = tr.try_step(0.0, &bad.at(), &x.0, Some(&x.1)).unwrap_err();
        assert_eq!(e.kind, FaultKind::Output);
    }

    #[test]
    fn on_fault_zero_and_hold_answer_until_reset() {
        let g = gains();
        let x = ([0.12, -0.2], [0.3, 0.0]);
        for on_fault in [OnFault::Reject, OnFault::Zero, OnFault::Hold] {
            let bounds = Bounds {
                on_fault,
                ..Bounds::default()
            };
            let mut tr = tracker(ST, None, Actuation::default()).with_bounds(bounds);
            let good = tr.step(0.0, &g.at(), &x.0, Some(&x.1));
            assert_ne!(good, [0.0; 2]);
            let answers: [[f64; 2]; 7] = core::array::from_fn(|k| {
                let q = if k == 0 { [f64::NAN, 0.0] } else { x.0 };
                tr.step(0.001 * (k + 1) as f64, &g.at(), &q, Some(&x.1))
            });
            for (k, a) in answers.iter().enumerate() {
                let expected = match on_fault {
                    OnFault::Hold if k < 5 => good,
                    _ => [0.0; 2],
                };
                assert_eq!(*a, expected, "{on_fault:?}, tick {k} after the fault");
            }
        }
    }

    #[test]
    fn the_torque_rate_limit_bounds_each_step() {
        let g = gains();
        let rate = Actuation {
            max_torque_rate: Some([100.0, 100.0]),
            ..Actuation::default()
        };
        let mut tr = tracker(LawParams::PolePlacement, None, rate);
        let first = tr.step(0.0, &g.at(), &[0.1, -0.2], Some(&[0.3, 0.0]));
        // A 0.05 rad step of joint 1 asks for 5 N·m more; 1 ms at 100 N·m/s allows 0.1.
        let next = tr.step(0.001, &g.at(), &[0.05, -0.2], Some(&[0.3, 0.0]));
        assert!(
            (next[0] - (first[0] + 0.1)).abs() < 1e-12,
            "{first:?} → {next:?}"
        );
        assert_eq!(next[1], first[1]);
    }

    #[test]
    fn the_observer_rejects_a_constant_disturbance() {
        // The double integrators of `gains` on the reference xs = (0.1, −0.2, 0, 0), u* = 0, with
        // a constant input disturbance: positions only, compensated, the error goes to 0.
        let mut g = gains();
        (g.xs, g.us) = ([0.1, -0.2, 0.0, 0.0], [0.0; 2]);
        let h = 1e-3;
        let observer = ObserverParams {
            bandwidth: [50.0; 2],
            period: h,
            compensate: true,
        };
        let mut tr = tracker(ST, Some(observer), Actuation::default());
        assert!(tr.observes());
        let d = [0.8, -0.1];
        let mut x = [0.12, -0.21, 0.0, 0.0];
        for k in 0..4000 {
            let tau = tr.step(k as f64 * h, &g.at(), &[x[0], x[1]], None);
            for i in 0..2 {
                let a = (tau[i] + d[i]) / J[i];
                x[i] += h * x[2 + i] + 0.5 * h * h * a;
                x[2 + i] += h * a;
            }
        }
        assert_eq!(tr.fault(), None);
        for i in 0..2 {
            assert!(
                (tr.last().d_hat[i] - d[i]).abs() < 1e-3 * d[i].abs(),
                "{:?}",
                tr.last()
            );
            assert!((x[i] - g.xs[i]).abs() < 1e-5, "{x:?}");
        }
    }
}
