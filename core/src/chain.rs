//! A serial kinematic chain of rigid bodies, as read from a URDF (root link → tip link): the
//! f64 description [`ChainParams`] that `tvsmc-urdf` produces and the dynamics are built from.
//!
//! Conventions (those of Pinocchio's `Model`, so that its values can be compared one to one):
//! - Joint i has a frame. Its [`Placement`] is given in the frame of joint i − 1 (the root link's
//!   frame for i = 0) at q_{i−1} = 0: fixed joints between two movable ones are folded into it.
//! - The joint moves its frame about (revolute, `continuous` included) or along (prismatic) its
//!   unit `axis`, expressed in the joint frame: at q_i the child frame is the joint frame
//!   rotated by R(axis, q_i), or translated by q_i · axis.
//! - Body i is everything rigidly attached to joint i's frame: its child link, the links hanging
//!   from it by fixed joints, and side branches locked at 0. Its inertia is given in joint i's
//!   frame: `mass` (kg), `com` (m), `inertia` about the centre of mass with the axes of the
//!   joint frame (kg·m²).
//! - x = (q_1 … q_n, q̇_1 … q̇_n) in chain order; u = joint torques (N·m) or forces (N).
//! - `gravity` is the acceleration of gravity in the root frame (m/s², default (0, 0, −9.81)).
//! - `armature` is the reflected rotor inertia added to M_ii (kg·m², or kg for prismatic joints),
//!   as MuJoCo's joint `armature`.
//!
//! [`SerialChain`] is the lifted model ([`ChainParams::model`]) and its dynamics, generic over
//! the scalar and branch-free (the pattern of [`crate::narm`], in space with [`crate::spatial`]),
//! in the body (joint) frames:
//! - [`SerialChain::rnea`]: the recursive Newton–Euler algorithm (Featherstone, *Rigid Body
//!   Dynamics Algorithms*, 2008, Table 5.1): forward pass v_i = X_i⁻¹ v_{i−1} + S_i q̇_i,
//!   a_i = X_i⁻¹ a_{i−1} + S_i q̈_i + v_i × S_i q̇_i with a_0 = −g (gravity as a base
//!   acceleration); backward pass f_i = I_i a_i + v_i ×* I_i v_i + Σ_children X* f_child,
//!   τ_i = S_iᵀ f_i + armature_i q̈_i.
//! - [`SerialChain::mass`]: M(q) by the composite-rigid-body algorithm (Table 6.2), armature on
//!   the diagonal; [`SerialChain::mass_by_columns`] is the same from RNEA columns (a check).
//! - [`Plant`]: f(x, u) = (q̇, M⁻¹(u − h(q, q̇))), h = rnea(q, q̇, 0), M⁻¹ by LDLᵀ;
//!   [`Mechanical`]: inverse dynamics = rnea, mass matrix = CRBA, so STEP 1 finds μ = (2, …, 2).
//! - [`SerialChain::tip_position`]: forward kinematics of the tip frame.

use crate::linalg::{ldlt_solve, Mat};
use crate::plant::{Lift, Mechanical, Plant};
use crate::real::Scalar;
use crate::spatial::{dot, mat_mul, Axis, Force, Inertia, Motion, Transform};

/// A rigid transform: a point with coordinates x in the child frame has coordinates
/// `rotation · x + translation` in the parent frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    /// Row-major rotation matrix (orthonormal, det 1).
    pub rotation: [[f64; 3]; 3],
    /// m.
    pub translation: [f64; 3],
}

impl Placement {
    /// The identity.
    pub const IDENTITY: Placement = Placement {
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        translation: [0.0; 3],
    };
}

/// How a joint moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis (URDF `revolute` and `continuous`), q in rad.
    Revolute,
    /// Translation along the axis, q in m.
    Prismatic,
}

/// One movable joint and the body it moves.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// The joint's name (URDF `<joint name>`).
    pub joint: String,
    pub kind: JointKind,
    /// The joint frame in the frame of the previous joint (the root frame for the first).
    pub placement: Placement,
    /// Unit axis in the joint frame.
    pub axis: [f64; 3],
    /// Mass of the body, kg.
    pub mass: f64,
    /// Centre of mass in the joint frame, m.
    pub com: [f64; 3],
    /// Inertia about the centre of mass, joint-frame axes, kg·m² (symmetric).
    pub inertia: [[f64; 3]; 3],
    /// Reflected rotor inertia added to M_ii.
    pub armature: f64,
}

