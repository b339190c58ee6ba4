//! `tvsmc study`: a tiny study (N = 4, the paper's s3 shortened to 4 s) runs every law, writes
//! every file, is reproducible (same seed → same bytes, for any thread count) and depends on
//! its seed; bad input is refused with exit 2 and nothing written.

use std::path::{Path, PathBuf};
use std::process::Command;

fn tvsmc(args: &[&str], threads: &str) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_tvsmc"))
        .args(args)
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .expect("the tvsmc binary runs")
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tvsmc-study-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The paper's s3 (friction, disturbance, torque limit), 4 s long.
fn tiny_config(d: &Path) -> PathBuf {
    let s3 = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/configs/s3-pp-dsmc-dist.toml"
    ))
    .unwrap();
    let p = d.join("tiny.toml");
    std::fs::write(
        &p,
        s3.replace("[simulation]", "[simulation]\nduration = 4.0"),
    )
    .unwrap();
    p
}

fn study(config: &Path, out: &Path, seed: &str, threads: &str) -> Vec<(String, Vec<u8>)> {
    let (c, o) = (config.to_str().unwrap(), out.to_str().unwrap());
    let r = tvsmc(
        &[
            "study", "--config", c, "--runs", "4", "--seed", seed, "--out", o,
        ],
        threads,
    );
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(out)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    files.sort();
    files
}

#[test]
fn a_tiny_study_is_reproducible_for_any_thread_count() {
    let d = dir("repro");
    let config = tiny_config(&d);
    let a = study(&config, &d.join("a"), "7", "2");
    let b = study(&config, &d.join("b"), "7", "1");
    let names: Vec<&str> = a.iter().map(|(n, _)| n.as_str()).collect();
    for f in [
        "runs.csv",
        "summary.csv",
        "summary.md",
        "winners.csv",
        "rms_error.png",
    ] {
        assert!(names.contains(&f), "{f} missing from {names:?}");
    }
    assert_eq!(a, b, "same seed, 2 threads vs 1: the files differ");
    let runs =
        String::from_utf8(a.iter().find(|(n, _)| n == "runs.csv").unwrap().1.clone()).unwrap();
    // 4 runs × every law, each named, no NaN printed.
    let laws = tvsmc_runtime::study::run::LAWS.len();
    assert_eq!(runs.lines().count(), 1 + 4 * laws, "{runs}");
    for law in [
        "pp_discrete_smc",
        "pp_super_twisting",
        "computed_torque",
        "slotine_li",
        "pid",
    ] {
        assert_eq!(runs.matches(&format!(",{law},")).count(), 4, "{law}");
    }
    assert!(!runs.to_lowercase().contains("nan"), "{runs}");
    let md =
        String::from_utf8(a.iter().find(|(n, _)| n == "summary.md").unwrap().1.clone()).unwrap();
    assert!(md.contains("## Winners"), "{md}");
    let c = study(&config, &d.join("c"), "8", "2");
    let runs_c = &c.iter().find(|(n, _)| n == "runs.csv").unwrap().1;
    assert_ne!(
        runs.as_bytes(),
        runs_c.as_slice(),
        "another seed gave the same runs"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_study_input_is_refused_and_writes_nothing() {
    let d = dir("bad");
    let config = tiny_config(&d);
    let out = d.join("out");
    let (c, o) = (config.to_str().unwrap(), out.to_str().unwrap());
    let r = tvsmc(&["study", "--config", c, "--runs", "0", "--out", o], "1");
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("--runs"));
    let bad = d.join("bad.toml");
    let text = std::fs::read_to_string(&config).unwrap() + "\n[study]\nmass_scale = [1.3, 0.7]\n";
    std::fs::write(&bad, text).unwrap();
    let r = tvsmc(
        &[
            "study",
            "--config",
            bad.to_str().unwrap(),
            "--runs",
            "1",
            "--out",
            o,
        ],
        "1",
    );
    assert_eq!(r.status.code(), Some(2));
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(err.contains("mass_scale"), "{err}");
    assert!(!out.exists(), "a refused study created --out");
    let _ = std::fs::remove_dir_all(&d);
}

/// Every shipped config (the paper's scenarios, the robots' runs and their study bases) loads
/// and validates, and builds its law.
#[test]
fn every_shipped_config_loads() {
    use tvsmc_runtime::config::RunConfig;
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs");
    let mut names: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    names.sort();
    assert!(names.len() >= 9, "{names:?}");
    for path in names {
        match RunConfig::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display())) {
            RunConfig::Robot(c) => assert!(c.law().is_ok(), "{}", path.display()),
            RunConfig::Arm(c) => assert!(c.law().is_ok(), "{}", path.display()),
        }
    }
}
