//! The numeric path end to end: reference jets → linearization → STEP 1 → STEP 2–5, on f64
//! jets at run time, for any mechanical plant and joint reference (any n, m, μ).
//!
//! The structure the generated code is specialized to — μ from STEP 1 and the frozen elimination
//! order of Rᵀ — is found once by [`analyze`] at a sample time; [`gains_at`] then evaluates the
//! same arithmetic the generator traces. The jet length follows from μ: a mechanical plant's
//! B(t) depends on q* only and A(t) on q̈* at most, so q* to order 2·max μ suffices.

use crate::closed_form::mechanical_gains;
use crate::controllability::{step1, step1_to_depth, ControllabilityError, Indices};
use crate::jet::Jet;
use crate::linalg::Mat;
use crate::placement::{
    self, elimination_order, r_inverse_rows, r_matrix, try_place_rows, Design, Placement,
};
use crate::plant::mass_rows;
use crate::plant::{linearize, linearize_mechanical, mechanical_reference, Mechanical};
use crate::reference::JointReference;

/// A failure of the method at some time.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MethodError {
    #[error("at t = {t} s: {source}")]
    NotControllable {
        t: f64,
        #[source]
        source: ControllabilityError,
    },
    #[error("at t = {t} s the controllability indices are {found:?}, but {expected:?} at the sample time: the structure changes along the trajectory")]
    StructureChanged {
        t: f64,
        expected: Vec<usize>,
        found: Vec<usize>,
    },
    #[error("at t = {t} s {what} is not finite")]
    NotFinite { t: f64, what: String },
    #[error("jets of length {0} are not supported (at most {MAX_JET_LEN}); the plant needs too many derivatives")]
    JetTooLong(usize),
    #[error("design: {0}")]
    Design(String),
    #[error("at t = {t} s the mass matrix M(q*) is not positive definite (smallest eigenvalue {smallest:.3e}, along joint {joint} mostly): a joint that moves no mass or inertia, or a body whose inertia is not physical; end the chain before it (the tip), give that joint a rotor inertia ([robot] armature), or check the links' masses and inertias")]
    MassMatrix {
        t: f64,
        smallest: f64,
        /// The joint (1-based, root → tip) with the largest component of the eigenvector.
        joint: usize,
    },
}

/// Longest jet the numeric path dispatches to.
pub const MAX_JET_LEN: usize = 33;

/// The jet lengths the numeric path is compiled for (each one instance of its generic code):
/// a jet of any length L ≤ [`MAX_JET_LEN`] runs as the shortest of them ≥ L.
pub const JET_LENS: [usize; 5] = [3, 5, 9, 17, MAX_JET_LEN];

/// The jet length a request for `len` runs with ([`JET_LENS`]), `None` past [`MAX_JET_LEN`].
pub fn supported_len(len: usize) -> Option<usize> {
    JET_LENS.into_iter().find(|&n| n >= len)
}

/// The structure found at a sample time.
#[derive(Debug, Clone, PartialEq)]
pub struct Structure {
    /// Controllability indices μ (STEP 1).
    pub mu: Vec<usize>,
    /// Margin of STEP 1 at the sample time (smallest relative residual of a kept column).
    pub margin: f64,
    /// Frozen elimination order for Rᵀ.
    pub order: Vec<usize>,
    /// How the rows of R⁻¹ that (8) needs are obtained.
    pub rows: RowsMethod,
    /// Length of the joint jets that determine R(t) (for [`r_at`]).
    pub r_jet_len: usize,
    /// Length of the joint jets needed by the gains (the shortest that leaves every output
    /// jet valid, and T valid to first order for Ṫ; 2·max μ + 3 for the arm).
    pub jet_len: usize,
}

/// How the rows μ1+…+μi of R⁻¹ are obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowsMethod {
    /// Solve Rᵀ y = e with the frozen elimination order (any plant).
    Inverse,
    /// [M_i(q*), 0] from the mechanical structure ([`crate::plant::mass_rows`]), checked
    /// against [`RowsMethod::Inverse`] at the sample point.
    MassMatrix,
}

