//! A firmware-style controller for the paper's 2-link arm: the generated single-precision gains
//! (`generated/arm_f32.rs`, included as it is checked in) and the discrete or super-twisting
//! sliding-mode law of [`tvsmc_controller`] on `f32`, in a `#![no_std]`,
//! `#![forbid(unsafe_code)]` crate that needs no allocator and does not panic on any input.
//!
//! One control tick ([`Controller::step`]) evaluates the generated `gains` at t (x*, u*, A, B, T,
//! D, Λ of the reference circle (60)–(61)), forms Δx = x − x*(t), runs the discrete law (42)–(52)
//! (v sampled every Ts and held, −Λ⁻¹DΔx every tick) and returns τ = u* + Δu
//! (+ F̂ sgn θ̇* when [`Params::friction_feedforward`] is set).
//!
//! With an observer in the [`Params`] ([`OBSERVED_ST`]: the super-twisting law of
//! [`Sliding::SuperTwisting`] on the extended-state observer), [`Controller::step_positions`]
//! takes the measured angles alone: the observer estimates Δx̂ and the disturbance d̂ from them,
//! the generated A(t), B(t) and the input it applied at the previous tick, and τ = u* + Δu − d̂
//! (+ F̂ sgn θ̇*), as `tvsmc simulate` and `tvsmc serve` compute it with `[estimator] kind =
//! "eso"`.
//!
//! # Inputs and units
//!
//! SI throughout (docs/conventions.md §1): t in s; the state x = (θ1, θ2, θ̇1, θ̇2) in rad and
//! rad/s, θ1 from the X axis, θ2 relative to link 1; the output τ = (τ1, τ2) in N·m. The
//! constant inputs of the generated code are [`Params`] in the layouts of the head of
//! `generated/arm_f32.rs`: `reference = [cx, cy, radius, period, l1, l2]` (m, m, m, s, m, m),
//! `model = [J1 + m1 r1², J2 + m2 r2², m2 r2 l1, extra M11 term]` (kg·m²),
//! `design = [λ1, λ2, α¹0, α¹1, α²0, α²1]` (1, 1, 1/s², 1/s, 1/s², 1/s). [`PAPER_S2`] holds
//! the paper's values and the parameters of scenario s2 (`configs/s2-pp-dsmc.toml`).
//!
//! # Bad input
//!
//! A firmware must not panic. On a non-finite t or x, or when the gains or the law's result are
//! not finite, [`Controller::step`] returns zero torque and latches a [`Fault`] (read it with
//! [`Controller::fault`]; [`Controller::try_step`] returns it as an error instead). Zero torque
//! leaves the arm to coast against its friction (the paper's arm moves in a horizontal plane:
//! no gravity); a supervisor decides what follows. The next tick with valid input computes
//! torque again. Nothing else can fail: every array has its size by type.
//!
//! # On a target
//!
//! Build with the `panic-handler` feature (a `#[panic_handler]` that loops; none of this crate's
//! code reaches it) for a bare-metal target, construct a [`Controller`] once at start-up, and call
//! [`Controller::step`] from the control interrupt with the time since start (f64: the time is
//! reduced modulo the circle's period in f64 before it is rounded to f32, so the reference keeps
//! f32 resolution for any uptime) and the measured state. The crate's README reports the code size
//! and the worst-case stack of a tick (`tools/embedded_report.py`).
//!
//! # Example
//!
//! ```
//! use tvsmc_embedded_example::{Controller, Fault, PAPER_S2};
//!
//! let mut ctl = Controller::new(PAPER_S2).expect("the paper's design is valid");
//! // On the reference Δx = 0, so v = 0 and Δu = 0: τ = u*(t).
//! let x_ref = ctl.reference_at(0.0).expect("finite");
//! let tau = ctl.step(0.0, x_ref);
//! assert_eq!(ctl.last().du, [0.0, 0.0]);
//! assert_eq!(tau, ctl.last().us);
//! // 1 ms later, 0.01 rad behind on joint 1: the law pushes joint 1 forward.
//! let x_ref = ctl.reference_at(0.001).unwrap();
//! let tau = ctl.step(0.001, [x_ref[0] - 0.01, x_ref[1], x_ref[2], x_ref[3]]);
//! assert!(tau[0] > ctl.last().us[0]);
//! // A sensor glitch: zero torque and a latched fault, no panic.
//! assert_eq!(ctl.step(0.002, [f32::NAN; 4]), [0.0, 0.0]);
//! assert_eq!(ctl.fault(), Some(Fault::State));
//! ```
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

