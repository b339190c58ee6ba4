//! The simulated arm (56)–(57): M(θ)θ̈ + C(θ, θ̇)θ̇ + D(θ̇) = τ + d, with its own parameters
//! (`[plant]`, possibly different from the design model; `rigid_body` adds m2 l1² to M11), and
//! Coulomb friction handled by a Karnopp stick–slip model, integrated by RK4 at a fixed step.
//!
//! **Karnopp friction.** D_i = F_i sgn θ̇_i outside a zero-velocity band |θ̇_i| < `stick_velocity`.
//! Inside the band a joint *sticks*: its friction torque is whatever holds θ̈_i = 0, as long as
//! that torque does not exceed the level F_i (static = Coulomb level, as in (57)). If it would,
//! the joint *slips*: friction is F_i sgn(holding torque), opposing the motion that starts. The
//! two joints are coupled through M, so the stick set is resolved jointly: start with every joint
//! inside the band stuck, solve, release the joint whose holding torque exceeds its level the
//! most, repeat (at most three solves for two joints). The model is a function of the state
//! alone (no hidden mode), so RK4 stays a fixed-step method on a piecewise-smooth field; a stuck
//! joint keeps its (in-band, tiny) velocity, a drift of at most `stick_velocity` rad/s.
//!
//! **Cost.** M and C depend on θ2 only through sin θ2 and cos θ2. The arm takes them once per
//! control tick ([`Plant::begin_tick`]) and hands them on from stage to stage and step to step
//! by the angle-addition formulas (`rotate`, for the small increments of θ2 within a step), so
//! the steps of a control period need one `sin_cos`.

use super::{JointKind, Plant};
use crate::law::sgn;
use crate::recording::Columns;
use tvsmc_core::arm::{forward_kinematics, ArmModel, ArmParams};

/// The true arm.
#[derive(Clone, Debug)]
pub struct Arm {
    params: ArmParams,
    model: ArmModel<f64>,
    stick_velocity: f64,
    /// Viscous friction b_i θ̇_i per joint, N·m·s/rad (0: none, the paper's arm).
    viscous: Option<[f64; 2]>,
    /// (sin θ2, cos θ2) of the current step's start state.
    sc: (f64, f64),
}

impl Arm {
    /// The arm with `params` and a Karnopp band of `stick_velocity` rad/s.
    pub fn new(params: ArmParams, stick_velocity: f64) -> Self {
        Self {
            params,
            model: params.model::<f64>(),
            stick_velocity,
            viscous: None,
            sc: (0.0, 1.0),
        }
    }

    /// The same arm with viscous friction b_i θ̇_i at joint i (N·m·s/rad) besides the Coulomb
    /// friction: part of the net torque before Karnopp's stick–slip resolution.
    pub fn with_viscous(mut self, b: [f64; 2]) -> Self {
        self.viscous = (b != [0.0; 2]).then_some(b);
        self
    }

    /// The parameters.
    pub fn params(&self) -> &ArmParams {
        &self.params
    }

    /// θ̈ for state x = (θ, θ̇) under the total input torque τ + d, with Karnopp friction.
    /// Also returns the friction torque D acting.
    pub fn acceleration(&self, x: &[f64; 4], torque: [f64; 2]) -> ([f64; 2], [f64; 2]) {
        self.acceleration_sc(x, x[1].sin_cos(), torque)
    }

    /// [`Arm::acceleration`] given (sin θ2, cos θ2) of the state. The common case, both joints
    /// outside the band (one solve, one reciprocal), is inlined into the integrator; a joint
    /// inside the band goes to [`Arm::stick_slip`].
    #[inline(always)]
    fn acceleration_sc(
        &self,
        x: &[f64; 4],
        (s2, c2): (f64, f64),
        torque: [f64; 2],
    ) -> ([f64; 2], [f64; 2]) {
        let ((m11, m12, m22), c) = self.model.mass_and_coriolis_sc(s2, c2, [x[2], x[3]]);
        // Net torque before Coulomb friction.
        let mut rhs = [torque[0] - c[0], torque[1] - c[1]];
        if let Some(b) = self.viscous {
            rhs = [rhs[0] - b[0] * x[2], rhs[1] - b[1] * x[3]];
        }
        // Friction of slipping joints: F sgn θ̇ (outside the band).
        let level = self.params.friction;
        let fric = coulomb(level, [x[2], x[3]]);
        if x[2].abs() < self.stick_velocity || x[3].abs() < self.stick_velocity {
            return self.stick_slip([[m11, m12], [m12, m22]], rhs, fric, x);
        }
        let (r0, r1) = (rhs[0] - fric[0], rhs[1] - fric[1]);
        let inv = 1.0 / self.model.mass_det_c(c2);
        (
            [(m22 * r0 - m12 * r1) * inv, (m11 * r1 - m12 * r0) * inv],
            fric,
        )
    }

