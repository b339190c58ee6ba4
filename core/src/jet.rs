//! Truncated Taylor series in time: the carrier of every time-varying quantity (docs/conventions.md §5).
//!
//! A `Jet<T, N>` holds normalized Taylor coefficients `c[k] = f⁽ᵏ⁾(t)/k!` of a function around the
//! current time, valid up to order `len - 1` (`len ≤ N`). Products truncate to the shorter of the
//! two operands, `d/dt` ([`Jet::deriv`]) shifts the coefficients and loses the top order, so each
//! quantity carries exactly the orders its inputs determine and nothing pretends to more. Constants
//! are exact to every order. The recursions are the standard ones of automatic Taylor expansion
//! (Griewank & Walther, ch. 13); none branches on a value, so the code traces.

use crate::real::Real;
use core::ops::{Add, Div, Mul, Neg, Sub};

/// A truncated Taylor series with at most `N` coefficients over the scalar `T`.
#[derive(Clone, Copy, Debug)]
pub struct Jet<T, const N: usize> {
    c: [T; N],
    len: usize,
    /// The exact constant 0 (structural: set only by [`Jet::zero`] / `cst(0.0)`, the same on
    /// every path, never from a value). It annihilates products at every order, so a term
    /// known to vanish does not shorten the jets it meets.
    zero: bool,
}

impl<T: Real, const N: usize> Jet<T, N> {
    /// A constant: exact at every order.
    pub fn constant(v: T) -> Self {
        let mut c = [T::zero(); N];
        c[0] = v;
        Self {
            c,
            len: N,
            zero: false,
        }
    }

    /// The exact constant 0.
    pub fn exact_zero() -> Self {
        Self {
            c: [T::zero(); N],
            len: N,
            zero: true,
        }
    }

    /// The independent variable t around `t0`: `t0 + 1·(t − t0)`.
    pub fn variable(t0: T) -> Self {
        let mut j = Self::constant(t0);
        if N > 1 {
            j.c[1] = T::one();
        }
        j
    }

    /// From normalized Taylor coefficients (`coeffs[k] = f⁽ᵏ⁾/k!`); valid to `coeffs.len() - 1`.
    pub fn from_taylor(coeffs: &[T]) -> Self {
        let len = coeffs.len().min(N);
        let mut c = [T::zero(); N];
        c[..len].copy_from_slice(&coeffs[..len]);
        Self {
            c,
            len,
            zero: false,
        }
    }

    /// From raw derivatives (`derivs[k] = f⁽ᵏ⁾`).
    pub fn from_derivatives(derivs: &[T]) -> Self {
        let mut j = Self::from_taylor(derivs);
        let mut fact = 1.0;
        for k in 1..j.len {
            fact *= k as f64;
            j.c[k] = j.c[k] / fact;
        }
        j
    }

    /// Number of valid coefficients (orders 0..len-1).
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when not even the value is known (the derivative of a jet of length 1).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The value f(t).
    pub fn re(&self) -> T {
        self.c[0]
    }

    /// Normalized Taylor coefficient k (f⁽ᵏ⁾/k!); zero past `len`.
    pub fn taylor(&self, k: usize) -> T {
        if k < self.len {
            self.c[k]
        } else {
            T::zero()
        }
    }

    /// The k-th time derivative f⁽ᵏ⁾(t), k < len.
    pub fn derivative(&self, k: usize) -> T {
        assert!(
            k < self.len,
            "derivative {k} of a jet valid to order {}",
            self.len - 1
        );
        let fact: f64 = (1..=k).map(|i| i as f64).product();
        self.c[k] * fact
    }

    /// d/dt: shifts the coefficients, loses the top order.
    pub fn deriv(&self) -> Self {
        if self.zero {
            return *self;
        }
        let mut c = [T::zero(); N];
        for k in 0..self.len.saturating_sub(1) {
            c[k] = self.c[k + 1] * (k + 1) as f64;
        }
        Self {
            c,
            len: self.len.saturating_sub(1),
            zero: false,
        }
    }

    /// Keeps at most `len` coefficients.
    pub fn truncate(mut self, len: usize) -> Self {
        for k in len..self.len {
            self.c[k] = T::zero();
        }
        self.len = self.len.min(len);
        self
    }

    /// Maps every coefficient (e.g. to lift a jet of f64 into a jet of dual numbers).
    pub fn map<U: Real>(&self, f: impl Fn(T) -> U) -> Jet<U, N> {
        let mut c = [U::zero(); N];
        for k in 0..self.len {
            c[k] = f(self.c[k]);
        }
        Jet {
            c,
            len: self.len,
            zero: self.zero,
        }
    }

