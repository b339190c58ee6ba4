//! STEP 2–5 in closed form for a mechanical plant: the gains from M, Ṁ, M̈ along the reference
//! and the partial derivatives of the inverse dynamics, with no matrix of jets and no
//! recursion over A(t).
//!
//! For x = (q, q̇), u = τ, f = (q̇, M⁻¹(u − h)), μ = (2, …, 2) and the rows of R⁻¹ that (8)
//! reads are [M_i, 0] ([`crate::plant::mass_rows`]). With A = [[0, I], [A₂₁, A₂₂]],
//! M A₂₁ = −∂τ/∂q and M A₂₂ = −∂τ/∂q̇ ([`crate::plant::linearize_mechanical`]), the
//! recursion (16) c̃^(k+1) = c̃^k A + d/dt c̃^k gives, row i, with λ_i of (9):
//!
//! - c̃_i⁰ = λ_i [M_i, 0],
//! - c̃_i¹ = λ_i [Ṁ_i, M_i],
//! - c̃_i² = λ_i [M̈_i − (∂τ/∂q)_i, 2 Ṁ_i − (∂τ/∂q̇)_i],
//!
//! so T has the rows c̃_i⁰, c̃_i¹ (25), Ṫ the rows λ_i [Ṁ_i, 0], λ_i [M̈_i, Ṁ_i],
//! D_i = α_0^i c̃_i⁰ + α_1^i c̃_i¹ + c̃_i² (15), and Λ_ij = c̃_i¹ b_j = λ_i δ_ij (13), exactly:
//! M⁻¹ appears only in the outputs A and B themselves. The same numbers as
//! [`crate::placement::try_place_rows`] on the mechanical rows, to round-off (a test), for a
//! fraction of the work: M to second order in t, and ∂τ/∂q, ∂τ/∂q̇ as values. For a plant
//! whose velocity terms are the Christoffel terms of M (a serial chain,
//! [`crate::plant::Mechanical::mass_times`]), ∂τ/∂q̇ = Ṁ + P − Pᵀ with P = ∂(M q̇*)/∂q
//! ([`inverse_dynamics_partials_along`]): dual numbers in q only, a quarter fewer operations
//! in the gains of Panda than dual numbers in q and q̇.
//!
//! Generic over the scalar and free of value-dependent branches, so it traces. Traced, its
//! phases are sections of the generated code and its quantities carry names
//! ([`crate::real::Real::named_eq`]): `m12`, `m12_dot`, `m12_ddot`, `u1_ref`, `dtau_dq12`,
//! `a8_1`, `t1_1`, `c1_2_3` (c̃_1², column 3), `d1_1`.

use crate::jet::Jet;
use crate::linalg::{Ldlt, Mat};
use crate::placement::Design;
use crate::plant::{Mechanical, DIRECTIONS};
use crate::real::{Real, Scalar};
use core::ops::Range;
use nalgebra::{Const, U1};
use num_dual::DualSVec;

/// Everything the gains are made of at one time (values, not jets).
#[derive(Clone, Debug, PartialEq)]
pub struct MechanicalGains<T> {
    /// x* = (q*, q̇*).
    pub xs: Vec<T>,
    /// u* = τ(q*, q̇*, q̈*).
    pub us: Vec<T>,
    /// A(t), B(t) of (55).
    pub a: Mat<T>,
    pub b: Mat<T>,
    /// T(t) (25) and its time derivative.
    pub t: Mat<T>,
    pub t_dot: Mat<T>,
    /// D(t) (15) and Λ(t) (14).
    pub d: Mat<T>,
    pub lambda: Mat<T>,
}

