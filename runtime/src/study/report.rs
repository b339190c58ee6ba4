//! The outputs of a study (issue 14, "`runs.csv` …, `summary.md` / `summary.csv` …, and box
//! plots"): the metric set of one run ([`RunMetrics`]), the collected results ([`Study`]), the
//! text of each table, and [`write_study`], which puts all of them and the box plots into a
//! directory at once.
//!
//! # Files
//!
//! - `runs.csv`: one row per run and law, runs in ascending index, laws in the study's order:
//!   `run, mass_scale_1..n, payload_fraction, coulomb_scale, viscous, disturbance_scale,
//!   encoder_counts, delay, initial_offset_1..n, law, rms_error, max_error, chattering,
//!   rms_torque, peak_torque, clipped_ticks, diverged` (the [`super::draw::Draw`] fields,
//!   1-based per link, then the [`RunMetrics`]). A diverged run has empty metric fields and
//!   `diverged` = 1; `delay` is 0/1.
//! - `summary.csv`: one row per law and metric (laws in order, metrics in [`Metric::ALL`]
//!   order): `law, metric, unit, runs, diverged, divergence_rate, median, p95, worst, mean`
//!   ([`super::stats::summarize`]; empty when every run diverged).
//! - `winners.csv`: one row per metric: `metric, unit, winner, winner_median, runner_up,
//!   runner_up_median, reduction, win_fraction, ci95_lo, ci95_hi, median_ratio` ([`Winner`]).
//! - `summary.md`: the study (seed, runs, ranges), a table per metric of every law's median, p95,
//!   worst and divergence rate, and the table of winners, each with how much lower its median
//!   is than the runner-up's and the paired fraction of runs in which it beats the runner-up
//!   with its 95 % Wilson interval.
//! - `<metric>.png`, `<metric>.svg` for [`PLOTTED`] (box plots, [`super::plot::box_plot`], log
//!   scale).
//!
//! # Formatting
//!
//! Reals in the CSV files are `{:.6e}` (7 significant digits, Rust's exponent form
//! `1.234568e-3`); counts are integers; an absent value is an empty field (never `NaN`). The
//! markdown uses [`crate::summary::fmt_sig`] (4 significant digits) and `—` for absent values.
//! The same study gives the same bytes.
//!
//! # Winner
//!
//! Per metric the winner is the law with the lowest median over its converged runs (equal
//! medians: the lower divergence rate, then the first in the study's order), the runner-up the
//! next one. "Lower by" is 1 − winner / runner-up median. The medians leave diverged runs out, so the table also gives both laws' divergence
//! rates and the paired win fraction ([`super::stats::paired`]), in which a diverged run loses.
//!
//! # Writing
//!
//! [`write_study`] is all or nothing: every file goes into a temporary sibling directory of the
//! target, which is renamed into place when all are written (a previous study there is moved
//! aside first and removed once the new one is in place). The target may be missing, empty, or
//! the output of an earlier study (its `summary.md` starts with [`MARK`]); anything else is
//! refused ([`check_out`]), so a study never deletes what it did not write.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::draw::Draw;
use super::plot::box_plot;
use super::stats::{paired, summarize, Paired, Summary};
use crate::atomic::{check_replaceable, replace_dir, OutputError, Refusal};
use crate::config::study::Ranges;
use crate::plot::PlotError;
use crate::summary::{csv_field, fmt_sig};

/// The first line of every `summary.md` a study writes; marks a directory as a study's output.
pub const MARK: &str = "# tvsmc study";

/// The metrics drawn as box plots, on a log scale (they span decades across laws).
pub const PLOTTED: [Metric; 3] = [Metric::RmsError, Metric::MaxError, Metric::Chattering];