/// The rows of R⁻¹ that (8) needs, by `method`.
pub fn rows_of<S: crate::real::Scalar, P: Mechanical<S>, const N: usize>(
    plant: &P,
    method: RowsMethod,
    q: &[Jet<S, N>],
    a: &Mat<Jet<S, N>>,
    b: &Mat<Jet<S, N>>,
    mu: &[usize],
    order: &[usize],
) -> Vec<Vec<Jet<S, N>>> {
    match method {
        RowsMethod::Inverse => r_inverse_rows(a, b, mu, order).unwrap_or_default(),
        RowsMethod::MassMatrix => mass_rows(plant, q),
    }
}

/// A(t), B(t) (55) as the rows method goes with: the closed form of a mechanical plant
/// ([`linearize_mechanical`], 2·dof passes of inverse dynamics) where the mechanical rows
/// apply, the dual numbers through f ([`linearize`], n + m passes) otherwise. Both are exact.
pub fn linearization_of<S: crate::real::Scalar, P: Mechanical<S>, const N: usize>(
    plant: &P,
    method: RowsMethod,
    q: &[Jet<S, N>],
    xs: &[Jet<S, N>],
    us: &[Jet<S, N>],
) -> (Mat<Jet<S, N>>, Mat<Jet<S, N>>) {
    match method {
        RowsMethod::Inverse => linearize(plant, xs, us),
        RowsMethod::MassMatrix => linearize_mechanical(plant, q),
    }
}

/// Everything at one time, as f64 values.
#[derive(Debug, Clone, PartialEq)]
pub struct GainsAt {
    pub t: f64,
    pub xs: Vec<f64>,
    pub us: Vec<f64>,
    pub a: Mat<f64>,
    pub b: Mat<f64>,
    pub t_mat: Mat<f64>,
    pub t_dot: Mat<f64>,
    pub d: Mat<f64>,
    pub lambda: Mat<f64>,
    /// Controllability indices the gains were computed for.
    pub mu: Vec<usize>,
}

impl GainsAt {
    /// Relative residual of identity (26) at t ([`placement::residual`]), for the α the gains
    /// were computed with. A check, computed on demand, not on the control path.
    pub fn residual(&self, alpha: &[Vec<f64>]) -> f64 {
        placement::residual(
            &self.a,
            &self.b,
            &self.t_mat,
            &self.t_dot,
            &self.d,
            &self.lambda,
            &self.mu,
            alpha,
        )
    }

    /// True when every number is finite.
    pub fn is_finite(&self) -> bool {
        let mats = [&self.a, &self.b, &self.t_mat, &self.d, &self.lambda];
        self.xs.iter().chain(&self.us).all(|x| x.is_finite())
            && mats
                .iter()
                .all(|m| m.values().iter().all(|x| x.is_finite()))
    }
}

/// Calls `$f::<N>(args)` with N = [`supported_len`]`($len)`; one arm per entry of
/// [`JET_LENS`] (a test checks that every length up to [`MAX_JET_LEN`] is served).
macro_rules! dispatch {
    ($len:expr, $f:ident ( $($arg:expr),* )) => {
        match supported_len($len) {
            Some(3) => Ok($f::<_, _, 3>($($arg),*)),
            Some(5) => Ok($f::<_, _, 5>($($arg),*)),
            Some(9) => Ok($f::<_, _, 9>($($arg),*)),
            Some(17) => Ok($f::<_, _, 17>($($arg),*)),
            Some(MAX_JET_LEN) => Ok($f::<_, _, MAX_JET_LEN>($($arg),*)),
            _ => Err(MethodError::JetTooLong($len)),
        }
    };
}

/// (x*, u*, A, B) as jets.
pub type Linearization<const N: usize> = (
    Vec<Jet<f64, N>>,
    Vec<Jet<f64, N>>,
    Mat<Jet<f64, N>>,
    Mat<Jet<f64, N>>,
);

/// x*, u*, A, B along the reference at time `t`, with joint jets of length N.
pub fn linearization<P: Mechanical<f64>, R: JointReference<f64>, const N: usize>(
    plant: &P,
    reference: &R,
    t: f64,
) -> Linearization<N> {
    let q = reference.joints(Jet::<f64, N>::variable(t));
    let (xs, us) = mechanical_reference(plant, &q);
    let (a, b) = linearize(plant, &xs, &us);
    (xs, us, a, b)
}

