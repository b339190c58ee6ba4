//! Spatial vector algebra (Featherstone, *Rigid Body Dynamics Algorithms*, 2008, ch. 2), generic
//! over the scalar and branch-free, for [`crate::chain`].
//!
//! - [`Motion`] (ω, v) and [`Force`] (n, f): 6-vectors, angular part first, both expressed in
//!   some frame at its origin; [`Motion::cross_motion`] is crm (v×), [`Motion::cross_force`] is
//!   crf (v×*), (2.31)–(2.32).
//! - [`Transform`] (R, p), Pinocchio's convention: a point with coordinates x in the child frame
//!   has coordinates R x + p in the parent frame. Its actions on motion and force vectors
//!   (`act_*` child → parent, `inv_act_*` parent → child) are Featherstone's X and X* (2.24)
//!   applied as two 3×3 rotations and a cross product, never as 6×6 matrices.
//! - [`Inertia`] (m, h = m c, I_o): the spatial inertia (2.62) with I_o the rotational inertia
//!   about the frame origin, applied to a motion vector without forming it, and re-expressed in a
//!   parent frame by [`Transform::act_inertia`] (what the composite-rigid-body algorithm needs).
//! - [`Axis`]: the constants of Rodrigues' formula R(a, q) = cos q (I − a aᵀ) + a aᵀ + sin q \[a\]×
//!   for a unit axis a, evaluated from one `sin_cos`.
//!
//! Sparsity: the code multiplies by the model's constants as scalars (lifted constants), so when
//! they are exact constants the generator's folding removes every product with a 0 and every
//! factor 1. Rodrigues' diagonal is written c·(1 − a_j²) + a_j², which folds to c or 1 when a_j
//! is 0 or 1: an axis along z gives [[c, −s, 0], [s, c, 0], [0, 0, 1]] with no arithmetic
//! (likewise x and y), and a zero offset or centre of mass costs nothing.

use crate::real::Real;

/// A 3-vector.
pub type Vec3<T> = [T; 3];
/// A 3×3 matrix, row-major.
pub type Mat3<T> = [[T; 3]; 3];

