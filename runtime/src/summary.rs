//! The summaries of runs, from their metrics ([`crate::metrics`]); pure functions of their
//! input: the same rows give the same bytes.
//!
//! **A set of runs** (the paper's scenarios, `tvsmc paper` and the arm's `tvsmc simulate`, one
//! row per run): `summary.csv` ([`summary_csv`], exact values, for programs), `summary.md`
//! ([`summary_md`], a Markdown table with units in the header, plus notes such as the checked
//! paper claims) and an aligned plain-text table for the terminal ([`table`]).
//!
//! **One robot run, per joint** (a robot's `tvsmc simulate`):
//! - `summary.csv` ([`run_csv`]): a header and one row, values in Rust's shortest round-trip
//!   form (`NaN` when undefined): `scenario, rms_joint_err_rad, max_joint_err_rad,
//!   final_joint_err_rad, rms_tip_err_mm, max_tip_err_mm, final_tip_err_mm, rms_sigma, rms_tau,
//!   rms_du, peak_tau, chatter_Nm_per_s, transient_s, window_s, samples`, then per joint
//!   i = 1 … n `rms_err_q{i}_rad, max_err_q{i}_rad, peak_tau{i}, clipped{i}` (clipped: control
//!   ticks at which the torque limit cut τ_i). For a prismatic joint, rad reads m and N·m reads N.
//! - `summary.md` ([`run_md`]): the same as two Markdown tables (the run, then one row per
//!   joint), four significant digits, with the law, the gain path and the windows;
//! - a few lines for the terminal ([`run_text`]).

use std::fmt::Write as _;

use crate::metrics::Metrics;
use crate::run::RunResult;

/// One column: CSV name, Markdown header (with units), terminal header (name, unit), value,
/// and how the human-readable outputs print it.
struct Column {
    csv: &'static str,
    human: &'static str,
    short: Option<(&'static str, &'static str)>,
    value: fn(&Metrics) -> f64,
    fmt: fn(f64) -> String,
}

const fn col(
    csv: &'static str,
    human: &'static str,
    short: Option<(&'static str, &'static str)>,
    value: fn(&Metrics) -> f64,
) -> Column {
    Column {
        csv,
        human,
        short,
        value,
        fmt: fmt_sig,
    }
}

/// In CSV order. Columns without a terminal header are left out of [`table`].
const COLUMNS: &[Column] = &[
    col(
        "rms_err_mm",
        "RMS error (mm)",
        Some(("RMS err", "mm")),
        |m| m.rms_err_mm,
    ),
    col(
        "max_err_mm",
        "max error (mm)",
        Some(("max err", "mm")),
        |m| m.max_err_mm,
    ),
    col(
        "rms_sigma",
        "RMS ‖σ‖ (N·m·s)",
        Some(("RMS ‖σ‖", "N·m·s")),
        |m| m.rms_sigma,
    ),
    col(
        "rms_tau",
        "RMS ‖τ‖ (N·m)",
        Some(("RMS ‖τ‖", "N·m")),
        |m| m.rms_tau,
    ),
    col(
        "chatter_Nm_per_s",
        "chattering (N·m/s)",
        Some(("chatter", "N·m/s")),
        |m| m.chatter,
    ),
    col(
        "final_err_mm",
        "final error (mm)",
        Some(("final err", "mm")),
        |m| m.final_err_mm,
    ),
    col("rms_du", "RMS ‖Δu‖ (N·m)", None, |m| m.rms_du),
    col(
        "peak_tau",
        "peak |τ| (N·m)",
        Some(("peak |τ|", "N·m")),
        |m| m.peak_tau,
    ),
    Column {
        csv: "transient_s",
        human: "transient (s)",
        short: None,
        value: |m| m.transient_s,
        fmt: fmt_short,
    },
    Column {
        csv: "window_s",
        human: "window (s)",
        short: None,
        value: |m| m.window_s,
        fmt: fmt_short,
    },
];

