//! Fuzzing the parser: random mutations of valid URDFs (the shipped robots, the paper's arm, a
//! small tree with every joint type) and random bytes. `parse` must never panic (the runner
//! catches a panic and reports the input); what it accepts must be a well-formed chain: finite
//! numbers, unit axes, orthonormal rotations, non-negative masses, ordered limits.

mod common;

use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, TestCaseError, TestRunner};
use tvsmc_urdf::{parse, Options, Robot};

/// A tree with a fixed mount, a prismatic joint, a locked side branch with a mimic joint, and a
/// hand below the tip.
fn branchy() -> String {
    use common::*;
    robot(&[
        link("base"),
        body("a", "0.1 0 0", "0.1 0.2 0.3", 1.0, [0.1, 0.01, 0.0, 0.2, 0.0, 0.25]),
        body("b", "0 0.1 0", "0 0 0", 2.0, [0.2, 0.0, 0.0, 0.2, 0.0, 0.2]),
        body("finger", "0.02 0 0", "0 0 0", 0.1, [1e-4, 0.0, 0.0, 1e-4, 0.0, 1e-4]),
        body("twin", "0.02 0 0", "0 0 0", 0.1, [1e-4, 0.0, 0.0, 1e-4, 0.0, 1e-4]),
        link("tip"),
        body("hand", "0 0 0.05", "0 0 0", 0.5, [1e-3, 0.0, 0.0, 1e-3, 0.0, 1e-3]),
        joint("j1", "revolute", "base", "a", "0 0 0.3", "0 0 0",
              "<axis xyz=\"0 0 1\"/><limit lower=\"-2\" upper=\"2\" effort=\"50\" velocity=\"2\"/>"),
        joint("j2", "prismatic", "a", "b", "0.2 0 0", "0 1.5707963267948966 0",
              "<axis xyz=\"1 0 0\"/><limit lower=\"0\" upper=\"0.5\" effort=\"100\" velocity=\"1\"/><dynamics damping=\"1\" friction=\"0.5\"/>"),
        joint("j3", "continuous", "b", "tip", "0 0 0.1", "0 0 0", "<axis xyz=\"0 1 1\"/>"),
        joint("f1", "revolute", "a", "finger", "0 0.05 0", "0 0 0",
              "<axis xyz=\"0 0 1\"/><limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"),
        joint("f2", "revolute", "a", "twin", "0 -0.05 0", "0 0 0",
              "<axis xyz=\"0 0 1\"/><mimic joint=\"f1\" multiplier=\"-1\"/>"),
        joint("hand_joint", "fixed", "tip", "hand", "0 0 0.02", "0 0 0.7853981633974483", ""),
    ])
}

/// (text, tip) of every valid seed.
fn seeds() -> Vec<(String, &'static str)> {
    let file = |path: &str| {
        let path = format!("{}/{path}", env!("CARGO_MANIFEST_DIR"));
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
    };
    vec![
        (file("../robots/panda.urdf"), "panda_link8"),
        (file("../robots/ur5.urdf"), "tool0"),
        (file("../robots/paper-arm.urdf"), "end"),
        (branchy(), "tip"),
    ]
}

/// What a number is replaced with.
const SPECIAL: &[&str] = &[
    "nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e999", "-1e999", "1e308", "-1e308",
    "1e-320", "5e-324", "-0", "0", "-0.0", "", " ", "-1", "1", "2", "1e9", "-1e-9", "abc", "1 2",
    "1 2 3 4", "0x10", "1_0", "+.5", "5.", ".", "-", "e5", "1e", "\"", "&amp;", "<",
];

#[derive(Clone, Debug)]
enum Mutation {
    /// Byte at (position mod length) set to the byte.
    Flip(usize, u8),
    DeleteLine(usize),
    DuplicateLine(usize),
    SwapLines(usize, usize),
    /// The (k mod count)-th number-like word replaced with `SPECIAL[i]`.
    Number(usize, usize),
    /// Text inserted at (position mod length).
    Insert(usize, &'static str),
}

const INSERTS: &[&str] = &[
    "<",
    ">",
    "/>",
    "\"",
    "<link name=\"a\"/>",
    "<joint name=\"x\" type=\"fixed\"><parent link=\"base\"/><child link=\"a\"/></joint>",
    "<inertial/>",
    "<origin xyz=\"1 1 1\"/>",
    "<mimic joint=\"j1\"/>",
    "type=\"floating\" ",
    "<!-- -->",
    "\n",
];

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(p, b)| Mutation::Flip(p, b)),
        any::<usize>().prop_map(Mutation::DeleteLine),
        any::<usize>().prop_map(Mutation::DuplicateLine),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        (any::<usize>(), 0..SPECIAL.len()).prop_map(|(k, i)| Mutation::Number(k, i)),
        (any::<usize>(), prop::sample::select(INSERTS)).prop_map(|(p, t)| Mutation::Insert(p, t)),
        // Numbers are where the values are: weigh them up.
        (any::<usize>(), 0..SPECIAL.len()).prop_map(|(k, i)| Mutation::Number(k, i)),
    ]
}

