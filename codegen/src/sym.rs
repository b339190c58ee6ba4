//! `Sym`, the symbolic tracing scalar.
//!
//! A `Sym` is a small `Copy` handle — a node id into the thread-local expression arena
//! of [`crate::graph`] plus a *sample value*. Every operation computes the sample with
//! f64 arithmetic (transcendentals through `libm`, like the generated code) **and**
//! records a node. `Sym` implements [`num_dual::DualNum`] (`Primitive = f64`,
//! `InnerDual = Sym`, `NDERIV = 0`), so `Dual<Sym>`, `Dual2<Sym>`, `Dual3<Sym>`, … trace
//! derivative code just as they compute it numerically.
//!
//! **The tracer's invariant: traced code never branches on a value.** A trace records the one
//! path that the sample values take; a branch on a value would be frozen into the emitted code
//! at the sample point and be silently wrong past it. Comparisons compile (num-dual requires
//! them: `PartialEq` and `PartialOrd` against a `Sym` or an `f64`, hence `==`, `<`, … built on
//! them; `Signed::is_positive`, `is_negative`) and compare the sample values, so each one is
//! counted; [`comparisons`] reads this thread's count. Those of `Dual<Sym>` and the like
//! (num-dual's comparisons, and its `abs` and `signum`, which branch) compare the real parts,
//! `Sym`s, and are counted too. A test of [`crate::targets`] traces every target and asserts
//! that the count stays put. (Reading a sample, [`Sym::value`] or `re()`, is not counted: it
//! is for checks and reports, never for a branch.)
//!
//! Semantics to keep in mind when tracing generic code:
//! - **Comparisons** look at the *sample values* and are counted (above).
//! - **`is_zero()` / `is_one()` are structural**: a `Sym` is zero only if it *is* the
//!   constant-0 node (and one only if it is the constant-1 node), never merely because
//!   its sample is 0. Skipping work on `is_zero()` is therefore safe: it only skips
//!   terms that are identically zero.
//! - Handles are tied to the arena they were created in; using one after
//!   [`crate::graph::reset`] / [`crate::graph::take`] (or on another thread) panics.
//! - `signum` is traced as `copysign(1, x)`, `abs_sub` as `fdim`, `%` as `fmod`,
//!   `powf`/`powd` with non-small-integer exponents as `pow`; `sph_j0/1/2` are traced
//!   through their closed forms in sin/cos (no small-argument branch).

use crate::graph::{self, Func, Func2, Graph, NodeId, Op, OpCounts};
use num_dual::{DualNum, DualStruct, Mappable};
use num_traits::{FromPrimitive, Inv, Num, One, Signed, Zero};
use std::cell::Cell;
use std::fmt;
use std::iter::{Product, Sum};
use std::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};

/// Symbolic scalar: node id into the current thread's arena plus a sample value.
#[derive(Clone, Copy)]
pub struct Sym {
    id: NodeId,
    epoch: u32,
    val: f64,
}

/// Largest |n| for which `powi(n)` is expanded into multiplications.
const MAX_POWI_EXPANSION: u32 = 16;

thread_local! {
    static COMPARISONS: Cell<u64> = const { Cell::new(0) };
}

/// How many comparisons of sample values ([`Sym`] `==`, `<`, …, `is_positive`, `is_negative`)
/// this thread has made so far. It only grows: read it before and after a trace (see the
/// module doc).
pub fn comparisons() -> u64 {
    COMPARISONS.with(Cell::get)
}

fn compared() {
    COMPARISONS.with(|c| c.set(c.get() + 1));
}

impl Sym {
    fn make(val: f64, f: impl FnOnce(&mut Graph) -> NodeId) -> Sym {
        graph::with(|g| {
            let id = f(g);
            // a result folded to a constant carries exactly that constant as its sample
            // (e.g. inf·0 folds to 0), so that samples always agree with [`eval`]
            let val = g.op(id).as_const().unwrap_or(val);
            Sym {
                id,
                epoch: g.epoch(),
                val,
            }
        })
    }

    /// The constant `c` (any f64; non-finite constants are rejected at emission).
    pub fn constant(c: f64) -> Sym {
        Sym::make(c, |g| g.constant(c))
    }

    /// `args[arg][index]` of the function being traced, with sample value `sample`.
    ///
    /// # Panics
    /// If the same input was created before with a different sample.
    pub fn input(arg: usize, index: usize, sample: f64) -> Sym {
        Sym::make(sample, |g| g.input(arg, index, sample))
    }