/// The metrics of one law on one run. When `diverged` is set the other fields are meaningless
/// and reported as absent ([`RunMetrics::get`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunMetrics {
    /// RMS of the end-point (tool) position error over the evaluation window, mm.
    pub rms_error: f64,
    /// Max of the end-point position error over the evaluation window, mm.
    pub max_error: f64,
    /// Chattering index, total variation of the feedback torque per second, N·m/s.
    pub chattering: f64,
    /// RMS of ‖τ‖ (applied torque) over the evaluation window, N·m.
    pub rms_torque: f64,
    /// Max |τ_i| over the whole run, N·m.
    pub peak_torque: f64,
    /// Control ticks at which some torque was clipped at the torque limit, count.
    pub clipped_ticks: usize,
    /// The run diverged (state past its bounds, or not finite): its metrics are absent.
    pub diverged: bool,
}

impl RunMetrics {
    /// A diverged run: every metric absent.
    pub fn diverged() -> Self {
        RunMetrics {
            rms_error: f64::NAN,
            max_error: f64::NAN,
            chattering: f64::NAN,
            rms_torque: f64::NAN,
            peak_torque: f64::NAN,
            clipped_ticks: 0,
            diverged: true,
        }
    }

    /// Metric `m` in its unit ([`Metric::unit`]); `None` for a diverged run or a non-finite value.
    pub fn get(&self, m: Metric) -> Option<f64> {
        if self.diverged {
            return None;
        }
        let v = match m {
            Metric::RmsError => self.rms_error,
            Metric::MaxError => self.max_error,
            Metric::Chattering => self.chattering,
            Metric::RmsTorque => self.rms_torque,
            Metric::PeakTorque => self.peak_torque,
            Metric::ClippedTicks => self.clipped_ticks as f64,
        };
        v.is_finite().then_some(v)
    }
}

/// One metric of [`RunMetrics`]; all are "lower is better".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Metric {
    RmsError,
    MaxError,
    Chattering,
    RmsTorque,
    PeakTorque,
    ClippedTicks,
}

impl Metric {
    /// Every metric, in the order of the tables.
    pub const ALL: [Metric; 6] = [
        Metric::RmsError,
        Metric::MaxError,
        Metric::Chattering,
        Metric::RmsTorque,
        Metric::PeakTorque,
        Metric::ClippedTicks,
    ];

    /// The column name (`rms_error`), also the box plot's file name.
    pub fn key(self) -> &'static str {
        match self {
            Metric::RmsError => "rms_error",
            Metric::MaxError => "max_error",
            Metric::Chattering => "chattering",
            Metric::RmsTorque => "rms_torque",
            Metric::PeakTorque => "peak_torque",
            Metric::ClippedTicks => "clipped_ticks",
        }
    }

    /// The name for people (`RMS error`).
    pub fn title(self) -> &'static str {
        match self {
            Metric::RmsError => "RMS error",
            Metric::MaxError => "max error",
            Metric::Chattering => "chattering",
            Metric::RmsTorque => "RMS torque",
            Metric::PeakTorque => "peak torque",
            Metric::ClippedTicks => "clipped ticks",
        }
    }

    /// The unit (`mm`, `N·m/s`, `N·m`, `ticks`).
    pub fn unit(self) -> &'static str {
        match self {
            Metric::RmsError | Metric::MaxError => "mm",
            Metric::Chattering => "N·m/s",
            Metric::RmsTorque | Metric::PeakTorque => "N·m",
            Metric::ClippedTicks => "ticks",
        }
    }
}

/// One run of a study: its draw and the metrics of every law, in the study's law order.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyRun {
    pub draw: Draw,
    pub metrics: Vec<RunMetrics>,
}

/// Why a study's results could not be reported.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// The results are inconsistent (a programming error of the caller).
    #[error("study results: {0}")]
    Invalid(String),
    /// The output directory cannot be used.
    #[error("{}: {message}", path.display())]
    OutDir { path: PathBuf, message: String },
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error(transparent)]
    Plot(#[from] PlotError),
}

/// The results of a study, checked consistent ([`Study::new`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Study {
    seed: u64,
    planned_runs: usize,
    ranges: Ranges,
    laws: Vec<String>,
    runs: Vec<StudyRun>,
}

