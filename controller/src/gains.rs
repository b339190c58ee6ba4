//! [`GainsView`]: the part of the pole-placement gains at time t that a law reads — T(t) (25),
//! D(t) (15) and Λ(t) (14), (17) — borrowed, row-major, in the law's precision.
//!
//! A view is built over whatever holds the gains: the arrays of a generated `Gains` struct on a
//! target, or the runtime's buffers in the simulator. n states, m inputs, n = 2m (μ = (2, …, 2)).

/// T (n × n), D (m × n) and Λ (m × m) at one time, row-major.
#[derive(Clone, Copy, Debug)]
pub struct GainsView<'a, R> {
    n: usize,
    m: usize,
    t: &'a [R],
    d: &'a [R],
    lambda: &'a [R],
}

impl<'a, R: Copy> GainsView<'a, R> {
    /// A view of T, D and Λ for n states and m inputs.
    ///
    /// # Panics
    /// When a slice does not have n², m·n or m² values.
    pub fn new(n: usize, m: usize, t: &'a [R], d: &'a [R], lambda: &'a [R]) -> Self {
        assert_eq!(t.len(), n * n, "T: {} values for n = {n}", t.len());
        assert_eq!(
            d.len(),
            m * n,
            "D: {} values for (n, m) = ({n}, {m})",
            d.len()
        );
        assert_eq!(
            lambda.len(),
            m * m,
            "Λ: {} values for m = {m}",
            lambda.len()
        );
        GainsView { n, m, t, d, lambda }
    }

    /// (n, m).
    pub fn dims(&self) -> (usize, usize) {
        (self.n, self.m)
    }

    /// Row i of T (n values). For μ = (2, …, 2) rows 2i and 2i + 1 are c̃_i⁰ and c̃_i¹ (24).
    pub fn t_row(&self, i: usize) -> &'a [R] {
        &self.t[i * self.n..(i + 1) * self.n]
    }

    /// Row i of D (n values).
    pub fn d_row(&self, i: usize) -> &'a [R] {
        &self.d[i * self.n..(i + 1) * self.n]
    }

    /// Λ_ij.
    pub fn lambda(&self, i: usize, j: usize) -> R {
        self.lambda[i * self.m + j]
    }

    /// Λ row-major (m² values).
    pub fn lambda_values(&self) -> &'a [R] {
        self.lambda
    }
}
