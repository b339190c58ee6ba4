//! Fuzzing every way in: random bytes and random mutations of the valid configs (the default
//! text and the shipped scenarios) at `Config::parse_and_validate`, mutations of the shipped
//! robot configs at `RunConfig::parse`; random finite states and
//! gains at the laws; random times at both gain sources (generated and numeric). Nothing may
//! panic (the runner catches a panic and reports the input); a law gives finite outputs for
//! bounded inputs, and a gain source finite gains or an error.
//!
//! The normal suite runs a few thousand cases ([`SMALL`]); the benchmark-size run (≥ 100 000
//! cases, [`LARGE`]) is ignored: `cargo test --release -- --ignored fuzz`.

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{
    Config as RunnerConfig, FileFailurePersistence, TestCaseError, TestRunner,
};
use std::sync::atomic::{AtomicU32, Ordering};
use std::time::Instant;
use tvsmc::generated::GeneratedSource;
use tvsmc_runtime::config::{default_config_text, Config, RunConfig};
use tvsmc_runtime::gains::{GainSource, Gains};
use tvsmc_runtime::numeric_source::NumericSource;
use tvsmc_runtime::scenarios::SCENARIOS;

/// Cases per property: (mutations, bytes, laws, gains, robot-config mutations).
struct Budget {
    mutations: u32,
    bytes: u32,
    laws: u32,
    gains: u32,
    robot: u32,
}

const SMALL: Budget = Budget {
    mutations: 4000,
    bytes: 1000,
    laws: 2000,
    gains: 1000,
    robot: 1000,
};

const LARGE: Budget = Budget {
    mutations: 60_000,
    bytes: 10_000,
    laws: 25_000,
    gains: 10_000,
    robot: 5_000,
};

/// The valid configs every mutation starts from.
fn seeds() -> Vec<&'static str> {
    let mut s = vec![default_config_text()];
    s.extend(SCENARIOS.iter().map(|(_, t)| *t));
    s
}

/// Runs `cases` cases of `test`; panics with the (shrunk) failing input. A failure's seed is
/// saved in `tests/fuzz.proptest-regressions` (check it in), and every case saved there runs
/// first on the next run, so a failure found once is reproduced.
fn check<S: Strategy>(
    name: &str,
    cases: u32,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) -> u32 {
    let mut runner = TestRunner::new(RunnerConfig {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource(
            "proptest-regressions",
        ))),
        source_file: Some(file!()),
        max_shrink_iters: 2000,
        ..RunnerConfig::default()
    });
    let start = Instant::now();
    if let Err(e) = runner.run(&strategy, test) {
        panic!("{name}: {e}");
    }
    eprintln!("{name}: {cases} cases in {:.2?}", start.elapsed());
    cases
}

// ---------------------------------------------------------------------------------------------
// Parser

/// Values a number is replaced with: edge cases, then anything.
const SPECIAL: &[&str] = &[
    "0",
    "0.0",
    "-0.0",
    "-1",
    "-1.5",
    "1e308",
    "-1e308",
    "1e-308",
    "5e-324",
    "1e400",
    "nan",
    "+nan",
    "-nan",
    "inf",
    "-inf",
    "+inf",
    "2",
    "2.0",
    "0.5",
    "1",
    "1e-9",
    "1e9",
    "3",
    "99999999999999999999",
    "1_000",
    "0x10",
    "0o7",
    "true",
    "\"x\"",
    "[]",
    "[1.0]",
    "[1.0, 2.0, 3.0]",
    "{}",
    "",
];

/// Characters a flipped character becomes.
const CHARS: &[char] = &[
    '[', ']', '=', '"', '\'', '.', ',', '#', '\n', '\t', ' ', '\\', '{', '}', '-', '+', 'e', '0',
    '1', '9', 'a', 'z', '_', 'θ', 'é', '\u{0}', '\u{feff}', '\u{7f}',
];

