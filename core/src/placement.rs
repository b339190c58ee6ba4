//! STEP 2–5: time-varying pole placement (Mutoh), equations (7)–(26).
//!
//! Given A(t), B(t) as jets and the controllability indices μ:
//! R = [b_1⁰ … b_1^(μ1−1) | … | b_m⁰ … b_m^(μm−1)] (7); only the rows μ1+…+μi of R⁻¹ are
//! needed (8)–(9), c̃_i = λ_i · (row μ1+…+μi of R⁻¹), solved as Rᵀ y = e with a frozen
//! elimination order over jets (so their time derivatives come exactly); c̃_i^(j+1) =
//! c̃_i^j A + d/dt c̃_i^j from j = 0 (16); T = rows c̃_i^0 … c̃_i^(μi−1) (25);
//! D_i = Σ_k α_k^i c̃_i^k + c̃_i^(μi) (15); Λ_ij = c̃_i^(μi−1) b_j (13), (17).
//! The feedback is u = −Λ⁻¹ D x (18); the closed loop satisfies Ṫ + T(A − BΛ⁻¹D) = A* T (26).
//!
//! [`try_place_rows`] forms the c̃_i^k of every channel first, then D, then Λ (the same
//! operations as channel by channel, in the order of the derivation), and names them for the
//! generator ([`crate::real::Real::named_eq`]): the rows of T as its entries `t{row}{col}`,
//! c̃_i^(μi) as `c{i}_{μi}_{col}`, then `d{i}{col}`, `lambda{i}{j}` (from 1).

use crate::controllability::input_chains;
use crate::jet::Jet;
use crate::linalg::{dot, pivot_order, JetLu, Lu, Mat};
use crate::real::Real;

/// The designer's choices: λ_i ≠ 0 (9) and the coefficients α_0^i … α_(μi−1)^i of (12).
#[derive(Clone, Debug, PartialEq)]
pub struct Design<T> {
    pub lambda: Vec<T>,
    pub alpha: Vec<Vec<T>>,
}

impl Design<f64> {
    /// The default of docs/conventions.md §1 for μ = (2, …, 2): λ_i = 1, α^i(p) = p² + 20p + 100.
    pub fn default_for(m: usize) -> Self {
        Self {
            lambda: vec![1.0; m],
            alpha: vec![vec![100.0, 20.0]; m],
        }
    }

    /// Lifts into the scalar `T` (symbols when traced).
    pub fn lift<T: Real>(&self, f: impl Fn(f64) -> T) -> Design<T> {
        Design {
            lambda: self.lambda.iter().map(|&x| f(x)).collect(),
            alpha: self
                .alpha
                .iter()
                .map(|a| a.iter().map(|&x| f(x)).collect())
                .collect(),
        }
    }
}

/// The result of STEP 2–5 at one time, as jets (their 0th coefficient is the value at t).
#[derive(Clone, Debug)]
pub struct Placement<T, const N: usize> {
    pub mu: Vec<usize>,
    /// T(t) of (25), n × n.
    pub t: Mat<Jet<T, N>>,
    /// D(t) of (15), m × n.
    pub d: Mat<Jet<T, N>>,
    /// Λ(t) of (14), m × m.
    pub lambda: Mat<Jet<T, N>>,
}

/// R(t) of (7) from the chains.
pub fn r_matrix<T: Real, const N: usize>(
    a: &Mat<Jet<T, N>>,
    b: &Mat<Jet<T, N>>,
    mu: &[usize],
) -> Mat<Jet<T, N>> {
    let chains = input_chains(a, b, mu);
    let cols: Vec<Vec<Jet<T, N>>> = chains.into_iter().flatten().collect();
    Mat::from_columns(a.rows(), &cols)
}

/// The frozen elimination order for Rᵀ, chosen by partial pivoting at a sample point.
pub fn elimination_order<T: Real, const N: usize>(r: &Mat<Jet<T, N>>) -> Vec<usize> {
    pivot_order(&r.transpose().map(|j| j.value()))
}

/// STEP 2–5. `order` comes from [`elimination_order`] at a sample point.
///
/// # Panics
/// When the jets are too short for μ (a caller's error: [`crate::numeric::analyze`] chooses
/// the length); [`try_place`] reports it instead.
pub fn place<T: Real, const N: usize>(
    a: &Mat<Jet<T, N>>,
    b: &Mat<Jet<T, N>>,
    mu: &[usize],
    design: &Design<T>,
    order: &[usize],
) -> Placement<T, N> {
    try_place(a, b, mu, design, order)
        .unwrap_or_else(|| panic!("jets of length {N} are too short for μ = {mu:?}: choose the length with numeric::analyze"))
}

