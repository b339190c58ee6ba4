//! Regression check of the paper's figures: a fresh `summary.csv` against the recorded one,
//! `runtime/tests/data/paper-summary.csv`. Every metric must lie within a factor [`FACTOR`] of
//! its recorded value (a recorded 0, the σ of pole placement alone, must stay 0); the scenarios,
//! the window and the sample counts must be the same. Shared by `runtime/tests/scenario.rs`
//! (numeric path) and `tests/paper.rs` (generated path, through `tvsmc paper`).
//!
//! The recorded file is what `tvsmc paper` writes; after a change that is meant to move the
//! figures, refresh it with
//! `cargo run --release -- paper && cp out/paper/summary.csv runtime/tests/data/paper-summary.csv`
//! and say why in the commit.

/// The recorded figures (`summary.csv` of `tvsmc paper`).
pub const RECORDED: &str = include_str!("../data/paper-summary.csv");

/// How far a metric may move from its recorded value before it is a regression.
pub const FACTOR: f64 = 2.0;

fn table(csv: &str) -> (Vec<String>, Vec<(String, Vec<f64>)>) {
    let mut lines = csv.lines();
    let header: Vec<String> = lines
        .next()
        .expect("a header line")
        .split(',')
        .map(String::from)
        .collect();
    let rows = lines
        .map(|l| {
            let mut f = l.split(',');
            let name = f.next().unwrap().to_string();
            let values = f
                .map(|v| v.parse().unwrap_or_else(|e| panic!("{name}: {v}: {e}")))
                .collect();
            (name, values)
        })
        .collect();
    (header, rows)
}

/// Every way `fresh` (a `summary.csv` text) departs from the recorded figures; empty when none.
pub fn regressions(fresh: &str) -> Vec<String> {
    let (header, want) = table(RECORDED);
    let (fresh_header, got) = table(fresh);
    assert_eq!(header, fresh_header, "summary.csv columns changed");
    let names = |t: &[(String, Vec<f64>)]| t.iter().map(|r| r.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(&want), names(&got), "scenarios changed");
    let mut out = Vec::new();
    for ((name, w), (_, g)) in want.iter().zip(&got) {
        for (col, (&w, &g)) in header[1..].iter().zip(w.iter().zip(g)) {
            let exact = matches!(col.as_str(), "transient_s" | "window_s" | "samples") || w == 0.0;
            let ok = if exact {
                g == w
            } else {
                g.is_finite() && g >= w / FACTOR && g <= w * FACTOR
            };
            if !ok {
                out.push(format!("{name}.{col}: {g} against the recorded {w}"));
            }
        }
    }
    out
}
