//! [`Supervisor`]: the measurement and output checks a controller runs around the law at every
//! tick, and what it answers on a fault: the same for `tvsmc serve`, the simulator's
//! [`crate::Tracker`], generated crates and firmware.
//!
//! Before the law ([`Supervisor::check_input`], [`Supervisor::check_measurement`]):
//! - **finite**: t, every position and every rate given ([`FaultKind::NotFinite`]);
//! - **time**: t strictly after the last accepted tick ([`FaultKind::TimeBackwards`],
//!   [`FaultKind::TimeRepeated`]), and at most `max_gap` control periods after it
//!   ([`FaultKind::Gap`]: ticks were lost or the clock stalled);
//! - **plausibility**: |q_i − q*_i(t)| ≤ `max_angle_error` ([`FaultKind::AngleError`]) and
//!   |q̇_i| ≤ `max_rate` for the rates given ([`FaultKind::Rate`]).
//!
//! After it: τ finite ([`FaultKind::Output`]); the caller clips τ to the torque limits, and
//! [`limit_torque_rate`] bounds |τ_i − τ_i(previous)| by `max_torque_rate_i` · h when a rate limit
//! is set.
//!
//! A fault **latches** ([`Supervisor::latch`]) until [`Supervisor::reset`]; while latched no
//! torque is computed, and the answer is that of [`OnFault`]: none (`Reject`, the default), zero
//! torque (`Zero`), or the last good torque for at most `max_gap` ticks, then zero (`Hold`).
//! A tick that faults changes no state of the law or the observer.

use crate::float::Float;
use core::fmt;

/// What a controller answers on a fault (`[limits] on_fault`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum OnFault {
    /// No torque: the caller reports the fault (an error line, an error status).
    #[default]
    Reject,
    /// τ = 0 with the fault flagged.
    Zero,
    /// The last good τ for at most `max_gap` ticks after the fault, then τ = 0, flagged.
    Hold,
}

impl OnFault {
    /// `reject`, `zero`, `hold`.
    pub fn name(self) -> &'static str {
        match self {
            OnFault::Reject => "reject",
            OnFault::Zero => "zero",
            OnFault::Hold => "hold",
        }
    }
}

/// The bounds a [`Supervisor`] checks (`[limits]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// |q_i − q*_i(t)| at most this (rad or m).
    pub max_angle_error: f64,
    /// |q̇_i| at most this (rad/s or m/s).
    pub max_rate: f64,
    /// At most this many control periods between accepted ticks (≥ 1).
    pub max_gap: u32,
    /// The control period the ticks come at, s.
    pub control_period: f64,
    /// What to answer on a fault.
    pub on_fault: OnFault,
}

impl Default for Bounds {
    /// 1 rad, 50 rad/s, 5 periods of 1 ms, reject.
    fn default() -> Self {
        Bounds {
            max_angle_error: 1.0,
            max_rate: 50.0,
            max_gap: 5,
            control_period: 1e-3,
            on_fault: OnFault::Reject,
        }
    }
}

/// Which check failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaultKind {
    /// t, a position or a rate is NaN or infinite.
    NotFinite,
    /// t before the last accepted tick's.
    TimeBackwards,
    /// t equal to the last accepted tick's.
    TimeRepeated,
    /// More than `max_gap` control periods since the last accepted tick.
    Gap,
    /// |q_i − q*_i| above `max_angle_error`.
    AngleError,
    /// |q̇_i| above `max_rate`.
    Rate,
    /// The gains at t are not finite (a reference through a singularity, bad parameters).
    Gains,
    /// Δu, σ or τ is not finite (a singular Λ, an overflow); the law's state is reset.
    Output,
    /// No rates given and no observer configured to estimate them.
    NoRates,
}

impl FaultKind {
    /// The name a status column and an error line use: `not_finite`, `time_backwards`,
    /// `time_repeated`, `gap`, `angle_error`, `rate`, `gains`, `output`, `no_rates`.
    pub fn name(self) -> &'static str {
        match self {
            FaultKind::NotFinite => "not_finite",
            FaultKind::TimeBackwards => "time_backwards",
            FaultKind::TimeRepeated => "time_repeated",
            FaultKind::Gap => "gap",
            FaultKind::AngleError => "angle_error",
            FaultKind::Rate => "rate",
            FaultKind::Gains => "gains",
            FaultKind::Output => "output",
            FaultKind::NoRates => "no_rates",
        }
    }
}