/// [`place`], or `None` when jets of length N leave an output undetermined.
pub fn try_place<T: Real, const N: usize>(
    a: &Mat<Jet<T, N>>,
    b: &Mat<Jet<T, N>>,
    mu: &[usize],
    design: &Design<T>,
    order: &[usize],
) -> Option<Placement<T, N>> {
    try_place_rows(a, b, mu, design, &r_inverse_rows(a, b, mu, order)?)
}

/// The rows μ1+…+μi of R⁻¹ (8), as jets, by solving Rᵀ y = e_r with the frozen order. `None`
/// when the jets do not determine even R's value.
pub fn r_inverse_rows<T: Real, const N: usize>(
    a: &Mat<Jet<T, N>>,
    b: &Mat<Jet<T, N>>,
    mu: &[usize],
    order: &[usize],
) -> Option<Vec<Vec<Jet<T, N>>>> {
    let n = a.rows();
    let r = r_matrix(a, b, mu);
    let lu = JetLu::new(&r.transpose(), order)?;
    let mut row_index = 0;
    let rows = mu
        .iter()
        .map(|&mi| {
            row_index += mi;
            let mut e = vec![Jet::<T, N>::cst(0.0); n];
            e[row_index - 1] = Jet::cst(1.0);
            lu.solve(&e)
        })
        .collect();
    Some(rows)
}

/// STEP 3–5 from given rows μ1+…+μi of R⁻¹ (`rows[i]`, unscaled): c̃_i = λ_i · `rows[i]`,
/// then (16), (15), (13). `None` when the jets are too short.
pub fn try_place_rows<T: Real, const N: usize>(
    a: &Mat<Jet<T, N>>,
    b: &Mat<Jet<T, N>>,
    mu: &[usize],
    design: &Design<T>,
    rows: &[Vec<Jet<T, N>>],
) -> Option<Placement<T, N>> {
    let n = a.rows();
    let m = b.cols();
    let zero = Jet::<T, N>::cst(0.0);
    let wide = n > 9;
    // c̃_i^k, k = 0 … μi, entry j named as the row of T it is (`t31`), c̃_i^μi as `c1_2_3`
    let name = |c: Vec<Jet<T, N>>, i: usize, k: usize, eq: &str| -> Vec<Jet<T, N>> {
        let row: usize = mu[..i].iter().sum::<usize>() + k;
        let c = c.into_iter().enumerate();
        c.map(|(j, x)| {
            x.named_with(eq, || match k < mu[i] {
                true => crate::linalg::entry_name("t", row, j, wide),
                false => format!("c{}_{k}_{}", i + 1, j + 1),
            })
        })
        .collect()
    };
    Jet::<T, N>::section(
        "rows of T: c̃_i = λ_i (row μ1+…+μi of R⁻¹) (8)–(9), c̃_i^(k+1) = c̃_i^k A + d/dt c̃_i^k (16), T (25)",
    );
    let mut chains: Vec<Vec<Vec<Jet<T, N>>>> = Vec::with_capacity(m);
    for i in 0..m {
        // (8)–(9): c̃_i = λ_i (row μ1+…+μi of R⁻¹).
        let lambda = Jet::constant(design.lambda[i]);
        let c: Vec<Jet<T, N>> = rows[i].iter().map(|&x| lambda * x).collect();
        // (16): c̃_i^0 … c̃_i^μi.
        let mut chain = vec![name(c, i, 0, "(8)–(9)")];
        for k in 0..mu[i] {
            let c = &chain[k];
            let ca = a.vec_mul(c);
            let next = ca.iter().zip(c).map(|(&x, y)| x + y.deriv()).collect();
            chain.push(name(next, i, k + 1, "(16)"));
        }
        chains.push(chain);
    }
    let t_rows: Vec<Vec<Jet<T, N>>> = (0..m)
        .flat_map(|i| chains[i][..mu[i]].iter().cloned())
        .collect();
    // (15): D_i = Σ_k α_k^i c̃_i^k + c̃_i^μi.
    Jet::<T, N>::section("D_i = Σ_k α_k^i c̃_i^k + c̃_i^(μi) (15)");
    let mut d_rows = Vec::with_capacity(m);
    for i in 0..m {
        let mut d_i: Vec<Jet<T, N>> = vec![zero; n];
        for (k, c) in chains[i].iter().enumerate() {
            d_i = match k == mu[i] {
                true => d_i.iter().zip(c).map(|(&x, &y)| x + y).collect(),
                false => {
                    let alpha = Jet::constant(design.alpha[i][k]);
                    d_i.iter().zip(c).map(|(&x, &y)| x + alpha * y).collect()
                }
            };
        }
        d_rows.push(d_i);
    }
    // (13), (17): Λ_ij = c̃_i^(μi−1) b_j.
    Jet::<T, N>::section("Λ_ij = c̃_i^(μi−1) b_j (13), (17)");
    let l_rows: Vec<Vec<Jet<T, N>>> = (0..m)
        .map(|i| {
            let c = &chains[i][mu[i] - 1];
            (0..m).map(|j| dot(c, &b.col(j))).collect()
        })
        .collect();
    let short =
        |rows: &Vec<Vec<Jet<T, N>>>, need: usize| rows.iter().flatten().any(|j| j.len() < need);
    if short(&t_rows, 2) || short(&d_rows, 1) || short(&l_rows, 1) {
        return None;
    }
    Some(Placement {
        mu: mu.to_vec(),
        t: Mat::from_rows(n, &t_rows),
        d: Mat::from_rows(n, &d_rows).named("d", "(15)"),
        lambda: Mat::from_rows(m, &l_rows).named("lambda", "(13)"),
    })
}