fn step1_at<P: Mechanical<f64>, R: JointReference<f64>, const N: usize>(
    plant: &P,
    reference: &R,
    t: f64,
) -> Result<Indices, ControllabilityError> {
    let (_, _, a, b) = linearization::<P, R, N>(plant, reference, t);
    step1(&a, &b)
}

/// Depth of the chains of (3) at which a mechanical plant's U_c is full
/// ([`crate::controllability::step1_to_depth`]).
const MECHANICAL_DEPTH: usize = 2;
/// The joint jets that determine those chains and R: b_k¹ needs ḃ_k⁰, and B through f carries
/// the orders of u* = τ(q*, q̇*, q̈*), two fewer than q*'s, so q* to order 3 (length 4), run as
/// the next length the numeric path is compiled for ([`JET_LENS`]).
const MECHANICAL_JET_LEN: usize = 5;

/// STEP 1 at time t. First on the chains to depth 2, from jets of length 3, which settle it for
/// a mechanical plant with M(q*) invertible (the same μ and margin as to depth n, for any
/// number of joints); otherwise on the chains to depth n, with jets long enough for them.
pub fn controllability_at<P: Mechanical<f64>, R: JointReference<f64>>(
    plant: &P,
    reference: &R,
    t: f64,
) -> Result<Indices, MethodError> {
    let (_, _, a, b) = linearization::<P, R, MECHANICAL_JET_LEN>(plant, reference, t);
    if let Ok(idx) = step1_to_depth(&a, &b, MECHANICAL_DEPTH) {
        return Ok(idx);
    }
    let len = 2 * plant.n() + 1;
    dispatch!(len, step1_at(plant, reference, t))?
        .map_err(|source| MethodError::NotControllable { t, source })
}

/// M(q*(t)) as values.
pub fn mass_matrix_at<P: Mechanical<f64>, R: JointReference<f64>>(
    plant: &P,
    reference: &R,
    t: f64,
) -> Mat<f64> {
    let q: Vec<f64> = (reference
        .joints(Jet::<f64, MECHANICAL_JET_LEN>::variable(t))
        .iter())
    .map(|j| j.re())
    .collect();
    plant.mass_matrix(&q)
}

/// M(q*(t)) must be positive definite (f = (q̇, M⁻¹(u − h)), B = [0; M⁻¹]): checked by its
/// Cholesky factor, the failure naming t, M's smallest eigenvalue and the joint along which it
/// lies.
pub fn check_mass_matrix<P: Mechanical<f64>, R: JointReference<f64>>(
    plant: &P,
    reference: &R,
    t: f64,
) -> Result<Mat<f64>, MethodError> {
    let m = mass_matrix_at(plant, reference, t);
    let k = m.rows();
    if !m.values().iter().all(|x| x.is_finite()) {
        return Err(MethodError::NotFinite {
            t,
            what: "the mass matrix M(q*)".into(),
        });
    }
    if nalgebra::DMatrix::from_fn(k, k, |i, j| m.get(i, j))
        .cholesky()
        .is_none()
    {
        let [(smallest, along), _] = crate::linalg::symmetric_extremes(&m);
        return Err(MethodError::MassMatrix {
            t,
            smallest,
            joint: along + 1,
        });
    }
    Ok(m)
}

/// With jets of length N at the sample time: the elimination order and whether the general
/// rows of R⁻¹ are determined (`None` if not), and whether the mechanical rows agree with them.
fn probe_inverse<P: Mechanical<f64>, R: JointReference<f64>, const N: usize>(
    plant: &P,
    reference: &R,
    t: f64,
    mu: &[usize],
) -> Option<(Vec<usize>, bool)> {
    let (xs, _, a, b) = linearization::<P, R, N>(plant, reference, t);
    let q = &xs[..plant.dof()];
    let r = r_matrix(&a, &b, mu);
    let n = r.rows();
    if (0..n).any(|i| (0..n).any(|j| r.get(i, j).is_empty())) {
        return None;
    }
    let order = elimination_order(&r);
    let design = probe_design(mu);
    let general = r_inverse_rows(&a, &b, mu, &order)?;
    try_place_rows(&a, &b, mu, &design, &general)?;
    let structural = mu.iter().all(|&k| k == 2) && {
        let by_mass = mass_rows(plant, q);
        let scale = general
            .iter()
            .flatten()
            .fold(0.0f64, |s, j| s.max(j.re().abs()));
        general
            .iter()
            .flatten()
            .zip(by_mass.iter().flatten())
            .all(|(g, m)| (g.re() - m.re()).abs() <= 1e-10 * scale)
    };
    Some((order, structural))
}