impl Study {
    /// The results of `runs` (any order; kept sorted by run index) of a study of `planned_runs`
    /// runs (more than `runs.len()` if it was interrupted) seeded by `seed`, drawn from `ranges`,
    /// with the laws `laws` in the order of every table and figure. Refuses no law, an empty or
    /// repeated law name, a run with another number of metrics than laws, two runs of one index,
    /// draws of different numbers of links, or more runs than planned.
    pub fn new(
        seed: u64,
        planned_runs: usize,
        ranges: Ranges,
        laws: Vec<String>,
        mut runs: Vec<StudyRun>,
    ) -> Result<Study, ReportError> {
        let bad = |m: String| Err(ReportError::Invalid(m));
        if laws.is_empty() {
            return bad("no laws".into());
        }
        for (i, l) in laws.iter().enumerate() {
            if l.is_empty() {
                return bad(format!("law {i} has an empty name"));
            }
            if laws[..i].contains(l) {
                return bad(format!("law `{l}` is listed twice"));
            }
        }
        runs.sort_by_key(|r| r.draw.run);
        for w in runs.windows(2) {
            if w[0].draw.run == w[1].draw.run {
                return bad(format!("run {} is there twice", w[0].draw.run));
            }
        }
        if runs.len() > planned_runs {
            return bad(format!(
                "{} runs but only {planned_runs} planned",
                runs.len()
            ));
        }
        let links = runs.first().map(|r| r.draw.mass_scale.len());
        for r in &runs {
            if r.metrics.len() != laws.len() {
                return bad(format!(
                    "run {} has {} metric sets for {} laws",
                    r.draw.run,
                    r.metrics.len(),
                    laws.len()
                ));
            }
            let n = r.draw.mass_scale.len();
            if Some(n) != links || r.draw.initial_offset.len() != n {
                return bad(format!(
                    "run {} has a draw of another number of links",
                    r.draw.run
                ));
            }
        }
        Ok(Study {
            seed,
            planned_runs,
            ranges,
            laws,
            runs,
        })
    }

    /// The laws, in order.
    pub fn laws(&self) -> &[String] {
        &self.laws
    }

    /// The runs, by ascending index.
    pub fn runs(&self) -> &[StudyRun] {
        &self.runs
    }

    /// Metric `m` of law `law` (index into [`laws`](Self::laws)) on every run, in run order;
    /// `None` where the run diverged.
    pub fn values(&self, law: usize, m: Metric) -> Vec<Option<f64>> {
        self.runs.iter().map(|r| r.metrics[law].get(m)).collect()
    }

    /// The [`Summary`] of metric `m` of law `law`.
    pub fn summary(&self, law: usize, m: Metric) -> Summary {
        summarize(&self.values(law, m))
    }

    /// The number of links of the draws (0 for no runs).
    fn links(&self) -> usize {
        self.runs.first().map_or(0, |r| r.draw.mass_scale.len())
    }
}

/// The law with the lowest median of one metric, and how it compares with the next (module
/// docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Winner {
    pub metric: Metric,
    /// Index of the winning law.
    pub law: usize,
    /// Its median, in the metric's unit.
    pub median: f64,
    /// Index and median of the runner-up, if another law has a median.
    pub runner_up: Option<(usize, f64)>,
    /// 1 − median / runner-up median, when the runner-up's median is > 0.
    pub reduction: Option<f64>,
    /// The winner against the runner-up, run by run.
    pub paired: Option<Paired>,
}

/// The [`Winner`] of every metric of [`Metric::ALL`], `None` where every law diverged on every
/// run.
pub fn winners(study: &Study) -> Vec<(Metric, Option<Winner>)> {
    Metric::ALL
        .iter()
        .map(|&m| {
            let mut ranked: Vec<(usize, f64, f64)> = (0..study.laws.len())
                .filter_map(|l| {
                    let x = study.summary(l, m);
                    x.median.map(|v| (l, v, x.divergence_rate()))
                })
                .collect();
            // Stable: equal medians and divergence rates keep the study's order.
            ranked.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.2.total_cmp(&b.2)));
            let ranked: Vec<(usize, f64)> = ranked.into_iter().map(|(l, v, _)| (l, v)).collect();
            let w = ranked.first().map(|&(law, median)| {
                let runner_up = ranked.get(1).copied();
                Winner {
                    metric: m,
                    law,
                    median,
                    runner_up,
                    reduction: runner_up.filter(|r| r.1 > 0.0).map(|r| 1.0 - median / r.1),
                    paired: runner_up
                        .map(|(r, _)| paired(&study.values(law, m), &study.values(r, m))),
                }
            });
            (m, w)
        })
        .collect()
}