    /// `inputs(arg, samples)[i] == Sym::input(arg, i, samples[i])`.
    pub fn inputs<const N: usize>(arg: usize, samples: &[f64; N]) -> [Sym; N] {
        std::array::from_fn(|i| Sym::input(arg, i, samples[i]))
    }

    /// The sample value.
    pub fn value(self) -> f64 {
        self.val
    }

    /// The node id in the arena.
    pub fn id(self) -> NodeId {
        self.id
    }

    pub(crate) fn epoch(self) -> u32 {
        self.epoch
    }

    /// The recorded operation of this node.
    pub fn op(self) -> Op {
        graph::with(|g| g.op(check(g, self)))
    }

    /// The constant value if this is a constant node.
    pub fn as_const(self) -> Option<f64> {
        self.op().as_const()
    }

    fn un(self, f: Func) -> Sym {
        let val = f.apply(self.val);
        Sym::make(val, |g| {
            let a = check(g, self);
            g.un(f, a)
        })
    }

    fn bin(self, f: Func2, other: Sym) -> Sym {
        let val = f.apply(self.val, other.val);
        Sym::make(val, |g| {
            let a = check(g, self);
            let b = check(g, other);
            g.bin(f, a, b)
        })
    }

    fn arith(self, other: Sym, val: f64, f: fn(&mut Graph, NodeId, NodeId) -> NodeId) -> Sym {
        Sym::make(val, |g| {
            let a = check(g, self);
            let b = check(g, other);
            f(g, a, b)
        })
    }

    fn pow_u(self, n: u32) -> Sym {
        // square-and-multiply, hash-consing shares the squares
        let mut result: Option<Sym> = None;
        let mut base = self;
        let mut n = n;
        while n > 0 {
            if n & 1 == 1 {
                result = Some(match result {
                    None => base,
                    Some(r) => r * base,
                });
            }
            n >>= 1;
            if n > 0 {
                base = base * base;
            }
        }
        result.unwrap_or_else(Sym::one)
    }
}

impl fmt::Debug for Sym {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Sym(#{} ≈ {:?})", self.id, self.val)
    }
}

/// Displays the sample value (so `Dual<Sym>` prints like `Dual<f64>`).
impl fmt::Display for Sym {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&self.val, f)
    }
}

/// Compares sample values, counted (a traced comparison is frozen at the sample point).
impl PartialEq for Sym {
    fn eq(&self, other: &Sym) -> bool {
        compared();
        self.val == other.val
    }
}

/// Compares sample values, counted (a traced comparison is frozen at the sample point).
impl PartialOrd for Sym {
    fn partial_cmp(&self, other: &Sym) -> Option<std::cmp::Ordering> {
        compared();
        self.val.partial_cmp(&other.val)
    }
}

/// Compares the sample value, counted.
impl PartialEq<f64> for Sym {
    fn eq(&self, other: &f64) -> bool {
        compared();
        self.val == *other
    }
}

/// Compares the sample value, counted.
impl PartialOrd<f64> for Sym {
    fn partial_cmp(&self, other: &f64) -> Option<std::cmp::Ordering> {
        compared();
        self.val.partial_cmp(other)
    }
}

impl From<f64> for Sym {
    fn from(c: f64) -> Sym {
        Sym::constant(c)
    }
}

// ---------------------------------------------------------------- arithmetic

impl Add for Sym {
    type Output = Sym;
    fn add(self, rhs: Sym) -> Sym {
        self.arith(rhs, self.val + rhs.val, Graph::add)
    }
}
impl Sub for Sym {
    type Output = Sym;
    fn sub(self, rhs: Sym) -> Sym {
        self.arith(rhs, self.val - rhs.val, Graph::sub)
    }
}
impl Mul for Sym {
    type Output = Sym;
    fn mul(self, rhs: Sym) -> Sym {
        self.arith(rhs, self.val * rhs.val, Graph::mul)
    }
}
impl Div for Sym {
    type Output = Sym;
    fn div(self, rhs: Sym) -> Sym {
        self.arith(rhs, self.val / rhs.val, Graph::div)
    }
}
impl Rem for Sym {
    type Output = Sym;
    fn rem(self, rhs: Sym) -> Sym {
        self.bin(Func2::Fmod, rhs)
    }
}
impl Neg for Sym {
    type Output = Sym;
    fn neg(self) -> Sym {
        Sym::make(-self.val, |g| {
            let a = check(g, self);
            g.neg(a)
        })
    }
}
impl Neg for &Sym {
    type Output = Sym;
    fn neg(self) -> Sym {
        -*self
    }
}

