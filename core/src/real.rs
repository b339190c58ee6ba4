//! The arithmetic every generic function is written against.
//!
//! [`Real`] is what the model, the trajectory and the recursion need: field operations plus a few
//! elementary functions, by value (`Copy`). It is implemented for every num-dual scalar (f64,
//! `Dual<f64>`, the tracing scalar of the generator, ...) and for [`crate::Jet`] over any of them.
//! [`Scalar`] is the num-dual side: the types dual numbers can be built over.

use core::ops::{Add, Div, Mul, Neg, Sub};
use num_dual::DualNum;

/// Field operations and elementary functions, by value. Write `x * 2.0`, not `2.0 * x`.
pub trait Real:
    Copy
    + core::fmt::Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// A constant (exact at every order for jets).
    fn cst(c: f64) -> Self;
    /// The f64 value (for a jet: of the 0th coefficient; for a symbol: its sample value).
    /// Only for checks and reports, never to choose a branch in traced code.
    fn value(&self) -> f64;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    fn sin_cos(self) -> (Self, Self);
    fn sqrt(self) -> Self;
    fn acos(self) -> Self;
    /// `self.atan2(x)` = atan2(self, x), as `f64::atan2`.
    fn atan2(self, x: Self) -> Self;
    fn recip(self) -> Self {
        Self::cst(1.0) / self
    }
    /// sgn, as `f64::signum` (sgn(±0) = ±1). Piecewise constant: a jet's derivatives are 0.
    fn signum(self) -> Self;
    fn zero() -> Self {
        Self::cst(0.0)
    }
    fn one() -> Self {
        Self::cst(1.0)
    }
}

/// A num-dual scalar with f64 as primitive: f64, `Dual<f64>`, the generator's `Sym`, ...
pub trait Scalar: DualNum<Primitive = f64> + Copy {}
impl<S: DualNum<Primitive = f64> + Copy> Scalar for S {}

impl<S: Scalar> Real for S {
    fn cst(c: f64) -> Self {
        S::from(c)
    }
    fn value(&self) -> f64 {
        self.re()
    }
    fn sin(self) -> Self {
        DualNum::sin(&self)
    }
    fn cos(self) -> Self {
        DualNum::cos(&self)
    }
    fn sin_cos(self) -> (Self, Self) {
        DualNum::sin_cos(&self)
    }
    fn sqrt(self) -> Self {
        DualNum::sqrt(&self)
    }
    fn acos(self) -> Self {
        DualNum::acos(&self)
    }
    fn atan2(self, x: Self) -> Self {
        DualNum::atan2(&self, x)
    }
    fn recip(self) -> Self {
        DualNum::recip(&self)
    }
    fn signum(self) -> Self {
        signed::signum(self)
    }
}

/// num-traits' `Signed::signum`, a supertrait of `DualNum`, called from a module where [`Real`]
/// is not in scope so that the method is not ambiguous. For `Sym` it is a copysign node; note
/// that num-dual's `Dual::signum` branches on the value, so do not trace it over duals.
mod signed {
    pub fn signum<S: super::Scalar>(x: S) -> S {
        x.signum()
    }
}