/// A real for CSV: `{:.6e}`, empty when absent or not finite.
fn real(v: Option<f64>) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x:.6e}"),
        _ => String::new(),
    }
}

/// A real for markdown: 4 significant digits, `—` when absent.
fn md(v: Option<f64>) -> String {
    match v {
        Some(x) if x.is_finite() => fmt_sig(x),
        _ => "—".into(),
    }
}

/// A fraction as a percentage for markdown, one decimal.
fn pct(v: f64) -> String {
    format!("{:.1} %", 100.0 * v)
}

/// The text of `runs.csv` (module docs).
pub fn runs_csv(study: &Study) -> String {
    let n = study.links();
    let mut s = String::from("run");
    for i in 1..=n {
        let _ = write!(s, ",mass_scale_{i}");
    }
    s.push_str(",payload_fraction,coulomb_scale,viscous,disturbance_scale,encoder_counts,delay");
    for i in 1..=n {
        let _ = write!(s, ",initial_offset_{i}");
    }
    s.push_str(",law");
    for m in Metric::ALL {
        let _ = write!(s, ",{}", m.key());
    }
    s.push_str(",diverged\n");
    for r in &study.runs {
        let x = &r.draw;
        let mut head = x.run.to_string();
        for v in &x.mass_scale {
            let _ = write!(head, ",{}", real(Some(*v)));
        }
        for v in [
            x.payload_fraction,
            x.coulomb_scale,
            x.viscous,
            x.disturbance_scale,
        ] {
            let _ = write!(head, ",{}", real(Some(v)));
        }
        let _ = write!(head, ",{},{}", x.encoder_counts, u8::from(x.delay));
        for v in &x.initial_offset {
            let _ = write!(head, ",{}", real(Some(*v)));
        }
        for (law, m) in study.laws.iter().zip(&r.metrics) {
            let _ = write!(s, "{head},{}", csv_field(law));
            for metric in Metric::ALL {
                let field = match (metric, m.get(metric)) {
                    (Metric::ClippedTicks, Some(v)) => format!("{v}"),
                    (_, v) => real(v),
                };
                let _ = write!(s, ",{field}");
            }
            let _ = writeln!(s, ",{}", u8::from(m.diverged));
        }
    }
    s
}

/// The text of `summary.csv` (module docs).
pub fn summary_csv(study: &Study) -> String {
    let mut s =
        String::from("law,metric,unit,runs,diverged,divergence_rate,median,p95,worst,mean\n");
    for (l, law) in study.laws.iter().enumerate() {
        for m in Metric::ALL {
            let x = study.summary(l, m);
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{}",
                csv_field(law),
                m.key(),
                m.unit(),
                x.runs,
                x.diverged,
                real(Some(x.divergence_rate())),
                real(x.median),
                real(x.p95),
                real(x.worst),
                real(x.mean)
            );
        }
    }
    s
}

/// The text of `winners.csv` (module docs).
pub fn winners_csv(study: &Study) -> String {
    let mut s = String::from(
        "metric,unit,winner,winner_median,runner_up,runner_up_median,reduction,win_fraction,\
         ci95_lo,ci95_hi,median_ratio\n",
    );
    for (m, w) in winners(study) {
        let _ = write!(s, "{},{}", m.key(), m.unit());
        match w {
            None => s.push_str(",,,,,,,,,\n"),
            Some(w) => {
                let ru = w.runner_up;
                let p = w.paired;
                let _ = writeln!(
                    s,
                    ",{},{},{},{},{},{},{},{},{}",
                    csv_field(&study.laws[w.law]),
                    real(Some(w.median)),
                    ru.map_or(String::new(), |(r, _)| csv_field(&study.laws[r])),
                    real(ru.map(|r| r.1)),
                    real(w.reduction),
                    real(p.and_then(|p| p.win_fraction)),
                    real(p.and_then(|p| p.ci95).map(|c| c.0)),
                    real(p.and_then(|p| p.ci95).map(|c| c.1)),
                    real(p.and_then(|p| p.median_ratio)),
                );
            }
        }
    }
    s
}