/// Snippets inserted somewhere.
const SNIPPETS: &[&str] = &[
    "[sliding]\n",
    "[[disturbance]]\nkind = \"step\"\namplitude = [1.0, 0.0]\n",
    "[[disturbance]]\nkind = \"pulse\"\namplitude = [1e308, -1e308]\nstart = 0.0\nend = 1e-300\n",
    "etta = 1\n",
    "law = \"continuous\"\n",
    "law = \"none\"\n",
    "rigid_body = true\n",
    "initial_state = [0.0, 1.5, 0.0, 0.0]\n",
    "torque_limit = [1e-300, 1e300]\n",
    " = ",
    "[simulation]\nduration = 0.1\n",
    "\"\"\"",
    "[a.b.c]\n",
];

/// One mutation: (kind, two positions, a random word).
type Op = (u8, usize, usize, u64);

/// Byte spans of the number-like tokens of `text` outside comments (digits with signs, dots,
/// exponents, underscores; and `inf`, `nan`).
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    let num_char =
        |c: u8| c.is_ascii_digit() || matches!(c, b'.' | b'e' | b'E' | b'_' | b'+' | b'-');
    while i < b.len() {
        // Skip comments (to the end of the line): their numbers change nothing.
        if b[i] == b'#' {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
            continue;
        }
        let starts_word = i == 0 || !b[i - 1].is_ascii_alphanumeric();
        if b[i].is_ascii_digit()
            || (starts_word && (b[i..].starts_with(b"inf") || b[i..].starts_with(b"nan")))
        {
            let mut s = i;
            while s > 0 && matches!(b[s - 1], b'-' | b'+') {
                s -= 1;
            }
            let mut e = i;
            if b[i].is_ascii_digit() {
                while e < b.len() && num_char(b[e]) {
                    e += 1;
                }
            } else {
                e += 3;
            }
            spans.push((s, e));
            i = e.max(i + 1);
        } else {
            i += 1;
        }
    }
    spans
}

