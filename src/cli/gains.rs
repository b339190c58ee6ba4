//! `tvsmc gains`: x*, u*, A, B, T, D, Λ along the reference as CSV on stdout.
//!
//! Columns: `t, xs_0..xs_3, us_0..us_1`, then `A_i_j, B_i_j, T_i_j, D_i_j, L_i_j`, row-major,
//! zero-based, shortest round-trip f64.

use super::setup::{gain_source, load_lap, path_of};
use super::{fmt_f64, time_grid, CliError, PathKind};
use std::io::Write;
use std::path::Path;
use tvsmc_runtime::config::Config;
use tvsmc_runtime::gains::{Gains, M, N};

/// The CSV header.
pub fn header() -> String {
    let mut cols: Vec<String> = vec!["t".into()];
    cols.extend((0..N).map(|i| format!("xs_{i}")));
    cols.extend((0..M).map(|i| format!("us_{i}")));
    for (name, rows, ncols) in [
        ("A", N, N),
        ("B", N, M),
        ("T", N, N),
        ("D", M, N),
        ("L", M, M),
    ] {
        for i in 0..rows {
            for j in 0..ncols {
                cols.push(format!("{name}_{i}_{j}"));
            }
        }
    }
    cols.join(",")
}

/// One CSV row.
pub fn row(t: f64, g: &Gains) -> String {
    let mut s = String::with_capacity(1024);
    fmt_f64(&mut s, t);
    let mut push = |x: f64| {
        s.push(',');
        fmt_f64(&mut s, x);
    };
    g.xs.iter().chain(&g.us).for_each(|&x| push(x));
    g.a.iter().flatten().for_each(|&x| push(x));
    g.b.iter().flatten().for_each(|&x| push(x));
    g.t.iter().flatten().for_each(|&x| push(x));
    g.d.iter().flatten().for_each(|&x| push(x));
    g.lambda.iter().flatten().for_each(|&x| push(x));
    s
}

/// The whole table as a string (nothing is printed unless every row succeeded).
pub fn table(
    config: &Config,
    path: PathKind,
    from: f64,
    to: f64,
    step: f64,
) -> Result<String, CliError> {
    let grid = time_grid(from, to, step)?;
    let source = gain_source(config, path)?;
    let mut out = header();
    out.push('\n');
    for t in grid {
        let g = source
            .gains(t)
            .map_err(|source| CliError::Gains { t, source })?;
        out.push_str(&row(t, &g));
        out.push('\n');
    }
    Ok(out)
}

pub fn run(
    config: Option<&Path>,
    path: Option<PathKind>,
    from: f64,
    to: f64,
    step: f64,
) -> Result<(), CliError> {
    let config = load_lap(config)?;
    let path = path_of(&config, path);
    let text = table(&config, path, from, to, step)?;
    std::io::stdout()
        .lock()
        .write_all(text.as_bytes())
        .map_err(CliError::Stdout)
}
