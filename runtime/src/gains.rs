//! The one trait every law and the simulator consume: the pole-placement gains at time t.
//!
//! Both the generated path (straight-line code emitted by `build.rs`) and the numeric path
//! (`tvsmc_core` run on dual numbers at run time) implement [`GainSource`], so a law never
//! knows which one it runs on and tests can swap them.
//!
//! Sizes are those of the 2-link arm of the paper: n = 4 states, m = 2 inputs, μ = (2, 2).
//! All matrices are row-major `[row][col]`, SI units (rad, rad/s, N·m).

use tvsmc_core::numeric::MethodError;

/// State dimension of the arm, x = (θ1, θ2, θ̇1, θ̇2).
pub const N: usize = 4;
/// Input dimension of the arm, u = (τ1, τ2).
pub const M: usize = 2;

/// Everything the laws need at one time t, from the linearization (54)–(55) and the
/// pole-placement procedure (7)–(25).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    /// Reference state x*(t).
    pub xs: [f64; N],
    /// Reference input u*(t) (friction-free inverse dynamics).
    pub us: [f64; M],
    /// A(t) = ∂f/∂x along the reference (55).
    pub a: [[f64; N]; N],
    /// B(t) = ∂f/∂u along the reference (55).
    pub b: [[f64; M]; N],
    /// T(t) of (25): ω = T Δx, rows c̃1⁰, c̃1¹, c̃2⁰, c̃2¹.
    pub t: [[f64; N]; N],
    /// D(t) of (15).
    pub d: [[f64; N]; M],
    /// Λ(t) of (14), (17).
    pub lambda: [[f64; M]; M],
}

impl Gains {
    /// From row-major flat values (as both the generated structs and `Mat::values` hold them).
    ///
    /// # Panics
    /// When a slice has the wrong length (a programming error of the caller).
    pub fn from_row_major(
        xs: &[f64],
        us: &[f64],
        a: &[f64],
        b: &[f64],
        t: &[f64],
        d: &[f64],
        lambda: &[f64],
    ) -> Self {
        fn rows<const R: usize, const C: usize>(flat: &[f64]) -> [[f64; C]; R] {
            assert_eq!(flat.len(), R * C, "a {R}×{C} matrix needs {} values", R * C);
            std::array::from_fn(|i| std::array::from_fn(|j| flat[i * C + j]))
        }
        Gains {
            xs: rows::<1, N>(xs)[0],
            us: rows::<1, M>(us)[0],
            a: rows(a),
            b: rows(b),
            t: rows(t),
            d: rows(d),
            lambda: rows(lambda),
        }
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
    /// Gains at time `t` (seconds).
    fn gains(&self, t: f64) -> Result<Gains, GainError>;
    /// Short name for reports: "generated" or "numeric".
    fn name(&self) -> &'static str;
}
