//! `tvsmc paper` end to end on the generated path: every claim of the paper holds
//! (`tvsmc_runtime::claims`), the figures match the recorded ones within a factor 2
//! (`runtime/tests/common/figures.rs`), and two runs write byte-identical output.

#[path = "../runtime/tests/common/figures.rs"]
mod figures;

use tvsmc::cli::run::paper;

#[test]
fn paper_claims_hold_figures_match_and_output_is_deterministic() {
    let base = std::env::temp_dir().join(format!("tvsmc-paper-test-{}", std::process::id()));
    let (a, b) = (base.join("a"), base.join("b"));
    let (runs, claims) = paper(&a, None).expect("paper runs");
    assert_eq!(runs.len(), 5);
    assert_eq!(claims.len(), 11, "{claims:#?}");
    for c in &claims {
        assert!(c.holds, "{c}");
    }
    let summary = std::fs::read_to_string(a.join("summary.csv")).unwrap();
    let bad = figures::regressions(&summary);
    assert!(
        bad.is_empty(),
        "figures moved by more than ×{}:\n{}",
        figures::FACTOR,
        bad.join("\n")
    );
    paper(&b, None).unwrap();
    for r in &runs {
        let x = std::fs::read(a.join(&r.name).join("trajectory.csv")).unwrap();
        let y = std::fs::read(b.join(&r.name).join("trajectory.csv")).unwrap();
        assert!(
            x == y,
            "{}: trajectory.csv differs between two runs",
            r.name
        );
    }
    assert_eq!(
        summary.as_bytes(),
        std::fs::read(b.join("summary.csv")).unwrap()
    );
    let _ = std::fs::remove_dir_all(&base);
}