/// A serial chain: the movable joints root → tip, gravity, and the tip frame.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainParams {
    pub links: Vec<Link>,
    /// Gravity in the root frame, m/s².
    pub gravity: [f64; 3],
    /// The tip link's frame in the frame of the last joint.
    pub tip: Placement,
}

impl ChainParams {
    /// Number of movable joints n (x has 2n entries).
    pub fn dof(&self) -> usize {
        self.links.len()
    }

    /// The first difference in kinematics (joint kinds, placements, axes) or gravity between
    /// two chains, or `None` when they have the same: code generated for one computes the other's
    /// dynamics from its inertial parameters. The tip frame does not enter the dynamics.
    pub fn kinematic_difference(&self, other: &ChainParams) -> Option<String> {
        if self.dof() != other.dof() {
            return Some(format!("{} joints against {}", self.dof(), other.dof()));
        }
        if self.gravity != other.gravity {
            return Some(format!(
                "gravity {:?} m/s² against {:?}",
                self.gravity, other.gravity
            ));
        }
        self.links
            .iter()
            .zip(&other.links)
            .enumerate()
            .find_map(|(i, (a, b))| {
                let what = if a.kind != b.kind {
                    "kind"
                } else if a.placement != b.placement {
                    "placement"
                } else if a.axis != b.axis {
                    "axis"
                } else {
                    return None;
                };
                Some(format!(
                    "joint {} (`{}`): its {what} differs",
                    i + 1,
                    a.joint
                ))
            })
    }

    /// Adds a point mass `m` (kg) at the tip frame's origin to the last body (parallel-axis
    /// theorem): a payload held by the end effector.
    pub fn add_tip_payload(&mut self, m: f64) {
        if m == 0.0 {
            return;
        }
        let p = self.tip.translation;
        let link = self.links.last_mut().expect("a chain has a joint");
        let total = link.mass + m;
        let com: [f64; 3] = std::array::from_fn(|k| (link.mass * link.com[k] + m * p[k]) / total);
        // I about the new centre: each part's own inertia plus its mass times the shift tensor.
        let shift = |mass: f64, at: [f64; 3]| -> [[f64; 3]; 3] {
            let d: [f64; 3] = std::array::from_fn(|k| at[k] - com[k]);
            let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            std::array::from_fn(|a| {
                std::array::from_fn(|b| mass * (if a == b { d2 } else { 0.0 } - d[a] * d[b]))
            })
        };
        let (s1, s2) = (shift(link.mass, link.com), shift(m, p));
        link.inertia = std::array::from_fn(|a| {
            std::array::from_fn(|b| link.inertia[a][b] + s1[a][b] + s2[a][b])
        });
        link.mass = total;
        link.com = com;
    }
}

/// One joint and its body, lifted into the scalar `S`.
#[derive(Clone, Debug)]
pub struct Joint<S> {
    pub kind: JointKind,
    /// The joint frame in the previous joint's frame.
    pub placement: Transform<S>,
    /// The unit axis in the joint frame, with the constants of Rodrigues' formula.
    pub axis: Axis<S>,
    /// The body's spatial inertia in the joint frame.
    pub inertia: Inertia<S>,
    pub armature: S,
}

/// The dynamics of a serial chain ([`ChainParams::model`]), generic over the scalar.
#[derive(Clone, Debug)]
pub struct SerialChain<S> {
    pub joints: Vec<Joint<S>>,
    /// −g: the root's acceleration that stands for gravity, m/s².
    pub base_acc: [S; 3],
    /// The tip frame in the last joint's frame.
    pub tip: Transform<S>,
}

fn transform(p: &Placement) -> Transform<f64> {
    Transform {
        rot: p.rotation,
        trans: p.translation,
    }
}

impl ChainParams {
    /// The model as the scalar `S` (a symbol when traced): every parameter a lifted constant.
    pub fn model<S: Scalar>(&self) -> SerialChain<S> {
        SerialChain {
            joints: self
                .links
                .iter()
                .map(|l| Joint {
                    kind: l.kind,
                    placement: transform(&l.placement),
                    axis: Axis::new(l.axis),
                    inertia: Inertia::from_com(l.mass, &l.com, &l.inertia),
                    armature: l.armature,
                })
                .collect(),
            base_acc: self.gravity.map(|g| -g),
            tip: transform(&self.tip),
        }
        .lift()
    }
}