/// Whether jets of length N determine every output with the mechanical rows and the mechanical
/// linearization.
fn probe_mass<P: Mechanical<f64>, R: JointReference<f64>, const N: usize>(
    plant: &P,
    reference: &R,
    t: f64,
    mu: &[usize],
) -> bool {
    let q = reference.joints(Jet::<f64, N>::variable(t));
    let (a, b) = linearize_mechanical(plant, &q);
    let rows = mass_rows(plant, &q);
    try_place_rows(&a, &b, mu, &probe_design(mu), &rows).is_some()
}

fn probe_design(mu: &[usize]) -> Design<f64> {
    Design {
        lambda: vec![1.0; mu.len()],
        alpha: mu.iter().map(|&k| vec![1.0; k]).collect(),
    }
}

/// STEP 1 and the elimination order at the sample time `t0`.
///
/// A mechanical plant is checked for what its structure needs (M(q*) positive definite,
/// [`check_mass_matrix`]); where μ = (2, …, 2) and its mass rows are rows of R⁻¹ at `t0`
/// ([`mechanical_structure`]) nothing needs jets longer than 3, for any number of joints.
/// Otherwise the rows of R⁻¹ are probed on jets of growing length.
pub fn analyze<P: Mechanical<f64>, R: JointReference<f64>>(
    plant: &P,
    reference: &R,
    t0: f64,
) -> Result<Structure, MethodError> {
    check_mass_matrix(plant, reference, t0)?;
    let idx = controllability_at(plant, reference, t0)?;
    match mechanical_structure(plant, reference, t0, &idx) {
        Some(s) => Ok(s),
        None => probe_structure(plant, reference, t0, idx),
    }
}

/// The structure by the general route, for any plant with indices `idx` at `t0`: the rows of
/// R⁻¹ probed on jets of growing length (up to [`MAX_JET_LEN`]), and the mechanical rows used
/// where they agree with them. [`analyze`] takes it where [`mechanical_structure`] does not
/// apply; the two agree where both run (a test).
pub fn probe_structure<P: Mechanical<f64>, R: JointReference<f64>>(
    plant: &P,
    reference: &R,
    t0: f64,
    idx: Indices,
) -> Result<Structure, MethodError> {
    // The general rows: the shortest jets that determine them.
    let mut jet_len = 3;
    let (order, structural) = loop {
        if let Some(found) = dispatch!(jet_len, probe_inverse(plant, reference, t0, &idx.mu))? {
            break found;
        }
        jet_len = past(jet_len);
    };
    let r_jet_len = jet_len;
    // The mechanical rows, when they agree, need shorter jets (θ* to order 2 for the arm).
    let rows = if structural {
        RowsMethod::MassMatrix
    } else {
        RowsMethod::Inverse
    };
    if structural {
        jet_len = mass_jet_len(plant, reference, t0, &idx.mu)?;
    }
    Ok(Structure {
        mu: idx.mu,
        margin: idx.margin,
        order,
        rows,
        r_jet_len,
        jet_len,
    })
}

/// The jet length to probe after `len` failed: a probe that fails at a length fails at every
/// length that runs as the same jets ([`supported_len`]), so the next one is past them.
fn past(len: usize) -> usize {
    supported_len(len).unwrap_or(len) + 2
}

/// The shortest jets with which the mechanical rows and linearization determine every output
/// (3 for a serial chain: θ* to order 2).
fn mass_jet_len<P: Mechanical<f64>, R: JointReference<f64>>(
    plant: &P,
    reference: &R,
    t0: f64,
    mu: &[usize],
) -> Result<usize, MethodError> {
    let mut jet_len = 3;
    while !dispatch!(jet_len, probe_mass(plant, reference, t0, mu))? {
        jet_len = past(jet_len);
    }
    Ok(jet_len)
}