/// `summary.csv`: header `scenario,rms_err_mm,max_err_mm,rms_sigma,rms_tau,chatter_Nm_per_s,
/// final_err_mm,rms_du,peak_tau,transient_s,window_s,samples`, one row per run, values in
/// Rust's shortest round-trip form (exact; `NaN` when undefined). Scenario names that contain a
/// comma, quote or line break are quoted (RFC 4180).
pub fn summary_csv(rows: &[(String, Metrics)]) -> String {
    let mut out = String::from("scenario");
    for c in COLUMNS {
        out.push(',');
        out.push_str(c.csv);
    }
    out.push_str(",samples\n");
    for (name, m) in rows {
        out.push_str(&csv_field(name));
        for c in COLUMNS {
            out.push(',');
            out.push_str(&format!("{}", (c.value)(m)));
        }
        out.push_str(&format!(",{}\n", m.samples));
    }
    out
}

/// `summary.md`: a heading line, a Markdown table (units in the header, four significant digits),
/// a line stating the evaluation window, and `notes` as a bullet list.
pub fn summary_md(rows: &[(String, Metrics)], notes: &[String]) -> String {
    let mut out = String::from("# tvsmc paper run: summary\n\n");
    out.push_str("| scenario |");
    for c in COLUMNS {
        out.push_str(&format!(" {} |", c.human.replace('|', "\\|")));
    }
    out.push_str("\n|---|");
    for _ in COLUMNS {
        out.push_str("---:|");
    }
    out.push('\n');
    for (name, m) in rows {
        out.push_str(&format!("| {} |", name.replace('|', "\\|")));
        for c in COLUMNS {
            out.push_str(&format!(" {} |", (c.fmt)((c.value)(m))));
        }
        out.push('\n');
    }
    out.push('\n');
    out.push_str(&window_note(rows));
    out.push_str(" Chattering is the total variation of Δu per second.\n");
    if !notes.is_empty() {
        out.push('\n');
        for n in notes {
            out.push_str(&format!("- {n}\n"));
        }
    }
    out
}