impl SerialChain<f64> {
    /// The same model over another scalar (each constant embedded with `S::from`).
    pub fn lift<S: Scalar>(&self) -> SerialChain<S> {
        let f = |x: f64| S::from(x);
        SerialChain {
            joints: self
                .joints
                .iter()
                .map(|j| Joint {
                    kind: j.kind,
                    placement: j.placement.map(f),
                    axis: j.axis.map(f),
                    inertia: j.inertia.map(f),
                    armature: f(j.armature),
                })
                .collect(),
            base_acc: self.base_acc.map(f),
            tip: self.tip.map(f),
        }
    }
}

impl<S: Scalar> Joint<S> {
    /// The motion subspace S times a rate: (a ẋ, 0) revolute, (0, a ẋ) prismatic.
    fn motion<U: Lift<S>>(&self, rate: U) -> Motion<U> {
        let a = self.axis.a.map(|x| U::lift(x) * rate);
        let zero = [U::zero(); 3];
        match self.kind {
            JointKind::Revolute => Motion { ang: a, lin: zero },
            JointKind::Prismatic => Motion { ang: zero, lin: a },
        }
    }

    /// Sᵀ f: the generalized force the joint transmits.
    fn project<U: Lift<S>>(&self, f: &Force<U>) -> U {
        let a = self.axis.a.map(U::lift);
        match self.kind {
            JointKind::Revolute => dot(&a, &f.ang),
            JointKind::Prismatic => dot(&a, &f.lin),
        }
    }

    /// The body frame at q in the previous body's frame: placement ∘ joint motion.
    fn transform<U: Lift<S>>(&self, q: U) -> Transform<U> {
        let p = self.placement.map(U::lift);
        match self.kind {
            JointKind::Revolute => {
                let (s, c) = q.sin_cos();
                Transform {
                    rot: mat_mul(&p.rot, &self.axis.map(U::lift).rotation(s, c)),
                    trans: p.trans,
                }
            }
            JointKind::Prismatic => {
                let d = self.axis.a.map(|x| U::lift(x) * q);
                Transform {
                    rot: p.rot,
                    trans: p.act_point(&d),
                }
            }
        }
    }
}

impl<S: Scalar> SerialChain<S> {
    /// Number of joints n.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Body i's frame in body i − 1's frame (the root's for i = 0), at q.
    pub fn transforms<U: Lift<S>>(&self, q: &[U]) -> Vec<Transform<U>> {
        self.joints
            .iter()
            .zip(q)
            .map(|(j, &qi)| j.transform(qi))
            .collect()
    }

    /// Body i's frame in the root frame, at q (forward kinematics).
    pub fn frames<U: Lift<S>>(&self, q: &[U]) -> Vec<Transform<U>> {
        let mut out: Vec<Transform<U>> = Vec::with_capacity(self.dof());
        for x in self.transforms(q) {
            let next = match out.last() {
                Some(prev) => prev.compose(&x),
                None => x,
            };
            out.push(next);
        }
        out
    }

    /// The tip frame's origin in the root frame, m.
    pub fn tip_position<U: Lift<S>>(&self, q: &[U]) -> [U; 3] {
        let last = self.frames(q).pop().expect("a chain has a joint");
        last.act_point(&self.tip.trans.map(U::lift))
    }

    /// Recursive Newton–Euler: τ = M(q) q̈ + h(q, q̇), gravity included, armature·q̈ added.
    pub fn rnea<U: Lift<S>>(&self, q: &[U], qd: &[U], qdd: &[U]) -> Vec<U> {
        self.rnea_at(&self.transforms(q), Some(qd), Some(qdd), true)
    }

    /// h(q, q̇) = rnea(q, q̇, 0): Coriolis, centrifugal and gravity forces.
    pub fn bias<U: Lift<S>>(&self, q: &[U], qd: &[U]) -> Vec<U> {
        self.rnea_at(&self.transforms(q), Some(qd), None, true)
    }