use tvsmc_controller::{
    levant_gains, sgn, AnyLaw, Discretization, Eso, EsoChannel, GainsView, Law, LawParams,
    ModelView, Output, Reaching, Square, TrackerError,
};

/// The paper's arm's generated controller in single precision, `generated/arm_f32.rs` as checked
/// in (the same text `build.rs` writes; `tests/generated_fresh.rs` keeps it current). Private:
/// only `gains` is used, so the rest is not compiled into the firmware.
mod arm_f32 {
    include!("../../../generated/arm_f32.rs");
}

/// The constant inputs: the generated code's (f32, in its layouts) and the discrete law's
/// parameters (f64: the law's constants are designed in f64 and rounded to f32 once).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// `[cx, cy, radius, period, l1, l2]` (m, m, m, s, m, m): the circle (60)–(61) and the link
    /// lengths its inverse kinematics uses.
    pub reference: [f32; 6],
    /// `[J1 + m1 r1², J2 + m2 r2², m2 r2 l1, extra M11 term]` (kg·m²): the design model (57).
    pub model: [f32; 4],
    /// `[λ1, λ2, α¹0, α¹1, α²0, α²1]`: λ_i of (9) and α^i(p) = p² + α^i1 p + α^i0 (12).
    pub design: [f32; 6],
    /// ξ0_i of the discrete surface ξ^i(z) = z + ξ0_i (44), |ξ0_i| < 1.
    pub xi0: [f64; 2],
    /// η_i of the reaching law (46), in (0, 2).
    pub eta: [f64; 2],
    /// Ts, the sampling period of the discrete law (s).
    pub sample_period: f64,
    /// F̂_i (N·m): adds F̂_i sgn θ̇*_i to τ_i (the friction feed-forward of `[feedforward]`);
    /// zero for τ = u* + Δu.
    pub friction_feedforward: [f32; 2],
    /// The sliding law on the pole placement (`[sliding] law`).
    pub sliding: Sliding,
    /// The extended-state observer of [`Controller::step_positions`] (`[estimator] kind =
    /// "eso"`); `None`: the controller takes the whole state ([`Controller::step`]) only.
    pub observer: Option<ObserverParams>,
}

/// Which sliding law runs on the pole placement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sliding {
    /// Discrete sliding mode (42)–(52) with [`Params::eta`] and [`Params::xi0`].
    Discrete,
    /// Super-twisting on the discrete law's surface ([`Params::xi0`]) and sample period, implicit,
    /// integral reaching (no reaching phase: `tvsmc_controller::Reaching`), with Levant's gains k1 = 1.5 √L_i, k2 = 1.1 L_i from `lipschitz` = L_i (N·m/s), and the
    /// cancelled residual filtered by `residual_gain` β ∈ (0, 1] (`tvsmc_controller`'s
    /// `SuperTwisting::with_residual_gain`).
    SuperTwisting {
        /// L_i, N·m/s.
        lipschitz: [f64; 2],
        /// β ∈ (0, 1].
        residual_gain: f64,
    },
}

/// The observer: per joint Δθ̂, Δθ̂̇ and the disturbance d̂ (N·m) from the measured angles, the
/// generated A(t), B(t) and the input applied at the previous tick; d̂ is subtracted from τ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObserverParams {
    /// ω₀ per joint, rad/s (gains 3ω₀, 3ω₀², ω₀³); ω₀ · `control_period` < 0.5.
    pub bandwidth: [f64; 2],
    /// The period the ticks come at, s.
    pub control_period: f64,
}

