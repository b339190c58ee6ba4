//! `tvsmc generate` on one of the paper's arm configs (no `[robot]` table): the crate holds the
//! arm's four functions as `codegen::targets` emits them (`generated/arm.rs`, `arm_f32.rs` in
//! f32), `gains(t, reference, model, design)`, `control(t, reference, model, design, x,
//! sliding)`, `gains_from_jets(q, model, design)` and `t_rate_from_jets(q, model, design)`,
//! with the reference, the model and the design as inputs (one crate serves any arm config of
//! the same structure), and the config's values of those inputs as `pub const` arrays.
//!
//! The self-check's points: [`TRAJECTORY_POINTS`] times over one lap of the config's circle
//! (at most its duration) with the config's reference, model and design, and [`RANDOM_POINTS`]
//! off it: random joint jets for `gains_from_jets` and `t_rate_from_jets`, and for all four a
//! model scaled by 0.7–1.3 per entry, another design and a random time. The expected values
//! are the numeric path's, as `tvsmc gains --path numeric` computes them
//! ([`tvsmc_core::numeric::gains_at`] on the config's structure, the recursion on jets), and
//! for `control` the continuous law (33)–(41) ([`tvsmc_core::sliding::continuous`]) + u*.

use super::{
    command_line, continuous_law, design_of, doc_comment, lang_c, literals, literals_in,
    precision_note, round_to, rounded, selfcheck_rs, selfcheck_section, state_off, Check, CliError,
    LangArg, Recorded, SelfCheck, GAINS_OUTPUTS, RANDOM_POINTS, REPORT_MARK, TRAJECTORY_POINTS,
};
use crate::cli::PrecisionArg;
use std::fmt::Write as _;
use std::path::Path;
use tvsmc_codegen::builder::tuple;
use tvsmc_codegen::targets::{arm_structure, arm_traced, default_sliding};
use tvsmc_codegen::{EmitOptions, Emitted, Precision};
use tvsmc_core::arm::ArmModel;
use tvsmc_core::jet::Jet;
use tvsmc_core::layout::{self, ARM_JET_LEN};
use tvsmc_core::numeric::{gains_at, gains_from_jets, GainsAt, RowsMethod, Structure};
use tvsmc_core::placement::Design;
use tvsmc_core::reference::{Circle, JointReference};
use tvsmc_core::sample::{random_design, Rng};
use tvsmc_runtime::config::{Config, LawKind};
use tvsmc_runtime::numeric_source::arm_structure as config_structure;

/// The arm crate's package name.
pub const PACKAGE: &str = "tvsmc-paper-arm-controller";

/// The inputs of the arm's code at one point, as the code is given them (rounded to its
/// precision).
struct Inputs {
    t: f64,
    reference: Vec<f64>,
    model: Vec<f64>,
    design: Vec<f64>,
}

impl Inputs {
    fn circle(&self) -> Circle<f64> {
        let r = &self.reference;
        Circle {
            center: [r[0], r[1]],
            radius: r[2],
            period: r[3],
            links: [r[4], r[5]],
        }
    }

    fn plant(&self) -> ArmModel<f64> {
        let m = &self.model;
        ArmModel {
            j1: m[0],
            j2: m[1],
            h: m[2],
            m11_extra: m[3],
        }
    }

    fn design(&self) -> Design<f64> {
        design_of(&self.design, 2)
    }
}

/// The `sliding` input of `control` at every point: the config's `[sliding]` s0, q, k when its
/// law is the continuous one, else the traced sample's (s0 = 10, q = 0.5, k = 5).
fn sliding_of(config: &Config) -> Vec<f64> {
    let s = &config.sliding;
    match s.law {
        LawKind::Continuous => [s.s0, s.q, s.k].concat(),
        _ => default_sliding(2),
    }
}

/// A file of the crate: its path relative to DIR and its text.
type File = (String, String);