    /// Integrates w into the series whose value at t is `z0`: z = z0 + ∫w, one order longer.
    fn integrate(z0: T, w: &Self) -> Self {
        let mut c = [T::zero(); N];
        c[0] = z0;
        let len = (w.len + 1).min(N);
        for k in 1..len {
            c[k] = w.c[k - 1] / k as f64;
        }
        Self {
            c,
            len,
            zero: false,
        }
    }

    fn binary(self, o: Self, f: impl Fn(T, T) -> T) -> Self {
        let len = self.len.min(o.len);
        let mut c = [T::zero(); N];
        for k in 0..len {
            c[k] = f(self.c[k], o.c[k]);
        }
        Self {
            c,
            len,
            zero: false,
        }
    }
}

impl<T: Real, const N: usize> Add for Jet<T, N> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        if self.zero {
            return o;
        }
        if o.zero {
            return self;
        }
        self.binary(o, |a, b| a + b)
    }
}

impl<T: Real, const N: usize> Sub for Jet<T, N> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        if o.zero {
            return self;
        }
        if self.zero {
            return -o;
        }
        self.binary(o, |a, b| a - b)
    }
}

impl<T: Real, const N: usize> Neg for Jet<T, N> {
    type Output = Self;
    fn neg(mut self) -> Self {
        for k in 0..self.len {
            self.c[k] = -self.c[k];
        }
        self
    }
}

/// Cauchy product, truncated to the shorter operand.
impl<T: Real, const N: usize> Mul for Jet<T, N> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        if self.zero || o.zero {
            return Self::exact_zero();
        }
        let len = self.len.min(o.len);
        let mut c = [T::zero(); N];
        for k in 0..len {
            let mut s = self.c[0] * o.c[k];
            for j in 1..=k {
                s = s + self.c[j] * o.c[k - j];
            }
            c[k] = s;
        }
        Self {
            c,
            len,
            zero: false,
        }
    }
}

/// q = a / b: q_k = (a_k − Σ_{j≥1} b_j q_{k−j}) / b_0, with one reciprocal of b_0.
impl<T: Real, const N: usize> Div for Jet<T, N> {
    type Output = Self;
    fn div(self, b: Self) -> Self {
        if self.zero {
            return self;
        }
        let len = self.len.min(b.len);
        let mut q = [T::zero(); N];
        let r = b.c[0].recip();
        q[0] = self.c[0] * r;
        for k in 1..len {
            let mut s = self.c[k];
            for j in 1..=k {
                s = s - b.c[j] * q[k - j];
            }
            q[k] = s * r;
        }
        Self {
            c: q,
            len,
            zero: false,
        }
    }
}

macro_rules! scalar_ops {
    ($($tr:ident $f:ident),*) => {$(
        impl<T: Real, const N: usize> $tr<f64> for Jet<T, N> {
            type Output = Self;
            fn $f(self, o: f64) -> Self {
                self.$f(Self::constant(T::cst(o)))
            }
        }
    )*};
}
scalar_ops!(Add add, Sub sub);

impl<T: Real, const N: usize> Mul<f64> for Jet<T, N> {
    type Output = Self;
    fn mul(mut self, o: f64) -> Self {
        if o == 0.0 {
            return Self::exact_zero();
        }
        for k in 0..self.len {
            self.c[k] = self.c[k] * o;
        }
        self
    }
}

impl<T: Real, const N: usize> Div<f64> for Jet<T, N> {
    type Output = Self;
    fn div(mut self, o: f64) -> Self {
        for k in 0..self.len {
            self.c[k] = self.c[k] / o;
        }
        self
    }
}