/// Why a [`Controller`] cannot be built from its [`Params`]: the law (Ts, a degenerate channel,
/// a super-twisting gain) or the observer's bandwidth against its period.
pub type ParamsError = TrackerError;

/// The paper's arm, circle and default design (`tvsmc config`), with scenario s2's discrete law
/// (`configs/s2-pp-dsmc.toml`: ξ0 = −0.9, η = 1, Ts = 10 ms). τ = u* + Δu: the friction
/// feed-forward s2 also applies (F̂ = (2, 0.25) N·m, the model's Coulomb levels) is off; set
/// [`Params::friction_feedforward`] to turn it on.
pub const PAPER_S2: Params = Params {
    reference: [0.3, 0.05, 0.08, 10.0, 0.2, 0.2],
    // J1 = 0.208 + 3.43·0.1², J2 = 0.03 + 1.55·0.1², h = 1.55·0.1·0.2, no rigid-body term.
    model: [0.2423, 0.0455, 0.031, 0.0],
    design: [1.0, 1.0, 100.0, 20.0, 100.0, 20.0],
    xi0: [-0.9, -0.9],
    eta: [1.0, 1.0],
    sample_period: 0.01,
    friction_feedforward: [0.0, 0.0],
    sliding: Sliding::Discrete,
    observer: None,
};

/// [`PAPER_S2`] with what issue 21's study recommends: the super-twisting law (L = 10 N·m/s,
/// β = 0.25) on the observer (ω₀ = 50 rad/s, 5 × the pole placement's poles, at 1 kHz), fed
/// the measured angles alone ([`Controller::step_positions`]).
pub const OBSERVED_ST: Params = Params {
    sliding: Sliding::SuperTwisting {
        lipschitz: [10.0, 10.0],
        residual_gain: 0.25,
    },
    observer: Some(ObserverParams {
        bandwidth: [50.0, 50.0],
        control_period: 1e-3,
    }),
    ..PAPER_S2
};

/// Why a tick gave no torque.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fault {
    /// t is not finite.
    Time,
    /// A component of x is not finite.
    State,
    /// The generated gains at t are not finite (a reference through a singularity, bad
    /// [`Params`]).
    Gains,
    /// τ, Δu or σ is not finite (a state so far off that f32 overflows, a singular Λ). The law's
    /// held v is reset.
    Output,
    /// [`Controller::step_positions`] without an observer in the [`Params`].
    NoObserver,
}

/// What one tick computed (all f32; zeros before the first tick).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Tick {
    /// τ = u* + Δu (+ F̂ sgn θ̇*), N·m.
    pub tau: [f32; 2],
    /// u*(t), N·m.
    pub us: [f32; 2],
    /// Δu = Λ⁻¹(−DΔx + v) (less d̂ with the observer), N·m.
    pub du: [f32; 2],
    /// σ_i of the discrete law (N·m·s for λ = 1).
    pub sigma: [f32; 2],
    /// x*(t) (rad, rad/s).
    pub x_ref: [f32; 4],
}

/// The observer on f32 for the arm's two joints.
type Observer = Eso<[EsoChannel<f32>; 2], Square<f32, 2>>;

/// The arm's controller: the constant inputs, the law with its held v and sample clock (and
/// integrator), the observer, the last tick and the latched fault: under 640 bytes (a test), no
/// heap.
#[derive(Clone, Debug)]
pub struct Controller {
    params: Params,
    law: AnyLaw<f32, 2>,
    observer: Option<Observer>,
    /// Δu applied over the period since the last [`Controller::step_positions`] (τ − u* − F̂ sgn θ̇*).
    applied: [f32; 2],
    last: Tick,
    fault: Option<Fault>,
}

