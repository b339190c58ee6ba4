//! Small dense linear algebra over any [`Real`], branch-free so that it traces.
//!
//! nalgebra's decompositions need `ComplexField`, which a symbolic scalar cannot be, and pick
//! pivots by value, which a trace would freeze. Here the elimination order is an *input*: it is
//! chosen once from f64 values at a sample point ([`pivot_order`]) and then used unchanged at
//! every time, on every path, so the numeric and the generated path run the same arithmetic.
//! `tvsmc check` monitors the conditioning of R and T along the trajectory with
//! [`condition_number`], f64 analysis that is never traced and so may use nalgebra's SVD. For
//! symmetric positive definite matrices (mass matrices) [`ldlt_solve`] needs no pivoting at all.

use crate::real::Real;

/// The name of entry (i, j) (from 0) of matrix `prefix`, counted from 1 as in the paper:
/// `m12`, or `m10_3` when a dimension is above 9 (`wide`).
pub fn entry_name(prefix: &str, i: usize, j: usize, wide: bool) -> String {
    if wide {
        format!("{prefix}{}_{}", i + 1, j + 1)
    } else {
        format!("{prefix}{}{}", i + 1, j + 1)
    }
}

/// A dense row-major matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct Mat<T> {
    rows: usize,
    cols: usize,
    data: Vec<T>,
}

impl<T: Real> Mat<T> {
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Self {
            rows,
            cols,
            data: vec![T::zero(); rows * cols],
        }
    }

    pub fn identity(n: usize) -> Self {
        Self::from_fn(n, n, |i, j| if i == j { T::one() } else { T::zero() })
    }

    pub fn from_fn(rows: usize, cols: usize, mut f: impl FnMut(usize, usize) -> T) -> Self {
        let mut data = Vec::with_capacity(rows * cols);
        for i in 0..rows {
            for j in 0..cols {
                data.push(f(i, j));
            }
        }
        Self { rows, cols, data }
    }

    /// From columns (each of length `rows`).
    pub fn from_columns(rows: usize, cols: &[Vec<T>]) -> Self {
        Self::from_fn(rows, cols.len(), |i, j| cols[j][i])
    }

    /// From rows (each of length `cols`).
    pub fn from_rows(cols: usize, rows: &[Vec<T>]) -> Self {
        Self::from_fn(rows.len(), cols, |i, j| rows[i][j])
    }

    pub fn rows(&self) -> usize {
        self.rows
    }

    pub fn cols(&self) -> usize {
        self.cols
    }

    pub fn get(&self, i: usize, j: usize) -> T {
        self.data[i * self.cols + j]
    }

    pub fn set(&mut self, i: usize, j: usize, v: T) {
        self.data[i * self.cols + j] = v;
    }

    pub fn row(&self, i: usize) -> Vec<T> {
        self.data[i * self.cols..(i + 1) * self.cols].to_vec()
    }

    pub fn col(&self, j: usize) -> Vec<T> {
        (0..self.rows).map(|i| self.get(i, j)).collect()
    }

    pub fn transpose(&self) -> Self {
        Self::from_fn(self.cols, self.rows, |i, j| self.get(j, i))
    }

    /// The matrix with entry (i, j) named by [`entry_name`]`(prefix, i, j)` (see
    /// [`Real::named_eq`]; the identity on the numeric path).
    pub fn named(mut self, prefix: &str, eq: &str) -> Self {
        if T::NAMES {
            let wide = self.rows.max(self.cols) > 9;
            for i in 0..self.rows {
                for j in 0..self.cols {
                    let k = i * self.cols + j;
                    self.data[k] = self.data[k].named_eq(&entry_name(prefix, i, j, wide), eq);
                }
            }
        }
        self
    }

    /// [`Mat::named`] with `suffix` after each entry's name (`named_dot("t", "_dot")`: Ṫ's
    /// entries `t11_dot`, …), without an equation.
    pub fn named_dot(mut self, prefix: &str, suffix: &str) -> Self {
        if T::NAMES {
            let wide = self.rows.max(self.cols) > 9;
            for i in 0..self.rows {
                for j in 0..self.cols {
                    let k = i * self.cols + j;
                    let name = format!("{}{suffix}", entry_name(prefix, i, j, wide));
                    self.data[k] = self.data[k].named(&name);
                }
            }
        }
        self
    }

    pub fn map<U: Real>(&self, f: impl Fn(T) -> U) -> Mat<U> {
        Mat {
            rows: self.rows,
            cols: self.cols,
            data: self.data.iter().map(|&x| f(x)).collect(),
        }
    }

    pub fn mul(&self, o: &Self) -> Self {
        assert_eq!(self.cols, o.rows, "matrix product shape");
        Self::from_fn(self.rows, o.cols, |i, j| {
            let mut s = self.get(i, 0) * o.get(0, j);
            for k in 1..self.cols {
                s = s + self.get(i, k) * o.get(k, j);
            }
            s
        })
    }

    pub fn add(&self, o: &Self) -> Self {
        Self::from_fn(self.rows, self.cols, |i, j| self.get(i, j) + o.get(i, j))
    }

    pub fn sub(&self, o: &Self) -> Self {
        Self::from_fn(self.rows, self.cols, |i, j| self.get(i, j) - o.get(i, j))
    }

    /// Matrix times column vector.
    pub fn mul_vec(&self, v: &[T]) -> Vec<T> {
        (0..self.rows).map(|i| dot(&self.row(i), v)).collect()
    }

    /// Row vector times matrix.
    pub fn vec_mul(&self, v: &[T]) -> Vec<T> {
        (0..self.cols).map(|j| dot(v, &self.col(j))).collect()
    }

    /// Row-major values (for f64 output).
    pub fn values(&self) -> Vec<f64> {
        self.data.iter().map(|x| x.value()).collect()
    }
}

