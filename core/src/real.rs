//! The arithmetic every generic function is written against.
//!
//! [`Real`] is what the model, the trajectory and the recursion need: field operations plus a few
//! elementary functions, by value (`Copy`). It is implemented for every num-dual scalar (f64,
//! `Dual<f64>`, the tracing scalar of the generator, ...) and for [`crate::Jet`] over any of them.
//! [`Scalar`] is the num-dual side: the types dual numbers can be built over.
//!
//! **Names.** [`Real::named`], [`Real::named_eq`] and [`Real::section`] are the generator's
//! naming hook: the generic code names the quantities of the model and the paper where it
//! forms them (`m11`, `th2_ref_dot`, the entries of T, D, Λ, σ, …) and marks the phases of the
//! derivation. On f64 and dual numbers over f64 they are the identity and a no-op
//! ([`Named::RECORDS`] is false, so not even a name string is formatted); on the generator's
//! symbolic scalar they record the name on the node and the section it was created in, which
//! the emitter uses for its `let`s and comments. They never change a value or an operation.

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
    /// Whether [`Real::named`] records anything (only when the scalar is the generator's
    /// symbol): guard the formatting of a computed name with it, or use [`Real::named_with`].
    const NAMES: bool = false;
    /// `self`, unchanged; when traced, its node is named `name` and tagged with the equation
    /// `eq` ("" for none) of the paper where it is formed. A jet names its coefficients
    /// (`name`, `name_dot`, `name_ddot_half` = f̈/2, …), a dual number its parts (`name_eps`).
    /// The first name given to a node is kept.
    #[inline(always)]
    fn named_eq(self, name: &str, eq: &str) -> Self {
        let _ = (name, eq);
        self
    }
    /// [`Real::named_eq`] without an equation.
    #[inline(always)]
    fn named(self, name: &str) -> Self {
        self.named_eq(name, "")
    }
    /// [`Real::named_eq`] with a name computed only when it is recorded (no formatting, no
    /// allocation on the numeric path).
    #[inline(always)]
    fn named_with(self, eq: &str, name: impl FnOnce() -> String) -> Self {
        if Self::NAMES {
            self.named_eq(&name(), eq)
        } else {
            self
        }
    }
    /// Marks the start of a phase of the derivation (`"mass matrix M(θ*) (57)"`): when traced,
    /// the nodes created from now on belong to it, and the emitter heads them with a comment.
    #[inline(always)]
    fn section(title: &str) {
        let _ = title;
    }
}

/// The naming hook on the num-dual side ([`Real::named_eq`], [`Real::section`] for every
/// [`Scalar`]): identity for f64 and dual numbers over f64, recorded by the generator's symbol.
pub trait Named: Sized {
    /// Whether names are recorded (false: every method is a no-op).
    const RECORDS: bool = false;
    /// `self`, its node(s) named `name`, tagged with equation `eq` ("" for none).
    #[inline(always)]
    fn record_name(self, name: &str, eq: &str) -> Self {
        let _ = (name, eq);
        self
    }
    /// Enters the section `title` (see [`Real::section`]).
    #[inline(always)]
    fn enter_section(title: &str) {
        let _ = title;
    }
}

impl Named for f64 {}

/// The real part keeps the name, the derivative part gets `name_eps`.
impl<T: DualNum<Primitive = f64> + Named + Copy> Named for num_dual::Dual<T> {
    const RECORDS: bool = T::RECORDS;
    #[inline(always)]
    fn record_name(self, name: &str, eq: &str) -> Self {
        if !Self::RECORDS {
            return self;
        }
        let eps = self.eps.record_name(&format!("{name}_eps"), eq);
        num_dual::Dual::new(self.re.record_name(name, eq), eps)
    }
    #[inline(always)]
    fn enter_section(title: &str) {
        T::enter_section(title)
    }
}

/// The real part keeps the name, derivative direction r gets `name_eps{r}`.
impl<T: DualNum<Primitive = f64> + Named + Copy, const K: usize> Named
    for num_dual::DualSVec<T, K>
{
    const RECORDS: bool = T::RECORDS;
    #[inline(always)]
    fn record_name(self, name: &str, eq: &str) -> Self {
        if !Self::RECORDS {
            return self;
        }
        let eps = self.eps.0.map(|v| {
            let mut v = v;
            for (r, e) in v.iter_mut().enumerate() {
                *e = e.record_name(&format!("{name}_eps{r}"), eq);
            }
            v
        });
        num_dual::DualSVec::new(
            self.re.record_name(name, eq),
            num_dual::Derivative::new(eps),
        )
    }
    #[inline(always)]
    fn enter_section(title: &str) {
        T::enter_section(title)
    }
}

/// A num-dual scalar with f64 as primitive: f64, `Dual<f64>`, the generator's `Sym`, ...
/// (with the naming hook [`Named`]).
pub trait Scalar: DualNum<Primitive = f64> + Copy + Named {}
impl<S: DualNum<Primitive = f64> + Copy + Named> Scalar for S {}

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
    const NAMES: bool = S::RECORDS;
    #[inline(always)]
    fn named_eq(self, name: &str, eq: &str) -> Self {
        self.record_name(name, eq)
    }
    #[inline(always)]
    fn section(title: &str) {
        S::enter_section(title)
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
