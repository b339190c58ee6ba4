//! The paper's claims (§5) as checks on finished runs: the one definition that `tvsmc paper`
//! prints and the tests assert.
//!
//! - **Chattering** (Fig. 6 against Fig. 9): the continuous law chatters, the discrete one does
//!   not: chattering index of `s1-…` ≥ [`CHATTER_RATIO`] × that of `s2-…`.
//! - **Disturbance rejection** (Fig. 13 against Fig. 14): RMS error of `s3-…` (discrete SMC) ≤
//!   [`DISTURBANCE_RATIO`] × that of `s4-…` (pole placement alone), same disturbance.
//! - **Reaching** (48), for every undisturbed run of the discrete law and each channel i, over
//!   the approach (the sample instants, at most [`REACHING_SAMPLES`], until |σ_i| is within
//!   [`REACHING_BAND`] of |σ_i(0)|): with η_i ≤ 1, |σ_i| does not grow; with 1 < η_i < 2, σ_i
//!   changes sign at every sample step. Below the band the residual that the model mismatch and
//!   the hold leave (|σ| ≈ 5·10⁻⁵ N·m·s in s2 and s5, 0.5 % of σ2(0)) decides the sign.
//! - **Convergence**, for every run: the end-point error over the last second (`final_err_mm`)
//!   is at most [`CONVERGED_MM`] without disturbance and [`BOUNDED_MM`] with one.
//!
//! How the bounds were chosen: the ratios are the paper's qualitative statements made
//! quantitative with a wide margin (measured: 3.6·10⁵ and 0.092). [`CONVERGED_MM`] = 10 µm is
//! 80× the largest measured undisturbed final error (s1, 1.25·10⁻⁴ mm: chattering against the
//! friction band) and 600× below the error the initial offset starts from (6.2 mm), so it says
//! "converged" without depending on integration details. [`BOUNDED_MM`] = 25 mm says "bounded,
//! not diverged" under the disturbance, which pole placement alone (s4, 19.4 mm) cannot reject;
//! the per-scenario regression tests (`tests/paper.rs`, `runtime/tests/scenario.rs`, within a
//! factor 2 of the recorded figures) are the tight check.

use crate::config::{Config, LawKind};
use crate::metrics::{self, Metrics};
use crate::recording::Recording;

/// Smallest chattering ratio s1 / s2 that upholds the claim.
pub const CHATTER_RATIO: f64 = 5.0;
/// Largest RMS-error ratio s3 / s4 that upholds the claim.
pub const DISTURBANCE_RATIO: f64 = 0.5;
/// Sample instants of the discrete law's reaching phase that are checked, at most.
pub const REACHING_SAMPLES: usize = 10;
/// The approach ends when |σ_i| is within this fraction of |σ_i(0)|.
pub const REACHING_BAND: f64 = 0.01;
/// Largest final end-point error of an undisturbed run, mm.
pub const CONVERGED_MM: f64 = 0.01;
/// Largest final end-point error of a disturbed run, mm.
pub const BOUNDED_MM: f64 = 25.0;

/// One finished run, as the claims see it.
#[derive(Clone, Copy, Debug)]
pub struct Observed<'a> {
    pub name: &'a str,
    pub config: &'a Config,
    pub record: &'a Recording,
    pub metrics: &'a Metrics,
}

/// One claim, measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Claim {
    pub holds: bool,
    /// What was measured, against which bound.
    pub statement: String,
}

impl std::fmt::Display for Claim {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let tag = if self.holds { "[holds]" } else { "[FAILS]" };
        write!(f, "{tag} {}", self.statement)
    }
}

fn claim(holds: bool, statement: String) -> Claim {
    Claim { holds, statement }
}

/// Every claim that applies to `runs` (the ratio claims need both scenarios of their pair).
pub fn check(runs: &[Observed]) -> Vec<Claim> {
    let get = |prefix: &str| runs.iter().find(|r| r.name.starts_with(prefix));
    let mut out = Vec::new();
    if let (Some(s1), Some(s2)) = (get("s1-"), get("s2-")) {
        let ratio = s1.metrics.chatter / s2.metrics.chatter;
        out.push(claim(
            ratio >= CHATTER_RATIO,
            format!("chattering s1 / s2 = {ratio:.4e} (claim: ≥ {CHATTER_RATIO}; continuous SMC chatters, discrete does not)"),
        ));
    }
    if let (Some(s3), Some(s4)) = (get("s3-"), get("s4-")) {
        let ratio = s3.metrics.rms_err_mm / s4.metrics.rms_err_mm;
        out.push(claim(
            ratio <= DISTURBANCE_RATIO,
            format!("RMS end-point error s3 / s4 = {ratio:.4} (claim: ≤ {DISTURBANCE_RATIO}; discrete SMC rejects the disturbance better than pole placement alone)"),
        ));
    }
    for r in runs {
        if r.config.sliding.law == LawKind::Discrete && r.config.disturbance.is_empty() {
            out.extend(reaching(r));
        }
    }
    for r in runs {
        let bound = if r.config.disturbance.is_empty() {
            CONVERGED_MM
        } else {
            BOUNDED_MM
        };
        let e = r.metrics.final_err_mm;
        out.push(claim(
            e <= bound,
            format!(
                "{}: converged, max end-point error over the last second {} mm (bound {bound} mm)",
                r.name,
                mm(e)
            ),
        ));
    }
    out
}

/// The reaching claims (48) of a discrete run, one per channel.
fn reaching(r: &Observed) -> Vec<Claim> {
    let ts = r.config.sliding.sample_period;
    (0..2)
        .map(|i| {
            let eta = r.config.sliding.eta[i];
            let sigma: Vec<f64> = metrics::sigma_at_instants(r.record, i, 0.0, ts)
                .iter()
                .take(REACHING_SAMPLES)
                .map(|p| p.1)
                .collect();
            let phase = reaching_phase(&sigma);
            let steps = phase.len().saturating_sub(1);
            let ch = i + 1;
            if eta <= 1.0 {
                let ok = steps >= 1 && phase.windows(2).all(|w| w[1].abs() <= w[0].abs());
                claim(ok, format!("{}: η{ch} = {eta}, |σ{ch}| does not grow over the approach ({}): {ok}", r.name, sample_steps(steps)))
            } else {
                let frac = if steps >= 1 { metrics::alternation_fraction(phase) } else { 0.0 };
                claim(frac == 1.0, format!("{}: η{ch} = {eta}, σ{ch} changes sign at {:.0}% of the approach ({}; claim: all)", r.name, frac * 100.0, sample_steps(steps)))
            }
        })
        .collect()
}

fn sample_steps(n: usize) -> String {
    format!("{n} sample step{}", if n == 1 { "" } else { "s" })
}

/// An error in mm, 4 decimals or 4 significant digits below 0.01 mm.
fn mm(e: f64) -> String {
    if e.abs() >= 0.01 {
        format!("{e:.4}")
    } else {
        format!("{e:.3e}")
    }
}

/// The approach to the surface: σ at the sample instants up to and including the first within
/// [`REACHING_BAND`] of σ(0) (NaN ends it too: the claim then fails).
fn reaching_phase(sigma: &[f64]) -> &[f64] {
    let band = REACHING_BAND * sigma.first().map_or(0.0, |s| s.abs());
    let end = sigma
        .iter()
        .position(|s| s.is_nan() || s.abs() <= band)
        .map_or(sigma.len(), |k| k + 1);
    &sigma[..end]
}