    /// RNEA (Featherstone, *Rigid Body Dynamics Algorithms*, Table 5.1) on the body transforms
    /// `xs`, in the body frames: q̇ = 0 and q̈ = 0 when absent (their terms are not formed), and
    /// gravity as the root's acceleration −g when `gravity`.
    fn rnea_at<U: Lift<S>>(
        &self,
        xs: &[Transform<U>],
        qd: Option<&[U]>,
        qdd: Option<&[U]>,
        gravity: bool,
    ) -> Vec<U> {
        let n = self.dof();
        let zero = [U::zero(); 3];
        // velocity and acceleration of the previous body (the root: at rest, accelerating by −g)
        let mut v: Option<Motion<U>> = None;
        let mut a = Motion {
            ang: zero,
            lin: if gravity {
                self.base_acc.map(U::lift)
            } else {
                zero
            },
        };
        let mut f = Vec::with_capacity(n);
        for (i, (j, x)) in self.joints.iter().zip(xs).enumerate() {
            a = x.inv_act_motion(&a);
            if let Some(qdd) = qdd {
                a = a.add(&j.motion(qdd[i]));
            }
            if let Some(qd) = qd {
                let vj = j.motion(qd[i]);
                let vi = match v {
                    Some(vp) => x.inv_act_motion(&vp).add(&vj),
                    None => vj,
                };
                a = a.add(&vi.cross_motion(&vj));
                v = Some(vi);
            }
            let inertia = j.inertia.map(U::lift);
            let mut fi = inertia.apply(&a);
            if let Some(vi) = &v {
                fi = fi.add(&vi.cross_force(&inertia.apply(vi)));
            }
            f.push(fi);
        }
        let mut tau = vec![U::zero(); n];
        for i in (0..n).rev() {
            tau[i] = self.joints[i].project(&f[i]);
            if let Some(qdd) = qdd {
                tau[i] = tau[i] + U::lift(self.joints[i].armature) * qdd[i];
            }
            if i > 0 {
                let up = xs[i].act_force(&f[i]);
                f[i - 1] = f[i - 1].add(&up);
            }
        }
        tau
    }

    /// M(q) by the composite-rigid-body algorithm (Featherstone, Table 6.2), armature on the
    /// diagonal.
    pub fn mass<U: Lift<S>>(&self, q: &[U]) -> Mat<U> {
        self.crba_at(&self.transforms(q))
    }

    /// M(q) by columns rnea(q, 0, e_j) without gravity (a check of [`SerialChain::mass`]; n
    /// RNEA passes, several times its cost).
    pub fn mass_by_columns<U: Lift<S>>(&self, q: &[U]) -> Mat<U> {
        let n = self.dof();
        let xs = self.transforms(q);
        let cols: Vec<Vec<U>> = (0..n)
            .map(|j| {
                let e: Vec<U> = (0..n)
                    .map(|i| if i == j { U::one() } else { U::zero() })
                    .collect();
                self.rnea_at(&xs, None, Some(&e), false)
            })
            .collect();
        Mat::from_columns(n, &cols)
    }

    /// CRBA on the body transforms `xs`: composite inertias I_i^c = I_i + Σ_children X* I^c X⁻¹
    /// from the tip, then M_ii = S_iᵀ I_i^c S_i and M_ij = S_jᵀ (X* … X* I_i^c S_i) up the chain.
    fn crba_at<U: Lift<S>>(&self, xs: &[Transform<U>]) -> Mat<U> {
        let n = self.dof();
        let mut ic: Vec<Inertia<U>> = self.joints.iter().map(|j| j.inertia.map(U::lift)).collect();
        for i in (1..n).rev() {
            let up = xs[i].act_inertia(&ic[i]);
            ic[i - 1] = ic[i - 1].add(&up);
        }
        let mut m = Mat::zeros(n, n);
        for i in 0..n {
            let ji = &self.joints[i];
            let mut f = ic[i].apply(&ji.motion(U::one()));
            m.set(i, i, ji.project(&f) + U::lift(ji.armature));
            for k in (0..i).rev() {
                f = xs[k + 1].act_force(&f);
                let mik = self.joints[k].project(&f);
                m.set(i, k, mik);
                m.set(k, i, mik);
            }
        }
        m.named("m", "")
    }
}

impl<S: Scalar> Plant<S> for SerialChain<S> {
    fn n(&self) -> usize {
        2 * self.dof()
    }
    fn m(&self) -> usize {
        self.dof()
    }
    /// ẋ = (q̇, M⁻¹(u − h(q, q̇))), M⁻¹ applied by LDLᵀ (M is positive definite); the body
    /// transforms are computed once for both.
    fn f<U: Lift<S>>(&self, x: &[U], u: &[U]) -> Vec<U> {
        let k = self.dof();
        let (q, qd) = x.split_at(k);
        let xs = self.transforms(q);
        let h = self.rnea_at(&xs, Some(qd), None, true);
        let rhs: Vec<U> = u.iter().zip(&h).map(|(&a, &b)| a - b).collect();
        let qdd = ldlt_solve(&self.crba_at(&xs), &rhs);
        qd.iter().copied().chain(qdd).collect()
    }
}

