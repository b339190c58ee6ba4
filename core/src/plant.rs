//! Plants and their linearization along a reference, (53)–(55).
//!
//! A [`Plant`] is `ẋ = f(x, u)` with parameters of scalar type `S`, evaluated on any [`Lift`]
//! of `S`. [`linearize`] runs `f` on jets of dual numbers: seeding the ε part of input j makes the
//! ε part of the output the column j of `[A(t) | B(t)]`, as a Taylor jet in t — exact
//! derivatives in both x and t, no finite differences. A [`Mechanical`] plant with
//! x = (q, q̇), u = generalized forces gives the reference input u*(t) by inverse dynamics, and
//! its A(t), B(t) in closed form by [`linearize_mechanical`], from inverse dynamics alone.

use crate::jet::Jet;
use crate::linalg::{Ldlt, Mat};
use crate::real::{Real, Scalar};
use nalgebra::{Const, U1};
use num_dual::{Dual, DualSVec};

/// A [`Real`] that parameters of scalar type `S` can be embedded in.
pub trait Lift<S>: Real {
    fn lift(s: S) -> Self;
}

impl<S: Scalar> Lift<S> for S {
    fn lift(s: S) -> Self {
        s
    }
}

impl<S: Scalar> Lift<S> for Dual<S> {
    fn lift(s: S) -> Self {
        Dual::from_re(s)
    }
}

impl<S: Scalar, const N: usize> Lift<S> for Jet<S, N> {
    fn lift(s: S) -> Self {
        Jet::constant(s)
    }
}

impl<S: Scalar, const N: usize> Lift<S> for Jet<Dual<S>, N> {
    fn lift(s: S) -> Self {
        Jet::constant(Dual::from_re(s))
    }
}

impl<S: Scalar, const K: usize> Lift<S> for DualSVec<S, K>
where
    DualSVec<S, K>: Scalar,
{
    fn lift(s: S) -> Self {
        DualSVec::from_re(s)
    }
}

impl<S: Scalar, const K: usize, const N: usize> Lift<S> for Jet<DualSVec<S, K>, N>
where
    DualSVec<S, K>: Scalar,
{
    fn lift(s: S) -> Self {
        Jet::constant(DualSVec::from_re(s))
    }
}

/// ẋ = f(x, u): the design model.
pub trait Plant<S: Scalar> {
    /// State dimension n.
    fn n(&self) -> usize;
    /// Input dimension m.
    fn m(&self) -> usize;
    /// The right-hand side f(x, u).
    fn f<U: Lift<S>>(&self, x: &[U], u: &[U]) -> Vec<U>;
}

/// A mechanical plant: x = (q, q̇), n = 2·dof, u = generalized forces (m = dof).
pub trait Mechanical<S: Scalar>: Plant<S> {
    /// Degrees of freedom.
    fn dof(&self) -> usize {
        self.m()
    }
    /// u = M(q) q̈ + C(q, q̇) q̇ (the design model's inverse dynamics, friction-free).
    fn inverse_dynamics<U: Lift<S>>(&self, q: &[U], qd: &[U], qdd: &[U]) -> Vec<U>;
    /// The mass matrix M(q), with f = (q̇, M⁻¹(u − C q̇)).
    fn mass_matrix<U: Lift<S>>(&self, q: &[U]) -> Mat<U>;
    /// M(q) w, for a plant whose velocity terms are those of its mass matrix (a Lagrangian plant
    /// with kinetic energy ½ q̇ᵀ M(q) q̇ and no other velocity dependence: rigid bodies, constant
    /// rotor inertias). Then C q̇ is made of the Christoffel symbols of M and
    /// ∂τ/∂q̇ = Ṁ + P − Pᵀ with P = ∂(M(q) w)/∂q at w = q̇ ([`crate::closed_form`]), fewer
    /// operations than the derivative of the inverse dynamics in q̇. `None` (the default): the
    /// plant makes no such claim, and ∂τ/∂q̇ comes from the inverse dynamics.
    fn mass_times<U: Lift<S>>(&self, _q: &[U], _w: &[U]) -> Option<Vec<U>> {
        None
    }
    /// The letter of the generalized coordinates in names (`q1_ref`, `th1_ref_dot`, …).
    fn coordinate(&self) -> &'static str {
        "q"
    }
}

