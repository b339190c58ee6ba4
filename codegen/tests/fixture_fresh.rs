//! The checked-in emitted sample (`tests/data/sample_gen.rs`) is up to date.
//! Refresh with `UPDATE_EXPECT=1 cargo test -p tvsmc-codegen --test fixture_fresh`: it writes
//! the file and fails once more, so that a run that changed it never passes; rerun it.

mod common;

#[test]
fn checked_in_sample_is_fresh() {
    let (e, _) = common::emit_sample();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(common::FIXTURE);
    let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
    if on_disk == e.code {
        return;
    }
    if std::env::var_os("UPDATE_EXPECT").is_some() {
        std::fs::write(&path, &e.code).unwrap();
        panic!(
            "{} was not up to date: updated it, rerun the test",
            path.display()
        );
    }
    panic!(
        "{} is stale; refresh it with `{}`",
        path.display(),
        common::UPDATE_FIXTURE
    );
}

#[test]
fn tracing_twice_gives_identical_bytes() {
    let (a, _) = common::emit_sample();
    let (b, _) = common::emit_sample();
    assert_eq!(a, b);
}