impl<S: Scalar> Mechanical<S> for SerialChain<S> {
    fn inverse_dynamics<U: Lift<S>>(&self, q: &[U], qd: &[U], qdd: &[U]) -> Vec<U> {
        self.rnea(q, qd, qdd)
    }
    fn mass_matrix<U: Lift<S>>(&self, q: &[U]) -> Mat<U> {
        self.mass(q)
    }
    /// M(q) w by the RNEA with the acceleration w, no velocity and no gravity: the chain is
    /// rigid bodies and armatures (constant rotor inertias), so its velocity terms are the
    /// Christoffel terms of M.
    fn mass_times<U: Lift<S>>(&self, q: &[U], w: &[U]) -> Option<Vec<U>> {
        Some(self.rnea_at(&self.transforms(q), None, Some(w), false))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arm::ArmParams;
    use crate::narm::NLinkArm;

    /// The n-link arm as a chain: axes z, links along x, gravity along z (no torque about z).
    fn planar(arm: &NLinkArm<f64>) -> ChainParams {
        let n = arm.links();
        let links = (0..n)
            .map(|i| Link {
                joint: format!("j{i}"),
                kind: JointKind::Revolute,
                placement: Placement {
                    translation: [if i == 0 { 0.0 } else { arm.l[i - 1] }, 0.0, 0.0],
                    ..Placement::IDENTITY
                },
                axis: [0.0, 0.0, 1.0],
                mass: arm.m[i],
                com: [arm.r[i], 0.0, 0.0],
                // the x and y inertias do not act on a planar motion about z
                inertia: [[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, arm.j[i]]],
                armature: 0.0,
            })
            .collect();
        ChainParams {
            links,
            gravity: [0.0, 0.0, -9.81],
            tip: Placement {
                translation: [arm.l[n - 1], 0.0, 0.0],
                ..Placement::IDENTITY
            },
        }
    }

    /// Uniform in [-2, 2) (xorshift).
    fn sample(state: &mut u64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|_| {
                *state ^= *state << 13;
                *state ^= *state >> 7;
                *state ^= *state << 17;
                (*state >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
            })
            .collect()
    }

    fn assert_close(a: &[f64], b: &[f64], what: &str) {
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() < 1e-12, "{what}: {a:?} vs {b:?}");
        }
    }

    #[test]
    fn planar_chain_equals_the_n_link_arm() {
        let mut rng = 0x2545_f491_4f6c_dd1d;
        for n in [2, 3] {
            let arm = NLinkArm::uniform(n);
            let chain = planar(&arm).model::<f64>();
            for _ in 0..20 {
                let (q, qd, qdd, u) = (
                    sample(&mut rng, n),
                    sample(&mut rng, n),
                    sample(&mut rng, n),
                    sample(&mut rng, n),
                );
                let x: Vec<f64> = q.iter().chain(&qd).copied().collect();
                assert_close(&chain.f(&x, &u), &arm.f(&x, &u), "f");
                assert_close(&chain.mass(&q).values(), &arm.mass(&q).values(), "M");
                assert_close(&chain.rnea(&q, &qd, &qdd), &arm.rnea(&q, &qd, &qdd), "rnea");
                // the tip at Σ l_k (cos φ_k, sin φ_k), φ_k = q_1 + … + q_k
                let mut phi = 0.0;
                let mut tip = [0.0; 3];
                for k in 0..n {
                    phi += q[k];
                    tip[0] += arm.l[k] * phi.cos();
                    tip[1] += arm.l[k] * phi.sin();
                }
                assert_close(&chain.tip_position(&q), &tip, "tip");
            }
        }
    }

    #[test]
    fn two_links_equal_the_rigid_body_paper_arm() {
        let p = ArmParams {
            rigid_body: true,
            ..ArmParams::paper()
        };
        let arm = p.model::<f64>();
        let chain = planar(&NLinkArm {
            m: p.m.to_vec(),
            l: p.l.to_vec(),
            r: p.r.to_vec(),
            j: p.j.to_vec(),
        })
        .model::<f64>();
        let mut rng = 0x9e37_79b9_7f4a_7c15;
        for _ in 0..20 {
            let (x, u) = (sample(&mut rng, 4), sample(&mut rng, 2));
            assert_close(&chain.f(&x, &u), &arm.f(&x, &u), "f");
        }
    }
}