macro_rules! forward_binop {
    ($($tr:ident $m:ident $atr:ident $am:ident),*) => {$(
        impl<'a> $tr<&'a Sym> for Sym {
            type Output = Sym;
            fn $m(self, rhs: &'a Sym) -> Sym { $tr::$m(self, *rhs) }
        }
        impl<'a> $tr<Sym> for &'a Sym {
            type Output = Sym;
            fn $m(self, rhs: Sym) -> Sym { $tr::$m(*self, rhs) }
        }
        impl<'a, 'b> $tr<&'b Sym> for &'a Sym {
            type Output = Sym;
            fn $m(self, rhs: &'b Sym) -> Sym { $tr::$m(*self, *rhs) }
        }
        impl $tr<f64> for Sym {
            type Output = Sym;
            fn $m(self, rhs: f64) -> Sym { $tr::$m(self, Sym::constant(rhs)) }
        }
        impl<'a> $tr<f64> for &'a Sym {
            type Output = Sym;
            fn $m(self, rhs: f64) -> Sym { $tr::$m(*self, Sym::constant(rhs)) }
        }
        impl $tr<Sym> for f64 {
            type Output = Sym;
            fn $m(self, rhs: Sym) -> Sym { $tr::$m(Sym::constant(self), rhs) }
        }
        impl<'a> $tr<&'a Sym> for f64 {
            type Output = Sym;
            fn $m(self, rhs: &'a Sym) -> Sym { $tr::$m(Sym::constant(self), *rhs) }
        }
        impl $atr for Sym {
            fn $am(&mut self, rhs: Sym) { *self = $tr::$m(*self, rhs); }
        }
        impl<'a> $atr<&'a Sym> for Sym {
            fn $am(&mut self, rhs: &'a Sym) { *self = $tr::$m(*self, *rhs); }
        }
        impl $atr<f64> for Sym {
            fn $am(&mut self, rhs: f64) { *self = $tr::$m(*self, rhs); }
        }
    )*};
}

forward_binop!(
    Add add AddAssign add_assign,
    Sub sub SubAssign sub_assign,
    Mul mul MulAssign mul_assign,
    Div div DivAssign div_assign,
    Rem rem RemAssign rem_assign
);

impl Sum for Sym {
    fn sum<I: Iterator<Item = Sym>>(iter: I) -> Sym {
        iter.fold(Sym::zero(), |a, b| a + b)
    }
}
impl<'a> Sum<&'a Sym> for Sym {
    fn sum<I: Iterator<Item = &'a Sym>>(iter: I) -> Sym {
        iter.fold(Sym::zero(), |a, b| a + *b)
    }
}
impl Product for Sym {
    fn product<I: Iterator<Item = Sym>>(iter: I) -> Sym {
        iter.fold(Sym::one(), |a, b| a * b)
    }
}
impl<'a> Product<&'a Sym> for Sym {
    fn product<I: Iterator<Item = &'a Sym>>(iter: I) -> Sym {
        iter.fold(Sym::one(), |a, b| a * *b)
    }
}

// ---------------------------------------------------------------- num-traits

impl Zero for Sym {
    fn zero() -> Sym {
        Sym::constant(0.0)
    }
    /// Structural: true only for the constant-0 node, not for a zero sample.
    fn is_zero(&self) -> bool {
        self.as_const() == Some(0.0)
    }
}

impl One for Sym {
    fn one() -> Sym {
        Sym::constant(1.0)
    }
    /// Structural: true only for the constant-1 node, not for a sample equal to 1.
    fn is_one(&self) -> bool {
        self.as_const() == Some(1.0)
    }
}

impl Num for Sym {
    type FromStrRadixErr = <f64 as Num>::FromStrRadixErr;
    fn from_str_radix(s: &str, radix: u32) -> Result<Sym, Self::FromStrRadixErr> {
        <f64 as Num>::from_str_radix(s, radix).map(Sym::constant)
    }
}

impl Signed for Sym {
    fn abs(&self) -> Sym {
        self.un(Func::Abs)
    }
    /// `fdim(self, other) = max(self − other, 0)`.
    fn abs_sub(&self, other: &Sym) -> Sym {
        self.bin(Func2::Fdim, *other)
    }
    /// Traced as `copysign(1, self)` (1 for +0, −1 for −0, like `f64::signum`).
    fn signum(&self) -> Sym {
        Sym::one().bin(Func2::Copysign, *self)
    }
    /// Sample-based, counted as a comparison.
    fn is_positive(&self) -> bool {
        compared();
        self.val.is_sign_positive()
    }
    /// Sample-based, counted as a comparison.
    fn is_negative(&self) -> bool {
        compared();
        self.val.is_sign_negative()
    }
}

impl Inv for Sym {
    type Output = Sym;
    fn inv(self) -> Sym {
        DualNum::recip(&self)
    }
}

impl FromPrimitive for Sym {
    fn from_i64(n: i64) -> Option<Sym> {
        Some(Sym::constant(n as f64))
    }
    fn from_u64(n: u64) -> Option<Sym> {
        Some(Sym::constant(n as f64))
    }
    fn from_f64(n: f64) -> Option<Sym> {
        Some(Sym::constant(n))
    }
}

// ---------------------------------------------------------------- names

/// The naming hook of the generic code (`tvsmc_core::real::Real::named_eq`, `section`): the
/// name and equation go to the node in the arena ([`Graph::set_name`]; a constant is never
/// named, the first name of a node is kept), the section becomes the one of the nodes created
/// from now on ([`Graph::enter_section`]). Neither creates or changes a node.
impl tvsmc_core::real::Named for Sym {
    const RECORDS: bool = true;
    fn record_name(self, name: &str, eq: &str) -> Sym {
        graph::with(|g| {
            let id = check(g, self);
            g.set_name(id, name, eq);
        });
        self
    }
    fn enter_section(title: &str) {
        graph::with(|g| g.enter_section(title));
    }
}

// ---------------------------------------------------------------- num-dual

impl DualStruct for Sym {
    type Real = f64;
    type Inner = Sym;
    /// The sample value.
    fn re(&self) -> f64 {
        self.val
    }
    fn from_inner(inner: &Sym) -> Sym {
        *inner
    }
}

impl Mappable<Sym> for Sym {
    type Output<O> = O;
    fn map_dual<M: Fn(Sym) -> O, O>(self, f: M) -> O {
        f(self)
    }
}

impl DualNum for Sym {
    type Primitive = f64;
    const NDERIV: usize = 0;
    type InnerDual = Sym;

    fn from_re(re: Sym) -> Sym {
        re
    }
    fn scale(self, factor: &Sym) -> Sym {
        self * *factor
    }
    /// `1 / x` as a division node.
    fn recip(&self) -> Sym {
        Sym::one() / *self
    }
    /// Small exponents (|n| ≤ 16) are expanded into multiplications (x⁻ⁿ = 1/xⁿ).
    fn powi(&self, n: i32) -> Sym {
        let k = n.unsigned_abs();
        if k > MAX_POWI_EXPANSION {
            return self.bin(Func2::Pow, Sym::constant(f64::from(n)));
        }
        let p = self.pow_u(k);
        if n < 0 {
            Sym::one() / p
        } else {
            p
        }
    }
    fn powf(&self, n: f64) -> Sym {
        if n == n.trunc() && n.abs() <= f64::from(MAX_POWI_EXPANSION) {
            self.powi(n as i32)
        } else if n == 0.5 {
            self.sqrt()
        } else {
            self.bin(Func2::Pow, Sym::constant(n))
        }
    }
    fn powd(&self, exp: Sym) -> Sym {
        match exp.as_const() {
            Some(n) => self.powf(n),
            None => self.bin(Func2::Pow, exp),
        }
    }
    fn mul_add(&self, a: Sym, b: Sym) -> Sym {
        *self * a + b
    }
    fn sqrt(&self) -> Sym {
        self.un(Func::Sqrt)
    }
    fn cbrt(&self) -> Sym {
        self.un(Func::Cbrt)
    }
    fn exp(&self) -> Sym {
        self.un(Func::Exp)
    }
    fn exp2(&self) -> Sym {
        self.un(Func::Exp2)
    }
    fn exp_m1(&self) -> Sym {
        self.un(Func::ExpM1)
    }
    fn ln(&self) -> Sym {
        self.un(Func::Ln)
    }
    /// `ln(x) / ln(base)`.
    fn log(&self, base: f64) -> Sym {
        self.ln() / Sym::constant(libm::log(base))
    }
    fn log2(&self) -> Sym {
        self.un(Func::Log2)
    }
    fn log10(&self) -> Sym {
        self.un(Func::Log10)
    }
    fn ln_1p(&self) -> Sym {
        self.un(Func::Ln1p)
    }
    fn sin(&self) -> Sym {
        self.un(Func::Sin)
    }
    fn cos(&self) -> Sym {
        self.un(Func::Cos)
    }
    fn tan(&self) -> Sym {
        self.un(Func::Tan)
    }
    /// Two nodes sharing the argument; the emitter fuses them into one `libm::sincos`.
    fn sin_cos(&self) -> (Sym, Sym) {
        (self.sin(), self.cos())
    }
    fn asin(&self) -> Sym {
        self.un(Func::Asin)
    }
    fn acos(&self) -> Sym {
        self.un(Func::Acos)
    }
    fn atan(&self) -> Sym {
        self.un(Func::Atan)
    }
    /// `atan2(self, other)`.
    fn atan2(&self, other: Sym) -> Sym {
        self.bin(Func2::Atan2, other)
    }
    fn sinh(&self) -> Sym {
        self.un(Func::Sinh)
    }
    fn cosh(&self) -> Sym {
        self.un(Func::Cosh)
    }
    fn tanh(&self) -> Sym {
        self.un(Func::Tanh)
    }
    fn asinh(&self) -> Sym {
        self.un(Func::Asinh)
    }
    fn acosh(&self) -> Sym {
        self.un(Func::Acosh)
    }
    fn atanh(&self) -> Sym {
        self.un(Func::Atanh)
    }
    /// `sin(x)/x` (no small-argument branch).
    fn sph_j0(&self) -> Sym {
        self.sin() / *self
    }
    /// `(sin(x)/x − cos(x))/x` (no small-argument branch).
    fn sph_j1(&self) -> Sym {
        let (s, c) = self.sin_cos();
        let rec = DualNum::recip(self);
        (s * rec - c) * rec
    }
    /// `((3 − x²) sin(x) − 3x cos(x)) / x³` (no small-argument branch).
    fn sph_j2(&self) -> Sym {
        let (s, c) = self.sin_cos();
        let x = *self;
        let s2 = x * x;
        ((Sym::constant(3.0) - s2) * s - x * c * 3.0) / (x * s2)
    }
}

/// Check that `s` belongs to the current arena and return its id.
pub(crate) fn check(g: &Graph, s: Sym) -> NodeId {
    assert!(
        s.epoch() == g.epoch(),
        "tvsmc-codegen: Sym #{} is from another arena (created before graph::reset/take, \
         or on another thread)",
        s.id()
    );
    s.id()
}

/// Evaluate `outputs` on `inputs` (`inputs[arg][index]`) in the current arena (graph.rs's
/// [`Graph::eval`] on their nodes).
///
/// This is the reference interpreter of the generated code: same operations, same
/// `libm` functions, same order of evaluation.
pub fn eval(outputs: &[Sym], inputs: &[&[f64]]) -> Vec<f64> {
    graph::with(|g| {
        let roots: Vec<NodeId> = outputs.iter().map(|&s| check(g, s)).collect();
        g.eval(&roots, inputs)
    })
}

/// Operation counts of `outputs` in the current arena.
pub fn count_ops(outputs: &[Sym]) -> OpCounts {
    graph::with(|g| {
        let roots: Vec<NodeId> = outputs.iter().map(|&s| check(g, s)).collect();
        g.count_ops(&roots)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::reset;
    use num_dual::{Dual, Dual2, Dual3, HyperDual};

    fn assert_dual<D: DualNum<Primitive = f64> + Copy + Send + Sync>() {}

    #[test]
    fn dual_types_over_sym_are_dualnum_copy() {
        assert_dual::<Sym>();
        assert_dual::<Dual<Sym>>();
        assert_dual::<Dual2<Sym>>();
        assert_dual::<Dual3<Sym>>();
        assert_dual::<Dual<Dual3<Sym>>>();
        assert_dual::<HyperDual<Sym>>();
    }

    #[test]
    fn dual_derivative_of_sin_x_times_x() {
        reset();
        let x0 = 0.7;
        let x = Sym::input(0, 0, x0);
        let d = Dual::new(x, Sym::one());
        let y = d.sin() * d;
        // samples agree with the numeric path
        let yn = Dual::new(x0, 1.0).sin() * Dual::new(x0, 1.0);
        assert!((y.re.value() - yn.re).abs() < 1e-15);
        assert!((y.eps.value() - yn.eps).abs() < 1e-15);
        // structure: one sincos, x·sin, x·cos, one add
        let k = count_ops(&[y.re, y.eps]);
        assert_eq!(k.calls.get("sincos"), Some(&1));
        assert_eq!(k.transcendental(), 1);
        assert_eq!((k.adds, k.muls, k.divs), (1, 2, 0));
        // interpreter at other points
        for &t in &[-2.0, 0.0, 0.3, 5.0] {
            let v = eval(&[y.eps], &[&[t]]);
            let want = libm::cos(t) * t + libm::sin(t);
            assert!((v[0] - want).abs() < 1e-14, "{t}: {} vs {want}", v[0]);
        }
    }

    #[test]
    fn dual3_matches_numeric() {
        reset();
        fn f<D: DualNum<Primitive = f64> + Copy>(x: D) -> D {
            (x * x + 1.0).sqrt() * x.cos() - x.powi(3) / (x.exp() + 2.0) + x.atan()
        }
        let x0 = 0.4;
        let xs = Sym::input(0, 0, x0);
        let ys = f(Dual3::new(xs, Sym::one(), Sym::zero(), Sym::zero()));
        let yn = f(Dual3::new(x0, 1.0, 0.0, 0.0));
        let parts = [ys.re, ys.v1, ys.v2, ys.v3];
        let want = [yn.re, yn.v1, yn.v2, yn.v3];
        for t in [0.4, -1.3, 2.2] {
            let got = eval(&parts, &[&[t]]);
            let yn = f(Dual3::new(t, 1.0, 0.0, 0.0));
            let want = [yn.re, yn.v1, yn.v2, yn.v3];
            for (g, w) in got.iter().zip(want) {
                assert!((g - w).abs() <= 1e-12 * (1.0 + w.abs()), "{t}: {g} vs {w}");
            }
        }
        for (p, w) in parts.iter().zip(want) {
            assert!((p.value() - w).abs() <= 1e-12 * (1.0 + w.abs()));
        }
    }

    #[test]
    fn powi_expands_into_multiplications() {
        reset();
        let x = Sym::input(0, 0, 1.1);
        assert_eq!(x.powi(0).as_const(), Some(1.0));
        assert_eq!(x.powi(1).id(), x.id());
        let k = count_ops(&[x.powi(2)]);
        assert_eq!((k.muls, k.divs, k.transcendental()), (1, 0, 0));
        let k = count_ops(&[x.powi(5)]);
        assert_eq!((k.muls, k.transcendental()), (3, 0));
        let k = count_ops(&[x.powi(-2)]);
        assert_eq!((k.muls, k.divs), (1, 1));
        let k = count_ops(&[x.powi(40)]);
        assert_eq!(k.calls.get("pow"), Some(&1));
        assert!((x.powi(5).value() - 1.1f64.powi(5)).abs() < 1e-15);
        assert_eq!(x.powf(2.0).id(), x.powi(2).id());
        assert_eq!(x.powf(0.5).id(), x.sqrt().id());
        assert_eq!(DualNum::recip(&x).op(), Op::Div(Sym::one().id(), x.id()));
        assert_eq!(x.mul_add(x, x).id(), (x * x + x).id());
    }

    #[test]
    fn exotic_functions_trace_without_panicking() {
        reset();
        let x = Sym::input(0, 0, 0.6);
        let y = Sym::input(0, 1, 1.9);
        let all = [
            x.cbrt(),
            x.exp2(),
            x.exp_m1(),
            x.log(3.0),
            x.log2(),
            x.log10(),
            x.ln_1p(),
            x.tan(),
            x.asin(),
            x.acos(),
            x.sinh(),
            x.cosh(),
            x.tanh(),
            x.asinh(),
            y.acosh(),
            x.atanh(),
            x.sph_j0(),
            x.sph_j1(),
            x.sph_j2(),
            x.powf(1.3),
            x.powd(y),
            x % y,
            x.abs(),
            x.signum(),
            x.abs_sub(&y),
            x.inv(),
            [x, y].iter().sum(),
            [x, y].into_iter().product(),
        ];
        let got = eval(&all, &[&[0.6, 1.9]]);
        for (s, g) in all.iter().zip(&got) {
            assert!(
                (s.value() - g).abs() <= 1e-15 * (1.0 + g.abs()),
                "{s:?}: {g}"
            );
        }
        assert!((x.sph_j1().value() - 0.6f64.sph_j1()).abs() < 1e-15);
        assert!((x.log(3.0).value() - 0.6f64.log(3.0)).abs() < 1e-15);
    }

    #[test]
    fn comparisons_use_samples() {
        reset();
        let a = Sym::input(0, 0, 1.0);
        let b = Sym::input(0, 1, 2.0);
        assert!(a < b);
        assert!(b > 1.5);
        assert!(a == 1.0);
        assert!(a.is_positive() && !(-a).is_positive());
        assert_eq!(format!("{a}"), "1");
        assert_eq!(
            Sym::from_str_radix("2.5", 10).unwrap().as_const(),
            Some(2.5)
        );
        assert_eq!(Sym::from_i64(3).unwrap().as_const(), Some(3.0));
        assert_eq!(Sym::from(4.0).as_const(), Some(4.0));
    }

    #[test]
    fn comparisons_are_counted() {
        reset();
        let a = Sym::input(0, 0, 1.0);
        let b = Sym::input(0, 1, 2.0);
        let before = comparisons();
        let _ = (a + b * 2.0).sin().abs().signum();
        assert_eq!(
            comparisons(),
            before,
            "arithmetic and functions compare nothing"
        );
        assert!(a < b);
        assert_eq!(comparisons(), before + 1);
        assert!(a != b && b > 1.5 && a.is_positive() && !a.is_negative());
        assert_eq!(comparisons(), before + 5);
        // num-dual compares the real parts: Dual's `<` and its `abs` (a branch on is_positive)
        let (da, db) = (Dual::new(a, Sym::one()), Dual::new(b, Sym::one()));
        assert!(da < db);
        let _ = da.abs();
        assert_eq!(comparisons(), before + 7);
    }

    #[test]
    fn f64_on_the_left() {
        reset();
        let a = Sym::input(0, 0, 3.0);
        assert_eq!((2.0 * a).id(), (a * 2.0).id());
        assert_eq!((1.0 - a).value(), -2.0);
        assert_eq!((6.0 / a).value(), 2.0);
        let mut b = a;
        b += 1.0;
        b *= a;
        b -= &a;
        b /= 2.0;
        assert_eq!(b.value(), ((3.0 + 1.0) * 3.0 - 3.0) / 2.0);
    }
}

#[cfg(test)]
mod graph_tests {
    //! The arena's folding and hash-consing, through the `Sym` constructors.
    use super::*;
    use crate::graph::*;
    use num_dual::DualNum;
    use num_traits::{One, Zero};

    fn x(i: usize) -> Sym {
        Sym::input(0, i, 1.5 + i as f64)
    }

    #[test]
    fn folding_rules() {
        reset();
        let (a, b) = (x(0), x(1));
        let zero = Sym::zero();
        let one = Sym::one();
        assert_eq!((a * zero).id(), zero.id());
        assert_eq!((zero * a).id(), zero.id());
        assert_eq!((a * one).id(), a.id());
        assert_eq!((one * a).id(), a.id());
        assert_eq!((a + zero).id(), a.id());
        assert_eq!((zero + a).id(), a.id());
        assert_eq!((a - zero).id(), a.id());
        assert_eq!((zero - a).op(), Op::Neg(a.id()));
        assert_eq!((a / one).id(), a.id());
        assert_eq!((-(-a)).id(), a.id());
        assert_eq!((a * -1.0).op(), Op::Neg(a.id()));
        assert_eq!((Sym::constant(-1.0) * a).op(), Op::Neg(a.id()));
        assert!((a - a).is_zero());
        assert_eq!((Sym::constant(2.0) * 3.5).as_const(), Some(7.0));
        assert_eq!((Sym::constant(2.0) - 3.5).as_const(), Some(-1.5));
        assert_eq!(Sym::constant(2.0).sqrt().as_const(), Some(libm::sqrt(2.0)));
        // exact reciprocal only
        let h = a / 4.0;
        match h.op() {
            Op::Mul(p, q) => {
                assert_eq!(p, a.id());
                assert_eq!(Sym::constant(0.25).id(), q);
            }
            op => panic!("expected a multiplication, got {op:?}"),
        }
        assert!(matches!((a / 3.0).op(), Op::Div(..)));
        assert!(matches!((a / 0.0).op(), Op::Div(..)));
        // a + (−b) → a − b, a − (−b) → a + b, −(a − b) → b − a
        assert_eq!((a + -b).op(), Op::Sub(a.id(), b.id()));
        assert_eq!((a - -b).id(), (a + b).id());
        assert_eq!((-(a - b)).op(), Op::Sub(b.id(), a.id()));
        // −0.0 is the zero node
        assert!(Sym::constant(-0.0).is_zero());
        assert_eq!(Sym::constant(-0.0).value().to_bits(), 0.0f64.to_bits());
    }

    #[test]
    fn structural_zero_not_sample_zero() {
        reset();
        let a = Sym::input(0, 0, 0.0);
        assert_eq!(a.value(), 0.0);
        assert!(!a.is_zero());
        assert!(Sym::constant(0.0).is_zero());
        assert!(!Sym::input(0, 1, 1.0).is_one());
        assert!(Sym::constant(1.0).is_one());
    }

    #[test]
    fn hash_consing_is_cse() {
        reset();
        let (a, b) = (x(0), x(1));
        let e1 = (a * b).sin() + a;
        let n = with(|g| g.len());
        let e2 = (a * b).sin() + a;
        assert_eq!(e1.id(), e2.id());
        assert_eq!(with(|g| g.len()), n, "no new node for the same expression");
        // commutativity
        assert_eq!((a * b).id(), (b * a).id());
        assert_eq!((a + b).id(), (b + a).id());
        assert_ne!((a - b).id(), (b - a).id());
        assert_eq!(Sym::input(0, 0, 1.5).id(), a.id());
    }

    #[test]
    fn op_counts_of_known_expression() {
        reset();
        let (a, b, c) = (x(0), x(1), x(2));
        // (a·b + c)/a − sqrt(a·b) + sin(c)·cos(c) + atan2(a, b)
        let ab = a * b;
        let _dead = (a * c).exp() + b * b; // unreachable from the output
        let e = (ab + c) / a - ab.sqrt() + c.sin() * c.cos() + a.atan2(b);
        let k = count_ops(&[e]);
        assert_eq!(k.inputs, 3);
        assert_eq!(k.adds, 4);
        assert_eq!(k.muls, 2);
        assert_eq!(k.divs, 1);
        assert_eq!(k.transcendental(), 3);
        assert_eq!(k.calls.get("sincos"), Some(&1));
        assert_eq!(k.calls.get("sqrt"), Some(&1));
        assert_eq!(k.calls.get("atan2"), Some(&1));
        assert_eq!(k.calls.get("exp"), None);
        assert_eq!(k.flops(), 7);
        // 3 inputs + 4 add + 2 mul + 1 div + sqrt, sin, cos, atan2
        assert_eq!(k.nodes, 14);
        assert_eq!(
            k.summary(),
            "4 add, 2 mul, 1 div, 3 transcendental (1 atan2, 1 sincos, 1 sqrt)"
        );
    }

    #[test]
    fn eval_matches_samples() {
        reset();
        let (a, b) = (x(0), x(1));
        let e = [(a * b).sin() / b - a.powi(3), a.atan2(b) * 0.5 + b.ln()];
        let v = eval(&e, &[&[1.5, 2.5]]);
        assert_eq!(v, vec![e[0].value(), e[1].value()]);
        let v = eval(&e, &[&[-0.3, 0.7]]);
        let want0 = libm::sin(-0.3 * 0.7) / 0.7 - (-0.3f64 * -0.3) * -0.3;
        assert!((v[0] - want0).abs() < 1e-15);
    }

    #[test]
    #[should_panic(expected = "another arena")]
    fn stale_handle_is_rejected() {
        reset();
        let a = x(0);
        reset();
        let _ = a + 1.0;
    }

    #[test]
    fn take_returns_graph() {
        reset();
        let a = x(0) * x(1);
        let g = take();
        assert!(matches!(g.op(a.id()), Op::Mul(..)));
        assert!(with(|g| g.is_empty()));
    }
}