/// The largest char boundary ≤ i.
fn floor_boundary(s: &str, i: usize) -> usize {
    let mut i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// A random finite or non-finite number as TOML text.
fn random_number(r: u64) -> String {
    match r % 4 {
        0 => SPECIAL[(r >> 8) as usize % SPECIAL.len()].to_string(),
        1 => format!("{}", (r >> 8) as i64 - (1 << 54)),
        2 => {
            let x = f64::from_bits(r.rotate_left(17));
            if x.is_finite() {
                format!("{x:e}")
            } else {
                "inf".into()
            }
        }
        _ => format!("{:?}", ((r >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 4.0),
    }
}

fn mutate(seed: &str, ops: &[Op]) -> String {
    let mut text = seed.to_string();
    for &(kind, a, b, r) in ops {
        let len = text.len().max(1);
        // Weights (of 16): flip 2, delete/duplicate/swap a line 1 each, number 9, insert 2.
        match kind % 16 {
            // Flip a character.
            0 | 1 => {
                let i = floor_boundary(&text, a % len);
                let c = CHARS[b % CHARS.len()];
                let end = text[i..].chars().next().map_or(i, |ch| i + ch.len_utf8());
                text.replace_range(i..end, c.encode_utf8(&mut [0; 4]));
            }
            // Delete, duplicate or swap lines.
            2..=4 => {
                let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
                if lines.is_empty() {
                    continue;
                }
                let (i, j) = (a % lines.len(), b % lines.len());
                match kind % 16 {
                    2 => {
                        lines.remove(i);
                    }
                    3 => {
                        let l = lines[i].clone();
                        lines.insert(i, l);
                    }
                    _ => lines.swap(i, j),
                }
                text = lines.join("\n");
                text.push('\n');
            }
            // Replace a number (the most frequent: it reaches the range checks).
            5..=13 => {
                let spans = numbers(&text);
                if spans.is_empty() {
                    continue;
                }
                let (s, e) = spans[a % spans.len()];
                text.replace_range(s..e, &random_number(r));
            }
            // Insert a snippet.
            _ => {
                let i = floor_boundary(&text, a % len);
                text.insert_str(i, SNIPPETS[b % SNIPPETS.len()]);
            }
        }
    }
    text
}

/// The paper's gains at t = 1 s.
fn paper_gains() -> &'static Gains {
    static G: std::sync::OnceLock<Gains> = std::sync::OnceLock::new();
    G.get_or_init(|| {
        let c = Config::default();
        let s = GeneratedSource::new(&c.model_params(), &c.circle(), &c.design()).unwrap();
        s.gains(1.0).unwrap()
    })
}

/// Parsing and validating must not panic; an accepted config round-trips through TOML and
/// validates again, and its law builds (or reports an error) and runs without panicking; an
/// error has a message.
fn parse_property(text: &str) -> Result<(), TestCaseError> {
    match Config::parse_and_validate(text) {
        Ok(c) => {
            let back = Config::from_toml_str(&c.to_toml_string())
                .map_err(|e| TestCaseError::fail(format!("round trip: {e}")))?;
            prop_assert_eq!(&back, &c);
            prop_assert!(back.validate().is_ok());
            if let Ok(mut l) = c.law() {
                let mut out = l.output();
                l.control(1.0, paper_gains(), &[0.01, -0.02, 0.1, -0.1], &mut out);
            }
        }
        Err(e) => {
            let msg = e.to_string();
            prop_assert!(!msg.is_empty());
            prop_assert!(!msg.contains("panicked"));
        }
    }
    Ok(())
}

fn mutation_strategy() -> impl Strategy<Value = (usize, Vec<Op>)> {
    (
        any::<usize>(),
        prop::collection::vec(
            (any::<u8>(), any::<usize>(), any::<usize>(), any::<u64>()),
            1..8,
        ),
    )
}

/// Half the cases: any mutation; half: numbers only (these reach the range checks).
fn fuzz_mutations(cases: u32) -> u32 {
    let seeds = seeds();
    let any_op = check("mutations", cases / 2, mutation_strategy(), |(k, ops)| {
        parse_property(&mutate(seeds[k % seeds.len()], &ops))
    });
    let numbers_only = (
        any::<usize>(),
        prop::collection::vec(
            (Just(5u8), any::<usize>(), any::<usize>(), any::<u64>()),
            1..4,
        ),
    );
    any_op
        + check(
            "number mutations",
            cases - cases / 2,
            numbers_only,
            |(k, ops)| parse_property(&mutate(seeds[k % seeds.len()], &ops)),
        )
}

/// Mutations of the shipped robot configs (their URDFs read from `robots/`): resolving must not
/// panic; an accepted config builds its law (or reports an error); an error has a message.
fn fuzz_robot_mutations(cases: u32) -> u32 {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs");
    let seeds: Vec<String> = ["panda-joint-sine.toml", "ur5-joint-sine.toml"]
        .iter()
        .map(|f| std::fs::read_to_string(dir.join(f)).unwrap())
        .collect();
    check(
        "robot config mutations",
        cases,
        mutation_strategy(),
        |(k, ops)| {
            match RunConfig::parse(&mutate(&seeds[k % seeds.len()], &ops), &dir) {
                Ok(RunConfig::Robot(c)) => {
                    let _ = c.law();
                }
                Ok(RunConfig::Arm(_)) => {}
                Err(e) => prop_assert!(!e.to_string().is_empty()),
            }
            Ok(())
        },
    )
}

fn fuzz_bytes(cases: u32) -> u32 {
    let seeds = seeds();
    let strategy = (
        prop::collection::vec(any::<u8>(), 0..600),
        any::<usize>(),
        any::<usize>(),
        any::<bool>(),
    );
    check("bytes", cases, strategy, |(bytes, k, at, splice)| {
        let noise = String::from_utf8_lossy(&bytes);
        if splice {
            // Random bytes inside a valid config.
            let seed = seeds[k % seeds.len()];
            let i = floor_boundary(seed, at % seed.len().max(1));
            parse_property(&format!("{}{noise}{}", &seed[..i], &seed[i..]))
        } else {
            parse_property(&noise)
        }
    })
}

// ---------------------------------------------------------------------------------------------
// Laws

/// Any finite f64: edge cases, wide magnitudes, and anything by bits.
fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(-0.0),
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
        -1e3..1e3f64,
        prop::num::f64::NORMAL | prop::num::f64::SUBNORMAL | prop::num::f64::ZERO,
    ]
}

/// The arm's state and input dimensions.
const N: usize = 4;
const M: usize = 2;