/// An aligned plain-text table for the terminal (about 100 columns wide): the scenario column
/// left-aligned, numbers right-aligned with four significant digits, a two-line header (name,
/// unit), and a footer line stating the evaluation window. RMS ‖Δu‖, the transient and the
/// window length are in the CSV and Markdown only.
pub fn table(rows: &[(String, Metrics)]) -> String {
    let cols: Vec<&Column> = COLUMNS.iter().filter(|c| c.short.is_some()).collect();
    let mut cells: Vec<Vec<String>> = Vec::with_capacity(rows.len() + 2);
    let mut names = vec!["scenario".to_string()];
    let mut units = vec![String::new()];
    for c in &cols {
        let (name, unit) = c.short.unwrap_or_default();
        names.push(name.to_string());
        units.push(unit.to_string());
    }
    cells.push(names);
    cells.push(units);
    for (name, m) in rows {
        let mut row = vec![name.clone()];
        row.extend(cols.iter().map(|c| (c.fmt)((c.value)(m))));
        cells.push(row);
    }
    let ncol = cols.len() + 1;
    let width: Vec<usize> = (0..ncol)
        .map(|j| {
            cells
                .iter()
                .map(|r| r[j].chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    let total: usize = width.iter().sum::<usize>() + 2 * (ncol - 1);
    let mut out = String::new();
    for (i, row) in cells.iter().enumerate() {
        let mut line = String::new();
        for (j, cell) in row.iter().enumerate() {
            let pad = width[j] - cell.chars().count();
            if j == 0 {
                line.push_str(cell);
                line.push_str(&" ".repeat(pad));
            } else {
                line.push_str("  ");
                line.push_str(&" ".repeat(pad));
                line.push_str(cell);
            }
        }
        out.push_str(line.trim_end());
        out.push('\n');
        if i == 1 {
            out.push_str(&"-".repeat(total));
            out.push('\n');
        }
    }
    out.push_str(&window_note(rows));
    out.push('\n');
    out
}

/// "RMS, max over t ≥ T s; …": the evaluation window, per scenario if the transients differ.
fn window_note(rows: &[(String, Metrics)]) -> String {
    let transient = match rows.first() {
        Some((_, m)) if rows.iter().all(|(_, r)| r.transient_s == m.transient_s) => {
            format!("t ≥ {} s", fmt_short(m.transient_s))
        }
        Some(_) => {
            let each: Vec<String> = rows
                .iter()
                .map(|(n, m)| format!("{n}: {} s", fmt_short(m.transient_s)))
                .collect();
            format!("t ≥ transient ({})", each.join(", "))
        }
        None => "t ≥ transient".to_string(),
    };
    format!(
        "RMS, max, chatter over {transient}; final err = max over the last second; \
         peak |τ| over the whole run."
    )
}

/// Four significant digits; scientific notation outside [10⁻³, 10⁶); `NaN`, `inf` as such.
pub fn fmt_sig(x: f64) -> String {
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if !(1e-3..1e6).contains(&a) {
        return format!("{x:.3e}");
    }
    let e = a.log10().floor() as i32;
    let digits = (3 - e).max(0) as usize;
    let s = format!("{x:.digits$}");
    // Rounding may carry into a new digit (9.9996 → "10.000"): one decimal fewer then.
    let carried = s.parse::<f64>().is_ok_and(|r| r.abs() >= 10f64.powi(e + 1));
    if digits > 0 && carried {
        let d = digits - 1;
        return format!("{x:.d$}");
    }
    s
}

/// Plain values such as times: up to six significant digits, trailing zeros dropped ("2",
/// "0.5", "8" for 7.999999999999998).
fn fmt_short(x: f64) -> String {
    if !x.is_finite() || x == 0.0 || !(1e-3..1e9).contains(&x.abs()) {
        return fmt_sig(x);
    }
    let digits = (5 - x.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// `s` as one CSV field, quoted (RFC 4180) when it holds a comma, quote or line break.
pub(crate) fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The columns of the run, in CSV order: (CSV name, Markdown name, value).
fn run_columns(m: &Metrics) -> [(&'static str, &'static str, f64); 12] {
    [
        ("rms_joint_err_rad", "RMS ‖q − q*‖ (rad)", m.rms_joint_err),
        ("max_joint_err_rad", "max ‖q − q*‖ (rad)", m.max_joint_err),
        (
            "final_joint_err_rad",
            "final ‖q − q*‖ (rad)",
            m.final_joint_err,
        ),
        ("rms_tip_err_mm", "RMS tip error (mm)", m.rms_err_mm),
        ("max_tip_err_mm", "max tip error (mm)", m.max_err_mm),
        ("final_tip_err_mm", "final tip error (mm)", m.final_err_mm),
        ("rms_sigma", "RMS ‖σ‖ (N·m·s)", m.rms_sigma),
        ("rms_tau", "RMS ‖τ‖ (N·m)", m.rms_tau),
        ("rms_du", "RMS ‖Δu‖ (N·m)", m.rms_du),
        ("peak_tau", "peak |τ_i| (N·m)", m.peak_tau),
        ("chatter_Nm_per_s", "chattering (N·m/s)", m.chatter),
        ("transient_s", "transient (s)", m.transient_s),
    ]
}

/// The `summary.csv` that `tvsmc simulate` writes for the run `result` of `config`: the arm's
/// one row of [`summary_csv`], a robot's [`run_csv`].
pub fn simulate_csv(config: &crate::config::RunConfig, result: &RunResult, m: &Metrics) -> String {
    match config {
        crate::config::RunConfig::Arm(_) => summary_csv(&[(result.name.clone(), m.clone())]),
        crate::config::RunConfig::Robot(_) => run_csv(result, m),
    }
}

/// A robot's `summary.csv`: one run, with a block of columns per joint (module docs).
pub fn run_csv(result: &RunResult, m: &Metrics) -> String {
    let cols = run_columns(m);
    let mut head = String::from("scenario");
    let mut row = csv_field(&result.name);
    for (name, _, v) in cols {
        let _ = write!(head, ",{name}");
        let _ = write!(row, ",{v}");
    }
    let _ = write!(head, ",window_s,samples");
    let _ = write!(row, ",{},{}", m.window_s, m.samples);
    for (i, (j, clipped)) in m.joints.iter().zip(&result.saturations).enumerate() {
        let i = i + 1;
        let _ = write!(
            head,
            ",rms_err_q{i}_rad,max_err_q{i}_rad,peak_tau{i},clipped{i}"
        );
        let _ = write!(row, ",{},{},{},{clipped}", j.rms_err, j.max_err, j.peak_tau);
    }
    format!("{head}\n{row}\n")
}

/// A robot's `summary.md`: the run's metrics, then one row per joint (module docs).
pub fn run_md(result: &RunResult, m: &Metrics) -> String {
    let mut out = format!("# tvsmc robot run: {}\n\n", result.name);
    let _ = writeln!(
        out,
        "{} joints, law: {}, gains: {} path.\n",
        result.joints.len(),
        result.law,
        result.gains
    );
    out.push_str("| metric | value |\n|---|---:|\n");
    for (_, human, v) in run_columns(m) {
        let _ = writeln!(out, "| {} | {} |", human.replace('|', "\\|"), fmt_sig(v));
    }
    out.push_str("\n| joint | name | RMS error (rad) | max error (rad) | peak \\|τ\\| (N·m) | clipped ticks |\n");
    out.push_str("|---:|---|---:|---:|---:|---:|\n");
    for (i, j) in m.joints.iter().enumerate() {
        let name = result.joints.get(i).map_or("", String::as_str);
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} |",
            i + 1,
            name.replace('|', "\\|"),
            fmt_sig(j.rms_err),
            fmt_sig(j.max_err),
            fmt_sig(j.peak_tau),
            result.saturations.get(i).copied().unwrap_or(0)
        );
    }
    let _ = writeln!(
        out,
        "\nRMS, max, chatter over t ≥ {} s ({} rows, {} s); final = max over the last second; \
         peaks over the whole run. Chattering is the total variation of Δu per second, summed \
         over the joints. A prismatic joint's errors are in m and its input in N.",
        m.transient_s, m.samples, m.window_s
    );
    out
}

/// A few lines for the terminal: the law, the tip and joint errors, σ, τ, chattering, and the
/// control ticks clipped per joint when any were.
pub fn run_text(result: &RunResult, m: &Metrics) -> String {
    let f = fmt_sig;
    let mut out = format!(
        "{}: {}, {} path, {} joints\n\
         tip error (mm):         RMS {}, max {}, final {}\n\
         joint error ‖q − q*‖:   RMS {}, max {}, final {} (rad)\n\
         RMS ‖σ‖ {} N·m·s, RMS ‖τ‖ {} N·m, peak |τ_i| {} N·m, chattering {} N·m/s\n\
         (RMS, max, chattering over t ≥ {} s; final = max over the last second)\n",
        result.name,
        result.law,
        result.gains,
        result.joints.len(),
        f(m.rms_err_mm),
        f(m.max_err_mm),
        f(m.final_err_mm),
        f(m.rms_joint_err),
        f(m.max_joint_err),
        f(m.final_joint_err),
        f(m.rms_sigma),
        f(m.rms_tau),
        f(m.peak_tau),
        f(m.chatter),
        m.transient_s,
    );
    if m.samples < 2 {
        let _ = writeln!(
            out,
            "note: the window t ≥ {} s holds {} control ticks, too few for RMS and chattering \
             (NaN): simulate past it (simulation.duration)",
            m.transient_s, m.samples
        );
    }
    if result.saturations.iter().any(|&k| k > 0) {
        let _ = writeln!(
            out,
            "torque limit reached on {:?} control ticks (joints 1 … {})",
            result.saturations,
            result.saturations.len()
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(x: f64) -> Metrics {
        Metrics {
            rms_err_mm: x,
            max_err_mm: 2.0 * x,
            final_err_mm: 0.5 * x,
            rms_joint_err: 0.0,
            max_joint_err: 0.0,
            final_joint_err: 0.0,
            rms_sigma: 0.0,
            rms_tau: 1.25,
            rms_du: 0.125,
            peak_tau: 12.0,
            chatter: 1234.5678,
            joints: Vec::new(),
            transient_s: 2.0,
            window_s: 8.0,
            samples: 8001,
        }
    }

    fn rows() -> Vec<(String, Metrics)> {
        vec![
            ("s1-pp-csmc".into(), m(0.1)),
            ("s5-pp-dsmc-eta1.5".into(), m(f64::NAN)),
        ]
    }

    #[test]
    fn csv_header_and_rows() {
        let csv = summary_csv(&rows());
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(
            lines[0],
            "scenario,rms_err_mm,max_err_mm,rms_sigma,rms_tau,chatter_Nm_per_s,final_err_mm,\
             rms_du,peak_tau,transient_s,window_s,samples"
        );
        assert_eq!(
            lines[1],
            "s1-pp-csmc,0.1,0.2,0,1.25,1234.5678,0.05,0.125,12,2,8,8001"
        );
        assert!(lines[2].starts_with("s5-pp-dsmc-eta1.5,NaN,NaN,0,"));
        assert_eq!(lines.len(), 3);
        let n = lines[0].split(',').count();
        assert!(lines.iter().all(|l| l.split(',').count() == n));
        assert_eq!(csv_field("a,b\"c"), "\"a,b\"\"c\"");
    }

    #[test]
    fn markdown_table_and_notes() {
        let md = summary_md(&rows(), &["claim 1: ok".into(), "claim 2: FAILED".into()]);
        assert!(md.contains("| scenario | RMS error (mm) | max error (mm) | RMS ‖σ‖ (N·m·s) |"));
        assert!(md.contains("| peak \\|τ\\| (N·m) |"));
        assert!(md.contains("| s1-pp-csmc | 0.1000 | 0.2000 | 0 | 1.250 | 1235 |"));
        assert!(md.contains(" | 12.00 | 2 | 8 |\n"), "{md}");
        assert!(md.contains("over t ≥ 2 s;"));
        assert!(md.contains("\n- claim 1: ok\n- claim 2: FAILED\n"));
        let table_lines: Vec<&str> = md.lines().filter(|l| l.starts_with('|')).collect();
        assert_eq!(table_lines.len(), 4);
        assert!(table_lines[1].starts_with("|---|---:|"));
    }

    #[test]
    fn markdown_table_has_consistent_columns() {
        // Unescaped pipes in the header would split cells.
        let md = summary_md(&rows(), &[]);
        let sep = md.lines().find(|l| l.starts_with("|---")).unwrap();
        assert_eq!(sep.matches('|').count(), COLUMNS.len() + 2);
        let header = md.lines().find(|l| l.starts_with("| scenario")).unwrap();
        assert_eq!(
            header.replace("\\|", "").matches('|').count(),
            COLUMNS.len() + 2
        );
    }

    #[test]
    fn terminal_table_is_aligned() {
        let t = table(&rows());
        let lines: Vec<&str> = t.lines().collect();
        assert_eq!(lines.len(), 6, "{t}");
        assert!(lines[0].starts_with("scenario") && lines[0].ends_with("peak |τ|"));
        assert!(lines[1].trim_start().starts_with("mm") && lines[1].ends_with("N·m"));
        assert!(lines[2].chars().all(|c| c == '-'));
        // Right-aligned numbers: every row ends at the rule's width.
        let w = lines[2].chars().count();
        for l in &lines[..5] {
            assert_eq!(l.chars().count(), w, "{l:?}");
        }
        assert!(w <= 110, "{w} columns");
        assert!(lines[4].starts_with("s5-pp-dsmc-eta1.5  ") && lines[4].contains(" NaN"));
        assert!(lines[5].contains("t ≥ 2 s"));
        let mut mixed = rows();
        mixed[1].1.transient_s = 3.0;
        assert!(table(&mixed).contains("s1-pp-csmc: 2 s, s5-pp-dsmc-eta1.5: 3 s"));
    }

    #[test]
    fn significant_digits() {
        assert_eq!(fmt_sig(0.0), "0");
        assert_eq!(fmt_sig(1.23456), "1.235");
        assert_eq!(fmt_sig(-12.3456), "-12.35");
        assert_eq!(fmt_sig(1234.56), "1235");
        assert_eq!(fmt_sig(123456.0), "123456");
        assert_eq!(fmt_sig(0.012345), "0.01235");
        assert_eq!(fmt_sig(9.99996), "10.00");
        assert_eq!(fmt_sig(0.00012345), "1.234e-4");
        assert_eq!(fmt_sig(2.5e7), "2.500e7");
        assert_eq!(fmt_sig(f64::NAN), "NaN");
        assert_eq!(fmt_sig(f64::INFINITY), "inf");
        assert_eq!(fmt_short(7.999999999999998), "8");
        assert_eq!(fmt_short(0.5), "0.5");
        assert_eq!(fmt_short(2.0), "2");
        assert_eq!(fmt_short(12.25), "12.25");
    }
}