/// Σ a_k b_k.
pub fn dot<T: Real>(a: &[T], b: &[T]) -> T {
    let mut s = a[0] * b[0];
    for k in 1..a.len() {
        s = s + a[k] * b[k];
    }
    s
}

/// Row order for LU by partial pivoting on f64 values: `order[k]` is the row used as the k-th
/// pivot. Computed once at a sample point, then frozen (module doc).
pub fn pivot_order(a: &Mat<f64>) -> Vec<usize> {
    let n = a.rows();
    let mut m = a.clone();
    let mut order: Vec<usize> = (0..n).collect();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| m.get(i, k).abs().total_cmp(&m.get(j, k).abs()))
            .unwrap_or(k);
        order.swap(k, p);
        for j in 0..n {
            let (x, y) = (m.get(k, j), m.get(p, j));
            m.set(k, j, y);
            m.set(p, j, x);
        }
        let piv = m.get(k, k);
        if piv != 0.0 {
            for i in k + 1..n {
                let l = m.get(i, k) / piv;
                for j in k..n {
                    m.set(i, j, m.get(i, j) - l * m.get(k, j));
                }
            }
        }
    }
    order
}

/// LU factors of `P·A` for a fixed row order, Doolittle, no pivot search.
#[derive(Clone, Debug)]
pub struct Lu<T> {
    lu: Mat<T>,
    order: Vec<usize>,
    /// Reciprocals of the pivots U_kk (one division each).
    inv_pivots: Vec<T>,
}

impl<T: Real> Lu<T> {
    /// Factors `a` with rows taken in `order` (from [`pivot_order`]).
    pub fn new(a: &Mat<T>, order: &[usize]) -> Self {
        let n = a.rows();
        let mut lu = Mat::from_fn(n, n, |i, j| a.get(order[i], j));
        let mut inv_pivots = Vec::with_capacity(n);
        for k in 0..n {
            let r = lu.get(k, k).recip();
            inv_pivots.push(r);
            for i in k + 1..n {
                let l = lu.get(i, k) * r;
                lu.set(i, k, l);
                for j in k + 1..n {
                    lu.set(i, j, lu.get(i, j) - l * lu.get(k, j));
                }
            }
        }
        Self {
            lu,
            order: order.to_vec(),
            inv_pivots,
        }
    }