/// A law name for a markdown table cell (`|` escaped, in backticks).
fn md_law(name: &str) -> String {
    format!("`{}`", name.replace('|', "\\|"))
}

/// The text of `summary.md` (module docs).
pub fn summary_md(study: &Study) -> String {
    let mut s = format!("{MARK}\n\n");
    let done = study.runs.len();
    let _ = write!(s, "{done} runs");
    if done < study.planned_runs {
        let _ = write!(s, " of {} planned (interrupted)", study.planned_runs);
    }
    let names: Vec<String> = study.laws.iter().map(|l| md_law(l)).collect();
    let _ = writeln!(
        s,
        ", seed {}, {} links; laws: {}. Every law ran on the same sampled plants.\n",
        study.seed,
        study.links(),
        names.join(", ")
    );
    let ranges = toml::to_string(&study.ranges).unwrap_or_default();
    let _ = writeln!(
        s,
        "The sampled perturbations (the `[study]` table; `runs.csv` has each run's values):\n\n\
         ```toml\n[study]\n{ranges}```\n"
    );
    s.push_str(
        "Statistics over the runs that did not diverge; quantiles of type 7 (linear \
         interpolation); lower is better for every metric.\n\n",
    );
    s.push_str("## Per law\n\n");
    for m in Metric::ALL {
        let _ = writeln!(s, "### {} ({})\n", m.title(), m.unit());
        s.push_str("| law | median | p95 | worst | mean | diverged |\n");
        s.push_str("|---|---:|---:|---:|---:|---:|\n");
        for (l, law) in study.laws.iter().enumerate() {
            let x = study.summary(l, m);
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} ({}) |",
                md_law(law),
                md(x.median),
                md(x.p95),
                md(x.worst),
                md(x.mean),
                x.diverged,
                pct(x.divergence_rate())
            );
        }
        s.push('\n');
    }
    s.push_str("## Winners\n\n");
    s.push_str(
        "Per metric, the law with the lowest median, how much lower it is than the runner-up's, \
         and the fraction of runs in which the winner beats the runner-up (ties count half, a \
         diverged run loses), with its 95 % Wilson interval.\n\n",
    );
    s.push_str(
        "| metric | winner | median | runner-up | median | lower by | winner beats runner-up in | 95 % CI |\n",
    );
    s.push_str("|---|---|---:|---|---:|---:|---:|---|\n");
    for (m, w) in winners(study) {
        let metric = format!("{} ({})", m.title(), m.unit());
        let Some(w) = w else {
            let _ = writeln!(s, "| {metric} | — (every run diverged) | | | | | | |");
            continue;
        };
        let law = |l: usize| {
            let rate = study.summary(l, m).divergence_rate();
            if rate > 0.0 {
                format!("{} ({} diverged)", md_law(&study.laws[l]), pct(rate))
            } else {
                md_law(&study.laws[l])
            }
        };
        match (w.runner_up, w.paired) {
            (Some((r, ru_median)), Some(p)) => {
                let by = match w.reduction {
                    Some(_) if w.median == ru_median => "tie".into(),
                    Some(x) => pct(x),
                    None => "— (both 0)".into(),
                };
                let frac = p.win_fraction.map_or("—".into(), pct);
                let ci = p
                    .ci95
                    .map_or("—".into(), |(a, b)| format!("{}–{}", pct(a), pct(b)));
                let _ = writeln!(
                    s,
                    "| {metric} | {} | {} | {} | {} | {by} | {frac} | {ci} |",
                    law(w.law),
                    md(Some(w.median)),
                    law(r),
                    md(Some(ru_median)),
                );
            }
            _ => {
                let _ = writeln!(
                    s,
                    "| {metric} | {} | {} | — (no other law converged) | | | | |",
                    law(w.law),
                    md(Some(w.median)),
                );
            }
        }
    }
    s
}

