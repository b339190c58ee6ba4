//! A planar n-link arm (no gravity, rigid bodies), the generator's second plant and the scale
//! study's family. Dynamics by the recursive Newton–Euler algorithm in the plane, generic over
//! the scalar: `rnea(q, q̇, q̈)` = M(q) q̈ + C(q, q̇) q̇; M(q) column j = rnea(q, 0, e_j);
//! f(x, u) = (q̇, M⁻¹(u − C q̇)) with M⁻¹ applied by LDLᵀ (M is positive definite).
//! With n = 2 it is the rigid-body variant of the paper's arm (M11 += m2 l1²).

use crate::linalg::{ldlt_solve, Mat};
use crate::plant::{Lift, Mechanical, Plant};
use crate::real::Scalar;

/// Link i: mass m, length l, joint-to-centre distance r, inertia about the centre j.
#[derive(Clone, Debug)]
pub struct NLinkArm<S> {
    pub m: Vec<S>,
    pub l: Vec<S>,
    pub r: Vec<S>,
    pub j: Vec<S>,
}

impl NLinkArm<f64> {
    /// n identical links of Table 1's second link (m 1.55 kg, l 0.2 m, r 0.1 m, J 0.03 kg·m²),
    /// with the first link of Table 1.
    pub fn uniform(n: usize) -> Self {
        let mut a = Self {
            m: vec![1.55; n],
            l: vec![0.2; n],
            r: vec![0.1; n],
            j: vec![0.03; n],
        };
        a.m[0] = 3.43;
        a.j[0] = 0.208;
        a
    }

    pub fn lift<S: Scalar>(&self) -> NLinkArm<S> {
        let f = |v: &Vec<f64>| v.iter().map(|&x| S::from(x)).collect();
        NLinkArm {
            m: f(&self.m),
            l: f(&self.l),
            r: f(&self.r),
            j: f(&self.j),
        }
    }
}

impl<S: Scalar> NLinkArm<S> {
    pub fn links(&self) -> usize {
        self.m.len()
    }

    /// Recursive Newton–Euler in the plane: joint torques for (q, q̇, q̈).
    pub fn rnea<U: Lift<S>>(&self, q: &[U], qd: &[U], qdd: &[U]) -> Vec<U> {
        let n = self.links();
        let cross = |a: [U; 2], b: [U; 2]| a[0] * b[1] - a[1] * b[0];
        let (mut phi, mut w, mut al) = (q[0], qd[0], qdd[0]);
        let mut acc = [U::zero(), U::zero()];
        let mut e = Vec::with_capacity(n);
        let mut alpha = Vec::with_capacity(n);
        let mut a_com = Vec::with_capacity(n);
        for i in 0..n {
            if i > 0 {
                phi = phi + q[i];
                w = w + qd[i];
                al = al + qdd[i];
            }
            let (s, c) = phi.sin_cos();
            let w2 = w * w;
            let (r, l) = (U::lift(self.r[i]), U::lift(self.l[i]));
            // a + α r e⊥ − ω² r e
            a_com.push([
                acc[0] - (al * s + w2 * c) * r,
                acc[1] + (al * c - w2 * s) * r,
            ]);
            acc = [
                acc[0] - (al * s + w2 * c) * l,
                acc[1] + (al * c - w2 * s) * l,
            ];
            e.push([c, s]);
            alpha.push(al);
        }
        let mut tau = vec![U::zero(); n];
        let mut force = [U::zero(), U::zero()];
        let mut t_next = U::zero();
        for i in (0..n).rev() {
            let m = U::lift(self.m[i]);
            let ma = [a_com[i][0] * m, a_com[i][1] * m];
            let (r, l) = (U::lift(self.r[i]), U::lift(self.l[i]));
            let re = [e[i][0] * r, e[i][1] * r];
            let le = [e[i][0] * l, e[i][1] * l];
            let t = U::lift(self.j[i]) * alpha[i] + t_next + cross(re, ma) + cross(le, force);
            force = [ma[0] + force[0], ma[1] + force[1]];
            tau[i] = t;
            t_next = t;
        }
        tau
    }

    /// M(q), column j = rnea(q, 0, e_j).
    pub fn mass<U: Lift<S>>(&self, q: &[U]) -> Mat<U> {
        let n = self.links();
        let zero = vec![U::zero(); n];
        let cols: Vec<Vec<U>> = (0..n)
            .map(|j| {
                let mut e = zero.clone();
                e[j] = U::one();
                self.rnea(q, &zero, &e)
            })
            .collect();
        Mat::from_columns(n, &cols).named("m", "")
    }
}

impl<S: Scalar> Plant<S> for NLinkArm<S> {
    fn n(&self) -> usize {
        2 * self.links()
    }
    fn m(&self) -> usize {
        self.links()
    }
    fn f<U: Lift<S>>(&self, x: &[U], u: &[U]) -> Vec<U> {
        let k = self.links();
        let (q, qd) = x.split_at(k);
        let zero = vec![U::zero(); k];
        let c = self.rnea(q, qd, &zero);
        let rhs: Vec<U> = u.iter().zip(&c).map(|(&a, &b)| a - b).collect();
        let qdd = ldlt_solve(&self.mass(q), &rhs);
        qd.iter().copied().chain(qdd).collect()
    }
}

impl<S: Scalar> Mechanical<S> for NLinkArm<S> {
    fn inverse_dynamics<U: Lift<S>>(&self, q: &[U], qd: &[U], qdd: &[U]) -> Vec<U> {
        self.rnea(q, qd, qdd)
    }
    fn mass_matrix<U: Lift<S>>(&self, q: &[U]) -> Mat<U> {
        self.mass(q)
    }
    fn coordinate(&self) -> &'static str {
        "th"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arm::ArmParams;

    #[test]
    fn two_links_equal_the_rigid_body_paper_arm() {
        let narm = NLinkArm {
            m: vec![3.43, 1.55],
            l: vec![0.2, 0.2],
            r: vec![0.1, 0.1],
            j: vec![0.208, 0.03],
        };
        let arm = ArmParams {
            rigid_body: true,
            ..ArmParams::paper()
        }
        .model::<f64>();
        let x = [0.3, 1.1, -0.7, 0.4];
        let u = [0.5, -0.2];
        let a = narm.f(&x, &u);
        let b = arm.f(&x, &u);
        for i in 0..4 {
            assert!((a[i] - b[i]).abs() < 1e-12, "{a:?} vs {b:?}");
        }
    }
}