/// τ(q, q̇, q̈) and its partial derivatives ∂τ/∂q, ∂τ/∂q̇ (dof × dof, row i = ∂τ_i), by the
/// inverse dynamics on vector dual numbers, [`DIRECTIONS`] directions a pass: the derivative of
/// τ in every q_j and q̇_j (the reference of [`inverse_dynamics_partials_along`]).
pub fn inverse_dynamics_partials<S: Scalar, P: Mechanical<S>>(
    plant: &P,
    q: &[S],
    qd: &[S],
    qdd: &[S],
) -> (Vec<S>, Mat<S>, Mat<S>)
where
    DualSVec<S, DIRECTIONS>: Scalar,
{
    let k = q.len();
    let mut tau = vec![S::zero(); k];
    let (mut dq, mut dqd) = (Mat::zeros(k, k), Mat::zeros(k, k));
    for pass in passes(2 * k) {
        let (x, v) = (seeded(q, 0, &pass), seeded(qd, k, &pass));
        let out = plant.inverse_dynamics(&x, &v, &seeded(qdd, 0, &(0..0)));
        for (i, t) in out.iter().enumerate() {
            tau[i] = t.re;
            for (j, e) in derivatives(t, &pass) {
                if j < k {
                    dq.set(i, j, e);
                } else {
                    dqd.set(i, j - k, e);
                }
            }
        }
    }
    (tau, dq, dqd)
}

/// The same as [`inverse_dynamics_partials`] along a reference whose Ṁ = Σ_k (∂M/∂q_k) q̇_k is
/// known, with half the directions when the plant is Lagrangian ([`Mechanical::mass_times`]):
/// its velocity terms are the Christoffel terms of M, h_i = Σ_jk Γ_ijk q̇_j q̇_k + g_i,
/// Γ_ijk = ½(∂_k M_ij + ∂_j M_ik − ∂_i M_jk), so
///
/// ∂τ_i/∂q̇_l = Σ_k (∂_k M_il + ∂_l M_ik − ∂_i M_lk) q̇_k = Ṁ_il + P_il − P_li,
///
/// P = ∂(M(q) w)/∂q at w = q̇, exactly (no approximation). P and ∂τ/∂q come from one pass of
/// dual numbers in the q directions (the chain's transforms shared); no direction in q̇.
/// Otherwise, the dual numbers in q and q̇ of [`inverse_dynamics_partials`].
pub fn inverse_dynamics_partials_along<S: Scalar, P: Mechanical<S>>(
    plant: &P,
    q: &[S],
    qd: &[S],
    qdd: &[S],
    m_dot: &Mat<S>,
) -> (Vec<S>, Mat<S>, Mat<S>)
where
    DualSVec<S, DIRECTIONS>: Scalar,
{
    let k = q.len();
    let mut tau = vec![S::zero(); k];
    let (mut dq, mut p) = (Mat::zeros(k, k), Mat::zeros(k, k));
    let none = 0..0;
    for pass in passes(k) {
        let (x, v) = (seeded(q, 0, &pass), seeded(qd, 0, &none));
        // whether the plant is Lagrangian is a property of its type: known at the first pass
        let Some(momentum) = plant.mass_times(&x, &v) else {
            return inverse_dynamics_partials(plant, q, qd, qdd);
        };
        let out = plant.inverse_dynamics(&x, &v, &seeded(qdd, 0, &none));
        for (i, (t, m)) in out.iter().zip(&momentum).enumerate() {
            tau[i] = t.re;
            derivatives(t, &pass).for_each(|(j, e)| dq.set(i, j, e));
            derivatives(m, &pass).for_each(|(j, e)| p.set(i, j, e));
        }
    }
    let p = p.named("p", "");
    let dqd = Mat::from_fn(k, k, |i, l| m_dot.get(i, l) + p.get(i, l) - p.get(l, i));
    (tau, dq, dqd)
}

/// The directions 0..count in passes of at most [`DIRECTIONS`].
fn passes(count: usize) -> impl Iterator<Item = Range<usize>> {
    (0..count)
        .step_by(DIRECTIONS)
        .map(move |first| first..count.min(first + DIRECTIONS))
}

