//! Statistics of a study (issue 14, "per law: median, p95, worst, divergence rate" and "a paired
//! statistic … with a confidence interval"): the [`Summary`] of one metric of one law over the
//! runs, and the [`Paired`] comparison of two laws run by run on the same samples.
//!
//! A metric of one run is an `Option<f64>`: `None` when the run diverged (its metrics are
//! absent). A `Some` value that is not finite is treated as absent too, so a NaN never enters
//! a statistic. Every metric of the study is "lower is better" and non-negative.
//!
//! # Definitions
//!
//! - **Quantile** ([`quantile`]): Hyndman & Fan's type 7 (the default of R, NumPy and Excel's
//!   `PERCENTILE.INC`): for sorted x_1 ≤ … ≤ x_n and p in [0, 1], h = (n − 1) p and
//!   Q(p) = x_⌊h⌋+1 + (h − ⌊h⌋)(x_⌊h⌋+2 − x_⌊h⌋+1), linear interpolation between order
//!   statistics; Q(0) = min, Q(1) = max. The median is Q(0.5), p95 is Q(0.95).
//! - **Summary** ([`summarize`]): median, p95, quartiles, mean and worst (max) over the runs that
//!   did not diverge; the divergence rate is diverged / runs.
//! - **Paired comparison** ([`paired`]) of law X against law Y over the same runs: per run, X
//!   *wins* if both converged and x < y, or if only Y diverged; *ties* if x = y or both diverged;
//!   *loses* otherwise (a diverged X loses to a converged Y). The win fraction is
//!   (wins + ties / 2) / runs. Its 95 % interval is the Wilson score interval ([`wilson`]) of
//!   that fraction over `runs` trials (with ties counted half the "successes" are not an
//!   integer; the interval is then the usual approximation). The median paired ratio x/y is
//!   over the runs where both converged and y > 0, the median paired difference x − y over the
//!   runs where both converged.

/// The two-sided 95 % standard-normal quantile z = Φ⁻¹(0.975).
pub const Z95: f64 = 1.959_963_984_540_054;

/// The type-7 quantile of `sorted` (ascending, finite) at p in [0, 1] (module docs); `None` for
/// an empty slice. `p` outside [0, 1] is clamped.
pub fn quantile(sorted: &[f64], p: f64) -> Option<f64> {
    let n = sorted.len();
    if n == 0 {
        return None;
    }
    let h = (n - 1) as f64 * p.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    Some(sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo]))
}

/// The finite values of `values`, sorted ascending.
fn finite_sorted(values: &[Option<f64>]) -> Vec<f64> {
    let mut v: Vec<f64> = values
        .iter()
        .flatten()
        .copied()
        .filter(|x| x.is_finite())
        .collect();
    v.sort_by(f64::total_cmp);
    v
}

/// The median (type 7) of the finite present values; `None` if there are none.
pub fn median(values: &[Option<f64>]) -> Option<f64> {
    quantile(&finite_sorted(values), 0.5)
}

/// One metric of one law over the runs, in the metric's unit; the statistics are over the runs
/// that did not diverge, `None` if every run diverged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    /// Runs in total.
    pub runs: usize,
    /// Runs whose metric is absent (diverged).
    pub diverged: usize,
    /// Q(0.5).
    pub median: Option<f64>,
    /// Q(0.95).
    pub p95: Option<f64>,
    /// The largest value.
    pub worst: Option<f64>,
    /// The arithmetic mean.
    pub mean: Option<f64>,
    /// Q(0.25), the lower quartile.
    pub q1: Option<f64>,
    /// Q(0.75), the upper quartile.
    pub q3: Option<f64>,
}

impl Summary {
    /// diverged / runs, 0 for no runs.
    pub fn divergence_rate(&self) -> f64 {
        if self.runs == 0 {
            0.0
        } else {
            self.diverged as f64 / self.runs as f64
        }
    }
}

/// The [`Summary`] of one metric over the runs (`None`: diverged).
pub fn summarize(values: &[Option<f64>]) -> Summary {
    let v = finite_sorted(values);
    let q = |p| quantile(&v, p);
    Summary {
        runs: values.len(),
        diverged: values.len() - v.len(),
        median: q(0.5),
        p95: q(0.95),
        worst: v.last().copied(),
        mean: (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64),
        q1: q(0.25),
        q3: q(0.75),
    }
}

