//! Pole placement on the gains at time t: ω = T Δx (24)–(25), Δu = Λ⁻¹(−D Δx + v) (27), (38),
//! and the companion matrices A_i* of the closed loop (20)–(21), for m channels, μ = (2, …, 2).
//!
//! With v = 0 this is the pole-placement-only law (18): the closed loop is equivalent through T(t)
//! to ω̇_i = A_i* ω_i, whose characteristic polynomial is α^i(p) = p² + α1 p + α0 (12).
//!
//! **Solving with Λ** ([`Feedback`]). Λ_ij = c̃_i¹ b_j (17) is m × m and in general neither
//! symmetric nor diagonal (it is diag λ for a mechanical plant, but a law takes any Λ it is
//! given). m = 1: one division by λ. m = 2: Cramer's rule, the arithmetic every recorded result
//! of the paper's arm was made with (kept so those stay bit-identical). m ≥ 3: Cramer's rule
//! costs O(m!) and is not backward stable, so Gaussian elimination with partial pivoting (an LU
//! factorization PΛ = LU applied to the right-hand side as it is formed), O(m³), backward stable,
//! in a workspace of m² values the law owns ([`Square`] for a const m, a `Vec` with the `alloc`
//! feature). This is plain code run on numbers, never traced, so choosing pivots by value is fine
//! here. A singular Λ gives non-finite Δu on every branch, which the caller reports.

use crate::float::Float;
use crate::gains::GainsView;
use crate::law::{check_sizes, Law, Output};

/// A_i* of (21) for μ_i = 2: `[[0, 1], [−α0, −α1]]`.
pub fn a_star(alpha: [f64; 2]) -> [[f64; 2]; 2] {
    [[0.0, 1.0], [-alpha[0], -alpha[1]]]
}

/// Σ_k a_k b_k, summed in index order.
fn dot<R: Float>(a: &[R], b: &[R]) -> R {
    a.iter().zip(b).map(|(x, y)| *x * *y).sum()
}

/// Channel i of ω = T(t) Δx (24): ω_i = (ω_{2i}, ω_{2i+1}) = (c̃_i⁰ Δx, c̃_i¹ Δx) for
/// μ = (2, …, 2).
#[inline]
pub fn omega_channel<R: Float>(g: &GainsView<'_, R>, dx: &[R], i: usize) -> [R; 2] {
    [dot(g.t_row(2 * i), dx), dot(g.t_row(2 * i + 1), dx)]
}

/// An m × m workspace for a const m, as one slice of m² values.
#[derive(Clone, Copy, Debug)]
pub struct Square<R, const M: usize>(pub [[R; M]; M]);

impl<R: Float, const M: usize> Default for Square<R, M> {
    fn default() -> Self {
        Square([[R::ZERO; M]; M])
    }
}

impl<R, const M: usize> AsMut<[R]> for Square<R, M> {
    fn as_mut(&mut self) -> &mut [R] {
        self.0.as_flattened_mut()
    }
}

/// Δu = Λ⁻¹(−D Δx + v) of (27)/(38) for m channels, with the workspace `W` of the m ≥ 3 solve
/// (m² values; any length for m ≤ 2, where it is not used).
#[derive(Clone, Debug)]
pub struct Feedback<W> {
    lu: W,
}

impl<W> Feedback<W> {
    /// With the workspace `lu`.
    pub fn new(lu: W) -> Self {
        Feedback { lu }
    }

    /// Writes Δu = Λ⁻¹(−D Δx + v) into `du` (m values; `dx` has n, `v` m).
    ///
    /// # Panics
    /// When m ≥ 3 and the workspace does not hold m² values.
    #[inline]
    pub fn apply<R: Float>(&mut self, g: &GainsView<'_, R>, dx: &[R], v: &[R], du: &mut [R])
    where
        W: AsMut<[R]>,
    {
        for (i, r) in du.iter_mut().enumerate() {
            *r = v[i] - dot(g.d_row(i), dx);
        }
        match du {
            [r] => *r = *r / g.lambda(0, 0),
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
            _ => {
                let lu = self.lu.as_mut();
                lu.copy_from_slice(g.lambda_values());
                solve_pivoted(lu, du);
            }
        }
    }
}

/// Solves X y = r in place (r ← y) by Gaussian elimination with partial pivoting on `lu`, the
/// row-major m × m X (overwritten by its factors): Λ here, M̂⁻¹ in the estimator.
pub(crate) fn solve_pivoted<R: Float>(lu: &mut [R], r: &mut [R]) {
    let m = r.len();
    assert_eq!(
        lu.len(),
        m * m,
        "Λ workspace of {} values for m = {m}",
        lu.len()
    );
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
                lu[i * m + j] = lu[i * m + j] - f * lu[c * m + j];
            }
            r[i] = r[i] - f * r[c];
        }
    }
    for c in (0..m).rev() {
        let s = r[c] - dot(&lu[c * m + c + 1..(c + 1) * m], &r[c + 1..]);
        r[c] = s / lu[c * m + c];
    }
}

/// Pole placement only: Δu = −Λ⁻¹ D Δx (18), v and σ reported as 0.
#[derive(Clone, Debug)]
pub struct PolePlacement<W> {
    feedback: Feedback<W>,
    m: usize,
}

impl<W> PolePlacement<W> {
    /// For m channels with the Λ workspace `lu` (m² values when m ≥ 3).
    pub fn from_parts(m: usize, lu: W) -> Self {
        PolePlacement {
            feedback: Feedback::new(lu),
            m,
        }
    }
}

impl<R: Float, const M: usize> PolePlacement<Square<R, M>> {
    /// For M channels.
    pub fn new() -> Self {
        Self::from_parts(M, Square::default())
    }
}

impl<R: Float, const M: usize> Default for PolePlacement<Square<R, M>> {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(feature = "alloc")]
impl<R: Float> PolePlacement<alloc::vec::Vec<R>> {
    /// For m channels chosen at run time.
    pub fn with_channels(m: usize) -> Self {
        Self::from_parts(m, workspace(m))
    }
}

/// The Λ workspace for m channels chosen at run time: m² values when m ≥ 3, none otherwise.
#[cfg(feature = "alloc")]
pub fn workspace<R: Float>(m: usize) -> alloc::vec::Vec<R> {
    alloc::vec![R::ZERO; if m >= 3 { m * m } else { 0 }]
}

impl<R: Float, W: AsMut<[R]>> Law<R> for PolePlacement<W> {
    fn channels(&self) -> usize {
        self.m
    }
    fn control(&mut self, _t: f64, g: &GainsView<'_, R>, dx: &[R], out: Output<'_, R>) {
        check_sizes(self.m, g, dx, &out);
        out.v.fill(R::ZERO);
        out.sigma.fill(R::ZERO);
        self.feedback.apply(g, dx, out.v, out.du);
    }
    fn reset(&mut self) {}
    fn name(&self) -> &'static str {
        "pole placement"
    }
}