    /// Karnopp's stick–slip resolution when a joint is inside the band: M, the net torque before
    /// friction, the slipping friction F sgn θ̇, and the state.
    #[cold]
    #[inline(never)]
    fn stick_slip(
        &self,
        mm: [[f64; 2]; 2],
        rhs: [f64; 2],
        mut fric: [f64; 2],
        x: &[f64; 4],
    ) -> ([f64; 2], [f64; 2]) {
        let level = self.params.friction;
        let mut stuck = [
            x[2].abs() < self.stick_velocity,
            x[3].abs() < self.stick_velocity,
        ];
        // Joints released inside the band get F sgn(holding torque) (set below).
        for _ in 0..3 {
            let (acc, hold) = solve_stuck(&mm, rhs, fric, stuck);
            // The stuck joint whose holding torque exceeds its level by the largest ratio.
            let mut worst: Option<(usize, f64)> = None;
            for i in 0..2 {
                if stuck[i] && hold[i].abs() > level[i] {
                    let ratio = if level[i] > 0.0 {
                        hold[i].abs() / level[i]
                    } else {
                        f64::INFINITY
                    };
                    if worst.is_none_or(|(_, r)| ratio > r) {
                        worst = Some((i, ratio));
                    }
                }
            }
            match worst {
                None => {
                    for i in 0..2 {
                        if stuck[i] {
                            fric[i] = hold[i];
                        }
                    }
                    return (acc, fric);
                }
                Some((i, _)) => {
                    stuck[i] = false;
                    fric[i] = level[i] * sgn(hold[i]);
                }
            }
        }
        unreachable!("at most two joints can be released")
    }
}

impl Plant for Arm {
    fn dof(&self) -> usize {
        2
    }

    fn kind(&self, _: usize) -> JointKind {
        JointKind::Revolute
    }

    fn columns(&self) -> Columns {
        Columns::ARM
    }

    /// The end point (X, Y) (60)–(61) of the plant's links.
    fn point(&self, q: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&forward_kinematics(self.params.l, [q[0], q[1]]));
    }

    /// The stages after the first rotate the step's (sin, cos) θ2 by their small increment of θ2.
    #[inline(always)]
    fn stage(&mut self, start: &[f64], y: &[f64], input: &[f64], out: &mut [f64]) {
        let y: &[f64; 4] = y.try_into().expect("the arm's state has 4 entries");
        let sc = rotate(self.sc, y[1] - start[1]);
        let (a, _) = self.acceleration_sc(y, sc, [input[0], input[1]]);
        out.copy_from_slice(&[y[2], y[3], a[0], a[1]]);
    }

    /// Hands (sin, cos) θ2 on to the end state, by rotation.
    fn stepped(&mut self, start: &[f64], end: &[f64]) {
        self.sc = rotate(self.sc, end[1] - start[1]);
    }

    /// A fresh `sin_cos` of θ2.
    fn begin_tick(&mut self, x: &[f64]) {
        self.sc = x[1].sin_cos();
    }
}

/// Coulomb friction F_i sgn v_i per joint (57), with sgn(0) = 0: the slipping friction of the
/// plant and the design model's friction feed-forward.
pub fn coulomb(level: [f64; 2], v: [f64; 2]) -> [f64; 2] {
    [level[0] * sgn(v[0]), level[1] * sgn(v[1])]
}

/// (sin(θ + δ), cos(θ + δ)) from (sin θ, cos θ) by the angle-addition formulas, with sin δ and
/// cos δ from their Taylor series when |δ| ≤ 1/64 (the first omitted terms, δ⁹/9! and δ⁸/8!, are
/// below 1e-19), else from `sin_cos`. An RK4 stage moves θ2 by h·θ̇2/2 or h·θ̇2 (≤ 5e-3 rad for
/// the default step and rate bound), so the stages after the first need no transcendental call.
#[inline]
fn rotate((s, c): (f64, f64), d: f64) -> (f64, f64) {
    let (sd, cd) = if d.abs() <= 1.0 / 64.0 {
        // Horner in δ², multiplications by constant reciprocals only.
        let d2 = d * d;
        (
            d * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0)))),
            1.0 - d2
                * 0.5
                * (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0)))),
        )
    } else {
        d.sin_cos()
    };
    (s * cd + c * sd, c * cd - s * sd)
}