/// The four texts of the arm config's crate, in the order of [`super::FILES`], and the `c/`
/// files with `--lang c` ([`lang_c`]).
pub(super) fn texts(
    config_path: &Path,
    out: &Path,
    config: &Config,
    precision: PrecisionArg,
    lang: LangArg,
) -> Result<([String; 4], Vec<File>), CliError> {
    let prec = Precision::from(precision);
    let (params, circle, design) = (config.model_params(), config.circle(), config.design());
    let s = config_structure(
        &params,
        &circle,
        &design,
        "the arm's generated code is specialized to",
    )
    .map_err(CliError::Design)?;
    let traced = arm_structure();
    let same = s.mu == traced.mu
        && s.rows == traced.rows
        && s.jet_len == traced.jet_len
        && (s.rows == RowsMethod::MassMatrix || s.order == traced.order);
    if !same {
        return Err(CliError::Usage(format!(
            "--config {}: STEP 1 at t = 0 gives μ = {:?}, rows {:?}, elimination order {:?}, \
             jets of length {}; the arm's generated code is specialized to μ = {:?}, rows {:?}, \
             order {:?}, length {} (the numeric path runs it: tvsmc simulate --path numeric)",
            config_path.display(),
            s.mu,
            s.rows,
            s.order,
            s.jet_len,
            traced.mu,
            traced.rows,
            traced.order,
            traced.jet_len
        )));
    }
    let opts = EmitOptions {
        generated_by: "tvsmc generate",
        precision: prec,
        ..EmitOptions::default()
    };
    let traced = arm_traced(prec);
    let emitted = traced.emit(&opts);
    let command = command_line(config_path, out, None, precision, lang);
    let points = record(config, &s, prec)?;
    let ty = prec.type_name();
    let on_circle = format!(
        "#[test]\n\
         fn the_config_values_are_those_recorded_on_the_circle() {{\n\
         \x20   use {krate}::{{DESIGN, MODEL, REFERENCE{sliding}}};\n\
         \x20   let on = POINTS.iter().filter(|p| p.at.ends_with(\"on the config's circle\"));\n\
         \x20   let mut count = 0;\n\
         \x20   for p in on {{\n\
         \x20       assert_eq!(p.reference, REFERENCE, \"{{}}\", p.at);\n\
         \x20       assert_eq!(p.model, MODEL, \"{{}}\", p.at);\n\
         \x20       assert_eq!(p.design, DESIGN, \"{{}}\", p.at);\n{sliding_eq}\
         \x20       count += 1;\n\
         \x20   }}\n\
         \x20   assert_eq!(count, {TRAJECTORY_POINTS});\n\
         }}\n",
        krate = PACKAGE.replace('-', "_"),
        sliding = if config.sliding.law == LawKind::Continuous {
            ", SLIDING"
        } else {
            ""
        },
        sliding_eq = if config.sliding.law == LawKind::Continuous {
            "        assert_eq!(p.sliding, SLIDING, \"{}\", p.at);\n"
        } else {
            ""
        },
    );
    let c_files = match lang {
        LangArg::C => lang_c::c_files(&traced, &opts, &checks(), &points)?,
        LangArg::Rust => Vec::new(),
    };
    let texts = [
        super::cargo_toml(
            PACKAGE,
            &format!(
                "The trajectory-tracking controller of the paper's 2-link arm (tvsmc generate, \
                 {ty}): straight-line, no_std"
            ),
            false,
        ),
        lib_rs(config_path, config, &emitted, &command, prec),
        report_md(config_path, config, &s, &emitted, &command, prec),
        selfcheck_rs(&SelfCheck {
            package: PACKAGE,
            precision: prec,
            what: format!(
                "{TRAJECTORY_POINTS} over one lap of the config's circle with its reference, \
                 model and design, and {RANDOM_POINTS} off it (random joint jets, a model scaled \
                 by 0.7–1.3 per entry, another design, a random time)"
            ),
            checks: checks(),
            points: &points,
            extra_tests: &format!("\n{on_circle}"),
        }),
    ];
    Ok((texts, c_files))
}