/// Gains of the arm's sizes from `v` (x*, u*, A, B, T, D, Λ row-major; 1.0 past its end).
fn gains_from(v: &[f64]) -> Gains {
    let mut it = v.iter().copied();
    let mut next = |k: usize| -> Vec<f64> { (0..k).map(|_| it.next().unwrap_or(1.0)).collect() };
    let (xs, us, a, b) = (next(N), next(M), next(N * N), next(N * M));
    let (t, d, lambda) = (next(N * N), next(M * N), next(M * M));
    Gains::from_row_major(N, M, &xs, &us, &a, &b, &t, &d, &lambda)
}

const GAIN_VALUES: usize = N + M + N * N + N * M + N * N + M * N + M * M;

/// The seeds, with each of the three laws.
fn law_configs() -> Vec<Config> {
    let mut out = Vec::new();
    for text in seeds() {
        for law in ["none", "continuous", "discrete"] {
            let mut c = Config::parse_and_validate(text).unwrap();
            c.sliding.law = match law {
                "none" => tvsmc_runtime::config::LawKind::None,
                "continuous" => tvsmc_runtime::config::LawKind::Continuous,
                _ => tvsmc_runtime::config::LawKind::Discrete,
            };
            c.sliding.boundary_layer = [0.0, 0.05];
            out.push(c);
        }
    }
    out
}

fn fuzz_laws(cases: u32) -> u32 {
    let configs = law_configs();
    // Half the cases: anything finite (no panic); half: bounded values and a well-conditioned Λ
    // (finite outputs required).
    let wild_case = (
        any::<usize>(),
        prop::collection::vec(wild(), GAIN_VALUES),
        prop::collection::vec(wild(), N),
        prop::collection::vec(wild(), 1..4),
    );
    let tame_case = (
        any::<usize>(),
        prop::collection::vec(-1e3..1e3f64, GAIN_VALUES),
        prop::collection::vec(-10.0..10.0f64, N),
        prop::collection::vec(-1e4..1e4f64, 1..4),
    );
    let n = check(
        "laws, any finite input",
        cases / 2,
        wild_case,
        |(k, g, dx, ts)| {
            let c = &configs[k % configs.len()];
            let mut l = c.law().map_err(|e| TestCaseError::fail(e.to_string()))?;
            let mut out = l.output();
            let g = gains_from(&g);
            for t in ts {
                l.control(t, &g, &dx, &mut out);
            }
            Ok(())
        },
    );
    n + check(
        "laws, bounded input",
        cases - cases / 2,
        tame_case,
        |(k, g, dx, ts)| {
            let c = &configs[k % configs.len()];
            let mut l = c.law().map_err(|e| TestCaseError::fail(e.to_string()))?;
            let mut o = l.output();
            // Λ = diag(λ) + a small off-diagonal part: |det Λ| ≥ 0.25.
            let mut g = g;
            let lam = &mut g[GAIN_VALUES - M * M..];
            (lam[0], lam[1], lam[2], lam[3]) = (
                1.0 + lam[0].abs() * 1e-3,
                lam[1] * 1e-4,
                lam[2] * 1e-4,
                -(0.5 + lam[3].abs() * 1e-3),
            );
            let g = gains_from(&g);
            for t in ts {
                l.control(t, &g, &dx, &mut o);
                let all = o.du.iter().chain(&o.v).chain(&o.sigma);
                prop_assert!(
                    all.clone().all(|x| x.is_finite()),
                    "{} at t = {t}: {o:?}",
                    l.name()
                );
            }
            Ok(())
        },
    )
}

// ---------------------------------------------------------------------------------------------
// Gain sources (and the laws on their gains)