impl Controller {
    /// The controller for `params`; an error when the law cannot be built (Ts not finite and
    /// positive, a channel not controllable at Ts, a super-twisting gain out of range) or the
    /// observer's bandwidth is out of range for its period.
    pub fn new(params: Params) -> Result<Self, ParamsError> {
        let d = params.design.map(f64::from);
        let alpha = [[d[2], d[3]], [d[4], d[5]]];
        let ts = params.sample_period;
        let law = match params.sliding {
            Sliding::Discrete => LawParams::Discrete {
                xi0: params.xi0,
                eta: params.eta,
                sample_period: ts,
            },
            Sliding::SuperTwisting {
                lipschitz,
                residual_gain,
            } => LawParams::SuperTwisting {
                xi0: params.xi0,
                k1: lipschitz.map(|l| levant_gains(l).0),
                k2: lipschitz.map(|l| levant_gains(l).1),
                sample_period: ts,
                residual_gain,
                discretization: Discretization::Implicit,
                reaching: Reaching::Integral,
            },
        };
        let law = AnyLaw::new(&law, &alpha)?;
        let observer = match params.observer {
            Some(o) => {
                let mut eso = Observer::new(&o.bandwidth, o.control_period)?;
                eso.reset(&[0.0f32; 2]);
                Some(eso)
            }
            None => None,
        };
        Ok(Controller {
            params,
            law,
            observer,
            applied: [0.0; 2],
            last: Tick::default(),
            fault: None,
        })
    }

    /// The constant inputs.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// One control tick at time `t` (s) for the measured state `x` (rad, rad/s): τ (N·m).
    /// Zero torque, and the fault latched, when [`Controller::try_step`] fails.
    pub fn step(&mut self, t: f64, x: [f32; 4]) -> [f32; 2] {
        let tick = self.try_step(t, x);
        self.latch(tick)
    }

    /// τ of a tick, or zero torque with the fault latched (the first one stays).
    fn latch(&mut self, tick: Result<Tick, Fault>) -> [f32; 2] {
        match tick {
            Ok(tick) => tick.tau,
            Err(fault) => {
                self.fault.get_or_insert(fault);
                [0.0; 2]
            }
        }
    }

    /// One control tick: the gains at t, Δx = x − x*(t), the law, τ. The error says what was not
    /// finite; then nothing is recorded, and the law's state is kept (reset for
    /// [`Fault::Output`]).
    pub fn try_step(&mut self, t: f64, x: [f32; 4]) -> Result<Tick, Fault> {
        if !t.is_finite() {
            return Err(Fault::Time);
        }
        if !x.iter().all(|v| v.is_finite()) {
            return Err(Fault::State);
        }
        let g = self.checked_gains(t)?;
        let dx: [f32; 4] = core::array::from_fn(|i| x[i] - g.xs[i]);
        self.control(t, &g, &dx, [0.0; 2])
    }

    /// One control tick from the measured angles `q` alone (rad), through the observer of
    /// [`Params::observer`]: Δx̂ and d̂ from Δθ = q − θ*(t) and the input applied since the
    /// previous call, the law on Δx̂, τ = u* + Δu − d̂ (+ F̂ sgn θ̇*). Call it once per
    /// `control_period`. Zero torque, and the fault latched, when it fails
    /// ([`Controller::try_step_positions`]).
    pub fn step_positions(&mut self, t: f64, q: [f32; 2]) -> [f32; 2] {
        let tick = self.try_step_positions(t, q);
        self.latch(tick)
    }

    /// [`Controller::step_positions`] returning what failed: [`Fault::NoObserver`] without an
    /// observer, else as [`Controller::try_step`].
    pub fn try_step_positions(&mut self, t: f64, q: [f32; 2]) -> Result<Tick, Fault> {
        if self.observer.is_none() {
            return Err(Fault::NoObserver);
        }
        if !t.is_finite() {
            return Err(Fault::Time);
        }
        if !q.iter().all(|v| v.is_finite()) {
            return Err(Fault::State);
        }
        let g = self.checked_gains(t)?;
        let dq = [q[0] - g.xs[0], q[1] - g.xs[1]];
        let (mut dx, mut d_hat) = ([0.0f32; 4], [0.0f32; 2]);
        if let Some(eso) = &mut self.observer {
            let model = ModelView::new(2, &g.a, &g.b);
            eso.update(t, &model, &dq, &self.applied, &mut dx, &mut d_hat);
        }
        let tick = self.control(t, &g, &dx, d_hat)?;
        self.applied = tick.du;
        Ok(tick)
    }

