//! STEP 1: the controllability matrix U_c (4) and the controllability indices μ (6).
//!
//! Columns are scanned in the order of (4), b_1⁰ … b_m⁰ | b_1¹ … b_m¹ | …; a column is kept when
//! it is linearly independent of those kept before it (modified Gram–Schmidt with a relative
//! tolerance), and once b_k^i is dependent every later b_k^j is skipped. μ_k counts the kept
//! columns of input k. This runs on f64 values at sample times (it chooses the structure that
//! the traced code is then specialized to), never inside traced code.

use crate::jet::Jet;
use crate::linalg::Mat;
use crate::real::Real;

/// Relative residual under which a column of U_c counts as dependent.
pub const RANK_TOL: f64 = 1e-9;

/// Why STEP 1 failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControllabilityError {
    #[error(
        "not controllable: rank U_c = {rank} < n = {n} (controllability indices so far {mu:?})"
    )]
    RankDeficient {
        rank: usize,
        n: usize,
        mu: Vec<usize>,
    },
}

/// The chains b_k^i of (3), i < depth_k, as column vectors of jets: `out[k][i]`.
pub fn input_chains<T: Real, const N: usize>(
    a: &Mat<Jet<T, N>>,
    b: &Mat<Jet<T, N>>,
    depth: &[usize],
) -> Vec<Vec<Vec<Jet<T, N>>>> {
    (0..b.cols())
        .map(|k| {
            let mut chain = Vec::with_capacity(depth[k]);
            let mut v = b.col(k);
            for i in 0..depth[k] {
                if i > 0 {
                    let av = a.mul_vec(&v);
                    v = av.iter().zip(&v).map(|(&x, y)| x - y.deriv()).collect();
                }
                chain.push(v.clone());
            }
            chain
        })
        .collect()
}

/// The result of STEP 1 at one time.
#[derive(Debug, Clone, PartialEq)]
pub struct Indices {
    /// Controllability indices μ_k.
    pub mu: Vec<usize>,
    /// Smallest relative residual of a kept column: a margin to rank loss (1 = orthogonal).
    pub margin: f64,
}

/// Controllability indices from the chains at one time (values of `chains[k][i]`, length n).
pub fn indices(chains: &[Vec<Vec<f64>>], n: usize) -> Result<Indices, ControllabilityError> {
    let m = chains.len();
    let mut basis: Vec<Vec<f64>> = Vec::new();
    let mut mu = vec![0usize; m];
    let mut open = vec![true; m];
    let mut margin = f64::INFINITY;
    let depth = chains.iter().map(|c| c.len()).max().unwrap_or(0);
    for i in 0..depth {
        for k in 0..m {
            if !open[k] || i >= chains[k].len() || basis.len() == n {
                continue;
            }
            let v = &chains[k][i];
            let norm0 = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            let mut w = v.clone();
            for q in &basis {
                let p: f64 = w.iter().zip(q).map(|(a, b)| a * b).sum();
                for (wj, qj) in w.iter_mut().zip(q) {
                    *wj -= p * qj;
                }
            }
            let norm = w.iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm0 > 0.0 && norm > RANK_TOL * norm0 {
                margin = margin.min(norm / norm0);
                basis.push(w.iter().map(|x| x / norm).collect());
                mu[k] += 1;
            } else {
                open[k] = false;
            }
        }
    }
    if basis.len() < n {
        return Err(ControllabilityError::RankDeficient {
            rank: basis.len(),
            n,
            mu,
        });
    }
    Ok(Indices { mu, margin })
}

/// STEP 1 on jets of A, B at one time: chains to depth n, then [`indices`].
pub fn step1<T: Real, const N: usize>(
    a: &Mat<Jet<T, N>>,
    b: &Mat<Jet<T, N>>,
) -> Result<Indices, ControllabilityError> {
    step1_to_depth(a, b, a.rows())
}

/// STEP 1 with the chains of (3) cut at `depth`. When U_c reaches rank n within it, the result
/// is that of [`step1`]: the scan of (4) goes level by level and stops once the basis is full,
/// so deeper columns are never read. A mechanical plant reaches it at depth 2
/// (b_k⁰ = [0; φ_k], b_k¹ = [φ_k; ·] with Φ = M⁻¹), from jets of length 3 whatever n.
pub fn step1_to_depth<T: Real, const N: usize>(
    a: &Mat<Jet<T, N>>,
    b: &Mat<Jet<T, N>>,
    depth: usize,
) -> Result<Indices, ControllabilityError> {
    let n = a.rows();
    let chains = input_chains(a, b, &vec![depth; b.cols()]);
    let vals: Vec<Vec<Vec<f64>>> = chains
        .iter()
        .map(|c| {
            c.iter()
                .filter(|v| v.iter().all(|j| !j.is_empty()))
                .map(|v| v.iter().map(|j| j.value()).collect())
                .collect()
        })
        .collect();
    indices(&vals, n)
}