/// `out` usable by [`write_study`]: missing, an empty directory, or the output of an earlier study
/// (its `summary.md` starts with [`MARK`]). Call it before a long study to fail early.
pub fn check_out(out: &Path) -> Result<(), ReportError> {
    let marked = |out: &Path| {
        std::fs::read_to_string(out.join("summary.md"))
            .map(|t| t.lines().next() == Some(MARK))
            .unwrap_or(false)
    };
    check_replaceable(out, marked).map_err(|r| ReportError::OutDir {
        path: out.to_path_buf(),
        message: match r {
            Refusal::Unusable(why) => why,
            Refusal::Foreign => format!(
                "a non-empty directory that is not the output of a study (no summary.md \
                 starting with \"{MARK}\"): refusing to replace it; choose another directory or \
                 remove this one"
            ),
        },
    })
}

/// Writes every file of the module docs into `out` at once (module docs, "Writing"): the tables,
/// then the box plots of [`PLOTTED`] (none when no run finished). Returns the files, as paths
/// inside `out`, in the order written.
pub fn write_study(out: &Path, study: &Study) -> Result<Vec<PathBuf>, ReportError> {
    check_out(out)?;
    let fail = |path: &Path, source: std::io::Error| {
        ReportError::Output(OutputError {
            path: path.to_path_buf(),
            source,
        })
    };
    replace_dir(out, "tvsmc-study", |tmp: &Path| {
        let mut written = Vec::new();
        let tables = [
            ("runs.csv", runs_csv(study)),
            ("summary.csv", summary_csv(study)),
            ("winners.csv", winners_csv(study)),
            ("summary.md", summary_md(study)),
        ];
        for (file, text) in tables {
            let path = tmp.join(file);
            std::fs::write(&path, text).map_err(|e| fail(&path, e))?;
            written.push(out.join(file));
        }
        if !study.runs.is_empty() {
            for m in PLOTTED {
                let values: Vec<Vec<Option<f64>>> =
                    (0..study.laws.len()).map(|l| study.values(l, m)).collect();
                if no_drawable(&values) {
                    // every run diverged, or no value is > 0: nothing to draw for this metric
                    continue;
                }
                let groups: Vec<(&str, &[Option<f64>])> = study
                    .laws
                    .iter()
                    .zip(&values)
                    .map(|(l, v)| (l.as_str(), v.as_slice()))
                    .collect();
                let files = box_plot(&tmp.join(m.key()), m.title(), m.unit(), &groups, true)?;
                written.extend(
                    files
                        .iter()
                        .filter_map(|f| f.file_name())
                        .map(|f| out.join(f)),
                );
            }
        }
        Ok(written)
    })
}