/// The outcome of one run for law X against law Y (lower is better).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    Win,
    Tie,
    Loss,
}

/// X's outcome against Y on one run (module docs): a diverged run (`None` or non-finite) loses to
/// a converged one; two diverged runs tie.
pub fn outcome(x: Option<f64>, y: Option<f64>) -> Outcome {
    let x = x.filter(|v| v.is_finite());
    let y = y.filter(|v| v.is_finite());
    match (x, y) {
        (None, None) => Outcome::Tie,
        (None, Some(_)) => Outcome::Loss,
        (Some(_), None) => Outcome::Win,
        (Some(a), Some(b)) if a < b => Outcome::Win,
        (Some(a), Some(b)) if a == b => Outcome::Tie,
        _ => Outcome::Loss,
    }
}

/// The Wilson score interval (Wilson 1927) of a proportion `successes` / `n` at the normal
/// quantile `z` (e.g. [`Z95`]): with p̂ = successes / n,
/// (p̂ + z²/2n ± z sqrt(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n), clamped to [0, 1]. `None` for
/// n = 0.
pub fn wilson(successes: f64, n: usize, z: f64) -> Option<(f64, f64)> {
    if n == 0 {
        return None;
    }
    let n = n as f64;
    let p = (successes / n).clamp(0.0, 1.0);
    let z2 = z * z;
    let denom = 1.0 + z2 / n;
    let center = (p + z2 / (2.0 * n)) / denom;
    let half = z / denom * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    Some(((center - half).max(0.0), (center + half).min(1.0)))
}

/// Law X against law Y over the same runs (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Paired {
    /// Runs compared.
    pub runs: usize,
    /// Runs X wins, ties, loses.
    pub wins: usize,
    pub ties: usize,
    pub losses: usize,
    /// (wins + ties/2) / runs; `None` for no runs.
    pub win_fraction: Option<f64>,
    /// The 95 % Wilson score interval of `win_fraction`.
    pub ci95: Option<(f64, f64)>,
    /// Median of x/y over runs where both converged and y > 0, 1.
    pub median_ratio: Option<f64>,
    /// Median of x − y over runs where both converged, in the metric's unit.
    pub median_difference: Option<f64>,
}

