//! The self-check a generated crate carries (`tests/selfcheck.rs`): the points it records (the
//! numeric path's values at [`super::TRAJECTORY_POINTS`] times along the trajectory and
//! [`super::RANDOM_POINTS`] random off-trajectory points, at states whose σ_i are each away from
//! 0 on their own scale, [`state_off`]) and the text of the test that compares the crate's
//! functions with them (the tolerances of the parent module's doc).

use super::*;

/// One point of the self-check: its inputs (values of the crate's precision, held as f64) and
/// the numeric path's outputs there, named `{function}_{output}` as the [`Check`]s list them.
pub(crate) struct Recorded {
    pub at: String,
    pub inputs: Vec<(&'static str, Vec<f64>)>,
    pub outputs: Vec<(String, Vec<f64>)>,
}

impl Recorded {
    /// Refuses a point with a non-finite input or output.
    pub(crate) fn finite(self) -> Result<Self, CliError> {
        let all = self.inputs.iter().map(|(_, v)| v);
        if all
            .chain(self.outputs.iter().map(|(_, v)| v))
            .flatten()
            .any(|v| !v.is_finite())
        {
            return Err(CliError::Check(format!(
                "the numeric path gave a non-finite value at {}: no self-check can be recorded",
                self.at
            )));
        }
        Ok(self)
    }
}

/// One function the self-check calls: its arguments (input fields of a point) and the fields
/// of its output struct, each compared with the point's `{function}_{field}`.
pub(crate) struct Check {
    pub function: &'static str,
    pub args: Vec<&'static str>,
    pub outputs: Vec<&'static str>,
}

/// The gains' outputs, as the emitted `Gains` struct names them.
pub(crate) const GAINS_OUTPUTS: [&str; 7] = ["xs", "us", "a", "b", "t", "d", "lambda"];

/// The robot crate's three functions.
pub(super) fn robot_checks(inertials: Inertials) -> Vec<Check> {
    let args: Vec<&'static str> = match inertials {
        Inertials::Input => vec!["q", "inertia", "design"],
        Inertials::Baked => vec!["q", "design"],
    };
    vec![
        Check {
            function: "gains_from_jets",
            args: args.clone(),
            outputs: GAINS_OUTPUTS.to_vec(),
        },
        Check {
            function: "t_rate_from_jets",
            args: args.clone(),
            outputs: vec!["t_dot"],
        },
        Check {
            function: "control_from_jets",
            args: [args, vec!["x", "sliding"]].concat(),
            outputs: vec!["tau", "sigma"],
        },
    ]
}

/// A state x and (τ, σ) of the law there.
pub(crate) type StateOff = (Vec<f64>, Vec<f64>, Vec<f64>);

/// Candidate states [`state_off`] draws at each point.
pub(super) const STATE_DRAWS: usize = 32;

/// A state x = x* + offset (rounded to `precision`) at which every σ_i is well away from 0 on
/// its own scale: [`STATE_DRAWS`] offsets drawn from `rng` (up to 0.02 rad, 0.05 rad/s), the
/// scale of σ_i the largest |σ_i| among them, and the first draw with every |σ_i| ≥ [`FLOOR`] ·
/// its scale chosen; then `law(x)` = (τ, σ) there. σ_i scales with joint i's inertia, which
/// differs by orders of magnitude between a shoulder and a wrist, so each channel is judged
/// against itself, not against the largest. An error naming the point `at` and the channel if
/// some σ_i is 0 at every draw, or if no draw has them all away from 0.
pub(crate) fn state_off(
    at: &str,
    xs: &[f64],
    precision: Precision,
    rng: &mut Rng,
    law: impl Fn(&[f64]) -> (Vec<f64>, Vec<f64>),
) -> Result<StateOff, CliError> {
    let scale = (0.02, 0.05);
    let n = xs.len() / 2;
    let draws: Vec<Vec<f64>> = (0..STATE_DRAWS)
        .map(|_| {
            (0..2 * n)
                .map(|i| {
                    let s = if i < n { scale.0 } else { scale.1 };
                    round_to(precision, xs[i] + s * rng.next())
                })
                .collect()
        })
        .collect();
    let laws: Vec<(Vec<f64>, Vec<f64>)> = draws.iter().map(|x| law(x)).collect();
    let m = laws[0].1.len();
    let own: Vec<f64> = (0..m)
        .map(|i| {
            laws.iter()
                .fold(0.0f64, |a, (_, sigma)| a.max(sigma[i].abs()))
        })
        .collect();
    if let Some(i) = own.iter().position(|s| !(*s > 0.0 && s.is_finite())) {
        return Err(CliError::Check(format!(
            "σ_{} is {} at every state near x* at {at}: no self-check can be recorded",
            i + 1,
            if own[i] == 0.0 { "0" } else { "not finite" }
        )));
    }
    let away = |sigma: &[f64]| sigma.iter().zip(&own).all(|(s, o)| s.abs() >= FLOOR * o);
    match draws
        .into_iter()
        .zip(laws)
        .find(|(_, (_, sigma))| away(sigma))
    {
        Some((x, (tau, sigma))) => Ok((x, tau, sigma)),
        None => Err(CliError::Check(format!(
            "no state with every |σ_i| away from 0 at {at}: no self-check can be recorded"
        ))),
    }
}

