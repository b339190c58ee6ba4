//! `generated/` holds the text build.rs emits, for reading and review. This test fails when it
//! is stale; refresh it with
//!
//!     UPDATE_GENERATED=1 cargo test --test generated_fresh

use std::path::Path;

#[test]
fn generated_dir_matches_build_output() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("generated");
    let update = std::env::var_os("UPDATE_GENERATED").is_some();
    let mut stale = Vec::new();
    for (name, text) in tvsmc::generated::SOURCES {
        let path = dir.join(name);
        let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
        if on_disk != text {
            if update {
                std::fs::write(&path, text).unwrap();
            } else {
                stale.push(name);
            }
        }
    }
    assert!(
        stale.is_empty(),
        "generated/ is stale ({stale:?} differ from what build.rs emits); refresh it with\n\n    UPDATE_GENERATED=1 cargo test --test generated_fresh\n"
    );
}

#[test]
fn emission_is_deterministic() {
    let a = tvsmc_codegen::targets::all();
    let b = tvsmc_codegen::targets::all();
    for ((na, ea), (_, eb)) in a.iter().zip(&b) {
        assert_eq!(
            ea.code, eb.code,
            "{na}.rs differs between two runs of the generator"
        );
        assert_eq!(ea.report, eb.report);
    }
    // And equal to what build.rs wrote.
    let built: std::collections::BTreeMap<_, _> = tvsmc::generated::SOURCES.into_iter().collect();
    for (name, e) in &a {
        assert_eq!(built[format!("{name}.rs").as_str()], e.code, "{name}.rs");
    }
}
