//! The figures of `plot`, drawn from synthetic runs: every file is written, atomically, the SVG is
//! byte-for-byte reproducible, errors name the file. (The real figures are what `tvsmc paper`
//! writes; its wall time, plots included, is a figure of `tvsmc bench`.)

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use tvsmc_runtime::plot::{overlay_error, scenario_plots, PlotError};
use tvsmc_runtime::recording::{Columns, Recording, Row};

/// A tick of a synthetic arm run.
#[derive(Clone, Copy, Debug)]
struct Sample {
    t: f64,
    th: [f64; 2],
    thd: [f64; 2],
    th_ref: [f64; 2],
    thd_ref: [f64; 2],
    xy: [f64; 2],
    xy_ref: [f64; 2],
    tau: [f64; 2],
    du: [f64; 2],
    sigma: [f64; 2],
    dist: [f64; 2],
}

/// The arm's recording of `samples`.
fn rec(samples: &[Sample]) -> Recording {
    let mut r = Recording::with_capacity(2, Columns::ARM, samples.len());
    for s in samples {
        r.push(&Row {
            t: s.t,
            q: &s.th,
            qd: &s.thd,
            q_ref: &s.th_ref,
            qd_ref: &s.thd_ref,
            point: &s.xy,
            point_ref: &s.xy_ref,
            tau: &s.tau,
            du: &s.du,
            sigma: &s.sigma,
            dist: &s.dist,
        });
    }
    r
}

const L1: f64 = 0.2;
const L2: f64 = 0.2;

fn fk(th: [f64; 2]) -> [f64; 2] {
    [
        L1 * th[0].cos() + L2 * (th[0] + th[1]).cos(),
        L1 * th[0].sin() + L2 * (th[0] + th[1]).sin(),
    ]
}

fn ik(xy: [f64; 2]) -> [f64; 2] {
    let c2 = (xy[0] * xy[0] + xy[1] * xy[1] - L1 * L1 - L2 * L2) / (2.0 * L1 * L2);
    let th2 = c2.acos();
    let th1 = xy[1].atan2(xy[0]) - (L2 * th2.sin()).atan2(L1 + L2 * th2.cos());
    [th1, th2]
}

