//! `generated/` holds the text build.rs emits, for reading and review, inside a `#![no_std]`
//! crate. This test fails when that text is stale or when the directory holds a file that is
//! neither build.rs's nor the crate's own; refresh it with
//!
//!     UPDATE_GENERATED=1 cargo test --test generated_fresh
//!
//! which writes the stale files and fails once more (so that a run that changed them never
//! passes): rerun it.

use std::path::Path;

/// The files of `generated/` that build.rs does not write: the crate around its text.
const CRATE_FILES: [&str; 2] = ["Cargo.toml", "lib.rs"];

#[test]
fn generated_dir_matches_build_output() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("generated");
    let update = std::env::var_os("UPDATE_GENERATED").is_some();
    let mut stale = Vec::new();
    for (name, text) in tvsmc::generated::SOURCES {
        let path = dir.join(name);
        if std::fs::read_to_string(&path).ok().as_deref() != Some(text) {
            if update {
                std::fs::write(&path, text).unwrap();
            }
            stale.push(name);
        }
    }
    let known = |name: &str| {
        CRATE_FILES.contains(&name) || tvsmc::generated::SOURCES.iter().any(|(n, _)| *n == name)
    };
    let extra: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|name| !known(name))
        .collect();
    assert!(
        extra.is_empty(),
        "generated/ holds {extra:?}, which build.rs does not write: remove them (or, if they \
         belong to the crate, add them to CRATE_FILES)"
    );
    let next = if update {
        "updated them; rerun the test"
    } else {
        "refresh them with\n\n    UPDATE_GENERATED=1 cargo test --test generated_fresh\n"
    };
    assert!(
        stale.is_empty(),
        "generated/ is not up to date ({stale:?} differ from what build.rs emits): {next}"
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