/// What the input names (for [`Fault`]'s message).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// t.
    Time,
    /// q_i (the joint, from 0).
    Position(usize),
    /// q̇_i.
    Rate(usize),
    /// The whole tick (gains, output, rates missing).
    Tick,
}

/// A fault: the check, what it looked at, the value and the bound it broke (`value` and `bound`
/// in the quantity's units: s, rad or m, rad/s or m/s; NaN where none applies).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fault {
    /// The check.
    pub kind: FaultKind,
    /// What it looked at.
    pub quantity: Quantity,
    /// The offending value (t, q_i − q*_i, q̇_i, the time since the last tick).
    pub value: f64,
    /// The bound (the last accepted t, `max_angle_error`, `max_rate`, `max_gap` periods in s).
    pub bound: f64,
}

impl Fault {
    /// A fault of `kind` about the whole tick, with no value.
    pub fn of(kind: FaultKind) -> Self {
        Fault {
            kind,
            quantity: Quantity::Tick,
            value: f64::NAN,
            bound: f64::NAN,
        }
    }
}

/// A value for a message: plain, or in exponent form when very large or very small.
struct Num(f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.0.abs();
        if a != 0.0 && a.is_finite() && !(1e-4..1e6).contains(&a) {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (value, bound) = (Num(self.value), Num(self.bound));
        let what = |f: &mut fmt::Formatter<'_>| match self.quantity {
            Quantity::Time => write!(f, "t"),
            Quantity::Position(i) => write!(f, "q_{}", i + 1),
            Quantity::Rate(i) => write!(f, "qd_{}", i + 1),
            Quantity::Tick => Ok(()),
        };
        write!(f, "{}: ", self.kind.name())?;
        match self.kind {
            FaultKind::NotFinite => {
                what(f)?;
                write!(f, " = {value} is not finite")
            }
            FaultKind::TimeBackwards => write!(
                f,
                "t = {value} s is before the last accepted tick's t = {bound} s"
            ),
            FaultKind::TimeRepeated => {
                write!(f, "t = {value} s repeats the last accepted tick's")
            }
            FaultKind::Gap => write!(
                f,
                "{value} s since the last accepted tick, more than max_gap = {bound} s"
            ),
            FaultKind::AngleError => {
                write!(f, "|")?;
                what(f)?;
                write!(
                    f,
                    " − q*| = {} exceeds max_angle_error = {bound}",
                    Num(self.value.abs())
                )
            }
            FaultKind::Rate => {
                write!(f, "|")?;
                what(f)?;
                write!(
                    f,
                    "| = {} exceeds max_rate = {bound}",
                    Num(self.value.abs())
                )
            }
            FaultKind::Gains => write!(f, "the gains at t are not finite"),
            FaultKind::Output => write!(f, "Δu, σ or τ is not finite"),
            FaultKind::NoRates => write!(f, "no rates given and no observer configured"),
        }
    }
}

/// The checks' state between ticks: the last accepted time, the latched fault and how many
/// ticks have been answered since it (for [`OnFault::Hold`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Supervisor {
    bounds: Bounds,
    last: Option<f64>,
    latched: Option<Fault>,
    since_fault: u32,
}

impl Supervisor {
    /// A supervisor of `bounds`, with no tick accepted yet.
    pub fn new(bounds: Bounds) -> Self {
        Supervisor {
            bounds,
            last: None,
            latched: None,
            since_fault: 0,
        }
    }

    /// The bounds.
    pub fn bounds(&self) -> &Bounds {
        &self.bounds
    }

    /// The latched fault, if any.
    pub fn latched(&self) -> Option<&Fault> {
        self.latched.as_ref()
    }

    /// Latches `fault` (the first one stays).
    pub fn latch(&mut self, fault: Fault) {
        if self.latched.is_none() {
            self.latched = Some(fault);
            self.since_fault = 0;
        }
    }

    /// What to answer on a tick with a latched fault, counting the tick: [`Bounds::on_fault`],
    /// except that `Hold` turns into `Zero` after `max_gap` ticks.
    pub fn answer(&mut self) -> OnFault {
        self.since_fault = self.since_fault.saturating_add(1);
        match self.bounds.on_fault {
            OnFault::Hold if self.since_fault > self.bounds.max_gap => OnFault::Zero,
            on_fault => on_fault,
        }
    }

