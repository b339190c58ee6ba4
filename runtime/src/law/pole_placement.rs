//! Pole placement on the gains at time t: ω = T Δx (24)–(25), Δu = Λ⁻¹(−D Δx + v) (27), (38),
//! and the companion matrices A_i* of the closed loop (20)–(21), for m channels, μ = (2, …, 2).
//!
//! With v = 0 this is the pole-placement-only law (18): the closed loop is equivalent through T(t)
//! to ω̇_i = A_i* ω_i, whose characteristic polynomial is α^i(p) = p² + α1 p + α0 (12).
//!
//! **Solving with Λ** ([`Feedback`]). Λ_ij = c̃_i¹ b_j (17) is m × m and in general neither
//! symmetric nor diagonal (it is diag λ for a mechanical plant, but the runtime takes any Λ a
//! gain source gives). m = 1: one division by λ. m = 2: Cramer's rule, the arithmetic every
//! recorded result of the paper's arm was made with (kept so those stay bit-identical).
//! m ≥ 3: Cramer's rule costs O(m!) and is not backward stable, so Gaussian elimination with
//! partial pivoting (an LU factorization PΛ = LU applied to the right-hand side as it is
//! formed), O(m³), backward stable. This is plain f64 code run at run time, never traced, so
//! choosing pivots by value is fine here (the branch-free rule is for the traced code in
//! `tvsmc_core`). A singular Λ gives non-finite Δu on every branch, which the caller reports.

use super::{check_sizes, Law, LawOutput};
use crate::gains::Gains;

/// A_i* of (21) for μ_i = 2: `[[0, 1], [−α0, −α1]]`.
pub fn a_star(alpha: [f64; 2]) -> [[f64; 2]; 2] {
    [[0.0, 1.0], [-alpha[0], -alpha[1]]]
}

/// Σ_k a_k b_k, summed in index order.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Channel i of ω = T(t) Δx (24): ω_i = (ω_{2i}, ω_{2i+1}) = (c̃_i⁰ Δx, c̃_i¹ Δx) for
/// μ = (2, …, 2).
pub fn omega_channel(g: &Gains, dx: &[f64], i: usize) -> [f64; 2] {
    [dot(g.t_row(2 * i), dx), dot(g.t_row(2 * i + 1), dx)]
}

/// Δu = Λ⁻¹(−D Δx + v) of (27)/(38) for m channels, with the workspace of the m ≥ 3 solve
/// (allocated once, at construction).
#[derive(Clone, Debug)]
pub struct Feedback {
    /// A copy of Λ, factored in place (m ≥ 3; empty otherwise).
    lu: Vec<f64>,
}

impl Feedback {
    /// For m channels.
    pub fn new(m: usize) -> Self {
        Feedback {
            lu: vec![0.0; if m >= 3 { m * m } else { 0 }],
        }
    }

    /// Writes Δu = Λ⁻¹(−D Δx + v) into `du` (m values; `dx` has n, `v` m).
    pub fn apply(&mut self, g: &Gains, dx: &[f64], v: &[f64], du: &mut [f64]) {
        for (i, r) in du.iter_mut().enumerate() {
            *r = v[i] - dot(g.d_row(i), dx);
        }
        match du {
            [r] => *r /= g.lambda(0, 0),
            [r0, r1] => {
                let (l00, l01, l10, l11) = (
                    g.lambda(0, 0),
                    g.lambda(0, 1),
                    g.lambda(1, 0),
                    g.lambda(1, 1),
                );
                let det = l00 * l11 - l01 * l10;
                let rhs = [*r0, *r1];
                *r0 = (l11 * rhs[0] - l01 * rhs[1]) / det;
                *r1 = (l00 * rhs[1] - l10 * rhs[0]) / det;
            }
            _ => solve_pivoted(g.lambda_values(), &mut self.lu, du),
        }
    }
}

/// Solves Λ y = r in place (r ← y) by Gaussian elimination with partial pivoting on `lu`, a
/// copy of the row-major m × m Λ.
fn solve_pivoted(lambda: &[f64], lu: &mut [f64], r: &mut [f64]) {
    let m = r.len();
    lu.copy_from_slice(lambda);
    for c in 0..m {
        // The largest |entry| of column c on or below the diagonal becomes the pivot.
        let p = (c + 1..m).fold(c, |p, i| {
            if lu[i * m + c].abs() > lu[p * m + c].abs() {
                i
            } else {
                p
            }
        });
        if p != c {
            for j in c..m {
                lu.swap(c * m + j, p * m + j);
            }
            r.swap(c, p);
        }
        let pivot = lu[c * m + c];
        for i in c + 1..m {
            let f = lu[i * m + c] / pivot;
            for j in c + 1..m {
                lu[i * m + j] -= f * lu[c * m + j];
            }
            r[i] -= f * r[c];
        }
    }
    for c in (0..m).rev() {
        let s = r[c] - dot(&lu[c * m + c + 1..(c + 1) * m], &r[c + 1..]);
        r[c] = s / lu[c * m + c];
    }
}

/// Pole placement only: Δu = −Λ⁻¹ D Δx (18), v and σ reported as 0.
#[derive(Clone, Debug)]
pub struct PolePlacement {
    feedback: Feedback,
    m: usize,
}

impl PolePlacement {
    /// For m channels.
    pub fn new(m: usize) -> Self {
        PolePlacement {
            feedback: Feedback::new(m),
            m,
        }
    }
}

impl Law for PolePlacement {
    fn channels(&self) -> usize {
        self.m
    }
    fn control(&mut self, _t: f64, g: &Gains, dx: &[f64], out: &mut LawOutput) {
        check_sizes(self.m, g, dx, out);
        out.v.fill(0.0);
        out.sigma.fill(0.0);
        self.feedback.apply(g, dx, &out.v, &mut out.du);
    }
    fn reset(&mut self) {}
    fn name(&self) -> &'static str {
        "pole placement"
    }
}