    /// Solves A y = b.
    pub fn solve(&self, b: &[T]) -> Vec<T> {
        let n = self.lu.rows();
        let mut y: Vec<T> = self.order.iter().map(|&i| b[i]).collect();
        for i in 0..n {
            for j in 0..i {
                y[i] = y[i] - self.lu.get(i, j) * y[j];
            }
        }
        for i in (0..n).rev() {
            for j in i + 1..n {
                y[i] = y[i] - self.lu.get(i, j) * y[j];
            }
            y[i] = y[i] * self.inv_pivots[i];
        }
        y
    }
}

/// Linear systems with matrices of jets, A(t) y(t) = b(t): the value A_0 is factored once
/// (frozen order) and the Taylor coefficients come from the recursion
/// A_0 y_k = b_k − Σ_{j=1..k} A_j y_{k−j}: only scalar solves, no jet divisions, and only the
/// orders the right-hand side asks for.
#[derive(Clone, Debug)]
pub struct JetLu<T, const N: usize> {
    lu0: Lu<T>,
    /// Taylor coefficient matrices A_0, A_1, … of A(t).
    coeffs: Vec<Mat<T>>,
    len: usize,
}

impl<T: Real, const N: usize> JetLu<T, N> {
    /// `None` when some entry of A carries not even its value.
    pub fn new(a: &Mat<crate::Jet<T, N>>, order: &[usize]) -> Option<Self> {
        let len = (0..a.rows())
            .flat_map(|i| (0..a.cols()).map(move |j| (i, j)))
            .map(|(i, j)| a.get(i, j).len())
            .min()
            .unwrap_or(0);
        if len == 0 {
            return None;
        }
        let coeffs: Vec<Mat<T>> = (0..len).map(|k| a.map(|x| x.taylor(k))).collect();
        Some(Self {
            lu0: Lu::new(&coeffs[0], order),
            coeffs,
            len,
        })
    }

    /// Solves A(t) y(t) = b(t) to the orders both A and b determine.
    pub fn solve(&self, b: &[crate::Jet<T, N>]) -> Vec<crate::Jet<T, N>> {
        let n = b.len();
        let len = b.iter().map(|j| j.len()).min().unwrap_or(0).min(self.len);
        let mut ys: Vec<Vec<T>> = Vec::with_capacity(len);
        for k in 0..len {
            let mut rhs: Vec<T> = b.iter().map(|j| j.taylor(k)).collect();
            for j in 1..=k {
                let prod = self.coeffs[j].mul_vec(&ys[k - j]);
                for i in 0..n {
                    rhs[i] = rhs[i] - prod[i];
                }
            }
            ys.push(self.lu0.solve(&rhs));
        }
        (0..n)
            .map(|i| crate::Jet::from_taylor(&ys.iter().map(|y| y[i]).collect::<Vec<T>>()))
            .collect()
    }
}

/// Solves M y = b for symmetric positive definite M by LDLᵀ, no pivoting needed.
pub fn ldlt_solve<T: Real>(m: &Mat<T>, b: &[T]) -> Vec<T> {
    Ldlt::new(m).solve(b)
}

/// M = L D Lᵀ of a symmetric positive definite M (no pivoting needed), factored once for
/// several right-hand sides; [`ldlt_solve`] is one factorization and one solve.
#[derive(Clone, Debug)]
pub struct Ldlt<T> {
    l: Mat<T>,
    dinv: Vec<T>,
}

impl<T: Real> Ldlt<T> {
    pub fn new(m: &Mat<T>) -> Self {
        let n = m.rows();
        let mut l = Mat::<T>::identity(n);
        let mut d = vec![T::zero(); n];
        let mut dinv = vec![T::zero(); n];
        for j in 0..n {
            let mut dj = m.get(j, j);
            for k in 0..j {
                dj = dj - l.get(j, k) * l.get(j, k) * d[k];
            }
            d[j] = dj;
            dinv[j] = dj.recip();
            for i in j + 1..n {
                let mut s = m.get(i, j);
                for k in 0..j {
                    s = s - l.get(i, k) * l.get(j, k) * d[k];
                }
                l.set(i, j, s * dinv[j]);
            }
        }
        Self { l, dinv }
    }