/// The arm's four functions.
fn checks() -> Vec<Check> {
    let timed = vec!["t", "reference", "model", "design"];
    let jets = vec!["q", "model", "design"];
    vec![
        Check {
            function: "gains",
            args: timed.clone(),
            outputs: GAINS_OUTPUTS.to_vec(),
        },
        Check {
            function: "control",
            args: [timed, vec!["x", "sliding"]].concat(),
            outputs: vec!["tau", "sigma"],
        },
        Check {
            function: "gains_from_jets",
            args: jets.clone(),
            outputs: GAINS_OUTPUTS.to_vec(),
        },
        Check {
            function: "t_rate_from_jets",
            args: jets,
            outputs: vec!["t_dot"],
        },
    ]
}

/// The gains' outputs of `g`, named `{function}_{output}`.
fn gains_outputs(function: &str, g: &GainsAt) -> Vec<(String, Vec<f64>)> {
    let values = [
        g.xs.clone(),
        g.us.clone(),
        g.a.values(),
        g.b.values(),
        g.t_mat.values(),
        g.d.values(),
        g.lambda.values(),
    ];
    GAINS_OUTPUTS
        .iter()
        .zip(values)
        .map(|(o, v)| (format!("{function}_{o}"), v))
        .collect()
}

/// The numeric path at one point: `gains` and `control` at (t, reference, model, design),
/// `gains_from_jets` and `t_rate_from_jets` at the joint jets `q` (rounded to `precision`).
fn record_at(
    at: String,
    inputs: &Inputs,
    q: &[f64],
    sliding: &[f64],
    s: &Structure,
    precision: Precision,
    rng: &mut Rng,
) -> Result<Recorded, CliError> {
    let (plant, circle, design) = (inputs.plant(), inputs.circle(), inputs.design());
    let bad = |e: tvsmc_core::numeric::MethodError| {
        CliError::Check(format!(
            "the numeric path failed at {at}: {e}; no self-check can be recorded"
        ))
    };
    let g = gains_at(&plant, &circle, &design, s, inputs.t).map_err(bad)?;
    let law = continuous_law(
        (&g.xs, &g.us),
        (&g.t_mat, &g.d, &g.lambda),
        &s.mu,
        &design.alpha,
        sliding,
    );
    let (x, tau, sigma) = state_off(&at, &g.xs, precision, rng, law)?;
    let jets: Vec<Jet<f64, ARM_JET_LEN>> =
        q.chunks(ARM_JET_LEN).map(Jet::from_derivatives).collect();
    let gj = gains_from_jets(&plant, &jets, &design, s, inputs.t);
    let mut outputs = gains_outputs("gains", &g);
    outputs.push(("control_tau".into(), tau));
    outputs.push(("control_sigma".into(), sigma));
    outputs.extend(gains_outputs("gains_from_jets", &gj));
    outputs.push(("t_rate_from_jets_t_dot".into(), gj.t_dot.values()));
    Recorded {
        at,
        inputs: vec![
            ("t", vec![inputs.t]),
            ("reference", inputs.reference.clone()),
            ("model", inputs.model.clone()),
            ("design", inputs.design.clone()),
            ("x", x),
            ("sliding", sliding.to_vec()),
            ("q", q.to_vec()),
        ],
        outputs,
    }
    .finite()
}