/// The structure of a mechanical plant from jets of length 5 (`MECHANICAL_JET_LEN`), when
/// μ = (2, …, 2) and the
/// rows [M_i(q*), 0] ([`mass_rows`]) are the rows μ1+…+μi of R⁻¹ at `t0`: checked as
/// [M_i, 0] R = e_{2i}ᵀ entry by entry, to 10⁻¹⁰ of Σ_j |M_ij R_jc| (no inverse formed, no
/// probe of the general rows on long jets). `None` when either fails.
pub fn mechanical_structure<P: Mechanical<f64>, R: JointReference<f64>>(
    plant: &P,
    reference: &R,
    t0: f64,
    idx: &Indices,
) -> Option<Structure> {
    if idx.mu.iter().any(|&k| k != 2) {
        return None;
    }
    let (xs, _, a, b) = linearization::<P, R, MECHANICAL_JET_LEN>(plant, reference, t0);
    let r = r_matrix(&a, &b, &idx.mu);
    let n = r.rows();
    if (0..n).any(|i| (0..n).any(|j| r.get(i, j).is_empty())) {
        return None;
    }
    let rows = mass_rows(plant, &xs[..plant.dof()]);
    let is_row_of_inverse = |(i, row): (usize, &Vec<Jet<f64, MECHANICAL_JET_LEN>>)| {
        (0..n).all(|c| {
            let terms = (0..n).map(|j| row[j].re() * r.get(j, c).re());
            let (sum, scale) = terms.fold((0.0, 0.0), |(s, a), x| (s + x, a + x.abs()));
            let unit = if c == 2 * i + 1 { 1.0 } else { 0.0 };
            (sum - unit).abs() <= 1e-10 * scale.max(1.0)
        })
    };
    if !rows.iter().enumerate().all(is_row_of_inverse) {
        return None;
    }
    let jet_len = mass_jet_len(plant, reference, t0, &idx.mu).ok()?;
    Some(Structure {
        mu: idx.mu.clone(),
        margin: idx.margin,
        order: elimination_order(&r),
        rows: RowsMethod::MassMatrix,
        r_jet_len: MECHANICAL_JET_LEN,
        jet_len,
    })
}

fn gains_n<P: Mechanical<f64>, R: JointReference<f64>, const N: usize>(
    plant: &P,
    reference: &R,
    design: &Design<f64>,
    s: &Structure,
    t: f64,
) -> GainsAt {
    let q = reference.joints(Jet::<f64, N>::variable(t));
    gains_from_jets(plant, &q, design, s, t)
}

/// The gains from given joint jets q*(t) (any trajectory, on or off the reference), with jets
/// of length N ≥ `s.jet_len`.
pub fn gains_from_jets<P: Mechanical<f64>, const N: usize>(
    plant: &P,
    q: &[Jet<f64, N>],
    design: &Design<f64>,
    s: &Structure,
    t: f64,
) -> GainsAt {
    let (xs, us) = mechanical_reference(plant, q);
    let (a, b) = linearization_of(plant, s.rows, q, &xs, &us);
    let rows = rows_of(plant, s.rows, q, &a, &b, &s.mu, &s.order);
    let p: Placement<f64, N> =
        try_place_rows(&a, &b, &s.mu, design, &rows).expect("jet length chosen by analyze");
    GainsAt {
        t,
        xs: xs.iter().map(|j| j.re()).collect(),
        us: us.iter().map(|j| j.re()).collect(),
        a: placement::values(&a),
        b: placement::values(&b),
        t_mat: placement::values(&p.t),
        t_dot: placement::rates(&p.t),
        d: placement::values(&p.d),
        lambda: placement::values(&p.lambda),
        mu: s.mu.clone(),
    }
}

fn r_n<P: Mechanical<f64>, R: JointReference<f64>, const N: usize>(
    plant: &P,
    reference: &R,
    s: &Structure,
    t: f64,
) -> Mat<f64> {
    let (_, _, a, b) = linearization::<P, R, N>(plant, reference, t);
    placement::values(&r_matrix(&a, &b, &s.mu))
}

/// R(t) of (7) along the reference (for conditioning checks; the gains do not need it when
/// the rows of R⁻¹ come from the mass matrix).
pub fn r_at<P: Mechanical<f64>, R: JointReference<f64>>(
    plant: &P,
    reference: &R,
    s: &Structure,
    t: f64,
) -> Result<Mat<f64>, MethodError> {
    dispatch!(s.r_jet_len, r_n(plant, reference, s, t))
}

