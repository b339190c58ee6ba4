//! Plants and their linearization along a reference, (53)–(55).
//!
//! A [`Plant`] is `ẋ = f(x, u)` with parameters of scalar type `S`, evaluated on any [`Lift`]
//! of `S`. [`linearize`] runs `f` on jets of dual numbers: seeding the ε part of input j makes the
//! ε part of the output the column j of `[A(t) | B(t)]`, as a Taylor jet in t — exact
//! derivatives in both x and t, no finite differences. A [`Mechanical`] plant with
//! x = (q, q̇), u = generalized forces gives the reference input u*(t) by inverse dynamics.

use crate::jet::Jet;
use crate::linalg::Mat;
use crate::real::{Real, Scalar};
use num_dual::Dual;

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
    let qd: Vec<_> = q.iter().map(|j| j.deriv()).collect();
    let qdd: Vec<_> = qd.iter().map(|j| j.deriv()).collect();
    let us = plant.inverse_dynamics(q, &qd, &qdd);
    let xs = q.iter().chain(qd.iter()).copied().collect();
    (xs, us)
}

/// A(t) = ∂f/∂x and B(t) = ∂f/∂u along (x*(t), u*(t)), as matrices of jets (55).
pub fn linearize<S: Scalar, P: Plant<S>, const N: usize>(
    plant: &P,
    xs: &[Jet<S, N>],
    us: &[Jet<S, N>],
) -> (Mat<Jet<S, N>>, Mat<Jet<S, N>>) {
    let (n, m) = (plant.n(), plant.m());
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
    let a = Mat::from_columns(n, &cols[..n]);
    let b = Mat::from_columns(n, &cols[n..]);
    (a, b)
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
