//! The 2-link arm of §5: model (56)–(59), Table 1, kinematics (docs/conventions.md §1).
//!
//! The design model is the paper's, friction-free: M = [[J1+J2+2h c2, J2+h c2], [J2+h c2, J2]],
//! C = [[−2h θ̇2 s2, −h θ̇2 s2], [h θ̇1 s2, 0]], with J_i the inertia about the joint
//! (J_i + m_i r_i², Table 1) and h = m2 r2 l1. `m11_extra` adds m2 l1² to M11 (the rigid-body
//! arm, a useful mismatch; 0 for the paper's model).

use crate::plant::{Lift, Mechanical, Plant};
use crate::real::{Real, Scalar};

/// Physical parameters, SI units. `j` is the inertia about the centre of gravity (Table 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmParams {
    /// Link masses m_i, kg.
    pub m: [f64; 2],
    /// Link lengths l_i, m.
    pub l: [f64; 2],
    /// Joint-to-centre-of-gravity distances r_i, m.
    pub r: [f64; 2],
    /// Inertias about the centre of gravity J_i, kg·m².
    pub j: [f64; 2],
    /// Coulomb friction levels (N·m) of D(θ̇) = (f1 sgn θ̇1, f2 sgn θ̇2).
    pub friction: [f64; 2],
    /// Rigid-body variant: M11 gets the m2 l1² term the paper's (57) omits.
    pub rigid_body: bool,
}

impl ArmParams {
    /// Table 1 and the friction of (57).
    pub fn paper() -> Self {
        Self {
            m: [3.43, 1.55],
            l: [0.2, 0.2],
            r: [0.1, 0.1],
            j: [0.208, 0.03],
            friction: [2.0, 0.25],
            rigid_body: false,
        }
    }

    /// Inertias about the joints J_i + m_i r_i² (the J_i of (57)).
    pub fn j_joint(&self) -> [f64; 2] {
        [
            self.j[0] + self.m[0] * self.r[0].powi(2),
            self.j[1] + self.m[1] * self.r[1].powi(2),
        ]
    }

    /// h = m2 r2 l1.
    pub fn h(&self) -> f64 {
        self.m[1] * self.r[1] * self.l[0]
    }

    /// The design-model constants, as the scalar `S` (a symbol when traced).
    pub fn model<S: Scalar>(&self) -> ArmModel<S> {
        let [j1, j2] = self.j_joint();
        let extra = if self.rigid_body {
            self.m[1] * self.l[0].powi(2)
        } else {
            0.0
        };
        ArmModel {
            j1: S::cst(j1),
            j2: S::cst(j2),
            h: S::cst(self.h()),
            m11_extra: S::cst(extra),
        }
    }
}

/// The constants the design model (58) depends on.
#[derive(Clone, Copy, Debug)]
pub struct ArmModel<S> {
    /// J1 + m1 r1², kg·m².
    pub j1: S,
    /// J2 + m2 r2², kg·m².
    pub j2: S,
    /// m2 r2 l1, kg·m².
    pub h: S,
    /// Added to M11 (m2 l1² for the rigid-body arm, else 0), kg·m².
    pub m11_extra: S,
}

impl<S: Scalar> ArmModel<S> {
    /// M(θ) of (57), entries (M11, M12, M22).
    pub fn mass<U: Lift<S>>(&self, th2: U) -> (U, U, U) {
        self.mass_c(th2.cos().named("cos_th2"))
    }

    /// C(θ, θ̇) θ̇ given sin θ2.
    fn coriolis_sc<U: Lift<S>>(&self, s2: U, thd: [U; 2]) -> [U; 2] {
        let hs = U::lift(self.h) * s2;
        let [w1, w2] = thd;
        [
            (-(hs * w2 * w1 * 2.0) - hs * w2 * w2).named_eq("coriolis1", "(57)"),
            (hs * w1 * w1).named_eq("coriolis2", "(57)"),
        ]
    }

    /// M(θ) entries (M11, M12, M22) given cos θ2.
    fn mass_c<U: Lift<S>>(&self, c2: U) -> (U, U, U) {
        let hc = U::lift(self.h) * c2;
        let j2 = U::lift(self.j2);
        (
            (U::lift(self.j1 + self.m11_extra) + j2 + hc * 2.0).named_eq("m11", "(57)"),
            (j2 + hc).named_eq("m12", "(57)"),
            j2.named_eq("m22", "(57)"),
        )
    }

    /// det M(θ) given cos θ2, in closed form: (J1′ + J2 + 2hc) J2 − (J2 + hc)² = J1′ J2 − h² c²
    /// (J1′ = J1 + m11_extra), without the cancellation of the expanded products.
    pub fn mass_det_c<U: Lift<S>>(&self, c2: U) -> U {
        let hc = U::lift(self.h) * c2;
        U::lift((self.j1 + self.m11_extra) * self.j2) - hc * hc
    }

    /// M(θ) and C(θ, θ̇) θ̇ with one sin/cos of θ2 (what the simulator calls at every stage).
    pub fn mass_and_coriolis<U: Lift<S>>(&self, th2: U, thd: [U; 2]) -> ((U, U, U), [U; 2]) {
        let (s2, c2) = th2.sin_cos();
        self.mass_and_coriolis_sc(s2.named("sin_th2"), c2.named("cos_th2"), thd)
    }