/// No value a log-scale box plot could draw (finite and > 0).
fn no_drawable(values: &[Vec<Option<f64>>]) -> bool {
    !values
        .iter()
        .flatten()
        .flatten()
        .any(|v| v.is_finite() && *v > 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn metrics(rms: f64) -> RunMetrics {
        RunMetrics {
            rms_error: rms,
            max_error: 3.0 * rms,
            chattering: 10.0 / rms,
            rms_torque: 1.5,
            peak_torque: 12.25,
            clipped_ticks: 2,
            diverged: false,
        }
    }

    /// Three laws over 12 runs: `fast` beats `slow` on error in every run but the last (where
    /// it diverges); `pid` diverges in every run.
    fn study(runs: usize) -> Study {
        let r = Ranges::default();
        let results = (0..runs)
            .rev()
            .map(|k| {
                let x = 1.0 + k as f64;
                let fast = if k == 11 {
                    RunMetrics::diverged()
                } else {
                    metrics(0.1 * x)
                };
                StudyRun {
                    draw: Draw::for_run(5, k, 2, &r),
                    metrics: vec![fast, metrics(x), RunMetrics::diverged()],
                }
            })
            .collect();
        let laws = vec!["fast".into(), "slow, tuned".into(), "pid".into()];
        Study::new(5, runs, r, laws, results).unwrap()
    }

    #[test]
    fn runs_csv_rows_and_empty_fields() {
        let s = study(12);
        let text = runs_csv(&s);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 1 + 12 * 3);
        assert_eq!(
            lines[0],
            "run,mass_scale_1,mass_scale_2,payload_fraction,coulomb_scale,viscous,\
             disturbance_scale,encoder_counts,delay,initial_offset_1,initial_offset_2,law,\
             rms_error,max_error,chattering,rms_torque,peak_torque,clipped_ticks,diverged"
        );
        let cols = lines[0].split(',').count();
        // Run 0 first (sorted), law order kept, quoted law name.
        assert!(lines[1].starts_with("0,") && lines[1].contains(",fast,1.000000e-1,"));
        assert!(lines[2].contains(",\"slow, tuned\",1.000000e0,3.000000e0,1.000000e1,"));
        assert!(
            lines[2].ends_with(",1.500000e0,1.225000e1,2,0"),
            "{}",
            lines[2]
        );
        // A diverged run: empty metrics, diverged = 1, never NaN.
        assert!(lines[3].ends_with(",pid,,,,,,,1"), "{}", lines[3]);
        assert!(!text.contains("NaN") && !text.contains("nan"));
        for l in &lines[1..] {
            // One quoted comma in the "slow, tuned" rows.
            let extra = usize::from(l.contains('"'));
            assert_eq!(l.split(',').count(), cols + extra, "{l}");
        }
    }

    #[test]
    fn same_study_same_bytes() {
        let (a, b) = (study(12), study(12));
        assert_eq!(runs_csv(&a), runs_csv(&b));
        assert_eq!(summary_csv(&a), summary_csv(&b));
        assert_eq!(winners_csv(&a), winners_csv(&b));
        assert_eq!(summary_md(&a), summary_md(&b));
        let d = std::env::temp_dir().join(format!("tvsmc-study-bytes-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        let (o1, o2) = (d.join("one"), d.join("two"));
        let f1 = write_study(&o1, &a).unwrap();
        let f2 = write_study(&o2, &b).unwrap();
        assert_eq!(f1.len(), 4 + 2 * PLOTTED.len());
        for (x, y) in f1.iter().zip(&f2) {
            assert_eq!(x.file_name(), y.file_name());
            assert_eq!(std::fs::read(x).unwrap(), std::fs::read(y).unwrap());
            assert!(std::fs::metadata(x).unwrap().len() > 0);
        }
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn summary_tables() {
        let s = study(12);
        let csv = summary_csv(&s);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 1 + 3 * Metric::ALL.len());
        // fast over runs 0..=10: RMS 0.1..=1.1, median 0.6; one run of 12 diverged.
        assert_eq!(
            lines[1],
            "fast,rms_error,mm,12,1,8.333333e-2,6.000000e-1,1.050000e0,1.100000e0,6.000000e-1"
        );
        assert!(lines
            .last()
            .unwrap()
            .starts_with("pid,clipped_ticks,ticks,12,12,1.000000e0,,"));
        let w = winners_csv(&s);
        let rms = w.lines().nth(1).unwrap();
        // slow's median over 12 runs is 6.5: 1 − 0.6/6.5 lower; fast wins 11 of 12.
        assert!(
            rms.starts_with(
                "rms_error,mm,fast,6.000000e-1,\"slow, tuned\",6.500000e0,9.076923e-1,9.166667e-1,"
            ),
            "{rms}"
        );
        // Chattering 10/rms: slow wins there.
        assert!(w
            .lines()
            .nth(3)
            .unwrap()
            .starts_with("chattering,N·m/s,\"slow, tuned\","));
    }

    #[test]
    fn markdown_names_the_winner() {
        let md = summary_md(&study(12));
        assert!(md.starts_with(MARK));
        assert!(md.contains("12 runs, seed 5, 2 links; laws: `fast`, `slow, tuned`, `pid`."));
        assert!(
            md.contains(
                "| RMS error (mm) | `fast` (8.3 % diverged) | 0.6000 | `slow, tuned` | 6.500 | 90.8 % | 91.7 % |"
            ),
            "{md}"
        );
        assert!(md.contains("| chattering (N·m/s) | `slow, tuned` |"));
        // Equal medians: the lower divergence rate wins (`slow` never diverged).
        assert!(md.contains("| RMS torque (N·m) | `slow, tuned` | 1.500 | `fast` (8.3 % diverged) | 1.500 | tie | 54.2 % |"), "{md}");
        assert!(md.contains("| `pid` | — | — | — | — | 12 (100.0 %) |"));
        // An interrupted study says so.
        let r = Ranges::default();
        let one = Study::new(
            1,
            10,
            r.clone(),
            vec!["a".into()],
            vec![StudyRun {
                draw: Draw::for_run(1, 0, 2, &r),
                metrics: vec![metrics(1.0)],
            }],
        )
        .unwrap();
        let md = summary_md(&one);
        assert!(md.contains("1 runs of 10 planned (interrupted)"));
        assert!(md.contains("| RMS error (mm) | `a` | 1.000 | — (no other law converged) |"));
    }

    #[test]
    fn inconsistent_results_are_refused() {
        let r = Ranges::default();
        let run = |k, n| StudyRun {
            draw: Draw::for_run(1, k, 2, &r),
            metrics: vec![metrics(1.0); n],
        };
        let new = |laws: Vec<&str>, runs| {
            Study::new(
                1,
                5,
                r.clone(),
                laws.into_iter().map(String::from).collect(),
                runs,
            )
            .unwrap_err()
            .to_string()
        };
        assert!(new(vec![], vec![]).contains("no laws"));
        assert!(new(vec!["a", "a"], vec![]).contains("twice"));
        assert!(new(vec!["a"], vec![run(0, 2)]).contains("2 metric sets for 1 laws"));
        assert!(new(vec!["a"], vec![run(0, 1), run(0, 1)]).contains("run 0 is there twice"));
        let mut odd = run(1, 1);
        odd.draw = Draw::for_run(1, 1, 3, &r);
        assert!(new(vec!["a"], vec![run(0, 1), odd]).contains("another number of links"));
    }

    #[test]
    fn writes_all_or_nothing_and_only_over_a_study() {
        let d = std::env::temp_dir().join(format!("tvsmc-study-write-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        let out = d.join("study");
        let files = write_study(&out, &study(12)).unwrap();
        assert!(
            files.contains(&out.join("rms_error.png")) && files.contains(&out.join("summary.md"))
        );
        // Over an earlier study: replaced whole, no temporary left.
        std::fs::write(out.join("stale.txt"), "x").unwrap();
        write_study(&out, &study(4)).unwrap();
        assert!(!out.join("stale.txt").exists());
        assert_eq!(
            runs_csv(&study(4)),
            std::fs::read_to_string(out.join("runs.csv")).unwrap()
        );
        let names: Vec<String> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, vec!["study".to_string()]);
        // Anything else is refused, untouched.
        let other = d.join("other");
        std::fs::create_dir_all(&other).unwrap();
        std::fs::write(other.join("notes.txt"), "mine").unwrap();
        let e = write_study(&other, &study(4)).unwrap_err().to_string();
        assert!(e.contains("refusing to replace it"), "{e}");
        assert_eq!(
            std::fs::read_to_string(other.join("notes.txt")).unwrap(),
            "mine"
        );
        let file = d.join("file");
        std::fs::write(&file, "x").unwrap();
        assert!(check_out(&file)
            .unwrap_err()
            .to_string()
            .contains("not a directory"));
        // Every law diverged everywhere: tables, no plots.
        let r = Ranges::default();
        let dead = Study::new(
            1,
            1,
            r.clone(),
            vec!["a".into()],
            vec![StudyRun {
                draw: Draw::for_run(1, 0, 2, &r),
                metrics: vec![RunMetrics::diverged()],
            }],
        )
        .unwrap();
        assert_eq!(write_study(&d.join("dead"), &dead).unwrap().len(), 4);
        std::fs::remove_dir_all(&d).unwrap();
    }
}