/// The self-check's points (module doc).
fn record(config: &Config, s: &Structure, precision: Precision) -> Result<Vec<Recorded>, CliError> {
    let mut rng = Rng(0x7e5e_ed00 ^ 0xa2);
    let circle = config.circle();
    let config_inputs = |t: f64| Inputs {
        t: round_to(precision, t),
        reference: rounded(precision, &layout::circle(&circle)),
        model: rounded(precision, &layout::arm_model(&config.model_params())),
        design: rounded(precision, &layout::design(&config.design())),
    };
    let sliding = rounded(precision, &sliding_of(config));
    let horizon = config.horizon();
    let mut points = Vec::with_capacity(TRAJECTORY_POINTS + RANDOM_POINTS);
    for k in 0..TRAJECTORY_POINTS {
        let inputs = config_inputs(horizon * k as f64 / (TRAJECTORY_POINTS - 1) as f64);
        let q = layout::joint_jets(
            &inputs
                .circle()
                .joints(Jet::<f64, ARM_JET_LEN>::variable(inputs.t)),
        );
        let at = format!("t = {:?} s on the config's circle", inputs.t);
        points.push(record_at(
            at,
            &inputs,
            &rounded(precision, &q),
            &sliding,
            s,
            precision,
            &mut rng,
        )?);
    }
    for k in 0..RANDOM_POINTS {
        let mut inputs = config_inputs(config.trajectory.period * 0.5 * (1.0 + rng.next()));
        inputs.model = rounded(
            precision,
            &inputs
                .model
                .iter()
                .map(|m| m * (1.0 + 0.3 * rng.next()))
                .collect::<Vec<_>>(),
        );
        inputs.design = rounded(precision, &layout::design(&random_design(2, &mut rng)));
        // Angles 0.3 ± 1.2 rad (θ2 away from the stretched arm), rates and accelerations ±2.
        let q: Vec<f64> = (0..2 * ARM_JET_LEN)
            .map(|i| {
                let r = rng.next();
                if i % ARM_JET_LEN == 0 {
                    0.3 + 1.2 * r
                } else {
                    2.0 * r
                }
            })
            .collect();
        let at = format!("random point {k} off the circle");
        points.push(record_at(
            at,
            &inputs,
            &rounded(precision, &q),
            &sliding,
            s,
            precision,
            &mut rng,
        )?);
    }
    Ok(points)
}

/// `pub const NAME: [ty; n] = [...];` with a doc line.
fn constant(name: &str, doc: &str, v: &[f64], precision: Precision) -> String {
    let mut s = doc_comment("///", doc);
    let _ = write!(
        s,
        "pub const {name}: [{}; {}] = [\n{}];\n",
        precision.type_name(),
        v.len(),
        literals_in(precision, &rounded(precision, v), "    ")
    );
    s
}

