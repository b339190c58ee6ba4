//! The one trait every law and the simulator consume: the pole-placement gains at time t.
//!
//! Both the generated path (straight-line code emitted by `build.rs`) and the numeric path
//! (`tvsmc_core` run on dual numbers at run time) implement [`GainSource`], so a law never
//! knows which one it runs on and tests can swap them.
//!
//! Sizes are run-time values: n states, m inputs (the paper's 2-link arm: n = 4, m = 2,
//! x = (θ1, θ2, θ̇1, θ̇2), u = (τ1, τ2)). Matrices are stored row-major in flat slices; entry
//! (i, j) is zero-based. SI units (rad, rad/s, N·m; for a prismatic joint m, m/s, N).
//!
//! The hot call is [`GainSource::gains_into`]: it fills a [`Gains`] the caller allocated once
//! ([`Gains::zeros`] with [`GainSource::dims`]), so a control tick allocates nothing on the
//! generated path. [`GainSource::gains`] allocates a fresh [`Gains`], for tests and the CLI.

use tvsmc_core::numeric::MethodError;

/// Everything the laws need at one time t, from the linearization (54)–(55) and the
/// pole-placement procedure (7)–(25), for n states and m inputs.
#[derive(Clone, Debug, PartialEq)]
pub struct Gains {
    n: usize,
    m: usize,
    /// x*(t), n.
    xs: Vec<f64>,
    /// u*(t), m.
    us: Vec<f64>,
    /// A(t), n × n.
    a: Vec<f64>,
    /// B(t), n × m.
    b: Vec<f64>,
    /// T(t), n × n.
    t: Vec<f64>,
    /// D(t), m × n.
    d: Vec<f64>,
    /// Λ(t), m × m.
    lambda: Vec<f64>,
}

/// True when every value of `v` is finite: x · 0 is ±0 for a finite x and NaN for ±∞ or NaN, and
/// eight independent sums of them pack into SIMD additions (80 ns instead of 170 ns with a
/// branch per value for Panda's 658 gains).
pub fn all_finite(v: &[f64]) -> bool {
    const LANES: usize = 8;
    let mut acc = [0.0f64; LANES];
    let chunks = v.chunks_exact(LANES);
    let rest: f64 = chunks.remainder().iter().map(|x| x * 0.0).sum();
    for c in chunks {
        for (a, x) in acc.iter_mut().zip(c) {
            *a += x * 0.0;
        }
    }
    acc.iter().sum::<f64>() + rest == 0.0
}

/// Copies `src` into `dst`, naming the quantity when the lengths differ.
fn fill(dst: &mut [f64], src: &[f64], what: &str) {
    assert_eq!(
        src.len(),
        dst.len(),
        "{what}: {} values given, {} expected",
        src.len(),
        dst.len()
    );
    dst.copy_from_slice(src);
}

impl Gains {
    /// All zeros, for n states and m inputs (the buffer [`GainSource::gains_into`] fills).
    pub fn zeros(n: usize, m: usize) -> Self {
        Gains {
            n,
            m,
            xs: vec![0.0; n],
            us: vec![0.0; m],
            a: vec![0.0; n * n],
            b: vec![0.0; n * m],
            t: vec![0.0; n * n],
            d: vec![0.0; m * n],
            lambda: vec![0.0; m * m],
        }
    }

    /// From row-major flat values (as both the generated structs and `Mat::values` hold them).
    ///
    /// # Panics
    /// When a slice has the wrong length for (n, m) (a programming error of the caller).
    #[allow(clippy::too_many_arguments)]
    pub fn from_row_major(
        n: usize,
        m: usize,
        xs: &[f64],
        us: &[f64],
        a: &[f64],
        b: &[f64],
        t: &[f64],
        d: &[f64],
        lambda: &[f64],
    ) -> Self {
        let mut g = Gains::zeros(n, m);
        g.copy_from_row_major(xs, us, a, b, t, d, lambda);
        g
    }

    /// Overwrites every value from row-major flat slices, in place (no allocation).
    ///
    /// # Panics
    /// When a slice has the wrong length for this (n, m).
    #[allow(clippy::too_many_arguments)]
    pub fn copy_from_row_major(
        &mut self,
        xs: &[f64],
        us: &[f64],
        a: &[f64],
        b: &[f64],
        t: &[f64],
        d: &[f64],
        lambda: &[f64],
    ) {
        fill(&mut self.xs, xs, "x*");
        fill(&mut self.us, us, "u*");
        fill(&mut self.a, a, "A");
        fill(&mut self.b, b, "B");
        fill(&mut self.t, t, "T");
        fill(&mut self.d, d, "D");
        fill(&mut self.lambda, lambda, "Λ");
    }

    /// Every value, quantity by quantity (x*, u*, A, B, T, D, Λ).
    fn parts(&self) -> [&[f64]; 7] {
        [
            &self.xs,
            &self.us,
            &self.a,
            &self.b,
            &self.t,
            &self.d,
            &self.lambda,
        ]
    }

    /// True when every value is finite (checked every tick, so without a branch per value:
    /// [`all_finite`]).
    pub fn is_finite(&self) -> bool {
        self.parts().iter().all(|v| all_finite(v))
    }

    /// The largest difference to `other`, quantity by quantity relative to the largest entry
    /// of that quantity in `other` (absolute where it is all zeros); NaN when a value is NaN.
    ///
    /// # Panics
    /// When the dimensions differ.
    pub fn relative_difference(&self, other: &Gains) -> f64 {
        assert_eq!(self.dims(), other.dims(), "gains of different dimensions");
        let mut worst = 0.0f64;
        for (a, b) in self.parts().iter().zip(other.parts()) {
            let scale = b.iter().fold(0.0f64, |s, x| s.max(x.abs()));
            for (x, y) in a.iter().zip(b) {
                let e = (x - y).abs() / if scale > 0.0 { scale } else { 1.0 };
                if e.is_nan() {
                    return f64::NAN;
                }
                worst = worst.max(e);
            }
        }
        worst
    }