/// Solves M θ̈ = rhs − f with θ̈_i = 0 for stuck joints (their friction f_i unknown, returned as
/// the holding torque) and f_j given for slipping joints.
fn solve_stuck(
    mm: &[[f64; 2]; 2],
    rhs: [f64; 2],
    fric: [f64; 2],
    stuck: [bool; 2],
) -> ([f64; 2], [f64; 2]) {
    match stuck {
        [true, true] => ([0.0; 2], rhs),
        [true, false] => {
            let a1 = (rhs[1] - fric[1]) / mm[1][1];
            ([0.0, a1], [rhs[0] - mm[0][1] * a1, 0.0])
        }
        [false, true] => {
            let a0 = (rhs[0] - fric[0]) / mm[0][0];
            ([a0, 0.0], [0.0, rhs[1] - mm[1][0] * a0])
        }
        [false, false] => {
            let r = [rhs[0] - fric[0], rhs[1] - fric[1]];
            let det = mm[0][0] * mm[1][1] - mm[0][1] * mm[1][0];
            (
                [
                    (mm[1][1] * r[0] - mm[0][1] * r[1]) / det,
                    (mm[0][0] * r[1] - mm[1][0] * r[0]) / det,
                ],
                [0.0; 2],
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::rk4::Rk4;
    use super::*;

    fn arm() -> Arm {
        Arm::new(ArmParams::paper(), 1e-3)
    }

    /// One RK4 step through the driver from a fresh (sin, cos) θ2.
    fn step(a: &mut Arm, x: &[f64; 4], t: f64, h: f64, u: impl Fn(f64) -> [f64; 2]) -> [f64; 4] {
        let mut y = *x;
        a.begin_tick(&y);
        Rk4::new(2).step(a, &mut y, t, h, |s, out| out.copy_from_slice(&u(s)));
        y
    }

    #[test]
    fn sticks_below_the_level_and_slips_above() {
        let a = arm();
        let x = [0.0, 1.0, 0.0, 0.0];
        // 1 N·m on joint 1 (< 2 N·m), 0.1 N·m on joint 2 (< 0.25): both hold.
        let (acc, f) = a.acceleration(&x, [1.0, 0.1]);
        assert_eq!(acc, [0.0, 0.0]);
        assert_eq!(f, [1.0, 0.1]);
        // 3 N·m on joint 1 breaks it loose; friction is at the level, opposing.
        let (acc, f) = a.acceleration(&x, [3.0, 0.0]);
        assert!(acc[0] > 0.0);
        assert_eq!(f[0], 2.0);
        assert!(f[1].abs() <= 0.25);
    }

    #[test]
    fn coulomb_outside_the_band_and_energy_decays() {
        let mut a = arm();
        let mut x = [0.0, 1.0, 1.0, -0.5];
        let (_, f) = a.acceleration(&x, [0.0; 2]);
        assert_eq!(f, [2.0, -0.25]);
        // Free motion with friction comes to rest and stays there.
        for k in 0..20000 {
            x = step(&mut a, &x, k as f64 * 1e-4, 1e-4, |_| [0.0; 2]);
        }
        assert!(x[2].abs() < 1e-3 && x[3].abs() < 1e-3, "{x:?}");
    }

    #[test]
    fn frictionless_rk4_conserves_energy() {
        let mut p = ArmParams::paper();
        p.friction = [0.0; 2];
        let mut a = Arm::new(p, 1e-3);
        let energy = |x: &[f64; 4]| {
            let (m11, m12, m22) = p.model::<f64>().mass(x[1]);
            0.5 * (m11 * x[2] * x[2] + 2.0 * m12 * x[2] * x[3] + m22 * x[3] * x[3])
        };
        let mut x = [0.0, 1.0, 1.0, -2.0];
        let e0 = energy(&x);
        for k in 0..10000 {
            x = step(&mut a, &x, k as f64 * 1e-4, 1e-4, |_| [0.0; 2]);
        }
        assert!((energy(&x) - e0).abs() < 1e-9 * e0);
    }

    #[test]
    fn carried_sin_cos_matches_fresh_steps() {
        // Ten steps handing (sin, cos) θ2 on by rotation (as the run loop does within a control
        // period) against ten steps each starting from a fresh sin_cos.
        let (mut a, mut b) = (arm(), arm());
        let (mut x, mut y): ([f64; 4], [f64; 4]) = ([0.3, 1.0, 2.0, -5.0], [0.3, 1.0, 2.0, -5.0]);
        let u = |s: f64| [1.0 + s, -0.5];
        let mut rk4 = Rk4::new(2);
        b.begin_tick(&y);
        for k in 0..10 {
            let t = k as f64 * 1e-4;
            x = step(&mut a, &x, t, 1e-4, u);
            rk4.step(&mut b, &mut y, t, 1e-4, |s, out| out.copy_from_slice(&u(s)));
        }
        for i in 0..4 {
            assert!(
                (x[i] - y[i]).abs() <= 1e-14 * (1.0 + x[i].abs()),
                "{x:?} vs {y:?}"
            );
        }
        let (s, c) = y[1].sin_cos();
        assert!(
            (b.sc.0 - s).abs() < 1e-15 && (b.sc.1 - c).abs() < 1e-15,
            "{:?}",
            b.sc
        );
    }
}

#[cfg(test)]
mod rotate_tests {
    use super::rotate;

    #[test]
    fn rotation_equals_sin_cos_of_the_sum() {
        for k in 0..2000 {
            let th = -3.0 + k as f64 * 0.003;
            let d = (k as f64 * 0.37).sin() * 0.02;
            let (s, c) = rotate(th.sin_cos(), d);
            let (s0, c0) = (th + d).sin_cos();
            assert!(
                (s - s0).abs() < 4e-16 && (c - c0).abs() < 4e-16,
                "θ = {th}, δ = {d}"
            );
        }
    }
}