/// The continuous law (33)–(41) on gains at one time as the map x → (τ, σ), τ = u* + Δu,
/// Δx = x − x*, the channels from `sliding` ([`channels`]).
pub(crate) fn continuous_law<'a>(
    (xs, us): (&'a [f64], &'a [f64]),
    (t, d, lambda): (
        &'a tvsmc_core::linalg::Mat<f64>,
        &'a tvsmc_core::linalg::Mat<f64>,
        &'a tvsmc_core::linalg::Mat<f64>,
    ),
    mu: &'a [usize],
    alpha: &'a [Vec<f64>],
    sliding: &[f64],
) -> impl Fn(&[f64]) -> (Vec<f64>, Vec<f64>) + 'a {
    let chans = channels(sliding);
    move |x: &[f64]| {
        let dx: Vec<f64> = x.iter().zip(xs).map(|(a, b)| a - b).collect();
        let (du, sigma) = continuous(t, d, lambda, mu, alpha, &chans, &dx);
        let tau: Vec<f64> = us.iter().zip(&du).map(|(u, d)| u + d).collect();
        (tau, sigma)
    }
}

/// Continuous-law channels from `sliding` = [s0_1 … s0_m, q_1 … q_m, k_1 … k_m] (μ = 2 each).
pub(crate) fn channels(sliding: &[f64]) -> Vec<Channel<f64>> {
    let m = sliding.len() / 3;
    (0..m)
        .map(|i| Channel {
            s: vec![sliding[i]],
            q: sliding[m + i],
            k: sliding[2 * m + i],
        })
        .collect()
}

/// Joint jets of length 3 from their layout `[q*, q̇*, q̈*]` per joint.
pub(super) fn jets_of(flat: &[f64]) -> Vec<Jet<f64, CHAIN_JET_LEN>> {
    flat.chunks(CHAIN_JET_LEN)
        .map(Jet::from_derivatives)
        .collect()
}

/// A design from its layout `[λ_1 … λ_n, α^1_0, α^1_1, …]` (μ = 2 each).
pub(crate) fn design_of(v: &[f64], n: usize) -> Design<f64> {
    Design {
        lambda: v[..n].to_vec(),
        alpha: v[n..].chunks(2).map(|a| a.to_vec()).collect(),
    }
}

/// `model` with the inertial parameters and armatures of the layout `inertia`
/// ([`layout::chain_inertia`]).
pub(super) fn with_inertia(model: &SerialChain<f64>, inertia: &[f64]) -> SerialChain<f64> {
    let n = model.dof();
    let mut m = model.clone();
    const K: usize = layout::CHAIN_LINK_PARAMETERS;
    for (i, j) in m.joints.iter_mut().enumerate() {
        let p: [f64; K] = inertia[K * i..K * (i + 1)]
            .try_into()
            .expect("ten per link");
        j.inertia = Inertia::from_parameters(&p);
        j.armature = inertia[K * n + i];
    }
    m
}

/// The numeric path at one point, its inputs first rounded to `precision`.
pub(super) fn record_at(
    at: String,
    chain: &ChainParams,
    design: &Design<f64>,
    q: &[Jet<f64, CHAIN_JET_LEN>],
    precision: Precision,
    inertials: Inertials,
    rng: &mut Rng,
) -> Result<Recorded, CliError> {
    let n = q.len();
    let q_in = rounded(precision, &layout::joint_jets(q));
    let q = jets_of(&q_in);
    let exact = chain.model::<f64>();
    let inertia = rounded(precision, &layout::chain_inertia(&exact));
    // Baked inertials are constants of the code (rounded there as every constant is); an
    // input is given the rounded values, and the numeric path uses exactly those.
    let model = match (precision, inertials) {
        (Precision::F32, Inertials::Input) => with_inertia(&exact, &inertia),
        _ => exact,
    };
    let design_in = rounded(precision, &layout::design(design));
    let design = design_of(&design_in, n);
    let g = mechanical_gains(&model, &q, &design);
    let sliding = rounded(precision, &default_sliding(n));
    let mu = vec![2; n];
    let law = continuous_law(
        (&g.xs, &g.us),
        (&g.t, &g.d, &g.lambda),
        &mu,
        &design.alpha,
        &sliding,
    );
    let (x, tau, sigma) = state_off(&at, &g.xs, precision, rng, law)?;
    let mut inputs = vec![("q", q_in)];
    if inertials == Inertials::Input {
        inputs.push(("inertia", inertia));
    }
    inputs.extend([("design", design_in), ("x", x), ("sliding", sliding)]);
    let gains = [
        g.xs.clone(),
        g.us.clone(),
        g.a.values(),
        g.b.values(),
        g.t.values(),
        g.d.values(),
        g.lambda.values(),
    ];
    let mut outputs: Vec<(String, Vec<f64>)> = GAINS_OUTPUTS
        .iter()
        .zip(gains)
        .map(|(o, v)| (format!("gains_from_jets_{o}"), v))
        .collect();
    outputs.push(("t_rate_from_jets_t_dot".into(), g.t_dot.values()));
    outputs.push(("control_from_jets_tau".into(), tau));
    outputs.push(("control_from_jets_sigma".into(), sigma));
    Recorded {
        at,
        inputs,
        outputs,
    }
    .finite()
}

