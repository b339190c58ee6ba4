//! The shipped robots (`robots/`) against Pinocchio's reduced model of the same URDF
//! (`core/tests/data/pinocchio/`, written by `tools/pinocchio_fixtures.py`): every joint
//! placement, axis, body inertia and the tip frame, to 1e-12.

mod common;

use common::{assert_close, flat};
use serde_json::Value;
use tvsmc_core::chain::{JointKind, Placement};
use tvsmc_urdf::{parse_file, Options};

const TOLERANCE: f64 = 1e-12;

fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(items) => items.iter().flat_map(numbers).collect(),
        other => vec![other
            .as_f64()
            .unwrap_or_else(|| panic!("not a number: {other}"))],
    }
}

fn check_placement(actual: &Placement, expected: &Value, what: &str) {
    assert_close(
        &flat(&actual.rotation),
        &numbers(&expected["rotation"]),
        TOLERANCE,
        &format!("{what} rotation"),
    );
    assert_close(
        &actual.translation,
        &numbers(&expected["translation"]),
        TOLERANCE,
        &format!("{what} translation"),
    );
}

fn compare(robot: &str) {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let fixture_path = format!("{root}/core/tests/data/pinocchio/{robot}.json");
    let text =
        std::fs::read_to_string(&fixture_path).unwrap_or_else(|e| panic!("{fixture_path}: {e}"));
    let fixture: Value = serde_json::from_str(&text).unwrap();
    let tip = fixture["tip"].as_str().unwrap();
    let options = Options {
        gravity: numbers(&fixture["gravity"]).try_into().unwrap(),
        armature: Some(numbers(&fixture["armature"])),
        ..Options::default()
    };
    let parsed = parse_file(format!("{root}/robots/{robot}.urdf"), tip, &options).unwrap();
    assert_eq!(parsed.name, fixture["robot"].as_str().unwrap());
    assert_eq!(parsed.chain.gravity, options.gravity);
    let links = fixture["links"].as_array().unwrap();
    assert_eq!(parsed.chain.dof(), links.len(), "{robot}: movable joints");
    for (link, expected) in parsed.chain.links.iter().zip(links) {
        let what = format!("{robot} {}", link.joint);
        assert_eq!(link.joint, expected["joint"].as_str().unwrap());
        let kind = match expected["kind"].as_str().unwrap() {
            "revolute" => JointKind::Revolute,
            "prismatic" => JointKind::Prismatic,
            other => panic!("{what}: kind {other}"),
        };
        assert_eq!(link.kind, kind, "{what}");
        check_placement(&link.placement, &expected["placement"], &what);
        assert_close(
            &link.axis,
            &numbers(&expected["axis"]),
            TOLERANCE,
            &format!("{what} axis"),
        );
        assert_close(
            &[link.mass],
            &numbers(&expected["mass"]),
            TOLERANCE,
            &format!("{what} mass"),
        );
        assert_close(
            &link.com,
            &numbers(&expected["com"]),
            TOLERANCE,
            &format!("{what} com"),
        );
        assert_close(
            &flat(&link.inertia),
            &numbers(&expected["inertia"]),
            TOLERANCE,
            &format!("{what} inertia"),
        );
    }
    check_placement(
        &parsed.chain.tip,
        &fixture["tip_placement"],
        &format!("{robot} tip"),
    );
    let armature: Vec<f64> = parsed.chain.links.iter().map(|l| l.armature).collect();
    assert_eq!(armature, options.armature.unwrap());
}

#[test]
fn panda_matches_pinocchio() {
    compare("panda");
}

#[test]
fn ur5_matches_pinocchio() {
    compare("ur5");
}

#[test]
fn panda_limits_and_damping_are_the_urdf_values() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/panda.urdf");
    let robot = parse_file(path, "panda_link8", &Options::default()).unwrap();
    assert_eq!(
        (robot.root.as_str(), robot.tip.as_str()),
        ("panda_link0", "panda_link8")
    );
    let j4 = &robot.joints[3];
    assert_eq!(j4.name, "panda_joint4");
    assert_eq!((j4.lower, j4.upper), (Some(-3.0718), Some(-0.0698)));
    assert_eq!((j4.effort, j4.velocity), (Some(87.0), Some(2.175)));
    assert_eq!((j4.damping, j4.friction), (0.003, 0.0));
    assert_eq!(robot.joints[6].effort, Some(12.0));
    // The hand (0.73 kg) and both fingers (0.015 kg each) count in body 7.
    assert!((robot.chain.links[6].mass - (0.735522 + 0.73 + 0.03)).abs() < 1e-15);
}
