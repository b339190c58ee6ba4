//! The commands on URDF robot configs (a `[robot]` table), through the built binary: `check`
//! (identity (26) on Panda and UR5), `gains` (the CSV sized by n), `serve` (lines of 2n + 1
//! numbers), `config --robot`, and every class of bad robot input: exit 2, a message naming the
//! field and the reason, nothing on stdout, never a panic.

#![allow(clippy::approx_constant)] // 4-decimal values the configs hold, not approximations of π

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

mod common;
use common::{repo, s, temp};

/// What one run of the binary gave.
struct Out {
    code: i32,
    stdout: String,
    stderr: String,
}

/// Runs `tvsmc args…` with `stdin`; asserts that nothing it printed is a panic report.
fn tvsmc_in(args: &[&str], stdin: &str) -> Out {
    use std::io::Write;
    let mut child = Command::new(env!("CARGO_BIN_EXE_tvsmc"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the tvsmc binary runs");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let out = Out {
        code: out.status.code().expect("exited, not killed by a signal"),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    };
    for text in [&out.stdout, &out.stderr] {
        assert!(
            !text.contains("panicked") && !text.contains("internal error"),
            "tvsmc {args:?}:\n{text}"
        );
    }
    out
}

fn tvsmc(args: &[&str]) -> Out {
    tvsmc_in(args, "")
}

/// Asserts a bad-input refusal: exit 2, an `error:` line containing each of `words`, nothing on
/// stdout.
fn refused(o: &Out, words: &[&str]) {
    assert_eq!(o.code, 2, "exit code; stderr:\n{}", o.stderr);
    assert!(o.stderr.starts_with("error: "), "{}", o.stderr);
    for w in words {
        assert!(o.stderr.contains(w), "stderr lacks `{w}`:\n{}", o.stderr);
    }
    assert!(o.stdout.is_empty(), "stdout:\n{}", o.stdout);
}

/// `check --config FILE --samples 21` passes (21 times over the horizon, the ends and every
/// 5 % of it: the default 101 costs 34 s on Panda in the test build); returns the identity (26)
/// residual it printed.
fn check_passes(config: &Path) -> f64 {
    let o = tvsmc(&["check", "--config", s(config), "--samples", "21"]);
    assert!(o.stdout.contains("samples            21 "), "{}", o.stdout);
    assert_eq!(o.code, 0, "{}\n{}", o.stdout, o.stderr);
    assert!(o.stdout.ends_with("ok\n"), "{}", o.stdout);
    let line = o
        .stdout
        .lines()
        .find(|l| l.starts_with("identity (26)"))
        .unwrap();
    line["identity (26)".len()..]
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

#[test]
fn check_passes_identity_26_on_panda_and_ur5() {
    // The two robots in parallel: STEP 1 on Panda is the slow part (tens of ms per sample).
    let runs: Vec<_> = [
        "configs/panda-joint-sine.toml",
        "configs/ur5-joint-sine.toml",
    ]
    .into_iter()
    .map(|c| std::thread::spawn(move || (c, check_passes(&repo(c)))))
    .collect();
    for r in runs {
        let (config, residual) = r.join().unwrap();
        println!("{config}: identity (26) residual {residual:.3e}");
        assert!(residual <= 1e-9, "{config}: {residual}");
    }
    // A robot's horizon needs both ends.
    let o = tvsmc(&[
        "check",
        "--config",
        s(&repo("configs/ur5-joint-sine.toml")),
        "--samples",
        "1",
    ]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("--samples: 1 is too few"), "{}", o.stderr);
}

#[test]
fn gains_csv_is_sized_by_the_robot() {
    let o = tvsmc(&[
        "gains",
        "--config",
        s(&repo("configs/panda-joint-sine.toml")),
        "--from",
        "0",
        "--to",
        "1",
        "--step",
        "0.5",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let lines: Vec<&str> = o.stdout.lines().collect();
    assert_eq!(lines.len(), 1 + 3, "{}", o.stdout);
    let header: Vec<&str> = lines[0].split(',').collect();
    let (n, m) = (14, 7);
    assert_eq!(
        header.len(),
        1 + n + m + n * n + n * m + n * n + m * n + m * m
    );
    assert_eq!(&header[..2], ["t", "xs_0"]);
    assert_eq!(header[n], "xs_13");
    assert_eq!(header[n + 1], "us_0");
    assert!(header.contains(&"B_13_6") && header.contains(&"D_6_13"));
    assert_eq!(*header.last().unwrap(), "L_6_6");
    for (k, row) in lines[1..].iter().enumerate() {
        let v: Vec<f64> = row.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(v.len(), header.len());
        assert_eq!(v[0], 0.5 * k as f64);
    }
    // x*(0) = the sine's centre, Λ = diag λ = I (to rounding: Λ = λ M(q*) M⁻¹(q*)).
    let row0: Vec<f64> = lines[1].split(',').map(|x| x.parse().unwrap()).collect();
    assert_eq!(row0[4], -1.5708);
    let l = |i: usize, j: usize| {
        row0[header
            .iter()
            .position(|h| *h == format!("L_{i}_{j}"))
            .unwrap()]
    };
    assert!((l(3, 3) - 1.0).abs() < 1e-12 && l(3, 4).abs() < 1e-12);
}

#[test]
fn serve_answers_lines_of_the_robot() {
    let config = repo("configs/ur5-joint-sine.toml");
    // At t = 0 on the reference (x*(0) = centre, q̇* = 2π a / period).
    let center = [0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0];
    let rate: Vec<f64> = [0.5, 0.4, 0.4, 0.5, 0.5, 0.5]
        .iter()
        .zip([8.0, 7.2, 6.4, 5.6, 4.8, 4.0])
        .map(|(a, p)| a * 2.0 * std::f64::consts::PI / p)
        .collect();
    let state: Vec<String> = center.iter().chain(&rate).map(|x| x.to_string()).collect();
    let input = format!(
        "0 {0}\n# comment\n0.001, {1}\n0.002 1 2 3\n",
        state.join(" "),
        state.join(", ")
    );
    let o = tvsmc_in(&["serve", "--config", s(&config)], &input);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let answers: Vec<Vec<f64>> = o
        .stdout
        .lines()
        .map(|l| l.split(' ').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(answers.len(), 2, "{}", o.stdout);
    assert!(answers.iter().all(|a| a.len() == 12));
    // On the reference at t = 0: σ = 0, τ = u* (gravity holds the upper arm: |τ_2| > 10 N·m).
    assert!(
        answers[0][6..].iter().all(|s| s.abs() < 1e-9),
        "{:?}",
        answers[0]
    );
    assert!(answers[0][1].abs() > 10.0, "{:?}", answers[0]);
    assert_eq!(o.stderr.lines().count(), 1, "{}", o.stderr);
    assert!(
        o.stderr
            .contains("line 4: expected 13 numbers `t q_1 q_2 q_3 q_4 q_5 q_6 qd_1"),
        "{}",
        o.stderr
    );
}

#[test]
fn config_robot_prints_a_valid_config() {
    let dir = temp("config");
    for (urdf, tip) in [
        ("robots/panda.urdf", "panda_link8"),
        ("robots/ur5.urdf", "tool0"),
        ("robots/paper-arm.urdf", "end"),
    ] {
        let o = tvsmc(&["config", "--robot", s(&repo(urdf)), "--tip", tip]);
        assert_eq!(o.code, 0, "{}", o.stderr);
        assert!(
            o.stdout.contains(&format!("tip = \"{tip}\"")),
            "{}",
            o.stdout
        );
        let file = dir.0.join("robot.toml");
        std::fs::write(&file, &o.stdout).unwrap();
        let g = tvsmc(&["gains", "--config", s(&file), "--to", "0"]);
        assert_eq!(g.code, 0, "{urdf}: {}", g.stderr);
        assert_eq!(g.stdout.lines().count(), 2);
    }
    // Without flags: the arm's config, unchanged.
    let o = tvsmc(&["config"]);
    assert_eq!(o.stdout, tvsmc_runtime::config::default_config_text());
    // Bad flags.
    let o = tvsmc(&[
        "config",
        "--robot",
        s(&repo("robots/panda.urdf")),
        "--tip",
        "hand",
    ]);
    refused(&o, &["--tip hand", "tip link \"hand\" is not defined"]);
    let o = tvsmc(&["config", "--robot", "/nonexistent.urdf", "--tip", "a"]);
    refused(&o, &["--robot", "cannot read /nonexistent.urdf"]);
    let o = tvsmc(&["config", "--robot", s(&repo("robots/panda.urdf"))]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("--tip"), "{}", o.stderr);
}

/// A 2-link pendulum; `{joint2}`, `{mass2}` and `{axis2}` are replaced by each case.
const PENDULUM: &str = r#"<robot name="pendulum">
  <link name="base"/>
  <link name="l1">
    <inertial><origin xyz="0 0 -0.25"/><mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="l2">
    <inertial><origin xyz="0 0 -0.25"/><mass value="MASS2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="end"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
  <joint name="j2" type="JOINT2">
    <parent link="PARENT2"/><child link="l2"/><origin xyz="0 0 -0.5"/><axis xyz="AXIS2"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
  <joint name="tip" type="fixed"><parent link="l2"/><child link="end"/><origin xyz="0 0 -0.5"/></joint>
</robot>"#;

/// PENDULUM with the given substitutions.
fn pendulum(joint2: &str, parent2: &str, mass2: &str, axis2: &str) -> String {
    PENDULUM
        .replace("JOINT2", joint2)
        .replace("PARENT2", parent2)
        .replace("MASS2", mass2)
        .replace("AXIS2", axis2)
}

/// Writes `urdf` and a config using it (with `extra` appended) into `dir`; the config's path.
fn robot_files(dir: &Path, urdf: &str, extra: &str) -> PathBuf {
    std::fs::write(dir.join("robot.urdf"), urdf).unwrap();
    let config = dir.join("robot.toml");
    std::fs::write(
        &config,
        format!("[robot]\nurdf = \"robot.urdf\"\ntip = \"end\"\n{extra}"),
    )
    .unwrap();
    config
}

#[test]
fn a_good_pendulum_runs_every_command() {
    let dir = temp("good");
    let config = robot_files(&dir.0, &pendulum("revolute", "l1", "1", "0 1 0"), "");
    check_passes(&config);
    let o = tvsmc_in(&["serve", "--config", s(&config)], "0 0 0 0.2 0.2\n");
    assert_eq!(
        (o.code, o.stdout.split(' ').count()),
        (0, 4),
        "{}",
        o.stderr
    );
}

#[test]
fn bad_urdf_input_is_refused_naming_robot_urdf() {
    let dir = temp("bad-urdf");
    let good = pendulum("revolute", "l1", "1", "0 1 0");
    for (urdf, tip, words) in [
        (
            good.replace("</robot>", ""),
            "end",
            &["robot.urdf", "malformed XML"][..],
        ),
        (
            good.clone(),
            "hand",
            &["robot.tip", "tip link \"hand\" is not defined"],
        ),
        (
            pendulum("revolute", "l9", "1", "0 1 0"),
            "end",
            &[
                "robot.urdf",
                "joint \"j2\"",
                "parent link \"l9\" is not defined",
            ],
        ),
        (
            pendulum("floating", "l1", "1", "0 1 0"),
            "end",
            &["robot.urdf", "floating joints are not supported"],
        ),
        (
            pendulum("revolute", "l1", "-1", "0 1 0"),
            "end",
            &["robot.urdf", "link \"l2\"", "mass"],
        ),
        (
            pendulum("revolute", "l1", "1", "0 0 0"),
            "end",
            &["robot.urdf", "joint \"j2\"", "axis"],
        ),
    ] {
        std::fs::write(dir.0.join("robot.urdf"), &urdf).unwrap();
        let config = dir.0.join("robot.toml");
        std::fs::write(
            &config,
            format!("[robot]\nurdf = \"robot.urdf\"\ntip = \"{tip}\"\n"),
        )
        .unwrap();
        for cmd in ["check", "gains", "serve"] {
            let o = tvsmc(&[cmd, "--config", s(&config)]);
            refused(&o, words);
            assert!(
                o.stderr.contains(&format!("{}: ", config.display())),
                "{}",
                o.stderr
            );
        }
    }
}

#[test]
fn bad_robot_config_is_refused_naming_the_field() {
    let dir = temp("bad-config");
    let urdf = pendulum("revolute", "l1", "1", "0 1 0");
    for (extra, words) in [
        (
            "[sliding]\neta = [1.0, 1.0, 1.0]",
            &["sliding.eta: 3 values, the robot has 2 joints"][..],
        ),
        (
            "[pole_placement]\nalpha = [[100.0, 20.0]]",
            &["pole_placement.alpha: 1 pair, the robot has 2 joints"],
        ),
        (
            "[simulation]\ninitial_offset = [0.0, 0.0]",
            &["simulation.initial_offset: 2 values, expected 4"],
        ),
        (
            "[sliding]\netta = [1.0, 1.0]",
            &["`sliding.etta`: unknown key `etta`; did you mean `eta`?"],
        ),
        // Position: j2 = 0.5 + 0.6 sin(2π t / 4) passes its upper limit 1 where sin = 5/6.
        (
            "[trajectory]\ncenter = [0.0, 0.5]\namplitude = [0.1, 0.6]\nperiod = [8.0, 4.0]",
            &[
                "trajectory: joint 2 `j2` at t = 0.627141 s",
                "above the upper limit 1 rad by up to 0.1000",
            ],
        ),
        // Velocity: 0.5 · 2π / 1 s = 3.14 rad/s against 2 rad/s, from t = 0.
        (
            "[trajectory]\namplitude = [0.5, 0.1]\nperiod = [1.0, 4.0]",
            &[
                "trajectory: joint 1 `j1` at t = 0.000000 s",
                "speed exceeds the velocity limit 2 rad/s by up to 1.14159",
            ],
        ),
    ] {
        let config = robot_files(&dir.0, &urdf, extra);
        for cmd in ["check", "gains", "serve"] {
            refused(&tvsmc(&[cmd, "--config", s(&config)]), words);
        }
    }
}

/// `--path generated` (or `[scenario] path = "generated"`) on a robot whose controller is not
/// compiled in is bad input that says how to compile one in; on a shipped robot it runs and
/// gives the numeric path's gains.
#[test]
fn path_generated_runs_the_shipped_robots_and_refuses_others() {
    let dir = temp("not-compiled");
    let pendulum = pendulum("revolute", "l1", "1", "0 1 0");
    let words = [
        "--path generated",
        "no generated controller for this robot is compiled in",
        if cfg!(feature = "shipped-robots") {
            "panda (robots/panda.urdf to panda_link8)"
        } else {
            "--features shipped-robots"
        },
        "--path numeric",
        "codegen/src/targets.rs",
    ];
    let config = robot_files(&dir.0, &pendulum, "");
    for cmd in ["gains", "serve", "simulate"] {
        let out = dir.0.join("out");
        let mut args = vec![cmd, "--config", s(&config), "--path", "generated"];
        if cmd == "simulate" {
            args.extend(["--out", s(&out)]);
        }
        refused(&tvsmc(&args), &words);
        assert!(!out.exists(), "{cmd} wrote output");
    }
    let config = robot_files(&dir.0, &pendulum, "[scenario]\npath = \"generated\"");
    refused(&tvsmc(&["gains", "--config", s(&config)]), &words);
    if !cfg!(feature = "shipped-robots") {
        // Without the feature, a shipped robot is refused the same way.
        let config = repo("configs/ur5-joint-sine.toml");
        let o = tvsmc(&["gains", "--config", s(&config), "--path", "generated"]);
        refused(&o, &words);
        return;
    }
    // A shipped robot: the same table on both paths, to round-off.
    let config = repo("configs/ur5-joint-sine.toml");
    let table = |path: &str| {
        let o = tvsmc(&["gains", "--config", s(&config), "--path", path, "--to", "1"]);
        assert_eq!(o.code, 0, "{}", o.stderr);
        o.stdout
    };
    let (generated, numeric) = (table("generated"), table("numeric"));
    let (g, n): (Vec<&str>, Vec<&str>) = (generated.lines().collect(), numeric.lines().collect());
    assert_eq!((g.len(), g[0]), (n.len(), n[0]), "rows and header");
    for (gl, nl) in g.iter().zip(&n).skip(1) {
        for (a, b) in gl.split(',').zip(nl.split(',')) {
            let (a, b): (f64, f64) = (a.parse().unwrap(), b.parse().unwrap());
            assert!((a - b).abs() <= 1e-9 * b.abs().max(1.0), "{a} against {b}");
        }
    }
}

/// Vendor inertials (issue 25, `tests/data/vendor_inertials.urdf`): a placeholder on the root
/// link is ignored and listed, a massless foot frame merges into its link, and a real triangle
/// violation is refused under `strict` naming the link, the moments and the option; with
/// `--inertia balance` it is repaired, said on stderr and in the header, and the config says
/// `inertia = "balance"`; `check` on that config warns again and passes.
#[test]
fn vendor_inertials_strict_and_balance() {
    let urdf = repo("tests/data/vendor_inertials.urdf");
    let args = ["config", "--robot", urdf.to_str().unwrap(), "--tip", "foot"];
    let o = tvsmc(&args);
    assert_eq!(o.code, 2, "{}", o.stderr);
    for word in [
        "link \"upper\"",
        "triangle inequality",
        "1e-3, 1e-3, 1e-2",
        "--inertia balance",
    ] {
        assert!(o.stderr.contains(word), "lacks {word:?}: {}", o.stderr);
    }
    let o = tvsmc(&[&args[..], &["--inertia", "balance"]].concat());
    assert_eq!(o.code, 0, "{}", o.stderr);
    let repaired = "robot.inertia = \"balance\": link \"upper\": principal moments (1e-3, 1e-3, \
                    1e-2) -> (5e-3, 5e-3, 1e-2) kg m^2";
    assert!(
        o.stderr
            .contains(&format!("warning: {}: {repaired}", urdf.display())),
        "{}",
        o.stderr
    );
    assert!(
        o.stdout.contains(&format!("# Repaired: {repaired}\n")),
        "{}",
        o.stdout
    );
    assert!(o.stdout.contains("or used): base\n"), "{}", o.stdout);
    assert!(
        o.stdout.contains("\ninertia = \"balance\" "),
        "{}",
        o.stdout
    );
    let tmp = temp("vendor-inertials");
    let config = tmp.0.join("vi.toml");
    // The URDF path is absolute as given: the config works from anywhere.
    std::fs::write(&config, &o.stdout).unwrap();
    let o = tvsmc(&[
        "check",
        "--config",
        config.to_str().unwrap(),
        "--samples",
        "3",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(o.stderr.contains(repaired), "{}", o.stderr);
}

/// Issue 25's Allegro hand: gram-scale links behind damped joints make a stiff plant (the
/// damping decays at ~3·10⁶ 1/s), for which RK4 at the former default step of 0.1 ms gave a
/// non-finite rate at t = 0.3 ms. `config --robot` now shortens the step and says why; a config
/// that sets a step RK4 is unstable at is refused, naming the joint and the step to use.
#[test]
fn a_stiff_gram_scale_finger_gets_a_short_step_and_simulates() {
    let urdf = repo("tests/data/gram_finger.urdf");
    let o = tvsmc(&["config", "--robot", s(&urdf), "--tip", "tip"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(
        o.stdout
            .contains("\nstep = 5e-7                      # RK4 integration step, s: shortened"),
        "{}",
        o.stdout
    );
    assert!(o.stdout.contains("mostly joint 4 j4"), "{}", o.stdout);
    let tmp = temp("gram-finger");
    let config = tmp.0.join("finger.toml");
    // 10 ms (2·10⁴ steps) is 30 times the former failure's time.
    let text = o.stdout.replace("\nduration = 20.0 ", "\nduration = 0.01 ");
    assert_ne!(text, o.stdout);
    std::fs::write(&config, &text).unwrap();
    let out = tmp.0.join("out");
    let o = tvsmc(&["simulate", "--config", s(&config), "--out", s(&out)]);
    assert_eq!(o.code, 0, "{}\n{}", o.stdout, o.stderr);
    assert!(out.join("trajectory.csv").is_file());
    // The former default, given explicitly: refused before the run, with what to change.
    let old = text.replace("\nstep = 5e-7 ", "\nstep = 1e-4 ");
    assert_ne!(old, text);
    std::fs::write(&config, &old).unwrap();
    let o = tvsmc(&["simulate", "--config", s(&config), "--out", s(&out)]);
    refused(
        &o,
        &[
            "simulation.step: 0.0001 s is too long for this plant",
            "joint 4 `j4`: plant.viscous[3] = 10 N·m·s/rad",
            "RK4 is unstable beyond step × rate = 2.785",
            "the default, without the key, is 5e-7 s",
        ],
    );
}

/// A 12-joint chain (issue 25): `config --robot` with its defaults, then `check` (identity (26)
/// and the conditioning at every sample), `gains` and a 0.5 s `simulate` run on the numeric path;
/// before the closed-form STEP 1 they stopped at "jets of length 49 are not supported". The run
/// is the default super-twisting law's; with direct reaching (`[sliding] reaching = "direct"`)
/// it diverges on this chain's light joints about its spine (|q̇_6| past 50 rad/s at 0.24 s),
/// which integral reaching (the default) removes.
#[test]
fn a_chain_of_12_joints_runs_every_command() {
    let tmp = temp("chain12");
    let urdf = tmp.0.join("chain12.urdf");
    std::fs::write(&urdf, tvsmc_urdf::synthetic::serial_chain(12)).unwrap();
    let o = tvsmc(&["config", "--robot", s(&urdf), "--tip", "end"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let config = tmp.0.join("chain12.toml");
    let text = o.stdout.replacen("duration = 20.0", "duration = 0.5", 1);
    assert_eq!(text.len() + 1, o.stdout.len(), "the defaults moved");
    std::fs::write(&config, text).unwrap();
    let residual = check_passes(&config);
    assert!(residual < 1e-10, "identity (26): {residual:e}");
    let o = tvsmc(&["check", "--config", s(&config), "--samples", "3"]);
    assert!(
        o.stdout
            .contains("mu                 [2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2]"),
        "{}",
        o.stdout
    );
    assert!(o.stdout.contains("cond(M)"), "{}", o.stdout);
    let o = tvsmc(&[
        "gains",
        "--config",
        s(&config),
        "--from",
        "0",
        "--to",
        "0.01",
        "--step",
        "0.005",
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let header = o.stdout.lines().next().unwrap();
    // t, x* (24), u* (12), then A, B, T, D, Λ.
    let columns = header.split(',').count();
    assert_eq!(
        columns,
        1 + 24 + 12 + 24 * 24 + 24 * 12 + 24 * 24 + 12 * 24 + 12 * 12,
        "{header}"
    );
    assert_eq!(o.stdout.lines().count(), 4, "{}", o.stdout);
    let out = tmp.0.join("sim");
    let o = tvsmc(&["simulate", "--config", s(&config), "--out", s(&out)]);
    assert_eq!(o.code, 0, "{}\n{}", o.stdout, o.stderr);
    assert!(out.join("trajectory.csv").exists());
    let direct = tmp.0.join("direct.toml");
    let text = std::fs::read_to_string(&config).unwrap();
    let text = text.replacen("reaching = \"integral\"", "reaching = \"direct\"", 1);
    std::fs::write(&direct, text).unwrap();
    let o = tvsmc(&[
        "simulate",
        "--config",
        s(&direct),
        "--out",
        s(&tmp.0.join("d")),
    ]);
    assert_ne!(
        o.code, 0,
        "direct reaching no longer diverges: {}",
        o.stdout
    );
    assert!(o.stderr.contains("diverged"), "{}", o.stderr);
}
