//! [`Float`]: the precision a law runs in, `f32` or `f64`.
//!
//! The laws are written once against this trait. It is field arithmetic, `Sum` (a dot product
//! is `iter().sum()`, as f64 code sums), the two constants, and the conversions from the f64
//! design values (a law's constants are designed in f64 and stored in the law's precision).

use core::fmt::Debug;
use core::iter::Sum;
use core::ops::{Add, Div, Mul, Neg, Sub};

/// `f32` or `f64`.
pub trait Float:
    Copy
    + Debug
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Sum
    + 'static
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// The nearest value (exact for f64).
    fn from_f64(x: f64) -> Self;
    /// |x|.
    fn abs(self) -> Self;
    /// `x.clamp(lo, hi)`, as the primitive's (NaN stays NaN).
    fn clamp(self, lo: Self, hi: Self) -> Self;
    /// √x (NaN for x < 0).
    fn sqrt(self) -> Self;
    /// Neither infinite nor NaN.
    fn is_finite(self) -> bool;
    /// The value as f64 (exact).
    fn to_f64(self) -> f64;
}

macro_rules! float {
    ($t:ty, $abs:path, $sqrt:path) => {
        impl Float for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            #[inline]
            fn from_f64(x: f64) -> Self {
                x as $t
            }
            #[inline]
            fn abs(self) -> Self {
                $abs(self)
            }
            #[inline]
            fn clamp(self, lo: Self, hi: Self) -> Self {
                <$t>::clamp(self, lo, hi)
            }
            #[inline]
            fn sqrt(self) -> Self {
                $sqrt(self)
            }
            #[inline]
            fn is_finite(self) -> bool {
                <$t>::is_finite(self)
            }
            #[inline]
            fn to_f64(self) -> f64 {
                f64::from(self)
            }
        }
    };
}

float!(f32, libm::fabsf, libm::sqrtf);
float!(f64, libm::fabs, libm::sqrt);