fn lib_rs(
    config_path: &Path,
    config: &Config,
    emitted: &Emitted,
    command: &str,
    precision: Precision,
) -> String {
    let ty = precision.type_name();
    let continuous = config.sliding.law == LawKind::Continuous;
    let doc = format!(
        "# `{PACKAGE}`\n\
         \n\
         The trajectory-tracking controller of the paper's 2-link arm (Mutoh et al., model \
         (56)–(59), the circle (60)–(61)), generated by tvsmc for the config `{config}`: \
         time-varying pole placement with a continuous sliding-mode law, as straight-line Rust. \
         `#![no_std]`, no allocator, no `unsafe`, one dependency (`libm`); the only \
         value-dependent operation is sgn σ (`libm::copysign`). {note}\n\
         \n\
         - [`gains`]`(t, reference, model, design)` → [`Gains`]: x*, u*, A, B, T, D, Λ at the \
         time t (s), the circle's inverse kinematics and jets traced in;\n\
         - [`control`]`(t, reference, model, design, x, sliding)` → [`Control`]: (τ, σ) of the \
         continuous law (33)–(41) at the state x, τ = u* + Δu (N·m), no boundary layer, no \
         friction feed-forward;\n\
         - [`gains_from_jets`]`(q, model, design)` → [`Gains`]: the same from joint jets (any \
         trajectory);\n\
         - [`t_rate_from_jets`]`(q, model, design)` → [`TRate`]: Ṫ, for checking identity (26).\n\
         \n\
         ## Input layouts ({ty}, SI units)\n\
         \n\
         - `t: &[{ty}; 1]`: the time, s.\n\
         - `reference: &[{ty}; 6]`: `[cx, cy, radius, period, l1, l2]` (m, m, m, s, m, m); the \
         config's: [`REFERENCE`].\n\
         - `model: &[{ty}; 4]`: `[J1 + m1 r1², J2 + m2 r2², m2 r2 l1, extra M11 term]` (kg·m²; \
         the extra term is m2 l1² for the rigid-body arm, else 0); the config's: [`MODEL`].\n\
         - `design: &[{ty}; 6]`: `[λ1, λ2, α¹0, α¹1, α²0, α²1]` (each channel's poles are the \
         roots of s² + α1 s + α0); the config's: [`DESIGN`].\n\
         - `x: &[{ty}; 4]`: the measured state (θ1, θ2, θ̇1, θ̇2), rad, rad/s.\n\
         - `sliding: &[{ty}; 6]`: `[s0_1, s0_2, q_1, q_2, k_1, k_2]` of the continuous law; \
         {sliding}\n\
         - `q: &[{ty}; 6]`: joint jets, `q[3i + k]` = k-th time derivative of θ_(i+1) (θ*, θ̇*, \
         θ̈*).\n\
         - Outputs, matrices row-major: `Gains {{ xs: [{ty}; 4], us: [{ty}; 2], a: [{ty}; 16], \
         b: [{ty}; 8], t: [{ty}; 16], d: [{ty}; 8], lambda: [{ty}; 4] }}`, `Control {{ tau: \
         [{ty}; 2], sigma: [{ty}; 2] }}`, `TRate {{ t_dot: [{ty}; 16] }}`.\n\
         \n\
         ## How it was generated\n\
         \n\
         ```text\n\
         {command}\n\
         ```\n\
         \n\
         by tvsmc {version}. REPORT.md has the operation counts, the structure and the config's \
         parameters; `tests/selfcheck.rs` holds the values of tvsmc's numeric path at {points} \
         points, which `cargo test` compares with these functions to {tol} relative.",
        config = config_path.display(),
        note = precision_note(precision),
        sliding = if continuous {
            "the config's: [`SLIDING`]."
        } else {
            "the config's law is not the continuous one (its parameters are in REPORT.md)."
        },
        version = env!("CARGO_PKG_VERSION"),
        points = TRAJECTORY_POINTS + RANDOM_POINTS,
        tol = super::tolerance_text(precision),
    );
    let mut s = doc_comment("//!", &doc);
    s.push_str("#![no_std]\n#![forbid(unsafe_code)]\n\n");
    s.push_str(&emitted.code);
    if !s.ends_with('\n') {
        s.push('\n');
    }
    let params = config.model_params();
    let t = &config.trajectory;
    s.push('\n');
    s.push_str(&constant(
        "REFERENCE",
        &format!(
            "The config's `reference` input: `[trajectory]` center {}, radius {:?} m, period \
             {:?} s, and `[model] l` {} m.",
            tuple(&t.center),
            t.radius,
            t.period,
            tuple(&params.l)
        ),
        &layout::circle(&config.circle()),
        precision,
    ));
    s.push_str(&constant(
        "MODEL",
        &format!(
            "The config's `model` input, from `[model]` m = {} kg, r = {} m, j = {} kg·m², l = \
             {} m, rigid_body = {}.",
            tuple(&params.m),
            tuple(&params.r),
            tuple(&params.j),
            tuple(&params.l),
            params.rigid_body
        ),
        &layout::arm_model(&params),
        precision,
    ));
    s.push_str(&constant(
        "DESIGN",
        "The config's `design` input: `[pole_placement]` lambda, then alpha per channel.",
        &layout::design(&config.design()),
        precision,
    ));
    if continuous {
        s.push_str(&constant(
            "SLIDING",
            "The config's `sliding` input: `[sliding]` s0, q, k (its boundary layer is not part \
             of `control`).",
            &sliding_of(config),
            precision,
        ));
    }
    s
}