    /// y = M⁻¹ b.
    pub fn solve(&self, b: &[T]) -> Vec<T> {
        let (l, n) = (&self.l, self.dinv.len());
        let mut y = b.to_vec();
        for i in 0..n {
            for k in 0..i {
                y[i] = y[i] - l.get(i, k) * y[k];
            }
        }
        for i in 0..n {
            y[i] = y[i] * self.dinv[i];
        }
        for i in (0..n).rev() {
            for k in i + 1..n {
                y[i] = y[i] - l.get(k, i) * y[k];
            }
        }
        y
    }
}

/// 2-norm condition number σ_max/σ_min of an f64 matrix, from its singular values (nalgebra's
/// SVD; f64 analysis for reports, not traced).
///
/// ∞ when σ_min ≤ ε·σ_max (cond ≥ 1/ε ≈ 4.5e15): singular to working precision, the zero
/// matrix included (nalgebra's SVD already returns 0 for singular values below about
/// ε·max|a_ij|). A singular matrix whose σ_min round-off leaves above that gives a value of the
/// order of 1/ε. NaN when an entry is not finite.
pub fn condition_number(a: &Mat<f64>) -> f64 {
    if a.data.iter().any(|x| !x.is_finite()) {
        return f64::NAN;
    }
    let sv = nalgebra::DMatrix::from_row_slice(a.rows, a.cols, &a.data).singular_values();
    let (max, min) = (sv.max(), sv.min());
    if min <= f64::EPSILON * max {
        f64::INFINITY
    } else {
        max / min
    }
}

