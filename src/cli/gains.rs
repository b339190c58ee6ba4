//! `tvsmc gains`: x*, u*, A, B, T, D, Λ along the reference as CSV on stdout.
//!
//! Columns: `t, xs_0..xs_{n-1}, us_0..us_{m-1}`, then `A_i_j, B_i_j, T_i_j, D_i_j, L_i_j`,
//! row-major, zero-based, shortest round-trip f64 (n = 4, m = 2 for the paper's arm; n = 2m,
//! m = the number of joints for a URDF robot).

use super::setup::{gain_source, load_any, path_of, robot_gain_source};
use super::{fmt_f64, time_grid, CliError, PathKind};
use std::io::Write;
use std::path::Path;
use tvsmc_runtime::config::{Config, RunConfig};
use tvsmc_runtime::gains::{GainSource, Gains};

/// The CSV header for n states and m inputs.
pub fn header(n: usize, m: usize) -> String {
    let mut cols: Vec<String> = vec!["t".into()];
    cols.extend((0..n).map(|i| format!("xs_{i}")));
    cols.extend((0..m).map(|i| format!("us_{i}")));
    for (name, rows, ncols) in [
        ("A", n, n),
        ("B", n, m),
        ("T", n, n),
        ("D", m, n),
        ("L", m, m),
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
    for x in g.values() {
        s.push(',');
        fmt_f64(&mut s, x);
    }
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
    table_of(source.as_ref(), &grid)
}

/// The table of `source` at the times of `grid`.
pub fn table_of(source: &dyn GainSource, grid: &[f64]) -> Result<String, CliError> {
    let (n, m) = source.dims();
    let mut out = header(n, m);
    out.push('\n');
    let mut g = Gains::zeros(n, m);
    for &t in grid {
        source
            .gains_into(t, &mut g)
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
    let text = match load_any(config)? {
        RunConfig::Arm(c) => table(&c, path_of(&c, path), from, to, step)?,
        RunConfig::Robot(c) => {
            let grid = time_grid(from, to, step)?;
            table_of(robot_gain_source(&c, path)?.as_ref(), &grid)?
        }
    };
    std::io::stdout()
        .lock()
        .write_all(text.as_bytes())
        .map_err(CliError::Stdout)
}