/// The gains at time t, on the numeric path. Non-finite results are an error naming t.
pub fn gains_at<P: Mechanical<f64>, R: JointReference<f64>>(
    plant: &P,
    reference: &R,
    design: &Design<f64>,
    s: &Structure,
    t: f64,
) -> Result<GainsAt, MethodError> {
    finite_at(t, || {
        dispatch!(s.jet_len, gains_n(plant, reference, design, s, t))
    })
}

/// `gains()` at a finite `t`, if every number it gives is finite; otherwise the error naming
/// t and what was not finite.
fn finite_at(
    t: f64,
    gains: impl FnOnce() -> Result<GainsAt, MethodError>,
) -> Result<GainsAt, MethodError> {
    let not_finite = |what: &str| MethodError::NotFinite {
        t,
        what: what.into(),
    };
    if !t.is_finite() {
        return Err(not_finite("the time"));
    }
    let g = gains()?;
    if !g.is_finite() {
        return Err(not_finite("the gains"));
    }
    Ok(g)
}

/// The gains at time t by the closed form of a mechanical plant
/// ([`crate::closed_form::mechanical_gains`]), from joint jets of length 3: the numbers of
/// [`gains_at`] on the mechanical rows, to round-off, at a fraction of the cost. `s` must have
/// the mechanical rows ([`RowsMethod::MassMatrix`], μ = (2, …, 2)); non-finite results are an
/// error naming t.
pub fn closed_form_at<P: Mechanical<f64>, R: JointReference<f64>>(
    plant: &P,
    reference: &R,
    design: &Design<f64>,
    s: &Structure,
    t: f64,
) -> Result<GainsAt, MethodError> {
    assert_eq!(
        s.rows,
        RowsMethod::MassMatrix,
        "the closed form needs the mechanical rows"
    );
    finite_at(t, || {
        let q = reference.joints(Jet::<f64, 3>::variable(t));
        let g = mechanical_gains(plant, &q, design);
        Ok(GainsAt {
            t,
            xs: g.xs,
            us: g.us,
            a: g.a,
            b: g.b,
            t_mat: g.t,
            t_dot: g.t_dot,
            d: g.d,
            lambda: g.lambda,
            mu: s.mu.clone(),
        })
    })
}

/// Checks a design against μ: λ_i ≠ 0 and α^i of degree μ_i with all roots in the open left
/// half plane (Routh–Hurwitz on the coefficients).
pub fn check_design(design: &Design<f64>, mu: &[usize]) -> Result<(), MethodError> {
    if design.lambda.len() != mu.len() || design.alpha.len() != mu.len() {
        return Err(MethodError::Design(format!(
            "lambda and alpha need {} entries (one per input), got {} and {}",
            mu.len(),
            design.lambda.len(),
            design.alpha.len()
        )));
    }
    for (i, (&l, a)) in design.lambda.iter().zip(&design.alpha).enumerate() {
        if l == 0.0 || !l.is_finite() {
            return Err(MethodError::Design(format!(
                "lambda[{i}] = {l}: must be finite and non-zero (9)"
            )));
        }
        if a.len() != mu[i] {
            return Err(MethodError::Design(format!(
                "alpha[{i}] has {} coefficients, but μ_{} = {} needs [α0 … α{}]",
                a.len(),
                i + 1,
                mu[i],
                mu[i] - 1
            )));
        }
        if !hurwitz(a) {
            return Err(MethodError::Design(format!(
                "alpha[{i}] = {a:?}: p^{} + … is not Hurwitz (a root is not in the open left half plane)",
                mu[i]
            )));
        }
    }
    Ok(())
}