/// The smallest and the largest eigenvalue of the symmetric part of a finite f64 matrix, each
/// with the index of its eigenvector's largest entry in magnitude (the coordinate it is mostly
/// along), from nalgebra's symmetric eigendecomposition (f64 analysis for reports and defaults,
/// not traced).
pub fn symmetric_extremes(a: &Mat<f64>) -> [(f64, usize); 2] {
    let n = a.rows;
    let sym = nalgebra::DMatrix::from_fn(n, n, |i, j| 0.5 * (a.get(i, j) + a.get(j, i)));
    let eig = sym.symmetric_eigen();
    let along = |k: usize| (eig.eigenvalues[k], eig.eigenvectors.column(k).iamax());
    [along(eig.eigenvalues.imin()), along(eig.eigenvalues.imax())]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Mat<f64> {
        Mat::from_rows(
            3,
            &[
                vec![0.0, 2.0, 1.0],
                vec![1.0, 1.0, 0.0],
                vec![3.0, 0.0, 1.0],
            ],
        )
    }

    #[test]
    fn lu_with_frozen_order_solves() {
        let a = sample();
        let order = pivot_order(&a);
        let lu = Lu::new(&a, &order);
        let b = [1.0, 2.0, 3.0];
        let y = lu.solve(&b);
        let r = a.mul_vec(&y);
        for i in 0..3 {
            assert!((r[i] - b[i]).abs() < 1e-14, "{r:?}");
        }
    }

    #[test]
    fn ldlt_solves_spd() {
        let m = Mat::from_rows(
            3,
            &[
                vec![4.0, 1.0, 0.5],
                vec![1.0, 3.0, 0.2],
                vec![0.5, 0.2, 2.0],
            ],
        );
        let b = [1.0_f64, -2.0, 0.5];
        let y = ldlt_solve(&m, &b);
        let r = m.mul_vec(&y);
        for i in 0..3 {
            assert!((r[i] - b[i]).abs() < 1e-14);
        }
    }

    #[test]
    fn condition_of_diagonal() {
        let m = Mat::from_rows(2, &[vec![10.0, 0.0], vec![0.0, 0.1]]);
        assert!((condition_number(&m) - 100.0).abs() < 1e-9);
    }

    /// Uniform in [−1, 1) from a 64-bit LCG (Knuth's MMIX constants): reproducible samples.
    fn uniform(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    /// U Σ Vᵀ for random orthogonal U, V (Q of the QR factorization of random matrices).
    fn with_singular_values(sigma: &[f64], state: &mut u64) -> Mat<f64> {
        let n = sigma.len();
        let mut orthogonal = || {
            nalgebra::DMatrix::from_fn(n, n, |_, _| uniform(state))
                .qr()
                .q()
        };
        let (u, v) = (orthogonal(), orthogonal());
        let sigma = nalgebra::DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(sigma));
        let a = u * sigma * v.transpose();
        Mat::from_fn(n, n, |i, j| a[(i, j)])
    }

    /// Random scale in [1e-3, 1e3).
    fn scale(state: &mut u64) -> f64 {
        10f64.powf(3.0 * uniform(state))
    }

    /// A backward-stable SVD gets σ_n to within a few n·ε·σ_1, so cond = σ_1/σ_n to a relative
    /// n·ε·cond, with no upper bound once that reaches 1. So a cond past the 1e8 of
    /// `tvsmc check` does not come out below it (AᵀA's eigenvalues gave 5e8 for 2e9).
    #[test]
    fn condition_number_of_known_singular_values() {
        let mut state = 1;
        for cond in [1.0_f64, 10.0, 1e3, 1e6, 1e8, 2e9, 1e10, 1e12, 1e14, 1e15] {
            for n in 2..=6 {
                for _ in 0..50 {
                    let s = scale(&mut state);
                    // σ_1 = s ≥ … ≥ σ_n = s / cond, geometrically spaced.
                    let sigma: Vec<f64> = (0..n)
                        .map(|i| s * cond.powf(-(i as f64) / (n - 1) as f64))
                        .collect();
                    let c = condition_number(&with_singular_values(&sigma, &mut state));
                    let tol = 4.0 * n as f64 * f64::EPSILON * (cond + 1.0);
                    let hi = if tol < 1.0 {
                        cond / (1.0 - tol)
                    } else {
                        f64::INFINITY
                    };
                    assert!(
                        cond / (1.0 + tol) <= c && c <= hi,
                        "n = {n}, cond {cond:e}: {c:e}"
                    );
                }
            }
        }
    }

    #[test]
    fn singular_matrices_have_infinite_condition() {
        // Exactly singular in f64: the zero matrix, a zero column, dependent rows.
        let exact = [
            Mat::zeros(4, 4),
            Mat::from_rows(
                3,
                &[
                    vec![1.0, 0.0, 3.0],
                    vec![4.0, 0.0, 6.0],
                    vec![7.0, 0.0, 9.0],
                ],
            ),
            Mat::from_rows(2, &[vec![1.0, 2.0], vec![2.0, 4.0]]),
            Mat::from_rows(
                3,
                &[
                    vec![1.0, 2.0, 3.0],
                    vec![4.0, 5.0, 6.0],
                    vec![7.0, 8.0, 9.0],
                ],
            ),
            Mat::from_rows(
                4,
                &[
                    vec![0.3, -1.7, 2.2, 0.1],
                    vec![1.1, 0.4, -0.6, 2.5],
                    vec![0.3, -1.7, 2.2, 0.1],
                    vec![-0.9, 0.2, 0.8, 1.3],
                ],
            ),
        ];
        for a in &exact {
            assert_eq!(condition_number(a), f64::INFINITY, "{a:?}");
        }
        // Rank 1 … n − 1 as U Σ Vᵀ: singular up to the rounding of the product, so σ_n comes
        // out within a few n·ε·σ_1.
        let mut state = 2;
        for n in 2..=6 {
            for rank in 1..n {
                for _ in 0..50 {
                    let s = scale(&mut state);
                    let sigma: Vec<f64> = (0..n)
                        .map(|i| if i < rank { s / (1 + i) as f64 } else { 0.0 })
                        .collect();
                    let c = condition_number(&with_singular_values(&sigma, &mut state));
                    assert!(
                        c >= 1.0 / (4.0 * n as f64 * f64::EPSILON),
                        "n = {n}, rank {rank}: {c:e}"
                    );
                }
            }
        }
    }

    #[test]
    fn non_finite_entries_give_nan() {
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut a = Mat::<f64>::identity(3);
            a.set(1, 2, x);
            assert!(condition_number(&a).is_nan(), "{x}");
        }
    }
}
