//! Every class of bad input and failure, through the built binary: the exit code (0 ok, 1 run
//! failed, 2 bad input), a message on stderr that names the field (or flag, or quantity) and the
//! time where there is one, nothing on stdout for a refused command, no file written by a failed
//! run, and never a panic report ("panicked") in anything the binary prints.

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::{s, temp};

/// What one run of the binary gave.
struct Out {
    code: i32,
    stdout: String,
    stderr: String,
}

/// Runs `tvsmc args…`; asserts that nothing it printed is a panic report.
fn tvsmc(args: &[&str]) -> Out {
    let out = Command::new(env!("CARGO_BIN_EXE_tvsmc"))
        .args(args)
        .output()
        .expect("the tvsmc binary runs");
    let out = Out {
        code: out.status.code().expect("exited, not killed by a signal"),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    };
    for (name, text) in [("stdout", &out.stdout), ("stderr", &out.stderr)] {
        assert!(
            !text.contains("panicked"),
            "tvsmc {args:?}: {name} contains a panic report:\n{text}"
        );
        assert!(
            !text.contains("internal error"),
            "tvsmc {args:?}: {name}:\n{text}"
        );
    }
    out
}

/// Writes `text` as DIR/config.toml.
fn config(dir: &Path, text: &str) -> PathBuf {
    let p = dir.join("config.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// Asserts a bad-input refusal: exit 2, an `error:` line naming `field` (and every `also`), and
/// nothing on stdout.
fn refused(o: &Out, field: &str, also: &[&str]) {
    assert_eq!(o.code, 2, "exit code; stderr:\n{}", o.stderr);
    assert!(o.stderr.starts_with("error: "), "{}", o.stderr);
    assert!(
        o.stderr.contains(field),
        "stderr does not name `{field}`:\n{}",
        o.stderr
    );
    for a in also {
        assert!(o.stderr.contains(a), "stderr lacks `{a}`:\n{}", o.stderr);
    }
    assert!(
        o.stdout.is_empty(),
        "stdout of a refused command:\n{}",
        o.stdout
    );
}

/// `tvsmc simulate` on `text`: refused with exit 2 naming `field` (as `FILE: field: …`) and
/// `why`, and nothing written to --out.
fn simulate_refuses(name: &str, text: &str, field: &str, why: &str) {
    let dir = temp(name);
    let cfg = config(&dir, text);
    let out = dir.join("out");
    let o = tvsmc(&["simulate", "--config", s(&cfg), "--out", s(&out)]);
    refused(&o, &format!("config.toml: {field}: "), &[why]);
    assert!(!out.exists(), "a refused config created --out");
}

// ---------------------------------------------------------------------------------------------
// Parse errors

#[test]
fn unknown_key_names_the_key_and_the_nearest_valid_one() {
    simulate_refuses(
        "unknown-key",
        "[sliding]\nlaw = \"discrete\"\netta = [1.0, 1.0]\n",
        "line 3, column 1",
        "unknown key `etta`; did you mean `eta`?",
    );
    let dir = temp("unknown-section");
    let o = tvsmc(&[
        "check",
        "--config",
        s(&config(&dir, "[simulatoin]\nduration = 1.0\n")),
    ]);
    refused(
        &o,
        "`simulatoin`",
        &["did you mean `simulation`?", "line 1"],
    );
    let o = tvsmc(&[
        "gains",
        "--config",
        s(&config(&dir, "[trajectory]\nraduis = 0.1\n")),
    ]);
    refused(
        &o,
        "line 2, column 1: `trajectory.raduis`: unknown key `raduis`; did you mean `radius`?",
        &[],
    );
}

#[test]
fn bad_element_is_named_by_its_key_path_and_line() {
    // In a multi-line array: the element, on its own line.
    simulate_refuses(
        "multi-line-array",
        "[sliding]\neta = [\n  1.0,\n  \"fast\",\n]\n",
        "line 4, column 3: `sliding.eta[1]`",
        "invalid type: string \"fast\", expected f64",
    );
    // In an inline table: the key inside it, not the table.
    simulate_refuses(
        "inline-table",
        "plant = { m = [1.0, \"x\"] }\n",
        "line 1, column 21: `plant.m[1]`",
        "invalid type: string \"x\", expected f64",
    );
}

#[test]
fn type_error_has_line_column_and_key() {
    simulate_refuses(
        "type-error",
        "[trajectory]\nradius = \"big\"\n",
        "line 2, column 10: `trajectory.radius`",
        "invalid type: string \"big\", expected f64",
    );
    simulate_refuses(
        "length-error",
        "[plant]\nm = [3.43, 1.55, 1.0]\n",
        "line 2, column 5: `plant.m`",
        "invalid length 3, expected an array of length 2",
    );
}

// ---------------------------------------------------------------------------------------------
// Range checks: one representative value per rule

macro_rules! range_class {
    ($name:ident, $text:expr, $field:expr, $why:expr) => {
        #[test]
        fn $name() {
            simulate_refuses(stringify!($name), $text, $field, $why);
        }
    };
}

range_class!(
    mass_not_positive,
    "[plant]\nm = [0.0, 1.55]",
    "plant.m[0]",
    "must be > 0"
);
range_class!(
    length_not_positive,
    "[model]\nl = [0.2, -0.2]",
    "model.l[1]",
    "must be > 0"
);
range_class!(
    inertia_not_positive,
    "[model]\nj = [0.0, 0.03]",
    "model.j[0]",
    "must be > 0"
);
range_class!(
    r_beyond_the_link,
    "[plant]\nr = [0.1, 0.25]",
    "plant.r[1]",
    "0.25 m is not within the link: need 0 < r ≤ l = 0.2 m"
);
range_class!(
    friction_negative,
    "[plant]\nfriction = [-2.0, 0.25]",
    "plant.friction[0]",
    "must be ≥ 0"
);
range_class!(
    mass_matrix_not_positive_definite,
    "[model]\nm = [0.01, 10.0]\nr = [0.01, 0.2]\nj = [1e-4, 1e-4]",
    "model",
    "the mass matrix M(θ) is not positive definite"
);
range_class!(
    eta_two,
    "[sliding]\neta = [1.0, 2.0]",
    "sliding.eta[1]",
    "2 is not in (0, 2)"
);
range_class!(
    sample_period_not_a_multiple,
    "[sliding]\nsample_period = 0.0105",
    "sliding.sample_period",
    "0.0105 s is not a whole multiple of the control period 0.001 s"
);
range_class!(
    control_period_below_step,
    "[simulation]\nstep = 0.002\ncontrol_period = 0.001",
    "simulation.control_period",
    "0.001 s is shorter than the integration step 0.002 s"
);
range_class!(
    control_period_not_a_multiple_of_step,
    "[simulation]\nstep = 0.0003",
    "simulation.control_period",
    "not a whole multiple of the integration step"
);
range_class!(
    duration_zero,
    "[simulation]\nduration = 0.0",
    "simulation.duration",
    "0 must be > 0"
);
range_class!(
    duration_too_long,
    "[simulation]\nduration = 1e12",
    "simulation.duration",
    "control ticks"
);
range_class!(
    lambda_zero,
    "[pole_placement]\nlambda = [1.0, 0.0]",
    "pole_placement.lambda[1]",
    "must be nonzero"
);
range_class!(
    alpha_not_hurwitz,
    "[pole_placement]\nalpha = [[100.0, -20.0], [100.0, 20.0]]",
    "pole_placement.alpha[0][1]",
    "must be Hurwitz"
);
range_class!(
    s0_not_hurwitz,
    "[sliding]\ns0 = [0.0, 10.0]",
    "sliding.s0[0]",
    "must be Hurwitz"
);
range_class!(
    xi0_outside_the_unit_circle,
    "[sliding]\nxi0 = [-0.9, 1.0]",
    "sliding.xi0[1]",
    "must lie inside the unit circle"
);
range_class!(
    q_negative,
    "[sliding]\nq = [-1.0, 1.0]",
    "sliding.q[0]",
    "must be ≥ 0"
);
range_class!(
    k_negative,
    "[sliding]\nk = [10.0, -1.0]",
    "sliding.k[1]",
    "must be ≥ 0"
);
range_class!(
    not_finite_nan,
    "[trajectory]\nradius = nan",
    "trajectory.radius",
    "NaN is not a finite number"
);
range_class!(
    not_finite_inf,
    "[simulation]\ninitial_offset = [0.0, inf, 0.0, 0.0]",
    "simulation.initial_offset[1]",
    "inf is not a finite number"
);
range_class!(
    pulse_without_end,
    "[[disturbance]]\nkind = \"pulse\"\namplitude = [1.0, 0.0]\nstart = 1.0",
    "disturbance[0].end",
    "a pulse needs a finite end"
);

// ---------------------------------------------------------------------------------------------
// Trajectory over the horizon

#[test]
fn trajectory_out_of_reach_names_the_first_time_and_the_amount() {
    // |p|² = 0.1044 + 0.072 sin(πt/5): beyond 0.4 m from t = 1.404 s, by 0.02 m at t = 2.5 s.
    simulate_refuses(
        "out-of-reach",
        "[trajectory]\ncenter = [0.0, 0.3]\nradius = 0.12\n",
        "trajectory",
        "at t = 1.40427 s the end point leaves the workspace of model.l: it is up to 0.02 m beyond \
         the reach l1 + l2 = 0.4 m (at t = 2.5 s)",
    );
    // A 1 s simulation never gets there, but `gains` and `check` use the whole lap.
    let dir = temp("out-of-reach-lap");
    let cfg = config(
        &dir,
        "[trajectory]\ncenter = [0.0, 0.3]\nradius = 0.12\n[simulation]\nduration = 1.0\n",
    );
    for cmd in ["gains", "check"] {
        let o = tvsmc(&[cmd, "--config", s(&cfg)]);
        refused(&o, "trajectory: at t = 1.40427 s", &["0.02 m beyond"]);
    }
}

#[test]
fn trajectory_through_a_singularity_names_the_first_time_and_the_distance() {
    simulate_refuses(
        "singular",
        "[trajectory]\ncenter = [0.0, 0.3]\nradius = 0.0995\n",
        "trajectory",
        "the reference comes within 0.01 of a kinematic singularity: cos θ2 reaches 0.995003 \
         (at t = 2.5 s), 0.004997 from the singularity at θ2 = 0",
    );
    let dir = temp("singular-folded");
    let cfg = config(&dir, "[trajectory]\ncenter = [0.05, 0.0]\nradius = 0.04\n");
    let o = tvsmc(&["gains", "--config", s(&cfg)]);
    // Closest to the shoulder (|p| = 0.01 m) at t = 5 s; within the bound from t = 4.044 s.
    refused(
        &o,
        "trajectory: at t = 4.04412 s",
        &[
            "cos θ2 reaches -0.99875 (at t = 5 s)",
            "singularity at θ2 = π",
        ],
    );
}

// ---------------------------------------------------------------------------------------------
// Loss of controllability

#[test]
fn loss_of_controllability_is_reported_by_check_with_the_time() {
    // A design model with an almost inertia-free link 1 (j1 = 1e-10 kg·m², m1 = 1e-7 kg) and
    // almost no coupling (r2 = 1e-6 m): every range holds and M(θ) stays positive definite, but
    // cond M ~ J2/J1 ~ 1e9 (1.2e9 measured), and R(t) = [b1 b1¹ b2 b2¹] with B = [0; M⁻¹]
    // inherits it: 12× past the limit.
    let dir = temp("uncontrollable");
    let cfg = config(
        &dir,
        "[model]\nm = [1e-7, 1.55]\nr = [1e-3, 1e-6]\nj = [1e-10, 0.03]\n",
    );
    let o = tvsmc(&["check", "--config", s(&cfg)]);
    assert_eq!(o.code, 1, "{}\n{}", o.stdout, o.stderr);
    assert!(o.stderr.starts_with("error: cond(R) = "), "{}", o.stderr);
    assert!(
        o.stderr.contains(" at t = ")
            && o.stderr
                .contains("exceeds 1e8: controllability is numerically lost"),
        "{}",
        o.stderr
    );
    // The report printed before the verdict gives the values and times.
    assert!(
        o.stdout.contains("cond(R)") && o.stdout.contains("STEP 1 margin"),
        "{}",
        o.stdout
    );
    // The paper's model passes.
    let good = tvsmc(&["check"]);
    assert_eq!(good.code, 0, "{}", good.stderr);
    assert!(good.stdout.ends_with("ok\n"), "{}", good.stdout);
}

// ---------------------------------------------------------------------------------------------
// Simulation

const DIVERGING: &str = "[sliding]\nlaw = \"continuous\"\n[pole_placement]\n\
                         lambda = [1e-6, 1e-6]\n[simulation]\nduration = 0.2\n";
const GOOD: &str = "[simulation]\nduration = 0.2\n";

#[test]
fn diverging_simulation_names_the_time_and_writes_nothing() {
    // λ = 1e-6 scales the switching term q/λ to 10⁶ N·m: the arm is thrown off at once.
    let dir = temp("diverging");
    let cfg = config(&dir, DIVERGING);
    let fresh = dir.join("fresh");
    let o = tvsmc(&["simulate", "--config", s(&cfg), "--out", s(&fresh)]);
    assert_eq!(o.code, 1, "{}", o.stderr);
    assert!(
        o.stderr.contains("simulation diverged at t = "),
        "{}",
        o.stderr
    );
    assert!(
        o.stderr.contains("th1 - th1_ref (rad)") && o.stderr.contains("exceeds the bound 1"),
        "{}",
        o.stderr
    );
    assert!(
        !fresh.join("trajectory.csv").exists(),
        "a failed run wrote trajectory.csv"
    );
    assert!(!fresh.join("summary.csv").exists());

    // An earlier good result in the same directory is left exactly as it was.
    let out = dir.join("kept");
    let good = tvsmc(&[
        "simulate",
        "--config",
        s(&config(&dir, GOOD)),
        "--out",
        s(&out),
    ]);
    assert_eq!(good.code, 0, "{}", good.stderr);
    let before: Vec<(PathBuf, Vec<u8>)> = files(&out);
    assert!(before.iter().any(|(p, _)| p.ends_with("trajectory.csv")));
    let o = tvsmc(&[
        "simulate",
        "--config",
        s(&config(&dir, DIVERGING)),
        "--out",
        s(&out),
    ]);
    assert_eq!(o.code, 1, "{}", o.stderr);
    assert!(o.stderr.contains("at t = "), "{}", o.stderr);
    assert_eq!(
        files(&out),
        before,
        "a failed run changed an earlier result"
    );
}

#[test]
fn non_finite_state_stops_the_run_with_the_time_and_the_quantity() {
    // A 1e308 N·m step at t = 0.1 s: θ̇1 overflows within the first integration step.
    let dir = temp("non-finite");
    let cfg = config(
        &dir,
        "[[disturbance]]\nkind = \"step\"\namplitude = [1e308, 0.0]\nstart = 0.1\n\
         [simulation]\nduration = 0.2\n",
    );
    let out = dir.join("out");
    let o = tvsmc(&["simulate", "--config", s(&cfg), "--out", s(&out)]);
    assert_eq!(o.code, 1, "{}", o.stderr);
    assert!(
        o.stderr
            .contains("simulation produced a non-finite thd1 at t = 0.1 s"),
        "{}",
        o.stderr
    );
    assert!(!out.join("trajectory.csv").exists());
}

/// Every file of `dir` (sorted) with its bytes.
fn files(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| {
            let b = std::fs::read(&p).unwrap();
            (p, b)
        })
        .collect();
    v.sort();
    v
}

#[test]
fn torque_saturation_is_applied_and_counted() {
    let dir = temp("saturation");
    let cfg = config(
        &dir,
        "[simulation]\nduration = 0.2\ntorque_limit = [1.0, 0.2]\n",
    );
    let o = tvsmc(&[
        "simulate",
        "--config",
        s(&cfg),
        "--out",
        s(&dir.join("out")),
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(
        o.stdout.contains("torque limit reached on ["),
        "{}",
        o.stdout
    );
}

// ---------------------------------------------------------------------------------------------
// Command line

#[test]
fn bad_flags_are_usage_errors() {
    refused(
        &tvsmc(&["gains", "--step", "0"]),
        "--step",
        &["must be a positive number of seconds, got 0"],
    );
    refused(
        &tvsmc(&["gains", "--from", "5", "--to", "1"]),
        "--from",
        &["5 s is after --to 1 s"],
    );
    refused(&tvsmc(&["gains", "--to", "inf"]), "--to", &["finite"]);
    // Unknown subcommand or flag, a value that is not a number: clap's usage errors.
    for args in [
        &["frobnicate"][..],
        &["gains", "--stp", "1"],
        &["gains", "--step", "abc"],
    ] {
        let o = tvsmc(args);
        assert_eq!(o.code, 2, "{args:?}: {}", o.stderr);
        assert!(o.stderr.contains("error:"), "{}", o.stderr);
        assert!(o.stdout.is_empty());
    }
}

#[test]
fn missing_config_file_is_a_usage_error() {
    let dir = temp("missing");
    let missing = dir.join("nope.toml");
    for cmd in [
        &["simulate", "--out", "/tmp/unused-tvsmc-out"][..],
        &["gains"],
        &["check"],
        &["serve"],
    ] {
        let mut args = cmd.to_vec();
        args.extend(["--config", s(&missing)]);
        let o = tvsmc(&args);
        refused(&o, "--config", &[s(&missing), "cannot read the file"]);
    }
    assert!(!Path::new("/tmp/unused-tvsmc-out").exists());
}

#[test]
fn unwritable_out_is_a_usage_error() {
    let dir = temp("unwritable");
    let file = dir.join("a-file");
    std::fs::write(&file, b"not a directory").unwrap();
    let under = file.join("out");
    let cfg = config(&dir, GOOD);
    let o = tvsmc(&["simulate", "--config", s(&cfg), "--out", s(&under)]);
    refused(&o, "--out", &[s(&under), "cannot create the directory"]);
    assert_eq!(std::fs::read(&file).unwrap(), b"not a directory");
    let o = tvsmc(&["paper", "--out", s(&under)]);
    refused(&o, "--out", &["cannot create the directory"]);
}

#[test]
fn gains_with_a_bad_config_prints_nothing_on_stdout() {
    let dir = temp("gains-bad");
    for (text, field) in [
        ("[sliding]\neta = [1.0, 2.0]", "sliding.eta[1]"),
        ("[plant]\nm = [3.43, \"x\"]", "plant.m[1]"),
        ("[trajectory]\nradius = 0.3", "trajectory"),
        ("not toml at all = = =", "line 1"),
    ] {
        let o = tvsmc(&["gains", "--config", s(&config(&dir, text))]);
        refused(&o, field, &[]);
    }
    // The same command with a good config prints the CSV.
    let o = tvsmc(&["gains", "--config", s(&config(&dir, GOOD)), "--to", "1"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert_eq!(o.stdout.lines().count(), 1 + 3);
}

#[test]
fn single_precision_is_refused_where_it_is_not_compiled_in() {
    let dir = temp("precision");
    let out = dir.join("out");
    let root = env!("CARGO_MANIFEST_DIR");
    let arm = format!("{root}/configs/s2-pp-dsmc.toml");
    let o = tvsmc(&[
        "simulate",
        "--config",
        &arm,
        "--out",
        s(&out),
        "--path",
        "numeric",
        "--precision",
        "f32",
    ]);
    refused(&o, "--precision f32", &["numeric path runs in f64"]);
    let panda = format!("{root}/configs/panda-joint-sine.toml");
    let o = tvsmc(&[
        "simulate",
        "--config",
        &panda,
        "--out",
        s(&out),
        "--precision",
        "f32",
    ]);
    refused(&o, "--precision f32", &["paper's arm only"]);
    assert!(!out.exists(), "a refused run created --out");
}