/// A synthetic run on the paper's circle (60)–(61), 1 ms ticks over `t_end` s: the joint error
/// decays from an initial offset to a residual of size `residual` (rad); `chatter` (N·m) is a
/// ±switching term in Δu every tick; `dist` adds a step on joint 1 at 4 s and a sine on joint 2.
fn synthetic(t_end: f64, residual: f64, chatter: f64, dist: bool, sigma_on: bool) -> Vec<Sample> {
    let w = PI / 5.0;
    let n = (t_end / 1e-3).round() as usize;
    (0..=n)
        .map(|k| {
            let t = k as f64 * 1e-3;
            let xy_ref = [0.08 * (w * t).cos() + 0.3, 0.08 * (w * t).sin() + 0.05];
            let th_ref = ik(xy_ref);
            let decay = (-2.5 * t).exp();
            let sw = if k % 2 == 0 { 1.0 } else { -1.0 };
            let d = if dist {
                [
                    if t >= 4.0 { 1.5 } else { 0.0 },
                    0.4 * (2.0 * PI * 0.5 * t).sin(),
                ]
            } else {
                [0.0, 0.0]
            };
            let res = [
                residual * (w * t).sin() + 0.5 * d[0] * residual,
                residual * (w * t).cos(),
            ];
            let e = [
                0.12 * decay + res[0],
                -0.08 * decay * (5.0 * t).cos() + res[1],
            ];
            let th = [th_ref[0] + e[0], th_ref[1] + e[1]];
            let du = [
                -30.0 * e[0] + chatter * sw,
                -12.0 * e[1] - 0.5 * chatter * sw,
            ];
            let ustar = [2.0 * (w * t).sin() + 2.0, 0.3 * (w * t).cos()];
            let sigma = if sigma_on {
                [
                    0.6 * decay + 0.002 * sw,
                    -0.25 * decay * (3.0 * t).cos() - 0.001 * sw,
                ]
            } else {
                [0.0, 0.0]
            };
            Sample {
                t,
                th,
                thd: [0.0, 0.0],
                th_ref,
                thd_ref: [0.0, 0.0],
                xy: fk(th),
                xy_ref,
                tau: [ustar[0] + du[0], ustar[1] + du[1]],
                du,
                sigma,
                dist: d,
            }
        })
        .collect()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tvsmc-plot-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn leftovers(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp"))
        .collect()
}

#[test]
fn writes_every_figure_as_png_and_svg() {
    let dir = scratch("all");
    let s = synthetic(10.0, 2e-4, 0.8, true, true);
    let files = scenario_plots(&dir, "s3-pp-dsmc-dist", &rec(&s)).unwrap();
    let names: Vec<String> = files
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        [
            "path.png",
            "path.svg",
            "torque.png",
            "torque.svg",
            "sigma.png",
            "sigma.svg",
            "joint_error.png",
            "joint_error.svg",
            "disturbance.png",
            "disturbance.svg"
        ]
    );
    for f in &files {
        let bytes = std::fs::read(f).unwrap();
        if f.extension().unwrap() == "png" {
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", f.display());
        } else {
            let text = String::from_utf8(bytes).unwrap();
            assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
            assert!(text.contains("s3-pp-dsmc-dist"), "title in {}", f.display());
        }
    }
    let torque = std::fs::read_to_string(dir.join("torque.svg")).unwrap();
    for label in ["τ (N·m)", "Δu (N·m)", "t (s)", "τ₁", "Δu₂"] {
        assert!(torque.contains(label), "torque.svg lacks {label}");
    }
    let path = std::fs::read_to_string(dir.join("path.svg")).unwrap();
    assert!(path.contains("X (m)") && path.contains("Y (m)") && path.contains("desired (X*, Y*)"));
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn svg_is_byte_identical_across_runs() {
    let (a, b) = (scratch("det-a"), scratch("det-b"));
    let s = synthetic(6.0, 1e-3, 0.5, true, true);
    scenario_plots(&a, "det", &rec(&s)).unwrap();
    scenario_plots(&b, "det", &rec(&s)).unwrap();
    overlay_error(
        &a.join("overlay"),
        &[("one", &rec(&s)), ("two", &rec(&s[100..]))],
    )
    .unwrap();
    overlay_error(
        &b.join("overlay"),
        &[("one", &rec(&s)), ("two", &rec(&s[100..]))],
    )
    .unwrap();
    for name in [
        "path",
        "torque",
        "sigma",
        "joint_error",
        "disturbance",
        "overlay",
    ] {
        for ext in ["svg", "png"] {
            let f = format!("{name}.{ext}");
            assert_eq!(
                std::fs::read(a.join(&f)).unwrap(),
                std::fs::read(b.join(&f)).unwrap(),
                "{f}"
            );
        }
    }
    std::fs::remove_dir_all(&a).unwrap();
    std::fs::remove_dir_all(&b).unwrap();
}

#[test]
fn overlay_keeps_dots_in_the_stem() {
    let dir = scratch("overlay");
    let s3 = synthetic(10.0, 2e-4, 0.0, true, true);
    let s4 = synthetic(10.0, 2e-3, 0.0, true, false);
    let files = overlay_error(
        &dir.join("error-s3-vs-s4.v1"),
        &[("s3", &rec(&s3)), ("s4", &rec(&s4))],
    )
    .unwrap();
    assert_eq!(
        files,
        vec![
            dir.join("error-s3-vs-s4.v1.png"),
            dir.join("error-s3-vs-s4.v1.svg")
        ]
    );
    assert!(files.iter().all(|f| f.exists()));
    assert!(leftovers(&dir).is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn empty_run_is_an_error_naming_the_file() {
    let dir = scratch("empty");
    let err = scenario_plots(&dir, "empty", &rec(&[])).unwrap_err();
    assert!(matches!(err, PlotError::Draw { .. }));
    let msg = err.to_string();
    assert!(
        msg.contains("path.png") && msg.contains("no samples"),
        "{msg}"
    );
    assert!(
        std::fs::read_dir(&dir).unwrap().next().is_none(),
        "nothing written"
    );
    let err = overlay_error(&dir.join("ov"), &[("a", &rec(&[]))]).unwrap_err();
    assert!(err.to_string().contains("ov.png"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn unwritable_directory_is_an_error_naming_it() {
    let dir = scratch("blocked");
    std::fs::create_dir_all(&dir).unwrap();
    let blocker = dir.join("file");
    std::fs::write(&blocker, b"x").unwrap();
    let s = synthetic(1.0, 0.0, 0.0, false, false);
    let err = scenario_plots(&blocker.join("sub"), "x", &rec(&s)).unwrap_err();
    // The message names the directory that could not be made.
    let want = blocker.join("sub").display().to_string();
    assert!(err.to_string().contains(&want), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn non_finite_values_do_not_break_plotting() {
    let dir = scratch("nan");
    let mut s = synthetic(2.0, 1e-3, 0.1, false, true);
    s[700].tau[0] = f64::NAN;
    s[701].xy[1] = f64::INFINITY;
    s[702].sigma[1] = f64::NAN;
    scenario_plots(&dir, "nan", &rec(&s)).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}