/// a × b.
pub fn cross<T: Real>(a: &Vec3<T>, b: &Vec3<T>) -> Vec3<T> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// a · b.
pub fn dot<T: Real>(a: &Vec3<T>, b: &Vec3<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// a + b.
pub fn add<T: Real>(a: &Vec3<T>, b: &Vec3<T>) -> Vec3<T> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// a − b.
pub fn sub<T: Real>(a: &Vec3<T>, b: &Vec3<T>) -> Vec3<T> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// a · s.
pub fn scale<T: Real>(a: &Vec3<T>, s: T) -> Vec3<T> {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// R x.
pub fn mat_vec<T: Real>(r: &Mat3<T>, x: &Vec3<T>) -> Vec3<T> {
    [dot(&r[0], x), dot(&r[1], x), dot(&r[2], x)]
}

/// Rᵀ x.
pub fn mat_tr_vec<T: Real>(r: &Mat3<T>, x: &Vec3<T>) -> Vec3<T> {
    core::array::from_fn(|k| r[0][k] * x[0] + r[1][k] * x[1] + r[2][k] * x[2])
}

/// A B.
pub fn mat_mul<T: Real>(a: &Mat3<T>, b: &Mat3<T>) -> Mat3<T> {
    core::array::from_fn(|i| {
        core::array::from_fn(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j])
    })
}

fn map3<T: Copy, U>(a: &Vec3<T>, f: impl Fn(T) -> U) -> Vec3<U> {
    [f(a[0]), f(a[1]), f(a[2])]
}

fn map33<T: Copy, U>(a: &Mat3<T>, f: impl Fn(T) -> U) -> Mat3<U> {
    [map3(&a[0], &f), map3(&a[1], &f), map3(&a[2], &f)]
}

/// A motion vector (ω, v): angular velocity and the linear velocity of the point at the origin.
#[derive(Clone, Copy, Debug)]
pub struct Motion<T> {
    pub ang: Vec3<T>,
    pub lin: Vec3<T>,
}

/// A force vector (n, f): the moment about the origin and the resultant force.
#[derive(Clone, Copy, Debug)]
pub struct Force<T> {
    pub ang: Vec3<T>,
    pub lin: Vec3<T>,
}

impl<T: Real> Motion<T> {
    pub fn add(&self, o: &Self) -> Self {
        Self {
            ang: add(&self.ang, &o.ang),
            lin: add(&self.lin, &o.lin),
        }
    }

    /// crm: self × m = (ω × ω_m, ω × v_m + v × ω_m).
    pub fn cross_motion(&self, m: &Motion<T>) -> Motion<T> {
        Motion {
            ang: cross(&self.ang, &m.ang),
            lin: add(&cross(&self.ang, &m.lin), &cross(&self.lin, &m.ang)),
        }
    }

    /// crf: self ×* f = (ω × n + v × f, ω × f).
    pub fn cross_force(&self, f: &Force<T>) -> Force<T> {
        Force {
            ang: add(&cross(&self.ang, &f.ang), &cross(&self.lin, &f.lin)),
            lin: cross(&self.ang, &f.lin),
        }
    }
}

impl<T: Real> Force<T> {
    pub fn add(&self, o: &Self) -> Self {
        Self {
            ang: add(&self.ang, &o.ang),
            lin: add(&self.lin, &o.lin),
        }
    }
}

/// A rigid transform (R, p): child coordinates x ↦ parent coordinates R x + p.
#[derive(Clone, Copy, Debug)]
pub struct Transform<T> {
    pub rot: Mat3<T>,
    pub trans: Vec3<T>,
}

impl<T: Real> Transform<T> {
    /// The entries mapped by `f` (to lift a model's constants into the scalar of a computation).
    pub fn map<U>(&self, f: impl Fn(T) -> U) -> Transform<U> {
        Transform {
            rot: map33(&self.rot, &f),
            trans: map3(&self.trans, &f),
        }
    }

    /// self ∘ o: (R R_o, R p_o + p), o's child frame → self's parent frame.
    pub fn compose(&self, o: &Self) -> Self {
        Self {
            rot: mat_mul(&self.rot, &o.rot),
            trans: add(&mat_vec(&self.rot, &o.trans), &self.trans),
        }
    }

    /// A point: R x + p.
    pub fn act_point(&self, x: &Vec3<T>) -> Vec3<T> {
        add(&mat_vec(&self.rot, x), &self.trans)
    }

    /// A motion vector from child to parent coordinates: (R ω, R v + p × R ω).
    pub fn act_motion(&self, m: &Motion<T>) -> Motion<T> {
        let ang = mat_vec(&self.rot, &m.ang);
        let lin = add(&mat_vec(&self.rot, &m.lin), &cross(&self.trans, &ang));
        Motion { ang, lin }
    }

    /// A motion vector from parent to child coordinates: (Rᵀ ω, Rᵀ (v − p × ω)).
    pub fn inv_act_motion(&self, m: &Motion<T>) -> Motion<T> {
        Motion {
            ang: mat_tr_vec(&self.rot, &m.ang),
            lin: mat_tr_vec(&self.rot, &sub(&m.lin, &cross(&self.trans, &m.ang))),
        }
    }

    /// A force vector from child to parent coordinates: (R n + p × R f, R f).
    pub fn act_force(&self, f: &Force<T>) -> Force<T> {
        let lin = mat_vec(&self.rot, &f.lin);
        let ang = add(&mat_vec(&self.rot, &f.ang), &cross(&self.trans, &lin));
        Force { ang, lin }
    }

    /// A force vector from parent to child coordinates: (Rᵀ (n − p × f), Rᵀ f).
    pub fn inv_act_force(&self, f: &Force<T>) -> Force<T> {
        Force {
            ang: mat_tr_vec(&self.rot, &sub(&f.ang, &cross(&self.trans, &f.lin))),
            lin: mat_tr_vec(&self.rot, &f.lin),
        }
    }

    /// A spatial inertia from child to parent coordinates (X* I X⁻¹): m, h' = R h + m p, and
    /// I_o' = R I_o Rᵀ + (p · (R h + h')) 1 − p (R h)ᵀ − h' pᵀ (the parallel-axis theorem for a
    /// moved origin, summed over the body's mass elements).
    pub fn act_inertia(&self, i: &Inertia<T>) -> Inertia<T> {
        let r = &self.rot;
        let p = &self.trans;
        let hr = mat_vec(r, &i.h);
        let h = add(&hr, &scale(p, i.mass));
        // R I_o, then (R I_o) Rᵀ on the upper triangle only (the result is symmetric).
        let ri = mat_mul(r, &i.rot);
        let shift = dot(p, &add(&hr, &h));
        let mut rot = [[T::zero(); 3]; 3];
        for j in 0..3 {
            for k in j..3 {
                let mut v = dot(&ri[j], &r[k]) - p[j] * hr[k] - h[j] * p[k];
                if j == k {
                    v = v + shift;
                }
                rot[j][k] = v;
                rot[k][j] = v;
            }
        }
        Inertia {
            mass: i.mass,
            h,
            rot,
        }
    }
}

/// A spatial inertia about the frame origin: mass m, first moment h = m c (c the centre of
/// mass), rotational inertia I_o about the origin (symmetric).
#[derive(Clone, Copy, Debug)]
pub struct Inertia<T> {
    pub mass: T,
    pub h: Vec3<T>,
    pub rot: Mat3<T>,
}

impl<T: Real> Inertia<T> {
    /// From mass, centre of mass c and inertia I_c about c (frame axes):
    /// h = m c, I_o = I_c + (h · c) 1 − h cᵀ (parallel axes).
    pub fn from_com(mass: T, com: &Vec3<T>, inertia: &Mat3<T>) -> Self {
        let h = scale(com, mass);
        let hc = dot(&h, com);
        let rot = core::array::from_fn(|j| {
            core::array::from_fn(|k| {
                let v = inertia[j][k] - h[j] * com[k];
                if j == k {
                    v + hc
                } else {
                    v
                }
            })
        });
        Self { mass, h, rot }
    }

    /// The ten inertial parameters in Pinocchio's order (`Inertia::toDynamicParameters`):
    /// `[m, h_x, h_y, h_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]`, h = m c, I about the origin.
    pub fn parameters(&self) -> [T; 10] {
        let (h, r) = (&self.h, &self.rot);
        [
            self.mass, h[0], h[1], h[2], r[0][0], r[0][1], r[1][1], r[0][2], r[1][2], r[2][2],
        ]
    }

    /// The inverse of [`Inertia::parameters`] (I symmetric by construction).
    pub fn from_parameters(p: &[T; 10]) -> Self {
        let [m, hx, hy, hz, ixx, ixy, iyy, ixz, iyz, izz] = *p;
        Self {
            mass: m,
            h: [hx, hy, hz],
            rot: [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]],
        }
    }

    /// The entries mapped by `f`.
    pub fn map<U>(&self, f: impl Fn(T) -> U) -> Inertia<U> {
        Inertia {
            mass: f(self.mass),
            h: map3(&self.h, &f),
            rot: map33(&self.rot, &f),
        }
    }

    /// I v = (I_o ω + h × v, m v − h × ω): the momentum of the body moving with v.
    pub fn apply(&self, v: &Motion<T>) -> Force<T> {
        Force {
            ang: add(&mat_vec(&self.rot, &v.ang), &cross(&self.h, &v.lin)),
            lin: sub(&scale(&v.lin, self.mass), &cross(&self.h, &v.ang)),
        }
    }

    /// The inertia of two bodies rigidly joined (both expressed in the same frame).
    pub fn add(&self, o: &Self) -> Self {
        Self {
            mass: self.mass + o.mass,
            h: add(&self.h, &o.h),
            rot: core::array::from_fn(|j| add(&self.rot[j], &o.rot[j])),
        }
    }
}