/// The self-check's points (module doc).
pub(super) fn record(
    config: &RobotConfig,
    info: &GenerationInfo,
    precision: Precision,
) -> Result<Vec<Recorded>, CliError> {
    let n = info.n;
    let mut rng = Rng(0x7e5e_ed00 ^ n as u64);
    let design = config.design();
    let horizon = config.horizon();
    let mut points = Vec::with_capacity(TRAJECTORY_POINTS + RANDOM_POINTS);
    for k in 0..TRAJECTORY_POINTS {
        let t = horizon * k as f64 / (TRAJECTORY_POINTS - 1) as f64;
        let q = config
            .reference()
            .joints(Jet::<f64, CHAIN_JET_LEN>::variable(t));
        let at = format!("t = {t:?} s on the config's trajectory");
        points.push(record_at(
            at,
            &info.chain,
            &design,
            &q,
            precision,
            info.inertials,
            &mut rng,
        )?);
    }
    for k in 0..RANDOM_POINTS {
        let chain = match info.inertials {
            Inertials::Input => perturbed_chain(&info.chain, &mut rng),
            Inertials::Baked => info.chain.clone(),
        };
        let q = random_jets(n, &mut rng);
        let design = random_design(n, &mut rng);
        let at = format!("random off-trajectory state {k}");
        points.push(record_at(
            at,
            &chain,
            &design,
            &q,
            precision,
            info.inertials,
            &mut rng,
        )?);
    }
    Ok(points)
}

/// What a `tests/selfcheck.rs` holds.
pub(crate) struct SelfCheck<'a> {
    pub package: &'a str,
    pub precision: Precision,
    /// Where the points are, for the doc: "12 along … and 12 …".
    pub what: String,
    pub checks: Vec<Check>,
    pub points: &'a [Recorded],
    /// More test functions, appended as they are.
    pub extra_tests: &'a str,
}