    /// Forgets the latched fault and the last accepted time: the next tick starts afresh.
    pub fn reset(&mut self) {
        (self.last, self.latched, self.since_fault) = (None, None, 0);
    }

    /// The checks on t and on the finiteness of `q` and `qd` (the rates given, if any).
    pub fn check_input<R: Float>(&self, t: f64, q: &[R], qd: Option<&[R]>) -> Result<(), Fault> {
        let not_finite = |quantity, value: f64| Fault {
            kind: FaultKind::NotFinite,
            quantity,
            value,
            bound: f64::NAN,
        };
        if !t.is_finite() {
            return Err(not_finite(Quantity::Time, t));
        }
        if let Some(i) = q.iter().position(|v| !v.is_finite()) {
            return Err(not_finite(Quantity::Position(i), q[i].to_f64()));
        }
        if let Some(qd) = qd {
            if let Some(i) = qd.iter().position(|v| !v.is_finite()) {
                return Err(not_finite(Quantity::Rate(i), qd[i].to_f64()));
            }
        }
        if let Some(last) = self.last {
            let time = |kind, bound| Fault {
                kind,
                quantity: Quantity::Time,
                value: t,
                bound,
            };
            if t < last {
                return Err(time(FaultKind::TimeBackwards, last));
            }
            if t == last {
                return Err(time(FaultKind::TimeRepeated, last));
            }
            let gap = f64::from(self.bounds.max_gap) * self.bounds.control_period;
            // A little slack over max_gap periods: ticks of a clock with jitter stay in.
            if t - last > gap * (1.0 + 1e-9) {
                return Err(Fault {
                    kind: FaultKind::Gap,
                    quantity: Quantity::Time,
                    value: t - last,
                    bound: gap,
                });
            }
        }
        Ok(())
    }

    /// The plausibility checks against the reference x* = (q*, q̇*) of the tick: |q_i − q*_i| and,
    /// for the rates given, |q̇_i|.
    pub fn check_measurement<R: Float>(
        &self,
        q: &[R],
        qd: Option<&[R]>,
        q_ref: &[R],
    ) -> Result<(), Fault> {
        let b = &self.bounds;
        for (i, (&q, &r)) in q.iter().zip(q_ref).enumerate() {
            let e = (q - r).to_f64();
            if e.abs() > b.max_angle_error {
                return Err(Fault {
                    kind: FaultKind::AngleError,
                    quantity: Quantity::Position(i),
                    value: e,
                    bound: b.max_angle_error,
                });
            }
        }
        for (i, &v) in qd.unwrap_or(&[]).iter().enumerate() {
            let v = v.to_f64();
            if v.abs() > b.max_rate {
                return Err(Fault {
                    kind: FaultKind::Rate,
                    quantity: Quantity::Rate(i),
                    value: v,
                    bound: b.max_rate,
                });
            }
        }
        Ok(())
    }

    /// Records t as the last accepted tick's.
    pub fn accept(&mut self, t: f64) {
        self.last = Some(t);
    }

    /// The last accepted tick's t.
    pub fn last(&self) -> Option<f64> {
        self.last
    }
}

/// Bounds the change of each τ_i since `previous` to `max_rate_i` · h (N·m/s · s): the torque
/// rate limit of `[limits] max_torque_rate`. Returns whether any joint was limited.
pub fn limit_torque_rate<R: Float>(tau: &mut [R], previous: &[R], max_rate: &[R], h: R) -> bool {
    let mut limited = false;
    for ((t, &p), &r) in tau.iter_mut().zip(previous).zip(max_rate) {
        let bounded = rate_limited(*t, p, r, h);
        limited |= bounded != *t;
        *t = bounded;
    }
    limited
}

