//! Literals of the emitted Rust: shortest round-trip values, in the code's precision.

use std::fmt::Write as _;
use tvsmc_codegen::Precision;

/// The shortest literal that reads back as `x` in `precision` (`x` a value of it).
pub fn literal(precision: Precision, x: f64) -> String {
    match precision {
        Precision::F64 => format!("{x:?}"),
        Precision::F32 => format!("{:?}", x as f32),
    }
}

/// [`literal`]s in `precision`, `, `-separated, wrapped to lines of about 100 columns, each
/// starting with `indent`.
pub fn literals_in(precision: Precision, v: &[f64], indent: &str) -> String {
    let mut s = String::new();
    let mut line = String::new();
    for &x in v {
        let lit = format!("{}, ", literal(precision, x));
        if line.len() + lit.len() > 100 - indent.len() && !line.is_empty() {
            let _ = writeln!(s, "{indent}{}", line.trim_end());
            line.clear();
        }
        line.push_str(&lit);
    }
    if !line.is_empty() {
        let _ = writeln!(s, "{indent}{}", line.trim_end());
    }
    s
}