    /// M(θ) and C(θ, θ̇) θ̇ given (sin θ2, cos θ2).
    pub fn mass_and_coriolis_sc<U: Lift<S>>(
        &self,
        s2: U,
        c2: U,
        thd: [U; 2],
    ) -> ((U, U, U), [U; 2]) {
        (self.mass_c(c2), self.coriolis_sc(s2, thd))
    }
}

impl<S: Scalar> Plant<S> for ArmModel<S> {
    fn n(&self) -> usize {
        4
    }
    fn m(&self) -> usize {
        2
    }
    /// (58): ẋ = (θ̇, M⁻¹(u − C θ̇)), M⁻¹ by its adjugate (M is 2×2 and positive definite).
    fn f<U: Lift<S>>(&self, x: &[U], u: &[U]) -> Vec<U> {
        let ((m11, m12, m22), c) = self.mass_and_coriolis(x[1], [x[2], x[3]]);
        let (r1, r2) = (u[0] - c[0], u[1] - c[1]);
        let inv_det = (m11 * m22 - m12 * m12)
            .recip()
            .named_eq("inv_det_m", "(58)");
        vec![
            x[2],
            x[3],
            (m22 * r1 - m12 * r2) * inv_det,
            (m11 * r2 - m12 * r1) * inv_det,
        ]
    }
}

impl<S: Scalar> Mechanical<S> for ArmModel<S> {
    fn inverse_dynamics<U: Lift<S>>(&self, q: &[U], qd: &[U], qdd: &[U]) -> Vec<U> {
        let ((m11, m12, m22), c) = self.mass_and_coriolis(q[1], [qd[0], qd[1]]);
        vec![
            m11 * qdd[0] + m12 * qdd[1] + c[0],
            m12 * qdd[0] + m22 * qdd[1] + c[1],
        ]
    }
    fn mass_matrix<U: Lift<S>>(&self, q: &[U]) -> crate::linalg::Mat<U> {
        let (m11, m12, m22) = self.mass(q[1]);
        crate::linalg::Mat::from_rows(2, &[vec![m11, m12], vec![m12, m22]])
    }
    fn coordinate(&self) -> &'static str {
        "th"
    }
}

/// Forward kinematics: X = l1 cos θ1 + l2 cos(θ1+θ2), Y = l1 sin θ1 + l2 sin(θ1+θ2).
pub fn forward_kinematics<T: Real>(l: [T; 2], th: [T; 2]) -> [T; 2] {
    let (s1, c1) = th[0].sin_cos();
    let (s12, c12) = (th[0] + th[1]).sin_cos();
    [l[0] * c1 + l[1] * c12, l[0] * s1 + l[1] * s12]
}

/// Inverse kinematics, branch θ2 ∈ (0, π):
/// c2 = (X²+Y²−l1²−l2²)/(2 l1 l2), θ2 = acos c2, θ1 = atan2(Y, X) − atan2(l2 s2, l1 + l2 c2).
/// Works on jets, giving θ*(t) with exact time derivatives. Out of reach gives NaN: check
/// [`reach`] first.
pub fn inverse_kinematics<T: Real>(l: [T; 2], p: [T; 2]) -> [T; 2] {
    let [x, y] = p;
    let c2 = (x * x + y * y - l[0] * l[0] - l[1] * l[1]) / (l[0] * l[1] * 2.0);
    let th2 = c2.named("cos_th2").acos();
    let (s2, c2) = th2.sin_cos();
    let th1 = y.atan2(x) - (l[1] * s2.named("sin_th2")).atan2(l[0] + l[1] * c2);
    [th1, th2]
}

/// cos θ2 of the inverse kinematics at an f64 point: |c2| < 1 is reachable; near ±1 singular.
pub fn reach(l: [f64; 2], p: [f64; 2]) -> f64 {
    (p[0] * p[0] + p[1] * p[1] - l[0] * l[0] - l[1] * l[1]) / (2.0 * l[0] * l[1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table1_constants() {
        let p = ArmParams::paper();
        let [j1, j2] = p.j_joint();
        assert!((j1 - 0.2423).abs() < 1e-12 && (j2 - 0.0455).abs() < 1e-12);
        assert!((p.h() - 0.031).abs() < 1e-12);
    }

    #[test]
    fn closed_form_det_is_the_mass_determinant() {
        let mut p = ArmParams::paper();
        for extra in [false, true] {
            p.rigid_body = extra;
            let m = p.model::<f64>();
            for k in 0..50 {
                let th2 = -3.0 + 0.12 * k as f64;
                let (m11, m12, m22) = m.mass(th2);
                let det = m11 * m22 - m12 * m12;
                assert!(
                    (m.mass_det_c(th2.cos()) - det).abs() <= 1e-12 * det,
                    "θ2 = {th2}"
                );
            }
        }
    }

    #[test]
    fn fk_of_ik_round_trips() {
        let l = [0.2, 0.2];
        for k in 0..100 {
            let a = k as f64 * 0.0628;
            let p = [0.3 + 0.08 * a.cos(), 0.05 + 0.08 * a.sin()];
            let th = inverse_kinematics(l, p);
            assert!(th[1] > 0.0 && th[1] < core::f64::consts::PI);
            let q = forward_kinematics(l, th);
            assert!((q[0] - p[0]).abs() < 1e-12 && (q[1] - p[1]).abs() < 1e-12);
        }
    }
}
