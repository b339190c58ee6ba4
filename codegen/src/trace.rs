//! What every traced target shares (the paper's arm, the n-link arm, URDF robots): the design
//! and the joint jets as named inputs, the sample state and sliding gains the trace is sampled
//! at, the continuous sliding-mode law (33)–(41) traced on the gains, and build.rs's emission
//! options.

use crate::emit::EmitOptions;
use crate::sym::Sym;
use tvsmc_core::jet::Jet;
use tvsmc_core::linalg::Mat;
use tvsmc_core::placement::Design;
use tvsmc_core::real::Real;
use tvsmc_core::sliding::{continuous, Channel};

/// The design `[λ…, α…]` as inputs of argument `arg`, named `lambda1`, `alpha1_0`, …, sampled
/// at `design`; with the number of inputs.
pub(crate) fn design_inputs(arg: usize, design: &Design<f64>) -> (Design<Sym>, usize) {
    let mut k = 0;
    let mut next = |v: f64, name: String| {
        let s = Sym::input(arg, k, v).named(&name);
        k += 1;
        s
    };
    let lambda = (design.lambda.iter().enumerate())
        .map(|(i, &v)| next(v, format!("lambda{}", i + 1)))
        .collect();
    let alpha = (design.alpha.iter().enumerate())
        .map(|(i, a)| {
            (a.iter().enumerate())
                .map(|(j, &v)| next(v, format!("alpha{}_{j}", i + 1)))
                .collect()
        })
        .collect();
    (Design { lambda, alpha }, k)
}

pub(crate) fn jets_input<const N: usize>(arg: usize, q: &[Jet<f64, N>]) -> Vec<Jet<Sym, N>> {
    q.iter()
        .enumerate()
        .map(|(i, j)| {
            let d: Vec<Sym> = (0..N)
                .map(|k| Sym::input(arg, i * N + k, j.derivative(k)))
                .collect();
            Jet::from_derivatives(&d)
        })
        .collect()
}

/// (τ, σ) of the continuous law (33)–(41) on traced gains (T, D, Λ) and reference (x*, u*):
/// the state x is input argument `x_arg` (sampled at `x_sample`; its entries named after
/// `coordinate`: `q1`, …, `q1_dot`, …), the channel gains `[s0_1 … s0_m, q_1 … q_m, k_1 …
/// k_m]` argument `x_arg + 1` (sampled at `sliding`); τ = u* + Δu.
pub(crate) fn traced_law(
    (t, d, lambda): (&Mat<Sym>, &Mat<Sym>, &Mat<Sym>),
    mu: &[usize],
    alpha: &[Vec<Sym>],
    (xs, us): (&[Sym], &[Sym]),
    (x_arg, coordinate): (usize, &str),
    x_sample: &[f64],
    sliding: &[f64],
) -> (Vec<Sym>, Vec<Sym>) {
    let m = mu.len();
    Sym::section("continuous sliding-mode law (33)–(41)");
    let dof = x_sample.len() / 2;
    let x: Vec<Sym> = (0..x_sample.len())
        .map(|i| {
            let (j, dot) = (i % dof + 1, if i < dof { "" } else { "_dot" });
            Sym::input(x_arg, i, x_sample[i]).named(&format!("{coordinate}{j}{dot}"))
        })
        .collect();
    let gain = ["s0", "q", "k"];
    let g: Vec<Sym> = (0..3 * m)
        .map(|i| {
            let name = format!("{}_{}", gain[i / m], i % m + 1);
            Sym::input(x_arg + 1, i, sliding[i]).named(&name)
        })
        .collect();
    let channels: Vec<Channel<Sym>> = (0..m)
        .map(|i| Channel {
            s: vec![g[i]; mu[i] - 1],
            q: g[m + i],
            k: g[2 * m + i],
        })
        .collect();
    let dx: Vec<Sym> = (x.iter().zip(xs).enumerate())
        .map(|(i, (&a, &b))| (a - b).named(&format!("dx{}", i + 1)))
        .collect();
    let (du, sigma) = continuous(t, d, lambda, mu, alpha, &channels, &dx);
    let tau: Vec<Sym> = (us.iter().zip(&du).enumerate())
        .map(|(i, (&u, &d))| (u + d).named(&format!("tau{}", i + 1)))
        .collect();
    (tau, sigma)
}

/// Default continuous-law gains of the benchmark map, `[s0_1 … s0_m, q_1 … q_m, k_1 … k_m]`:
/// s0 = 10, q = 0.5, k = 5 per channel (sample values of the traced `sliding` input).
pub fn default_sliding(m: usize) -> Vec<f64> {
    [vec![10.0; m], vec![0.5; m], vec![5.0; m]].concat()
}

/// A sample state near the reference (only the sample values of the trace depend on it).
pub(crate) fn sample_state<const N: usize>(q: &[Jet<f64, N>]) -> Vec<f64> {
    q.iter()
        .map(|j| j.re() + 0.01)
        .chain(q.iter().map(|j| j.derivative(1) - 0.02))
        .collect()
}

/// How build.rs emits: the default layout, in files headed as written by build.rs.
pub(crate) fn build_rs() -> EmitOptions {
    EmitOptions {
        generated_by: "tvsmc build.rs",
        ..EmitOptions::default()
    }
}