    /// State dimension n.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Input dimension m.
    pub fn m(&self) -> usize {
        self.m
    }

    /// (n, m).
    pub fn dims(&self) -> (usize, usize) {
        (self.n, self.m)
    }

    /// Reference state x*(t) (n values).
    pub fn xs(&self) -> &[f64] {
        &self.xs
    }

    /// Reference input u*(t) (m values; friction-free inverse dynamics).
    pub fn us(&self) -> &[f64] {
        &self.us
    }

    /// A(t)_ij = ∂f_i/∂x_j along the reference (55).
    pub fn a(&self, i: usize, j: usize) -> f64 {
        self.a[i * self.n + j]
    }

    /// B(t)_ij = ∂f_i/∂u_j along the reference (55).
    pub fn b(&self, i: usize, j: usize) -> f64 {
        self.b[i * self.m + j]
    }

    /// T(t)_ij of (25): ω = T Δx. For μ = (2, …, 2) rows 2i and 2i + 1 are c̃_i⁰ and c̃_i¹.
    pub fn t(&self, i: usize, j: usize) -> f64 {
        self.t[i * self.n + j]
    }

    /// D(t)_ij of (15).
    pub fn d(&self, i: usize, j: usize) -> f64 {
        self.d[i * self.n + j]
    }

    /// Λ(t)_ij of (14), (17).
    pub fn lambda(&self, i: usize, j: usize) -> f64 {
        self.lambda[i * self.m + j]
    }

    /// Λ row-major (m² values).
    pub fn lambda_values(&self) -> &[f64] {
        &self.lambda
    }

    /// T row-major (n² values).
    pub fn t_values(&self) -> &[f64] {
        &self.t
    }

    /// D row-major (m·n values).
    pub fn d_values(&self) -> &[f64] {
        &self.d
    }

    /// The lower blocks of A and B as the estimator of `tvsmc-controller` reads them.
    pub fn model(&self) -> tvsmc_controller::ModelView<'_, f64> {
        tvsmc_controller::ModelView::new(self.m, &self.a, &self.b)
    }

    /// T, D and Λ as the laws of `tvsmc-controller` read them.
    pub fn view(&self) -> tvsmc_controller::GainsView<'_, f64> {
        tvsmc_controller::GainsView::new(self.n, self.m, &self.t, &self.d, &self.lambda)
    }

    /// Every value in the order x*, u*, A, B, T, D, Λ, each matrix row-major (the column order
    /// of `tvsmc gains`).
    pub fn values(&self) -> impl Iterator<Item = f64> + '_ {
        self.parts().into_iter().flat_map(|v| v.iter().copied())
    }
}

/// Why gains could not be produced at some time.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GainError {
    /// The input time (or a parameter) is not finite.
    #[error("non-finite input to the gain computation: {0}")]
    NonFinite(String),
    /// The result contains NaN or infinity (e.g. a kinematic singularity).
    #[error("gains at t = {t} s are not finite ({what})")]
    NotFinite { t: f64, what: String },
    /// STEP 1 found controllability indices the gain source is not built for.
    #[error("controllability indices {mu:?}; {built} μ = (2, 2)")]
    Structure { mu: Vec<usize>, built: &'static str },
    /// Any other failure of the method (loss of controllability, a design that does not fit μ,
    /// a jet too long, ...).
    #[error(transparent)]
    Method(MethodError),
}

impl From<MethodError> for GainError {
    /// A non-finite result is reported as [`GainError::NotFinite`] whichever path found it.
    fn from(e: MethodError) -> Self {
        match e {
            MethodError::NotFinite { t, what } => GainError::NotFinite { t, what },
            e => GainError::Method(e),
        }
    }
}

/// A source of gains along the reference trajectory.
pub trait GainSource {
    /// (n, m): the state and input dimensions of the gains this source produces.
    fn dims(&self) -> (usize, usize);

    /// Gains at time `t` (seconds), written into `out` (the hot call: no allocation on the
    /// generated path). On an error `out` may hold partial values.
    ///
    /// # Panics
    /// When `out.dims()` is not [`GainSource::dims`].
    fn gains_into(&self, t: f64, out: &mut Gains) -> Result<(), GainError>;

    /// Gains at time `t` (seconds) in a freshly allocated [`Gains`] (tests, the CLI).
    fn gains(&self, t: f64) -> Result<Gains, GainError> {
        let (n, m) = self.dims();
        let mut g = Gains::zeros(n, m);
        self.gains_into(t, &mut g)?;
        Ok(g)
    }

    /// Short name for reports: "generated" or "numeric".
    fn name(&self) -> &'static str;

    /// The compiled forward dynamics of the robot this source was generated for, if any: the
    /// simulator evaluates a plant of the same kinematics with it
    /// ([`crate::plant::chain::Chain::with_compiled`]).
    fn compiled_dynamics(&self) -> Option<&crate::plant::chain::CompiledDynamics> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::all_finite;

    #[test]
    fn all_finite_finds_a_non_finite_value_anywhere() {
        for len in 0..20 {
            // finite extremes: negative, −0, subnormal, the largest
            let v: Vec<f64> = (0..len)
                .map(|k| [-3.5, -0.0, 5e-324, f64::MAX, -f64::MAX][k % 5])
                .collect();
            assert!(all_finite(&v), "len {len}");
            for at in 0..len {
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    let mut w = v.clone();
                    w[at] = bad;
                    assert!(!all_finite(&w), "len {len}, {bad} at {at}");
                }
            }
        }
    }
}
