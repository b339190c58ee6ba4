//! `generated/` holds the text the generator emits for every target of
//! `tvsmc_codegen::targets::TARGETS`, for reading and review, inside a `#![no_std]` crate
//! (`lib.rs`, also derived from `TARGETS`). This test traces every target, whether or not this
//! build compiles it in, and fails when that text is stale or when the directory holds a file
//! that is neither the generator's nor the crate's own; refresh it with
//!
//!     UPDATE_GENERATED=1 cargo test --test generated_fresh
//!
//! which writes the stale files and fails once more (so that a run that changed them never
//! passes): rerun it.

use std::path::Path;
use tvsmc_codegen::targets;

/// The files of `generated/` that the generator does not derive: the crate's manifest.
const CRATE_FILES: [&str; 1] = ["Cargo.toml"];

/// Every file of `generated/` the generator writes, by name.
fn expected() -> Vec<(String, String)> {
    let all = targets::all();
    let mut files: Vec<(String, String)> = all
        .iter()
        .flat_map(|(name, e)| {
            [
                (format!("{name}.rs"), e.code.clone()),
                (format!("{name}.md"), e.report.clone()),
            ]
        })
        .collect();
    files.push(("REPORT.md".into(), targets::report(&all)));
    files.push(("lib.rs".into(), targets::generated_lib_rs()));
    files
}

#[test]
fn generated_dir_matches_the_generator() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("generated");
    let update = std::env::var_os("UPDATE_GENERATED").is_some();
    let files = expected();
    let mut stale = Vec::new();
    for (name, text) in &files {
        let path = dir.join(name);
        if std::fs::read_to_string(&path).ok().as_deref() != Some(text) {
            if update {
                std::fs::write(&path, text).unwrap();
            }
            stale.push(name.clone());
        }
    }
    let known = |name: &str| CRATE_FILES.contains(&name) || files.iter().any(|(n, _)| n == name);
    let extra: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|name| !known(name))
        .collect();
    assert!(
        extra.is_empty(),
        "generated/ holds {extra:?}, which the generator does not write: remove them (or, if \
         they belong to the crate, add them to CRATE_FILES)"
    );
    let next = if update {
        "updated them; rerun the test"
    } else {
        "refresh them with\n\n    UPDATE_GENERATED=1 cargo test --test generated_fresh\n"
    };
    assert!(
        stale.is_empty(),
        "generated/ is not up to date ({stale:?} differ from what the generator emits): {next}"
    );
}

#[test]
fn emission_is_deterministic_and_equal_to_what_build_rs_compiled() {
    let a = targets::all();
    let b = targets::all();
    for ((na, ea), (_, eb)) in a.iter().zip(&b) {
        assert_eq!(
            ea.code, eb.code,
            "{na}.rs differs between two runs of the generator"
        );
        assert_eq!(ea.report, eb.report);
    }
    // What build.rs wrote into OUT_DIR for the targets this build compiles.
    let emitted: std::collections::BTreeMap<String, &str> = a
        .iter()
        .map(|(name, e)| (format!("{name}.rs"), e.code.as_str()))
        .collect();
    let compiled: Vec<&str> = tvsmc::generated::SOURCES
        .iter()
        .map(|(name, text)| {
            assert_eq!(
                emitted[*name], *text,
                "{name}: build.rs against the generator"
            );
            *name
        })
        .collect();
    let mut want = vec!["arm.rs", "arm_f32.rs", "arm3.rs"];
    if cfg!(feature = "shipped-robots") {
        want.extend(["panda.rs", "ur5.rs"]);
    }
    assert_eq!(compiled, want, "the modules this build compiles in");
}