/// Byte ranges of the words made of number characters that hold a digit.
fn number_words(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let is_num = |b: u8| b.is_ascii_digit() || b"+-.eE".contains(&b);
    let mut words = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        if is_num(bytes[i]) && (i == 0 || !bytes[i - 1].is_ascii_alphanumeric()) {
            let start = i;
            while i < bytes.len() && is_num(bytes[i]) {
                i += 1;
            }
            if bytes[start..i].iter().any(u8::is_ascii_digit) {
                words.push((start, i));
            }
        } else {
            i += 1;
        }
    }
    words
}

fn apply(text: &str, mutations: &[Mutation]) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for m in mutations {
        let len = bytes.len().max(1);
        let lines =
            || -> Vec<Vec<u8>> { bytes.split(|&b| b == b'\n').map(<[u8]>::to_vec).collect() };
        bytes = match *m {
            Mutation::Flip(p, b) => {
                let mut out = bytes.clone();
                if let Some(x) = out.get_mut(p % len) {
                    *x = b;
                }
                out
            }
            Mutation::DeleteLine(i) => {
                let mut l = lines();
                let n = l.len();
                l.remove(i % n);
                l.join(&b'\n')
            }
            Mutation::DuplicateLine(i) => {
                let mut l = lines();
                let i = i % l.len();
                l.insert(i, l[i].clone());
                l.join(&b'\n')
            }
            Mutation::SwapLines(a, b) => {
                let mut l = lines();
                let n = l.len();
                l.swap(a % n, b % n);
                l.join(&b'\n')
            }
            Mutation::Number(k, i) => {
                let s = String::from_utf8_lossy(&bytes).into_owned();
                let words = number_words(&s);
                if words.is_empty() {
                    s.into_bytes()
                } else {
                    let (start, end) = words[k % words.len()];
                    format!("{}{}{}", &s[..start], SPECIAL[i], &s[end..]).into_bytes()
                }
            }
            Mutation::Insert(p, t) => {
                let mut out = bytes.clone();
                let p = p % (out.len() + 1);
                out.splice(p..p, t.bytes());
                out
            }
        };
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

/// What an accepted robot must be.
fn well_formed(robot: &Robot) -> Result<(), TestCaseError> {
    let chain = &robot.chain;
    prop_assert!(chain.dof() >= 1);
    prop_assert_eq!(robot.joints.len(), chain.dof());
    let mut placements = vec![chain.tip];
    for (link, info) in chain.links.iter().zip(&robot.joints) {
        placements.push(link.placement);
        let numbers = link
            .axis
            .iter()
            .chain(&link.com)
            .chain(link.inertia.iter().flatten());
        prop_assert!(
            numbers
                .chain([&link.mass, &link.armature])
                .all(|v| v.is_finite()),
            "{:?}",
            link
        );
        let norm: f64 = link.axis.iter().map(|a| a * a).sum::<f64>().sqrt();
        prop_assert!((norm - 1.0).abs() < 1e-12, "axis {:?}", link.axis);
        prop_assert!(link.mass >= 0.0);
        prop_assert_eq!(&info.name, &link.joint);
        if let (Some(lower), Some(upper)) = (info.lower, info.upper) {
            prop_assert!(lower <= upper);
        }
    }
    for p in placements {
        prop_assert!(p
            .translation
            .iter()
            .chain(p.rotation.iter().flatten())
            .all(|v| v.is_finite()));
        for i in 0..3 {
            for j in 0..3 {
                let dot: f64 = (0..3).map(|k| p.rotation[i][k] * p.rotation[j][k]).sum();
                prop_assert!((dot - f64::from(i == j)).abs() < 1e-12, "{:?}", p.rotation);
            }
        }
    }
    Ok(())
}

fn runner(cases: u32) -> TestRunner {
    TestRunner::new(Config {
        cases,
        // A failure is saved in tests/fuzz.proptest-regressions (check it in) and replayed first.
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource(
            "proptest-regressions",
        ))),
        source_file: Some(file!()),
        ..Config::default()
    })
}

#[test]
fn mutated_urdfs_never_panic_and_what_is_accepted_is_well_formed() {
    let seeds = seeds();
    let strategy = (0..seeds.len(), prop::collection::vec(mutation(), 1..4));
    runner(3000)
        .run(&strategy, |(seed, mutations)| {
            let (text, tip) = &seeds[seed];
            let text = apply(text, &mutations);
            if let Ok(robot) = parse(&text, tip, &Options::default()) {
                well_formed(&robot)?;
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn random_text_never_panics() {
    let strategy = (prop::collection::vec(any::<u8>(), 0..300), "[a-z_]{0,8}");
    runner(1000)
        .run(&strategy, |(bytes, tip)| {
            let text = String::from_utf8_lossy(&bytes);
            let _ = parse(&text, &tip, &Options::default());
            let wrapped = format!("<robot name=\"r\">{text}</robot>");
            if let Ok(robot) = parse(&wrapped, &tip, &Options::default()) {
                well_formed(&robot)?;
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn the_mutations_do_mutate() {
    let (text, _) = &seeds()[3];
    let words = number_words(text);
    assert!(words.len() > 50, "{}", words.len());
    let replaced = apply(text, &[Mutation::Number(0, 0)]);
    assert_ne!(&replaced, text);
    assert!(replaced.contains("nan"));
    // Every seed is valid as it stands.
    for (text, tip) in seeds() {
        well_formed(&parse(&text, tip, &Options::default()).unwrap()).unwrap();
    }
}
