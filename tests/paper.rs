//! `tvsmc paper` end to end on the generated path: every claim of the paper holds, and two runs
//! write byte-identical CSV.

use tvsmc::cli::run::paper;

#[test]
fn paper_claims_hold_and_output_is_deterministic() {
    let base = std::env::temp_dir().join(format!("tvsmc-paper-test-{}", std::process::id()));
    let (a, b) = (base.join("a"), base.join("b"));
    let (runs, claims) = paper(&a, None).expect("paper runs");
    assert_eq!(runs.len(), 5);
    for (ok, what) in &claims {
        assert!(ok, "claim fails: {what}");
    }
    assert!(claims.len() >= 9, "{claims:?}");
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
        std::fs::read(a.join("summary.csv")).unwrap(),
        std::fs::read(b.join("summary.csv")).unwrap()
    );
    let _ = std::fs::remove_dir_all(&base);
}