/// One joint of [`limit_torque_rate`]: `tau` within `max_rate` · h of `previous`.
pub fn rate_limited<R: Float>(tau: R, previous: R, max_rate: R, h: R) -> R {
    let step = max_rate * h;
    tau.clamp(previous - step, previous + step)
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::string::ToString;

    fn sup(on_fault: OnFault) -> Supervisor {
        Supervisor::new(Bounds {
            on_fault,
            ..Bounds::default()
        })
    }

    #[test]
    fn time_must_increase_without_gaps() {
        let mut s = sup(OnFault::Reject);
        let q = [0.0f64; 2];
        assert_eq!(s.check_input(0.0, &q, None), Ok(()));
        s.accept(0.0);
        assert_eq!(s.check_input(0.001, &q, None), Ok(()));
        let kind = |t: f64| s.check_input(t, &q, None).unwrap_err().kind;
        assert_eq!(kind(-5.0), FaultKind::TimeBackwards);
        assert_eq!(kind(0.0), FaultKind::TimeRepeated);
        // Five periods is the most; six is a gap.
        assert_eq!(s.check_input(0.005, &q, None), Ok(()));
        assert_eq!(kind(0.006), FaultKind::Gap);
        let e = s.check_input(0.006, &q, None).unwrap_err();
        assert_eq!(
            e.to_string(),
            "gap: 0.006 s since the last accepted tick, more than max_gap = 0.005 s"
        );
    }

    #[test]
    fn non_finite_and_implausible_measurements_name_the_joint() {
        let s = sup(OnFault::Reject);
        let e = s.check_input(0.0, &[0.0, f64::NAN], None).unwrap_err();
        assert_eq!(
            (e.kind, e.quantity),
            (FaultKind::NotFinite, Quantity::Position(1))
        );
        assert_eq!(e.to_string(), "not_finite: q_2 = NaN is not finite");
        let e = s
            .check_input(0.0, &[0.0f32; 2], Some(&[f32::INFINITY, 0.0]))
            .unwrap_err();
        assert_eq!(e.quantity, Quantity::Rate(0));
        assert_eq!(
            s.check_input(f64::NAN, &[0.0f64], None)
                .unwrap_err()
                .quantity,
            Quantity::Time
        );
        let e = s
            .check_measurement(&[0.1, 1e308], None, &[0.0, 0.0])
            .unwrap_err();
        assert_eq!(
            (e.kind, e.quantity),
            (FaultKind::AngleError, Quantity::Position(1))
        );
        assert_eq!(
            e.to_string(),
            "angle_error: |q_2 − q*| = 1e308 exceeds max_angle_error = 1"
        );
        let e = s
            .check_measurement(&[0.0, 0.0], Some(&[0.0, -51.0]), &[0.0, 0.0])
            .unwrap_err();
        assert_eq!((e.kind, e.quantity), (FaultKind::Rate, Quantity::Rate(1)));
        assert_eq!(
            s.check_measurement(&[0.9, -0.9], Some(&[50.0, -50.0]), &[0.0, 0.0]),
            Ok(())
        );
    }

    #[test]
    fn a_latched_fault_answers_by_on_fault_until_reset() {
        for (on_fault, answers) in [
            (OnFault::Reject, [OnFault::Reject; 7]),
            (OnFault::Zero, [OnFault::Zero; 7]),
            (
                OnFault::Hold,
                [
                    OnFault::Hold,
                    OnFault::Hold,
                    OnFault::Hold,
                    OnFault::Hold,
                    OnFault::Hold,
                    OnFault::Zero,
                    OnFault::Zero,
                ],
            ),
        ] {
            let mut s = sup(on_fault);
            s.accept(0.0);
            let first = Fault::of(FaultKind::Output);
            s.latch(first);
            s.latch(Fault::of(FaultKind::Gains));
            assert_eq!(
                s.latched().map(|f| f.kind),
                Some(first.kind),
                "the first fault stays"
            );
            let got: [OnFault; 7] = core::array::from_fn(|_| s.answer());
            assert_eq!(got, answers, "{on_fault:?}");
            s.reset();
            assert_eq!((s.latched(), s.last()), (None, None));
        }
    }

    #[test]
    fn the_torque_rate_is_bounded_per_joint() {
        let mut tau = [10.0f64, -3.0, 0.5];
        let limited =
            limit_torque_rate(&mut tau, &[0.0, 0.0, 0.0], &[1000.0, 1000.0, 1000.0], 1e-3);
        assert!(limited);
        assert_eq!(tau, [1.0, -1.0, 0.5]);
        assert!(!limit_torque_rate(
            &mut tau,
            &[1.0, -1.0, 0.5],
            &[1.0; 3],
            1e-3
        ));
    }
}