    /// The gains at t, or [`Fault::Gains`].
    fn checked_gains(&self, t: f64) -> Result<arm_f32::Gains, Fault> {
        let g = self.gains(t);
        if finite(&[&g.xs, &g.us, &g.a, &g.b, &g.t, &g.d, &g.lambda]) {
            Ok(g)
        } else {
            Err(Fault::Gains)
        }
    }

    /// The law on `dx`, less `d_hat`, and τ; the tick recorded.
    fn control(
        &mut self,
        t: f64,
        g: &arm_f32::Gains,
        dx: &[f32; 4],
        d_hat: [f32; 2],
    ) -> Result<Tick, Fault> {
        let view = GainsView::new(4, 2, &g.t, &g.d, &g.lambda);
        let (mut du, mut v, mut sigma) = ([0.0f32; 2], [0.0f32; 2], [0.0f32; 2]);
        let out = Output {
            du: &mut du,
            v: &mut v,
            sigma: &mut sigma,
        };
        self.law.control(t, &view, dx, out);
        let du = [du[0] - d_hat[0], du[1] - d_hat[1]];
        let ff = self.params.friction_feedforward;
        let tau = [0, 1].map(|i| g.us[i] + du[i] + ff[i] * sgn(g.xs[2 + i]));
        if !finite(&[&tau, &du, &sigma]) {
            self.law.reset();
            return Err(Fault::Output);
        }
        self.last = Tick {
            tau,
            us: g.us,
            du,
            sigma,
            x_ref: g.xs,
        };
        Ok(self.last)
    }

    /// x*(t) = (θ*, θ̇*) (rad, rad/s), `None` when t or the result is not finite.
    pub fn reference_at(&self, t: f64) -> Option<[f32; 4]> {
        if !t.is_finite() {
            return None;
        }
        let xs = self.gains(t).xs;
        finite(&[&xs]).then_some(xs)
    }

    /// The last successful tick.
    pub fn last(&self) -> &Tick {
        &self.last
    }

    /// The first fault since the controller was built or [`Controller::clear_fault`].
    pub fn fault(&self) -> Option<Fault> {
        self.fault
    }

    /// Forgets the latched fault.
    pub fn clear_fault(&mut self) {
        self.fault = None;
    }

    /// Forgets the law's held v, sample clock and integrator (the next tick samples), the
    /// observer's state (its next tick takes the measurement as it is, at rest relative to the
    /// reference), the last tick and the fault.
    pub fn reset(&mut self) {
        self.law.reset();
        if let Some(eso) = &mut self.observer {
            eso.reset(&[0.0f32; 2]);
        }
        self.applied = [0.0; 2];
        self.last = Tick::default();
        self.fault = None;
    }

    /// The generated gains at t (finite), the time reduced modulo the period in f64 first.
    fn gains(&self, t: f64) -> arm_f32::Gains {
        let p = &self.params;
        let period = f64::from(p.reference[3]);
        let phase = t - libm::floor(t / period) * period;
        arm_f32::gains(&[phase as f32], &p.reference, &p.model, &p.design)
    }
}

/// True when every value is finite.
fn finite(parts: &[&[f32]]) -> bool {
    parts.iter().all(|p| p.iter().all(|v| v.is_finite()))
}

/// Loops forever: this crate's code has no reachable panic (every size is fixed by type, every
/// input checked), so this only satisfies the bare-metal link.
#[cfg(feature = "panic-handler")]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo<'_>) -> ! {
    loop {}
}