/// A* of (20)–(21): block-diagonal companion matrices of the α^i.
pub fn a_star(mu: &[usize], alpha: &[Vec<f64>]) -> Mat<f64> {
    let n: usize = mu.iter().sum();
    let mut a = Mat::zeros(n, n);
    let mut off = 0;
    for (i, &mi) in mu.iter().enumerate() {
        for r in 0..mi {
            if r + 1 < mi {
                a.set(off + r, off + r + 1, 1.0);
            } else {
                for c in 0..mi {
                    a.set(off + r, off + c, -alpha[i][c]);
                }
            }
        }
        off += mi;
    }
    a
}

/// Values at t of a matrix of jets.
pub fn values<T: Real, const N: usize>(m: &Mat<Jet<T, N>>) -> Mat<f64> {
    m.map(|j| j.value())
}

/// First time derivatives at t of a matrix of jets.
pub fn rates<T: Real, const N: usize>(m: &Mat<Jet<T, N>>) -> Mat<f64> {
    m.map(|j| j.deriv().value())
}

/// Solves Λ X = D for X = Λ⁻¹ D in f64 (partial pivoting; not traced).
pub fn lambda_inv_d(lambda: &Mat<f64>, d: &Mat<f64>) -> Mat<f64> {
    let lu = Lu::new(lambda, &pivot_order(lambda));
    let cols: Vec<Vec<f64>> = (0..d.cols()).map(|j| lu.solve(&d.col(j))).collect();
    Mat::from_columns(lambda.rows(), &cols)
}

/// The residual of (26), Ṫ + T(A − BΛ⁻¹D) − A*T, from f64 values: its largest entry relative
/// to the largest entry of Ṫ and of T·A (so that it is scale-free).
#[allow(clippy::too_many_arguments)]
pub fn residual(
    a: &Mat<f64>,
    b: &Mat<f64>,
    t: &Mat<f64>,
    t_dot: &Mat<f64>,
    d: &Mat<f64>,
    lambda: &Mat<f64>,
    mu: &[usize],
    alpha: &[Vec<f64>],
) -> f64 {
    let closed = a.sub(&b.mul(&lambda_inv_d(lambda, d)));
    let res = t_dot.add(&t.mul(&closed)).sub(&a_star(mu, alpha).mul(t));
    let scale = t_dot
        .values()
        .iter()
        .chain(t.mul(a).values().iter())
        .fold(0.0_f64, |s, x| s.max(x.abs()));
    res.values().iter().fold(0.0_f64, |s, x| s.max(x.abs())) / scale.max(f64::MIN_POSITIVE)
}

/// [`residual`] of a placement on jets.
pub fn identity_residual<T: Real, const N: usize>(
    a: &Mat<Jet<T, N>>,
    b: &Mat<Jet<T, N>>,
    p: &Placement<T, N>,
    alpha: &[Vec<f64>],
) -> f64 {
    let (t, t_dot) = (values(&p.t), rates(&p.t));
    residual(
        &values(a),
        &values(b),
        &t,
        &t_dot,
        &values(&p.d),
        &values(&p.lambda),
        &p.mu,
        alpha,
    )
}