/// The text of `tests/selfcheck.rs`.
pub(crate) fn selfcheck_rs(c: &SelfCheck) -> String {
    let krate = c.package.replace('-', "_");
    let ty = c.precision.type_name();
    let (tol, sigma_tol) = (tolerance(c.precision), tolerance_of(c.precision, "sigma"));
    let points = c.points;
    let first = &points[0];
    let doc = format!(
        "The self-check of `{}`: its functions against the values of tvsmc's numeric path \
         (tvsmc-core on f64), recorded by `tvsmc generate` at {} points: {} (REPORT.md, \
         \"Self-check\"). The inputs are {ty} values, the expected values the numeric path's \
         f64 results at exactly those inputs. Entry i of an output passes when |got − e_i| ≤ \
         tol · max(|e_i|, FLOOR · max_j |e_j|) (max over that output at that point), tol = \
         TOLERANCE (σ: SIGMA_TOLERANCE); a \
         failure names the function, the output, the index and the point; `cargo test -- \
         --nocapture` prints the worst error of each output. No dependency but the crate itself.",
        c.package,
        points.len(),
        c.what,
    );
    let functions: Vec<&str> = {
        let mut f: Vec<&str> = c.checks.iter().map(|k| k.function).collect();
        f.sort_unstable();
        f
    };
    let mut s = format!(
        "// {REPORT_MARK}\n{}\
         #![allow(clippy::approx_constant)] // recorded values, not approximations of π\n\
         #![allow(clippy::excessive_precision, clippy::unreadable_literal)]\n\
         #![allow(clippy::useless_conversion)] // f64::from(got) in the f64 crate too\n\
         \n\
         use {krate}::{{{}}};\n\
         \n\
         /// The relative tolerance of {ty} code (tvsmc generate's module doc says why).\n\
         const TOLERANCE: f64 = {tol:e};\n\
         /// The tolerance of σ, formed from x − x* (the rounding of x* comes back amplified).\n\
         const SIGMA_TOLERANCE: f64 = {sigma_tol:e};\n\
         /// The absolute floor, relative to the largest entry of the same output at the same \
         point.\n\
         const FLOOR: f64 = {FLOOR:e};\n\
         \n\
         /// One point: the inputs and what the numeric path gave there.\n\
         struct Point {{\n\
         \x20   at: &'static str,\n",
        doc_comment("//!", &doc),
        functions.join(", "),
    );
    for (name, v) in &first.inputs {
        let _ = writeln!(s, "    {name}: [{ty}; {}],", v.len());
    }
    for (name, v) in &first.outputs {
        let _ = writeln!(s, "    {name}: [f64; {}],", v.len());
    }
    let _ = writeln!(
        s,
        "}}\n\n/// The recorded points.\nstatic POINTS: [Point; {}] = [",
        points.len()
    );
    for p in points {
        let _ = writeln!(s, "    Point {{\n        at: {:?},", p.at);
        for (name, v) in &p.inputs {
            let _ = write!(
                s,
                "        {name}: [\n{}        ],\n",
                literals_in(c.precision, v, "            ")
            );
        }
        for (name, v) in &p.outputs {
            let _ = write!(
                s,
                "        {name}: [\n{}        ],\n",
                literals(v, "            ")
            );
        }
        s.push_str("    },\n");
    }
    s.push_str("];\n");
    let _ = write!(
        s,
        r#"
/// Compares `got` with `expected` entry by entry: a line in `failures` per entry off by more
/// than the output's tolerance (NaN included); `worst` keeps the largest |got − e_i| /
/// max(|e_i|, FLOOR · max_j |e_j|).
fn compare(
    function: &str,
    output: &str,
    at: &str,
    got: &[{ty}],
    expected: &[f64],
    worst: &mut f64,
    failures: &mut Vec<String>,
) {{
    assert_eq!(got.len(), expected.len(), "{{function}}: {{output}}");
    let tolerance = if output == "sigma" {{ SIGMA_TOLERANCE }} else {{ TOLERANCE }};
    let largest = expected.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    for (i, (&g, &e)) in got.iter().zip(expected).enumerate() {{
        let g = f64::from(g);
        let scale = e.abs().max(FLOOR * largest).max(f64::MIN_POSITIVE);
        let err = (g - e).abs() / scale;
        let err = if err.is_nan() {{ f64::INFINITY }} else {{ err }};
        *worst = worst.max(err);
        if err > tolerance {{
            failures.push(format!(
                "{{function}}: {{output}}[{{i}}] at {{at}}: got {{g:?}}, expected {{e:?}} \
                 (error {{err:.2e}} of the scale {{scale:.3e}}, tolerance {{tolerance:e}})"
            ));
        }}
    }}
}}

/// Prints the worst error of each output; fails with the first failures, if any.
fn conclude(function: &str, outputs: &[&str], worst: &[f64], failures: &[String]) {{
    let worst: Vec<String> = outputs
        .iter()
        .zip(worst)
        .map(|(o, w)| format!("{{o}} {{w:.2e}}"))
        .collect();
    println!(
        "{{function}}: worst error per output (tolerance {{TOLERANCE:e}}, σ {{SIGMA_TOLERANCE:e}}): \
         {{}}",
        worst.join(", ")
    );
    assert!(
        failures.is_empty(),
        "{{function}}: {{}} entries off the numeric path by more than their tolerance (relative, \
         floor {{FLOOR:e}} of the largest entry):\n{{}}",
        failures.len(),
        failures.iter().take(20).cloned().collect::<Vec<_>>().join("\n")
    );
}}

#[test]
fn at_least_twenty_points() {{
    assert!(POINTS.len() >= 20);
}}
"#
    );
    for check in &c.checks {
        let f = check.function;
        let args: Vec<String> = check.args.iter().map(|a| format!("&p.{a}")).collect();
        let outputs: Vec<String> = check.outputs.iter().map(|o| format!("{o:?}")).collect();
        let _ = write!(
            s,
            "\n#[test]\n\
             fn {f}_matches_the_numeric_path() {{\n\
             \x20   let outputs = [{}];\n\
             \x20   let mut worst = [0.0; {}];\n\
             \x20   let mut failures = Vec::new();\n\
             \x20   for p in &POINTS {{\n\
             \x20       let r = {f}({});\n",
            outputs.join(", "),
            check.outputs.len(),
            args.join(", "),
        );
        for (k, o) in check.outputs.iter().enumerate() {
            let _ = writeln!(
                s,
                "        compare({f:?}, {o:?}, p.at, &r.{o}, &p.{f}_{o}, &mut worst[{k}], &mut \
                 failures);"
            );
        }
        let _ = write!(
            s,
            "    }}\n    conclude({f:?}, &outputs, &worst, &failures);\n}}\n"
        );
    }
    s.push_str(c.extra_tests);
    s
}