/// Is the monic polynomial p^k + a_{k−1} p^{k−1} + … + a_0 Hurwitz? (Routh table.)
pub fn hurwitz(a: &[f64]) -> bool {
    // Coefficients from the highest power: [1, a_{k−1}, …, a_0].
    let mut c: Vec<f64> = std::iter::once(1.0)
        .chain(a.iter().rev().copied())
        .collect();
    if c.iter().any(|x| !x.is_finite()) {
        return false;
    }
    while c.len() > 1 {
        if c.iter().any(|&x| x <= 0.0) {
            return false;
        }
        // One Routh step: reduce the degree by one.
        let r = c[0] / c[1];
        let mut next = Vec::with_capacity(c.len() - 1);
        for i in 1..c.len() {
            let v = if i % 2 == 1 {
                c[i]
            } else {
                c[i] - r * c.get(i + 1).copied().unwrap_or(0.0)
            };
            next.push(v);
        }
        // next = [c1, c2 − r c3, c3, c4 − r c5, …]
        c = next;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn jet_len_of<A, B, const N: usize>(_: A, _: B) -> usize {
        N
    }

    #[test]
    fn every_length_up_to_the_longest_is_dispatched_to_the_shortest_jets_that_hold_it() {
        for len in 0..=MAX_JET_LEN {
            let n = dispatch!(len, jet_len_of((), ())).unwrap();
            assert_eq!(Some(n), supported_len(len), "length {len}");
            assert!(n >= len && JET_LENS.contains(&n));
        }
        assert!(matches!(
            dispatch!(MAX_JET_LEN + 1, jet_len_of((), ())),
            Err(MethodError::JetTooLong(34))
        ));
    }

    /// The short route of STEP 1 (chains to depth 2, jets of length 3) gives the indices and
    /// the margin of the chains to depth n bit for bit, and the mechanical structure is the one
    /// the general route probes on long jets (but for the jet length R is evaluated with): on
    /// the paper's arm along its circle and on a 6-link arm along a joint sine.
    #[test]
    fn the_short_routes_equal_the_general_ones_where_both_run() {
        fn compare<P: Mechanical<f64>, R: JointReference<f64>>(what: &str, plant: &P, r: &R) {
            for t in [0.0, 0.37, 1.9] {
                let short = controllability_at(plant, r, t).unwrap();
                let full = dispatch!(2 * plant.n() + 1, step1_at(plant, r, t))
                    .unwrap()
                    .unwrap();
                assert_eq!(short, full, "{what} at t = {t}");
                let s = analyze(plant, r, t).unwrap();
                let mut g = probe_structure(plant, r, t, full).unwrap();
                assert!(g.r_jet_len > s.r_jet_len, "{what}: {g:?}");
                g.r_jet_len = s.r_jet_len;
                assert_eq!(s, g, "{what} at t = {t}");
                assert_eq!(r_at(plant, r, &s, t), r_at(plant, r, &g, t), "{what}");
            }
        }
        let arm = crate::arm::ArmParams::paper().model::<f64>();
        compare("the paper's arm", &arm, &crate::reference::Circle::paper());
        let six = crate::narm::NLinkArm::uniform(6);
        let sine = crate::reference::JointSine {
            center: vec![0.3; 6],
            amplitude: vec![0.4; 6],
            period: (0..6).map(|i| 2.0 + 0.3 * i as f64).collect(),
            phase: (0..6).map(|i| 0.5 * i as f64).collect(),
        };
        compare("the 6-link arm", &six, &sine);
    }

    /// A singular mass matrix is refused before STEP 1, naming the joint that moves nothing
    /// (Romeo's finger chain has such links).
    #[test]
    fn a_singular_mass_matrix_is_refused_naming_the_joint() {
        let mut arm = crate::narm::NLinkArm::uniform(3);
        arm.m[2] = 0.0;
        arm.j[2] = 0.0;
        let sine = crate::reference::JointSine {
            center: vec![0.0; 3],
            amplitude: vec![0.1; 3],
            period: vec![2.0; 3],
            phase: vec![0.0; 3],
        };
        match analyze(&arm, &sine, 0.5) {
            Err(e @ MethodError::MassMatrix { .. }) => {
                let msg = e.to_string();
                assert!(
                    msg.contains("t = 0.5 s")
                        && msg.contains("not positive definite")
                        && msg.contains("along joint 3"),
                    "{msg}"
                );
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn hurwitz_examples() {
        assert!(hurwitz(&[100.0, 20.0]));
        assert!(!hurwitz(&[100.0, -20.0]));
        assert!(!hurwitz(&[-1.0, 2.0]));
        assert!(hurwitz(&[6.0, 11.0, 6.0])); // (p+1)(p+2)(p+3)
        assert!(!hurwitz(&[10.0, 1.0, 1.0])); // p³+p²+p+10: unstable
        assert!(hurwitz(&[2.0]));
    }
}