impl<T: Real, const N: usize> Real for Jet<T, N> {
    fn cst(c: f64) -> Self {
        if c == 0.0 {
            Self::exact_zero()
        } else {
            Self::constant(T::cst(c))
        }
    }
    fn value(&self) -> f64 {
        self.c[0].value()
    }
    fn sin(self) -> Self {
        self.sin_cos().0
    }
    fn signum(self) -> Self {
        let mut j = Self::constant(self.c[0].signum());
        j.len = self.len;
        j
    }
    fn cos(self) -> Self {
        self.sin_cos().1
    }
    /// s' = c·u', c' = −s·u': s_k = (1/k) Σ j u_j c_{k−j}, c_k = −(1/k) Σ j u_j s_{k−j}.
    fn sin_cos(self) -> (Self, Self) {
        let mut s = [T::zero(); N];
        let mut c = [T::zero(); N];
        (s[0], c[0]) = self.c[0].sin_cos();
        for k in 1..self.len {
            let mut ss = self.c[1] * c[k - 1];
            let mut cc = self.c[1] * s[k - 1];
            for j in 2..=k {
                ss = ss + self.c[j] * c[k - j] * j as f64;
                cc = cc + self.c[j] * s[k - j] * j as f64;
            }
            s[k] = ss / k as f64;
            c[k] = -cc / k as f64;
        }
        (
            Self {
                c: s,
                len: self.len,
                zero: false,
            },
            Self {
                c,
                len: self.len,
                zero: false,
            },
        )
    }
    /// s² = u: s_k = (u_k − Σ_{1≤j<k} s_j s_{k−j}) / (2 s_0).
    fn sqrt(self) -> Self {
        let mut s = [T::zero(); N];
        s[0] = self.c[0].sqrt();
        let r = (s[0] * 2.0).recip();
        for k in 1..self.len {
            let mut a = self.c[k];
            for j in 1..k {
                a = a - s[j] * s[k - j];
            }
            s[k] = a * r;
        }
        Self {
            c: s,
            len: self.len,
            zero: self.zero,
        }
    }
    /// acos(u)' = −u' / sqrt(1 − u²).
    fn acos(self) -> Self {
        let w = -self.deriv() / (Self::cst(1.0) - self * self).sqrt();
        Self::integrate(self.c[0].acos(), &w).truncate(self.len)
    }
    /// atan2(y, x)' = (x y' − y x') / (x² + y²).
    fn atan2(self, x: Self) -> Self {
        let y = self;
        let w = (x * y.deriv() - y * x.deriv()) / (x * x + y * y);
        Self::integrate(y.c[0].atan2(x.c[0]), &w).truncate(y.len.min(x.len))
    }
    const NAMES: bool = T::NAMES;
    /// Names coefficient k of the jet of f = `name` by what it is: f, ḟ (`_dot`), then
    /// f⁽ᵏ⁾/k! (`_ddot_half`, `_dddot_over6`, …); a name that already ends in `_dot` or
    /// `_ddot` counts its dots (the jet of θ̇ names its coefficient 1 `th_ddot`).
    fn named_eq(mut self, name: &str, eq: &str) -> Self {
        if !T::NAMES || self.zero {
            return self;
        }
        let (stem, dots) = split_dots(name);
        for k in 0..self.len {
            self.c[k] = self.c[k].named_eq(&coefficient_name(stem, dots, k), eq);
        }
        self
    }
    fn section(title: &str) {
        T::section(title)
    }
}

/// `name` without its derivative suffix, and the order that suffix stands for.
fn split_dots(name: &str) -> (&str, usize) {
    for (suffix, dots) in [("_dddot", 3), ("_ddot", 2), ("_dot", 1)] {
        if let Some(stem) = name.strip_suffix(suffix) {
            return (stem, dots);
        }
    }
    (name, 0)
}

/// The name of Taylor coefficient k of the jet of the `dots`-th derivative of `stem`:
/// f⁽ᵈ⁾ for k ≤ 1 (`th`, `th_dot`, `th_ddot`, `th_dddot`, `th_d4`, …), f⁽ᵈ⁾/k! beyond.
fn coefficient_name(stem: &str, dots: usize, k: usize) -> String {
    let d = dots + k;
    let suffix = match d {
        0 => String::new(),
        1 => "_dot".into(),
        2 => "_ddot".into(),
        3 => "_dddot".into(),
        _ => format!("_d{d}"),
    };
    let scale = match k {
        0 | 1 => String::new(),
        2 => "_half".into(),
        _ => format!("_over{}", (1..=k).product::<usize>()),
    };
    format!("{stem}{suffix}{scale}")
}

#[cfg(test)]
mod tests {
    use super::{coefficient_name, split_dots};

    /// Coefficient k of the jet of f⁽ᵈ⁾ is f⁽ᵈ⁺ᵏ⁾/k!: named for what it is.
    #[test]
    fn coefficient_names_say_what_the_coefficient_is() {
        let names: Vec<String> = (0..4).map(|k| coefficient_name("th1_ref", 0, k)).collect();
        assert_eq!(
            names,
            [
                "th1_ref",
                "th1_ref_dot",
                "th1_ref_ddot_half",
                "th1_ref_dddot_over6"
            ]
        );
        let (stem, dots) = split_dots("th1_ref_dot");
        assert_eq!((stem, dots), ("th1_ref", 1));
        assert_eq!(coefficient_name(stem, dots, 1), "th1_ref_ddot");
        assert_eq!(coefficient_name(stem, dots, 4), "th1_ref_d5_over24");
        assert_eq!(split_dots("m11"), ("m11", 0));
    }
}