/// A unit axis a with the constants of Rodrigues' formula: a, a aᵀ and 1 − a_j².
#[derive(Clone, Copy, Debug)]
pub struct Axis<T> {
    pub a: Vec3<T>,
    /// a aᵀ.
    outer: Mat3<T>,
    /// 1 − a_j², the diagonal of I − a aᵀ.
    comp: Vec3<T>,
}

impl<T: Real> Axis<T> {
    /// From a unit vector (not normalized here).
    pub fn new(a: Vec3<T>) -> Self {
        Self {
            a,
            outer: core::array::from_fn(|j| scale(&a, a[j])),
            comp: map3(&a, |x| T::one() - x * x),
        }
    }

    /// The entries mapped by `f`.
    pub fn map<U>(&self, f: impl Fn(T) -> U) -> Axis<U> {
        Axis {
            a: map3(&self.a, &f),
            outer: map33(&self.outer, &f),
            comp: map3(&self.comp, &f),
        }
    }

    /// R(a, q) from (sin q, cos q): cos q (I − a aᵀ) + a aᵀ + sin q \[a\]×; the diagonal is
    /// c (1 − a_j²) + a_j², the off-diagonal (1 − c) a_j a_k ± s a_l.
    pub fn rotation(&self, s: T, c: T) -> Mat3<T> {
        let t = T::one() - c;
        let (a, o) = (&self.a, &self.outer);
        let sa = scale(a, s);
        [
            [
                c * self.comp[0] + o[0][0],
                t * o[0][1] - sa[2],
                t * o[0][2] + sa[1],
            ],
            [
                t * o[1][0] + sa[2],
                c * self.comp[1] + o[1][1],
                t * o[1][2] - sa[0],
            ],
            [
                t * o[2][0] - sa[1],
                t * o[2][1] + sa[0],
                c * self.comp[2] + o[2][2],
            ],
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &[f64], b: &[f64]) {
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() < 1e-13, "{a:?} vs {b:?}");
        }
    }

    fn unit(v: [f64; 3]) -> [f64; 3] {
        let n = dot(&v, &v).sqrt();
        scale(&v, 1.0 / n)
    }

    #[test]
    fn rodrigues_is_a_rotation_about_the_axis() {
        let a = unit([0.3, -0.5, 0.8]);
        let (s, c) = 0.7f64.sin_cos();
        let r = Axis::new(a).rotation(s, c);
        // orthonormal, fixes the axis, rotates a perpendicular vector by q
        let rrt = mat_mul(
            &r,
            &core::array::from_fn(|i| core::array::from_fn(|j| r[j][i])),
        );
        close(
            &rrt.concat(),
            &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        );
        close(&mat_vec(&r, &a), &a);
        let u = unit(cross(&a, &[1.0, 0.0, 0.0]));
        let ru = mat_vec(&r, &u);
        close(&[dot(&u, &ru)], &[c]);
        close(&cross(&u, &ru), &scale(&a, s));
        // about z: [[c, −s, 0], [s, c, 0], [0, 0, 1]]
        let rz = Axis::new([0.0, 0.0, 1.0]).rotation(s, c);
        close(&rz.concat(), &[c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0]);
    }

    #[test]
    fn actions_are_consistent() {
        let x = Transform {
            rot: Axis::new(unit([1.0, 2.0, -0.5])).rotation(0.4f64.sin(), 0.4f64.cos()),
            trans: [0.3, -0.2, 0.9],
        };
        let m = Motion {
            ang: [0.1, -0.7, 0.4],
            lin: [1.2, 0.3, -0.6],
        };
        let f = Force {
            ang: [0.5, 0.2, -1.1],
            lin: [-0.4, 0.8, 0.6],
        };
        // inverse actions undo the actions
        let mm = x.inv_act_motion(&x.act_motion(&m));
        close(&[mm.ang, mm.lin].concat(), &[m.ang, m.lin].concat());
        let ff = x.inv_act_force(&x.act_force(&f));
        close(&[ff.ang, ff.lin].concat(), &[f.ang, f.lin].concat());
        // power is invariant: (X m) · (X* f) = m · f
        let (xm, xf) = (x.act_motion(&m), x.act_force(&f));
        let power = |m: &Motion<f64>, f: &Force<f64>| dot(&m.ang, &f.ang) + dot(&m.lin, &f.lin);
        close(&[power(&xm, &xf)], &[power(&m, &f)]);
        // an inertia re-expressed in the parent maps transformed motions to transformed forces
        let i = Inertia::from_com(
            2.0,
            &[0.1, 0.2, -0.3],
            &[[0.3, 0.01, 0.02], [0.01, 0.2, -0.03], [0.02, -0.03, 0.25]],
        );
        let a = x.act_inertia(&i).apply(&xm);
        let b = x.act_force(&i.apply(&m));
        close(&[a.ang, a.lin].concat(), &[b.ang, b.lin].concat());
        // v ×* (I v) is the rate of momentum: crf and crm are dual, (v× m)·f = −m·(v×* f)
        let v = Motion {
            ang: [0.2, 0.1, -0.3],
            lin: [0.0, 0.5, 0.1],
        };
        close(
            &[power(&v.cross_motion(&m), &f)],
            &[-power(&m, &v.cross_force(&f))],
        );
    }
}
