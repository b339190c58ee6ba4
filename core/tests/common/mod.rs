//! Identity (26), Ṫ + T(A − BΛ⁻¹D) − A*T = 0: its residual computed a second time,
//! independently of `placement` (nalgebra, A* built here from (20)–(21)), and checked to detect
//! wrong gains.

use nalgebra::DMatrix;
use tvsmc_core::linalg::Mat;
use tvsmc_core::numeric::GainsAt;

/// `tvsmc check`'s tolerance on the relative residual of (26) (`IDENTITY_TOL`).
pub const TOL: f64 = 1e-9;

/// Relative size of the one-entry perturbations of T, D and Ṫ.
const PERTURBATION: f64 = 1e-6;

fn dmatrix(m: &Mat<f64>) -> DMatrix<f64> {
    DMatrix::from_row_slice(m.rows(), m.cols(), &m.values())
}

/// A* = diag(A_1*, …, A_m*) (20), A_i* the companion matrix of α^i (21).
fn a_star(mu: &[usize], alpha: &[Vec<f64>]) -> DMatrix<f64> {
    let n = mu.iter().sum();
    let mut a_star = DMatrix::zeros(n, n);
    let mut first = 0;
    for (&mi, alpha_i) in mu.iter().zip(alpha) {
        // Ones on the superdiagonal, −α_0^i … −α_(μi−1)^i in the last row.
        let block = DMatrix::from_fn(mi, mi, |r, c| {
            if r + 1 == mi {
                -alpha_i[c]
            } else if c == r + 1 {
                1.0
            } else {
                0.0
            }
        });
        a_star.view_mut((first, first), (mi, mi)).copy_from(&block);
        first += mi;
    }
    a_star
}

/// With R = Ṫ + T(A − BK) − A*T, K = Λ⁻¹D, and s = max(|Ṫ|, |TA|): max |R| / s, what
/// `placement::residual` reports, and n·ε·max(|Ṫ| + |T|(|A| + |B||K|) + |A*||T|) / s, the
/// round-off of evaluating it to first order (|·| entrywise).
pub fn independent_residual(g: &GainsAt, alpha: &[Vec<f64>]) -> (f64, f64) {
    let (a, b, t, t_dot) = (
        dmatrix(&g.a),
        dmatrix(&g.b),
        dmatrix(&g.t_mat),
        dmatrix(&g.t_dot),
    );
    let k = dmatrix(&g.lambda)
        .lu()
        .solve(&dmatrix(&g.d))
        .expect("Λ is invertible");
    let a_star = a_star(&g.mu, alpha);
    let res = &t_dot + &t * (&a - &b * &k) - &a_star * &t;
    let size = t_dot.abs() + t.abs() * (a.abs() + b.abs() * k.abs()) + a_star.abs() * t.abs();
    let s = t_dot.amax().max((&t * &a).amax());
    let n = a.nrows() as f64;
    (res.amax() / s, n * f64::EPSILON * size.amax() / s)
}

/// The residual that `tvsmc check` uses ([`GainsAt::residual`]), asserted equal to
/// [`independent_residual`] to within the round-off of evaluating it.
fn agreed(g: &GainsAt, alpha: &[Vec<f64>], what: &str) -> f64 {
    let r = g.residual(alpha);
    let (s, roundoff) = independent_residual(g, alpha);
    assert!(
        (r - s).abs() <= roundoff,
        "{what}: placement::residual {r:e}, independently {s:e} (round-off {roundoff:e})"
    );
    r
}

/// (row, column) of the entry of largest magnitude.
fn largest(m: &Mat<f64>) -> (usize, usize) {
    let v = m.values();
    let k = (0..v.len())
        .max_by(|&i, &j| v[i].abs().total_cmp(&v[j].abs()))
        .unwrap();
    (k / m.cols(), k % m.cols())
}

/// `g` with the largest entry of one of its matrices changed by `delta(entry)`.
fn perturbed(
    g: &GainsAt,
    which: fn(&mut GainsAt) -> &mut Mat<f64>,
    delta: impl Fn(f64) -> f64,
) -> GainsAt {
    let mut h = g.clone();
    let m = which(&mut h);
    let (i, j) = largest(m);
    m.set(i, j, m.get(i, j) + delta(m.get(i, j)));
    h
}

/// Residuals of (26) of the gains and with one entry perturbed, each one [`agreed`].
pub struct Residuals {
    pub gains: f64,
    /// The largest entry of T times 1 + [`PERTURBATION`].
    pub t: f64,
    /// The largest entry of D times 1 + [`PERTURBATION`].
    pub d: f64,
}

/// [`Residuals`] of `g`; also checks that Ṫ + δ at its largest entry, δ = PERTURBATION·s
/// (s = max(|Ṫ|, |TA|)), gives the relative residual PERTURBATION: that entry of the residual
/// becomes δ plus at most `gains`·s, and s moves by at most δ.
pub fn residuals(g: &GainsAt, alpha: &[Vec<f64>]) -> Residuals {
    let gains = agreed(g, alpha, "gains");
    let s = dmatrix(&g.t_dot)
        .amax()
        .max((dmatrix(&g.t_mat) * dmatrix(&g.a)).amax());
    let t_dot = agreed(
        &perturbed(g, |g| &mut g.t_dot, |_| PERTURBATION * s),
        alpha,
        "perturbed Ṫ",
    );
    assert!(
        (t_dot - PERTURBATION).abs() <= 2.0 * (gains + PERTURBATION * PERTURBATION),
        "perturbed Ṫ: residual {t_dot:e}, want {PERTURBATION:e}"
    );
    let relative = |x: f64| PERTURBATION * x;
    Residuals {
        gains,
        t: agreed(
            &perturbed(g, |g| &mut g.t_mat, relative),
            alpha,
            "perturbed T",
        ),
        d: agreed(&perturbed(g, |g| &mut g.d, relative), alpha, "perturbed D"),
    }
}

/// [`residuals`], and identity (26) holds to [`TOL`] while the perturbed T and D give a
/// residual at least 100 × [`TOL`]. Returns the residual of `g`.
pub fn check_identity(g: &GainsAt, alpha: &[Vec<f64>]) -> f64 {
    let r = residuals(g, alpha);
    assert!(r.gains <= TOL, "identity (26) residual {:e}", r.gains);
    for (what, x) in [("T", r.t), ("D", r.d)] {
        assert!(x >= 1e2 * TOL, "perturbed {what}: residual only {x:e}");
    }
    r.gains
}