/// The rows μ1+…+μi of R⁻¹ (8) of a mechanical plant, from its structure: with
/// B = [0; M⁻¹] and A = [[0, I], [·, ·]], each b_k = [0; φ_k], b_k¹ = [φ_k; ·], so R with its
/// columns reordered is [[0, Φ], [Φ, Ψ]], Φ = M⁻¹, whose inverse has the rows [Φ⁻¹, 0] = [M, 0]
/// where (8) reads. Hence row i is [M_i(q*), 0] and μ = (2, …, 2): no inverse is formed.
/// `numeric::analyze` checks this against the general rows at the sample point before using it.
pub fn mass_rows<S: Scalar, P: Mechanical<S>, const N: usize>(
    plant: &P,
    q: &[Jet<S, N>],
) -> Vec<Vec<Jet<S, N>>> {
    let m = plant.mass_matrix(q);
    let dof = q.len();
    (0..dof)
        .map(|i| {
            (0..dof)
                .map(|j| m.get(i, j))
                .chain((0..dof).map(|_| Jet::cst(0.0)))
                .collect()
        })
        .collect()
}

/// The reference of a mechanical plant from joint jets q*(t): x* = (q*, q̇*), u* = ID(q*, q̇*, q̈*).
pub fn mechanical_reference<S: Scalar, P: Mechanical<S>, const N: usize>(
    plant: &P,
    q: &[Jet<S, N>],
) -> (Vec<Jet<S, N>>, Vec<Jet<S, N>>) {
    let c = plant.coordinate();
    let name = |js: &[Jet<S, N>], dots: &str| -> Vec<Jet<S, N>> {
        let js = js.iter().enumerate();
        js.map(|(i, j)| j.named_with("", || format!("{c}{}_ref{dots}", i + 1)))
            .collect()
    };
    let q = name(q, "");
    let qd: Vec<_> = name(&q.iter().map(|j| j.deriv()).collect::<Vec<_>>(), "_dot");
    let qdd: Vec<_> = name(&qd.iter().map(|j| j.deriv()).collect::<Vec<_>>(), "_ddot");
    Jet::<S, N>::section("mass matrix M(q*) and reference input u* = M(q*) q̈* + C(q*, q̇*) q̇*");
    let us = plant.inverse_dynamics(&q, &qd, &qdd);
    let us = us.iter().enumerate();
    let us = us.map(|(i, u)| u.named_with("", || format!("u{}_ref", i + 1)));
    let xs = q.iter().chain(qd.iter()).copied().collect();
    (xs, us.collect())
}

/// A(t) = ∂f/∂x and B(t) = ∂f/∂u along (x*(t), u*(t)), as matrices of jets (55).
pub fn linearize<S: Scalar, P: Plant<S>, const N: usize>(
    plant: &P,
    xs: &[Jet<S, N>],
    us: &[Jet<S, N>],
) -> (Mat<Jet<S, N>>, Mat<Jet<S, N>>) {
    let (n, m) = (plant.n(), plant.m());
    Jet::<S, N>::section("linearization A(t), B(t) (54)–(55): f on dual numbers over jets");
    let lift = |j: &Jet<S, N>| j.map(Dual::from_re);
    let mut cols: Vec<Vec<Jet<S, N>>> = Vec::with_capacity(n + m);
    for seed in 0..n + m {
        let mut x: Vec<Jet<Dual<S>, N>> = xs.iter().map(lift).collect();
        let mut u: Vec<Jet<Dual<S>, N>> = us.iter().map(lift).collect();
        let v = if seed < n {
            &mut x[seed]
        } else {
            &mut u[seed - n]
        };
        *v = *v + Jet::constant(Dual::new(S::zero(), S::one()));
        let fx = plant.f(&x, &u);
        cols.push(fx.iter().map(|j| j.map(|d| d.eps)).collect());
    }
    let a = Mat::from_columns(n, &cols[..n]).named("a", "(55)");
    let b = Mat::from_columns(n, &cols[n..]).named("b", "(55)");
    (a, b)
}

/// Directions one pass of [`linearize_mechanical`] carries (dual numbers with a vector part).
pub const DIRECTIONS: usize = 7;