/// Compares law X (`x[run]`) with law Y (`y[run]`) run by run. Panics if the two have not the
/// same number of runs (they must come from the same samples).
pub fn paired(x: &[Option<f64>], y: &[Option<f64>]) -> Paired {
    assert_eq!(x.len(), y.len(), "a paired comparison needs the same runs");
    let (mut wins, mut ties, mut losses) = (0, 0, 0);
    let mut ratios = Vec::new();
    let mut differences = Vec::new();
    for (&a, &b) in x.iter().zip(y) {
        match outcome(a, b) {
            Outcome::Win => wins += 1,
            Outcome::Tie => ties += 1,
            Outcome::Loss => losses += 1,
        }
        if let (Some(a), Some(b)) = (a, b) {
            if a.is_finite() && b.is_finite() {
                differences.push(Some(a - b));
                if b > 0.0 {
                    ratios.push(Some(a / b));
                }
            }
        }
    }
    let runs = x.len();
    let score = wins as f64 + 0.5 * ties as f64;
    Paired {
        runs,
        wins,
        ties,
        losses,
        win_fraction: (runs > 0).then(|| score / runs as f64),
        ci95: wilson(score, runs, Z95),
        median_ratio: median(&ratios),
        median_difference: median(&differences),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn type_7_quantiles_of_one_to_ten() {
        let v: Vec<f64> = (1..=10).map(f64::from).collect();
        // R: quantile(1:10, c(0, .25, .5, .75, .95, 1)) = 1, 3.25, 5.5, 7.75, 9.55, 10.
        let q = |p| quantile(&v, p).unwrap();
        assert_eq!(q(0.0), 1.0);
        assert_eq!(q(0.25), 3.25);
        assert_eq!(q(0.5), 5.5);
        assert_eq!(q(0.75), 7.75);
        assert!(close(q(0.95), 9.55, 1e-12));
        assert_eq!(q(1.0), 10.0);
        assert_eq!(quantile(&[4.0], 0.95), Some(4.0));
        assert_eq!(quantile(&[], 0.5), None);
    }

    #[test]
    fn summary_leaves_diverged_runs_out() {
        let mut v: Vec<Option<f64>> = (1..=10).rev().map(|k| Some(k as f64)).collect();
        v.push(None);
        v.push(Some(f64::NAN));
        let s = summarize(&v);
        assert_eq!((s.runs, s.diverged), (12, 2));
        assert_eq!(s.median, Some(5.5));
        assert!(close(s.p95.unwrap(), 9.55, 1e-12));
        assert_eq!((s.worst, s.mean), (Some(10.0), Some(5.5)));
        assert_eq!((s.q1, s.q3), (Some(3.25), Some(7.75)));
        assert!(close(s.divergence_rate(), 1.0 / 6.0, 1e-15));
        let all = summarize(&[None, None]);
        assert_eq!((all.median, all.worst, all.mean), (None, None, None));
        assert_eq!(all.divergence_rate(), 1.0);
        assert_eq!(summarize(&[]).divergence_rate(), 0.0);
    }

    #[test]
    fn wilson_matches_newcombe() {
        // Newcombe (1998), Stat. Med. 17, 857–872, Table I, method 3 (score, no continuity
        // correction): 81/263 → 0.2553–0.3662, 15/148 → 0.0624–0.1605, 0/20 → 0–0.1611,
        // 1/29 → 0.0061–0.1718.
        for (s, n, lo, hi) in [
            (81.0, 263, 0.2553, 0.3662),
            (15.0, 148, 0.0624, 0.1605),
            (0.0, 20, 0.0, 0.1611),
            (1.0, 29, 0.0061, 0.1718),
        ] {
            let (a, b) = wilson(s, n, Z95).unwrap();
            assert!(close(a, lo, 5e-5) && close(b, hi, 5e-5), "{s}/{n}: {a} {b}");
        }
        assert_eq!(wilson(1.0, 0, Z95), None);
        let (a, b) = wilson(20.0, 20, Z95).unwrap();
        assert!(close(a, 1.0 - 0.1611, 5e-5) && b == 1.0);
    }

    #[test]
    fn outcomes_count_divergence_as_losing() {
        use Outcome::*;
        assert_eq!(outcome(Some(1.0), Some(2.0)), Win);
        assert_eq!(outcome(Some(2.0), Some(1.0)), Loss);
        assert_eq!(outcome(Some(1.0), Some(1.0)), Tie);
        assert_eq!(outcome(None, Some(1.0)), Loss);
        assert_eq!(outcome(Some(1e9), None), Win);
        assert_eq!(outcome(None, None), Tie);
        assert_eq!(outcome(Some(f64::NAN), Some(1.0)), Loss);
    }

    #[test]
    fn paired_comparison_by_hand() {
        // Runs: win, win, tie, loss, X diverged (loss), both diverged (tie), Y diverged (win).
        let x = [
            Some(1.0),
            Some(2.0),
            Some(3.0),
            Some(8.0),
            None,
            None,
            Some(5.0),
        ];
        let y = [
            Some(2.0),
            Some(8.0),
            Some(3.0),
            Some(4.0),
            Some(1.0),
            None,
            None,
        ];
        let p = paired(&x, &y);
        assert_eq!((p.runs, p.wins, p.ties, p.losses), (7, 3, 2, 2));
        assert_eq!(p.win_fraction, Some(4.0 / 7.0));
        assert_eq!(p.ci95, wilson(4.0, 7, Z95));
        // Ratios 0.5, 0.25, 1, 2 → median 0.75; differences −1, −6, 0, 4 → median −0.5.
        assert_eq!(p.median_ratio, Some(0.75));
        assert_eq!(p.median_difference, Some(-0.5));
        let (lo, hi) = p.ci95.unwrap();
        assert!(lo < 4.0 / 7.0 && 4.0 / 7.0 < hi);
        let none = paired(&[], &[]);
        assert_eq!(
            (none.win_fraction, none.ci95, none.median_ratio),
            (None, None, None)
        );
    }

    #[test]
    #[should_panic(expected = "same runs")]
    fn paired_needs_the_same_runs() {
        paired(&[Some(1.0)], &[]);
    }
}