fn fuzz_gains(cases: u32) -> u32 {
    let configs: Vec<Config> = seeds()
        .iter()
        .map(|t| Config::parse_and_validate(t).unwrap())
        .collect();
    let mut sources: Vec<(Box<dyn GainSource>, Config)> = Vec::new();
    for c in &configs {
        let (m, circle, d) = (c.model_params(), c.circle(), c.design());
        sources.push((
            Box::new(NumericSource::new(&m, &circle, &d).unwrap()),
            c.clone(),
        ));
        sources.push((
            Box::new(GeneratedSource::new(&m, &circle, &d).unwrap()),
            c.clone(),
        ));
    }
    let time = prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(1e300),
        -1e6..1e6f64,
        -100.0..100.0f64,
        any::<f64>(),
    ];
    let strategy = (any::<usize>(), time, prop::collection::vec(-1.0..1.0f64, N));
    let (ok, err) = (AtomicU32::new(0), AtomicU32::new(0));
    let n = check("gain sources", cases, strategy, |(k, t, dx)| {
        let (source, config) = &sources[k % sources.len()];
        let r = source.gains(t);
        if r.is_ok() { &ok } else { &err }.fetch_add(1, Ordering::Relaxed);
        match r {
            Ok(g) => {
                prop_assert!(t.is_finite(), "gains at non-finite t = {t}");
                prop_assert!(
                    g.values().all(|x| x.is_finite()),
                    "{} at t = {t}",
                    source.name()
                );
                // Moderate times: the law on these gains is finite for a bounded Δx.
                if t.abs() <= 1e6 {
                    let mut l = config.law().unwrap();
                    let mut o = l.output();
                    l.control(t, &g, &dx, &mut o);
                    prop_assert!(
                        o.du.iter().chain(&o.sigma).all(|x| x.is_finite()),
                        "{} at t = {t}: {o:?}",
                        l.name()
                    );
                }
            }
            Err(e) => {
                prop_assert!(
                    !t.is_finite() || t.abs() > 1e6,
                    "{} at t = {t}: {e}",
                    source.name()
                );
            }
        }
        Ok(())
    });
    let (ok, err) = (ok.into_inner(), err.into_inner());
    eprintln!("gain sources: {ok} evaluations gave gains, {err} an error");
    assert!(ok >= n / 3 && err >= n / 10, "{ok} / {err}");
    n
}

fn run_all(b: &Budget) -> u32 {
    let start = Instant::now();
    let n = fuzz_mutations(b.mutations)
        + fuzz_bytes(b.bytes)
        + fuzz_laws(b.laws)
        + fuzz_gains(b.gains)
        + fuzz_robot_mutations(b.robot);
    eprintln!("fuzz total: {n} cases in {:.2?}", start.elapsed());
    n
}

#[test]
fn fuzz_parser_mutations() {
    fuzz_mutations(SMALL.mutations);
}

#[test]
fn fuzz_parser_bytes() {
    fuzz_bytes(SMALL.bytes);
}

#[test]
fn fuzz_robot_config_mutations() {
    fuzz_robot_mutations(SMALL.robot);
}

#[test]
fn fuzz_laws_random_states_and_gains() {
    fuzz_laws(SMALL.laws);
}

#[test]
fn fuzz_gain_sources_random_times() {
    fuzz_gains(SMALL.gains);
}

#[test]
fn mutations_reach_the_range_checks() {
    // The mutator does not only produce syntax errors: number mutations parse and are then
    // refused by a range check of many different fields (or accepted).
    let seeds = seeds();
    let mut runner = TestRunner::deterministic();
    let mut fields = std::collections::BTreeSet::new();
    let (mut invalid, mut ok) = (0, 0);
    for _ in 0..500 {
        let (k, mut ops) = mutation_strategy().new_tree(&mut runner).unwrap().current();
        ops.iter_mut().for_each(|op| op.0 = 5);
        match Config::parse_and_validate(&mutate(seeds[k % seeds.len()], &ops)) {
            Ok(_) => ok += 1,
            Err(tvsmc_runtime::config::ConfigError::Invalid { field, .. }) => {
                invalid += 1;
                fields.insert(field);
            }
            Err(_) => {}
        }
    }
    eprintln!(
        "of 500 number-mutated configs: {invalid} refused by a range check ({} distinct fields), \
         {ok} accepted",
        fields.len()
    );
    assert!(
        invalid >= 150 && ok >= 20 && fields.len() >= 20,
        "{invalid}, {ok}, {fields:?}"
    );
}

/// The benchmark-size run: `cargo test --release -- --ignored fuzz`.
#[test]
#[ignore]
fn fuzz_benchmark_100k() {
    assert!(run_all(&LARGE) >= 100_000);
}