fn report_md(
    config_path: &Path,
    config: &Config,
    s: &Structure,
    emitted: &Emitted,
    command: &str,
    precision: Precision,
) -> String {
    let p = config.model_params();
    let (t, sl) = (&config.trajectory, &config.sliding);
    let mut r = format!(
        "# `{PACKAGE}`: the controller of the paper's 2-link arm\n\n{REPORT_MARK}\n\nWritten \
         by tvsmc {} with\n\n```text\n{command}\n```\n\nPrecision: {}\n\n## Config\n\n| | |\n\
         |---|---|\n",
        env!("CARGO_PKG_VERSION"),
        precision.type_name(),
    );
    let rows = [
        ("config", format!("`{}`", config_path.display())),
        ("scenario", format!("`{}`", config.scenario.name)),
        ("[model] m", format!("{} kg", tuple(&p.m))),
        ("[model] l", format!("{} m", tuple(&p.l))),
        ("[model] r", format!("{} m", tuple(&p.r))),
        ("[model] j", format!("{} kg·m²", tuple(&p.j))),
        ("[model] friction", format!("{} N·m", tuple(&p.friction))),
        ("[model] rigid_body", p.rigid_body.to_string()),
        ("[trajectory] center", format!("{} m", tuple(&t.center))),
        ("[trajectory] radius", format!("{:?} m", t.radius)),
        ("[trajectory] period", format!("{:?} s", t.period)),
        (
            "[pole_placement] lambda",
            tuple(&config.pole_placement.lambda),
        ),
        (
            "[pole_placement] alpha",
            format!(
                "{}, {}",
                tuple(&config.pole_placement.alpha[0]),
                tuple(&config.pole_placement.alpha[1])
            ),
        ),
        ("[sliding] law", format!("{:?}", sl.law).to_lowercase()),
        (
            "[sliding] continuous: s0, q, k, boundary_layer",
            format!(
                "{}, {}, {}, {}",
                tuple(&sl.s0),
                tuple(&sl.q),
                tuple(&sl.k),
                tuple(&sl.boundary_layer)
            ),
        ),
        (
            "[sliding] discrete: eta, xi0, sample_period",
            format!(
                "{}, {}, {:?} s",
                tuple(&sl.eta),
                tuple(&sl.xi0),
                sl.sample_period
            ),
        ),
        (
            "[feedforward] friction",
            config.feedforward.friction.to_string(),
        ),
    ];
    for (k, v) in rows {
        let _ = writeln!(r, "| {k} | {v} |");
    }
    let _ = write!(
        r,
        "\nThe functions' inputs from it (`pub const` in src/lib.rs; in {ty}):\n\n```text\n\
         REFERENCE = {}\nMODEL     = {}\nDESIGN    = {}\n```\n\n\
         `control` is the continuous law; the config's `sliding` input is {}. The discrete law \
         (42)–(52), the friction feed-forward and a boundary layer run outside this code, on its \
         gains (tvsmc-controller).\n\n## Structure\n\n\
         STEP 1 at t = 0 on the config's model and circle: μ = {:?}, rows of R⁻¹ {:?}, \
         elimination order of Rᵀ {:?}, jets of length {} — the structure the code is specialized \
         to (it was traced on the paper's arm, and tvsmc generate refuses a config whose \
         structure differs).\n\n## Operation counts\n\n{}",
        literals_in(precision, &layout::circle(&config.circle()), "")
            .trim_end()
            .trim_end_matches(','),
        literals_in(precision, &layout::arm_model(&p), "")
            .trim_end()
            .trim_end_matches(','),
        literals_in(precision, &layout::design(&config.design()), "")
            .trim_end()
            .trim_end_matches(','),
        if sl.law == LawKind::Continuous {
            format!(
                "`SLIDING` = {}",
                literals(&sliding_of(config), "")
                    .trim_end()
                    .trim_end_matches(',')
            )
        } else {
            "not set by it (the law is not the continuous one); the self-check uses s0 = 10, \
             q = 0.5, k = 5"
                .into()
        },
        s.mu,
        s.rows,
        s.order,
        s.jet_len,
        emitted.report,
        ty = precision.type_name(),
    );
    r.push_str(&selfcheck_section(
        &format!(
            "The values of tvsmc's numeric path (`tvsmc_core::numeric::gains_at` and \
             `gains_from_jets` on f64, the recursion on jets, as `tvsmc gains --path numeric`; \
             `tvsmc_core::sliding::continuous` + u* for `control`) at {TRAJECTORY_POINTS} times \
             evenly spaced over [0, {:?}] s on the config's circle with its reference, model and \
             design, and at {RANDOM_POINTS} points off it: a random time, the model scaled by \
             0.7–1.3 per entry, another design (λ in 0.5–1.5, α0 in 50–150, α1 in 15–25), and \
             random joint jets for `gains_from_jets` and `t_rate_from_jets`; x = x* + a \
             deterministic offset (up to 0.02 rad, 0.05 rad/s).",
            config.horizon()
        ),
        precision,
    ));
    r
}
