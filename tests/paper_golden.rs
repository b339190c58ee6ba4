//! The paper's outputs pinned byte for byte: `tvsmc paper` on both paths, the SHA-256 of every
//! `trajectory.csv`, `summary.csv` and `summary.md` against `tests/data/paper.sha256`.
//!
//! The recorded file is in `sha256sum` format, each path prefixed by the gain path
//! (`generated/s1-pp-csmc/trajectory.csv`), so `cd out && sha256sum -c` can check a run by hand
//! (after `tvsmc paper --path generated --out out/generated`, and the same for numeric).
//!
//! A change meant to move the figures refreshes it with
//! `UPDATE_GOLDEN=1 cargo test --test paper_golden` (which rewrites the file and still fails once,
//! so a refresh never passes silently) and says why in its commit.

use sha2::{Digest, Sha256};
use std::fmt::Write as _;
use std::path::Path;
use tvsmc::cli::run::paper;
use tvsmc::cli::PathKind;

const RECORDED: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/paper.sha256");

/// `sha256sum` lines for one path's outputs: every scenario's `trajectory.csv`, then the summaries.
fn digests(label: &str, path: PathKind, out: &Path) -> String {
    let (runs, _) = paper(out, Some(path)).expect("paper runs");
    assert_eq!(runs.len(), 5);
    let mut files: Vec<String> = runs
        .iter()
        .map(|r| format!("{}/trajectory.csv", r.name))
        .collect();
    files.push("summary.csv".into());
    files.push("summary.md".into());
    let mut s = String::new();
    for f in files {
        let bytes = std::fs::read(out.join(&f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        let hex: String = Sha256::digest(&bytes)
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        writeln!(s, "{hex}  {label}/{f}").unwrap();
    }
    s
}

#[test]
fn paper_outputs_match_the_recorded_sha256() {
    let base = std::env::temp_dir().join(format!("tvsmc-golden-{}", std::process::id()));
    let got = [
        ("generated", PathKind::Generated),
        ("numeric", PathKind::Numeric),
    ]
    .into_iter()
    .map(|(label, path)| digests(label, path, &base.join(label)))
    .collect::<String>();
    let _ = std::fs::remove_dir_all(&base);
    let recorded = std::fs::read_to_string(RECORDED).unwrap_or_default();
    if got == recorded {
        return;
    }
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(RECORDED, &got).unwrap();
        panic!("rewrote {RECORDED}; rerun without UPDATE_GOLDEN to see it pass");
    }
    let moved: Vec<&str> = got
        .lines()
        .filter(|l| !recorded.lines().any(|r| r == *l))
        .collect();
    panic!(
        "the paper's outputs moved ({} of {} files):\n{}\n\nIf the change is meant to move the \
         figures, refresh with `UPDATE_GOLDEN=1 cargo test --test paper_golden` and say why.",
        moved.len(),
        got.lines().count(),
        moved.join("\n")
    );
}
