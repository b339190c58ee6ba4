//! Reference trajectories as joint jets q*(t), (60)–(61).
//!
//! [`Circle`] is the paper's end-point circle X* = cx + r cos(2πt/P), Y* = cy + r sin(2πt/P),
//! mapped to joint space by the inverse kinematics of docs/conventions.md §1 on Taylor jets, so θ*(t) and
//! all its time derivatives are exact. [`JointSine`] is a joint-space reference for arms where
//! inverse kinematics is not unique (the n-link arm, URDF robots); [`crate::waypoints`] gives
//! joint positions at given times through quintic segments.

use crate::arm::{inverse_kinematics, reach};
use crate::jet::Jet;
use crate::real::{Real, Scalar};

/// A reference trajectory in joint space.
pub trait JointReference<S: Scalar> {
    /// Number of joints.
    fn dof(&self) -> usize;
    /// q*(t) as jets, given the time jet t (value t0, unit slope).
    fn joints<const N: usize>(&self, t: Jet<S, N>) -> Vec<Jet<S, N>>;
}

/// The end point of a 2-link arm on a circle, (60)–(61).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle<S> {
    /// Centre (X, Y), m.
    pub center: [S; 2],
    /// Radius, m.
    pub radius: S,
    /// Period, s.
    pub period: S,
    /// Link lengths used by the inverse kinematics, m.
    pub links: [S; 2],
}

impl Circle<f64> {
    /// (60)–(61): centre (0.3, 0.05) m, radius 0.08 m, period 10 s (ω = π/5), Table 1 links.
    pub fn paper() -> Self {
        Self {
            center: [0.3, 0.05],
            radius: 0.08,
            period: 10.0,
            links: [0.2, 0.2],
        }
    }

    /// Desired end point at time t.
    pub fn point(&self, t: f64) -> [f64; 2] {
        let (s, c) = (2.0 * core::f64::consts::PI / self.period * t).sin_cos();
        [
            self.center[0] + self.radius * c,
            self.center[1] + self.radius * s,
        ]
    }

    /// The extreme values of cos θ2 over the circle (sampled finely): both must lie in (−1, 1)
    /// for the circle to be reachable without passing through a singularity.
    pub fn cos_theta2_range(&self) -> (f64, f64) {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for k in 0..3600 {
            let p = self.point(self.period * k as f64 / 3600.0);
            let c = reach(self.links, p);
            lo = lo.min(c);
            hi = hi.max(c);
        }
        (lo, hi)
    }

    /// Lifts the parameters into the scalar `S` (symbols when traced).
    pub fn lift<S: Scalar>(&self) -> Circle<S> {
        Circle {
            center: [S::cst(self.center[0]), S::cst(self.center[1])],
            radius: S::cst(self.radius),
            period: S::cst(self.period),
            links: [S::cst(self.links[0]), S::cst(self.links[1])],
        }
    }
}

impl<S: Scalar> Circle<S> {
    /// (X*(t), Y*(t)) as jets.
    pub fn end_point<const N: usize>(&self, t: Jet<S, N>) -> [Jet<S, N>; 2] {
        let w = Jet::constant(S::cst(2.0 * core::f64::consts::PI) / self.period);
        let (s, c) = (w * t).sin_cos();
        let r = Jet::constant(self.radius);
        [
            (Jet::constant(self.center[0]) + r * c).named_eq("x_ref", "(60)–(61)"),
            (Jet::constant(self.center[1]) + r * s).named_eq("y_ref", "(60)–(61)"),
        ]
    }
}

impl<S: Scalar> JointReference<S> for Circle<S> {
    fn dof(&self) -> usize {
        2
    }
    fn joints<const N: usize>(&self, t: Jet<S, N>) -> Vec<Jet<S, N>> {
        Jet::<S, N>::section(
            "reference θ*(t): the circle (60)–(61) through the inverse kinematics, on jets",
        );
        let l = [Jet::constant(self.links[0]), Jet::constant(self.links[1])];
        let [th1, th2] = inverse_kinematics(l, self.end_point(t));
        vec![th1.named("th1_ref"), th2.named("th2_ref")]
    }
}

/// q*_i(t) = center_i + amplitude_i sin(2π t / period_i + phase_i) (rad or m, s, rad).
#[derive(Clone, Debug, PartialEq)]
pub struct JointSine<S> {
    pub center: Vec<S>,
    pub amplitude: Vec<S>,
    pub period: Vec<S>,
    pub phase: Vec<S>,
}

impl<S: Scalar> JointReference<S> for JointSine<S> {
    fn dof(&self) -> usize {
        self.center.len()
    }
    fn joints<const N: usize>(&self, t: Jet<S, N>) -> Vec<Jet<S, N>> {
        Jet::<S, N>::section("reference q*(t): joint sines, on jets");
        (0..self.dof())
            .map(|i| {
                let w = Jet::constant(S::cst(2.0 * core::f64::consts::PI) / self.period[i]);
                let arg = w * t + Jet::constant(self.phase[i]);
                Jet::constant(self.center[i]) + Jet::constant(self.amplitude[i]) * arg.sin()
            })
            .collect()
    }
}