/// A(t), B(t) (55) of a mechanical plant along the reference q*(t), in closed form: the
/// linearization (54) of f = (q̇, M(q)⁻¹(u − h(q, q̇))) at x* = (q*, q̇*), u* = τ(q*, q̇*, q̈*)
/// ([`mechanical_reference`]), τ the inverse dynamics, is
///
/// A = [[0, I], [−M⁻¹ ∂τ/∂q, −M⁻¹ ∂τ/∂q̇]], B = [0; M⁻¹],
///
/// with M = M(q*) and ∂τ/∂q, ∂τ/∂q̇ the derivatives of q ↦ τ(q, q̇, q̈*), q̇ ↦ τ(q, q̇, q̈*)
/// at (q*, q̇*). This is exact, not an approximation: writing f₂ = M⁻¹(u − h), the derivative
/// of M⁻¹ in q_j gives −M⁻¹ (∂M/∂q_j) M⁻¹(u* − h) = −M⁻¹ (∂M/∂q_j) q̈*, because at u = u* the
/// plant accelerates by exactly q̈*; so ∂f₂/∂q = −M⁻¹ (∂h/∂q + (∂M/∂q) q̈*) = −M⁻¹ ∂τ/∂q, and
/// likewise in q̇ (M does not depend on q̇). The same A, B as [`linearize`], but the 2·dof
/// directions (q, q̇) are carried by vector dual numbers over jets, [`DIRECTIONS`] per pass of
/// inverse dynamics (two passes for 7 joints), instead of 3·dof passes of f (no mass matrix,
/// no solve in the passes); M is factored once by LDLᵀ and applied to every column.
///
/// The derivatives of τ are valid to the order of q̈*, and a jet's coefficient k depends on the
/// coefficients ≤ k of the inputs only, so the passes run on jets truncated to that order: the
/// same coefficients, fewer of them. The lengths, and whether a dual number's vector part is
/// present, are structural (never values): it traces.
pub fn linearize_mechanical<S: Scalar, P: Mechanical<S>, const N: usize>(
    plant: &P,
    q: &[Jet<S, N>],
) -> (Mat<Jet<S, N>>, Mat<Jet<S, N>>)
where
    DualSVec<S, DIRECTIONS>: Scalar,
{
    let k = q.len();
    Jet::<S, N>::section("linearization A(t), B(t) (54)–(55): ∂τ/∂q, ∂τ/∂q̇ and M⁻¹");
    let qd: Vec<_> = q.iter().map(|j| j.deriv()).collect();
    let qdd: Vec<_> = qd.iter().map(|j| j.deriv()).collect();
    let len = qdd.iter().map(Jet::len).min().unwrap_or(N);
    let lift = |js: &[Jet<S, N>]| -> Vec<Jet<DualSVec<S, DIRECTIONS>, N>> {
        js.iter()
            .map(|j| j.truncate(len).map(DualSVec::from_re))
            .collect()
    };
    let (q0, qd0, qdd0) = (lift(q), lift(&qd), lift(&qdd));
    let ldlt = Ldlt::new(&plant.mass_matrix(q));
    // column j of [A | B]: the upper block is that of x ↦ q̇, the lower M⁻¹ times a column
    let zero = || Jet::cst(0.0);
    let unit = |i: usize, j: usize| Jet::cst(if i == j { 1.0 } else { 0.0 });
    let mut a_cols = Vec::with_capacity(2 * k);
    for first in (0..2 * k).step_by(DIRECTIONS) {
        let width = DIRECTIONS.min(2 * k - first);
        let (mut x, mut v) = (q0.clone(), qd0.clone());
        for r in 0..width {
            let seed = Jet::constant(DualSVec::from_re(S::zero()).derivative(r));
            let j = first + r;
            if j < k {
                x[j] = x[j] + seed;
            } else {
                v[j - k] = v[j - k] + seed;
            }
        }
        let tau = plant.inverse_dynamics(&x, &v, &qdd0);
        for r in 0..width {
            let j = first + r;
            let dtau: Vec<Jet<S, N>> = tau
                .iter()
                .map(|t| -t.map(|d| d.eps.unwrap_generic(Const::<DIRECTIONS>, U1)[r]))
                .collect();
            let upper = (0..k).map(|i| if j < k { zero() } else { unit(i, j - k) });
            a_cols.push(upper.chain(ldlt.solve(&dtau)).collect());
        }
    }
    let b_cols: Vec<Vec<Jet<S, N>>> = (0..k)
        .map(|j| {
            let e: Vec<_> = (0..k).map(|i| unit(i, j)).collect();
            (0..k).map(|_| zero()).chain(ldlt.solve(&e)).collect()
        })
        .collect();
    (
        Mat::from_columns(2 * k, &a_cols).named("a", "(55)"),
        Mat::from_columns(2 * k, &b_cols).named("b", "(55)"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ẋ = x² u: A = 2 x u, B = x².
    struct Toy;
    impl Plant<f64> for Toy {
        fn n(&self) -> usize {
            1
        }
        fn m(&self) -> usize {
            1
        }
        fn f<U: Lift<f64>>(&self, x: &[U], u: &[U]) -> Vec<U> {
            vec![x[0] * x[0] * u[0]]
        }
    }

    #[test]
    fn linearize_gives_exact_jets() {
        // x*(t) = t around t = 2, u* = 3.
        let xs = [Jet::<f64, 4>::variable(2.0)];
        let us = [Jet::<f64, 4>::constant(3.0)];
        let (a, b) = linearize(&Toy, &xs, &us);
        // A(t) = 6t: value 12, derivative 6.
        assert_eq!(a.get(0, 0).re(), 12.0);
        assert_eq!(a.get(0, 0).derivative(1), 6.0);
        // B(t) = t²: 4, 4, 2.
        let bj = b.get(0, 0);
        assert_eq!(
            (bj.re(), bj.derivative(1), bj.derivative(2)),
            (4.0, 4.0, 2.0)
        );
    }
}