/// `v` as dual numbers; entry j is direction `offset + j`, seeded (a unit derivative in its
/// lane) when `pass` holds it.
fn seeded<S: Scalar>(v: &[S], offset: usize, pass: &Range<usize>) -> Vec<DualSVec<S, DIRECTIONS>> {
    (v.iter().enumerate())
        .map(|(j, &x)| {
            let d = DualSVec::from_re(x);
            if pass.contains(&(offset + j)) {
                d + DualSVec::from_re(S::zero()).derivative(offset + j - pass.start)
            } else {
                d
            }
        })
        .collect()
}

/// (direction, derivative of `y` in it) for the directions of `pass`.
fn derivatives<S: Scalar>(
    y: &DualSVec<S, DIRECTIONS>,
    pass: &Range<usize>,
) -> impl Iterator<Item = (usize, S)> {
    let eps = y.eps.unwrap_generic(Const::<DIRECTIONS>, U1);
    let first = pass.start;
    pass.clone().map(move |j| (j, eps[j - first]))
}

/// The gains at one time from the joint jets q*(t) (valid to second order: q*, q̇*, q̈*).
///
/// # Panics
/// When a jet of `q` is shorter than 3 (a caller's error).
pub fn mechanical_gains<S: Scalar, P: Mechanical<S>>(
    plant: &P,
    q: &[Jet<S, 3>],
    design: &Design<S>,
) -> MechanicalGains<S>
where
    DualSVec<S, DIRECTIONS>: Scalar,
{
    let k = q.len();
    assert!(
        q.iter().all(|j| j.len() == 3),
        "the closed form needs q*, q̇*, q̈*: joint jets of length 3"
    );
    let c = plant.coordinate();
    let q: Vec<Jet<S, 3>> = (q.iter().enumerate())
        .map(|(i, j)| j.named_with("", || format!("{c}{}_ref", i + 1)))
        .collect();
    let qv: Vec<S> = q.iter().map(|j| j.derivative(0)).collect();
    let qdv: Vec<S> = q.iter().map(|j| j.derivative(1)).collect();
    let qddv: Vec<S> = (q.iter().enumerate())
        .map(|(i, j)| (j.derivative(2)).named_with("", || format!("{c}{}_ref_ddot", i + 1)))
        .collect();
    // M, Ṁ, M̈ along the reference: the mass matrix on the jets.
    Jet::<S, 3>::section("mass matrix M(q*), Ṁ, M̈ along the reference (CRBA on jets)");
    let mj = plant.mass_matrix(&q);
    let m = Mat::from_fn(k, k, |i, j| mj.get(i, j).derivative(0));
    let md = Mat::from_fn(k, k, |i, j| mj.get(i, j).derivative(1));
    let mdd = Mat::from_fn(k, k, |i, j| mj.get(i, j).derivative(2)).named_dot("m", "_ddot");
    S::section(
        "reference input u* = τ(q*, q̇*, q̈*), ∂τ/∂q and P = ∂(M q̇*)/∂q (RNEA on dual numbers in q), ∂τ/∂q̇ = Ṁ + P − Pᵀ",
    );
    let (us, dq, dqd) = inverse_dynamics_partials_along(plant, &qv, &qdv, &qddv, &md);
    let us: Vec<S> = (us.into_iter().enumerate())
        .map(|(i, u)| u.named_with("", || format!("u{}_ref", i + 1)))
        .collect();
    let (dq, dqd) = (dq.named("dtau_dq", ""), dqd.named("dtau_dqd", ""));
    // A = [[0, I], [−M⁻¹ ∂τ/∂q, −M⁻¹ ∂τ/∂q̇]], B = [0; M⁻¹] (55).
    S::section(
        "A(t), B(t) (55): A = [[0, I], [−M⁻¹ ∂τ/∂q, −M⁻¹ ∂τ/∂q̇]], B = [0; M⁻¹] by LDLᵀ of M",
    );
    let ldlt = Ldlt::new(&m);
    let minv_cols: Vec<Vec<S>> = (0..k)
        .map(|j| ldlt.solve(&(0..k).map(|i| unit::<S>(i, j)).collect::<Vec<_>>()))
        .collect();
    let (n, zero) = (2 * k, S::zero());
    let mut a = Mat::zeros(n, n);
    let mut b = Mat::zeros(n, k);
    for j in 0..k {
        a.set(j, k + j, S::one());
    }
    for j in 0..n {
        let col: Vec<S> = (0..k)
            .map(|i| {
                if j < k {
                    -dq.get(i, j)
                } else {
                    -dqd.get(i, j - k)
                }
            })
            .collect();
        let sol = ldlt.solve(&col);
        for i in 0..k {
            a.set(k + i, j, sol[i]);
        }
    }
    // M⁻¹ is symmetric: its lower triangle from the solves (the back substitution stops at
    // row j for column j: the entries above are never read, so the trace drops them)
    for i in 0..k {
        for j in 0..k {
            b.set(k + i, j, minv_cols[i.min(j)][i.max(j)]);
        }
    }
    let (a, b) = (a.named("a", "(55)"), b.named("b", "(55)"));
    // T, Ṫ (25) row by row from c̃_i⁰, c̃_i¹, then D (15) from c̃_i², Λ (13).
    S::section("rows of T: c̃_i⁰ = λ_i [M_i, 0], c̃_i¹ = λ_i [Ṁ_i, M_i] (16), T (25) and Ṫ");
    let (mut t, mut t_dot, mut d) = (Mat::zeros(n, n), Mat::zeros(n, n), Mat::zeros(k, n));
    let mut lambda = Mat::zeros(k, k);
    for i in 0..k {
        let l = design.lambda[i];
        for j in 0..k {
            let (mij, mdij, mddij) = (m.get(i, j), md.get(i, j), mdd.get(i, j));
            // position block (column j) and velocity block (column k + j)
            let c0 = [l * mij, zero];
            let c1 = [l * mdij, l * mij];
            for (block, col) in [j, k + j].into_iter().enumerate() {
                t.set(2 * i, col, c0[block]);
                t.set(2 * i + 1, col, c1[block]);
            }
            t_dot.set(2 * i, j, l * mdij);
            t_dot.set(2 * i + 1, j, l * mddij);
            t_dot.set(2 * i + 1, k + j, l * mdij);
        }
    }
    let t = t.named("t", "(25)");
    let t_dot = t_dot.named_dot("t", "_dot");
    S::section("D_i = α_0^i c̃_i⁰ + α_1^i c̃_i¹ + c̃_i² (15), c̃_i² = λ_i [M̈_i − (∂τ/∂q)_i, 2Ṁ_i − (∂τ/∂q̇)_i] (16); Λ = diag λ (13)");
    for i in 0..k {
        let (l, a0, a1) = (design.lambda[i], design.alpha[i][0], design.alpha[i][1]);
        lambda.set(i, i, l);
        for j in 0..k {
            let (mdij, mddij) = (md.get(i, j), mdd.get(i, j));
            let c2 = [l * (mddij - dq.get(i, j)), l * (mdij * 2.0 - dqd.get(i, j))];
            for (block, col) in [j, k + j].into_iter().enumerate() {
                let c2 = c2[block].named_with("(16)", || format!("c{}_2_{}", i + 1, col + 1));
                let (c0, c1) = (t.get(2 * i, col), t.get(2 * i + 1, col));
                d.set(i, col, a0 * c0 + a1 * c1 + c2);
            }
        }
    }
    let d = d.named("d", "(15)");
    let xs = qv.iter().chain(&qdv).copied().collect();
    MechanicalGains {
        xs,
        us,
        a,
        b,
        t,
        t_dot,
        d,
        lambda,
    }
}

fn unit<S: Scalar>(i: usize, j: usize) -> S {
    if i == j {
        S::one()
    } else {
        S::zero()
    }
}
