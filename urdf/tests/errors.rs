//! Every refusal: its variant, and a message that names the element, its line and the reason.

mod common;

use common::*;
use tvsmc_urdf::{parse, Options, UrdfError};

fn refuse(text: &str, tip: &str) -> UrdfError {
    refuse_with(text, tip, &Options::default())
}

fn refuse_with(text: &str, tip: &str, options: &Options) -> UrdfError {
    match parse(text, tip, options) {
        Ok(robot) => panic!("accepted: {robot:?}\n{text}"),
        Err(e) => e,
    }
}

/// The message contains every one of `parts`.
fn says(e: &UrdfError, parts: &[&str]) {
    let message = e.to_string();
    for part in parts {
        assert!(message.contains(part), "{message:?} lacks {part:?}");
    }
}

#[test]
fn malformed_xml_gives_the_position() {
    let e = refuse("<robot name=\"x\">\n<link name=\"a\">\n</robot>", "a");
    assert!(matches!(e, UrdfError::Xml(_)), "{e:?}");
    says(&e, &["malformed XML", "3:"]);
    assert!(matches!(refuse("", "a"), UrdfError::Xml(_)));
    assert!(matches!(refuse("not xml at all", "a"), UrdfError::Xml(_)));
}

#[test]
fn the_document_must_be_a_robot() {
    let e = refuse("<?xml version=\"1.0\"?>\n<model name=\"x\"/>", "a");
    assert!(matches!(e, UrdfError::NotRobot { line: 2, .. }), "{e:?}");
    says(&e, &["line 2", "<model>", "expected <robot>"]);
    says(
        &refuse("<robot><link name=\"a\"/></robot>", "a"),
        &["<robot> (line 1): <robot name>: missing"],
    );
}

#[test]
fn an_unknown_tip_lists_the_links() {
    let e = refuse(&two_links(), "hand");
    assert!(matches!(e, UrdfError::TipNotFound { .. }), "{e:?}");
    says(&e, &["tip link \"hand\" is not defined", "base, a, b, tip"]);
}

#[test]
fn the_links_must_form_one_tree() {
    // Line 2 + index: a(2) b(3) c(4) j1(5) j2(6).
    let two_parents = robot(&[
        link("a"),
        link("b"),
        link("c"),
        hinge("j1", "a", "c"),
        hinge("j2", "b", "c"),
    ]);
    let e = refuse(&two_parents, "c");
    assert!(matches!(e, UrdfError::TwoParents { .. }), "{e:?}");
    says(&e, &["link \"c\" (line 4)", "\"j1\" and \"j2\""]);

    let cycle = robot(&[
        link("a"),
        link("b"),
        hinge("j1", "a", "b"),
        hinge("j2", "b", "a"),
    ]);
    let e = refuse(&cycle, "b");
    assert!(matches!(e, UrdfError::Cycle { .. }), "{e:?}");
    says(&e, &["lies on a cycle"]);
    // A cycle beside a proper root, and a joint that is its own parent.
    let beside = robot(&[
        link("r"),
        link("a"),
        link("b"),
        hinge("j1", "a", "b"),
        hinge("j2", "b", "a"),
    ]);
    assert!(matches!(refuse(&beside, "r"), UrdfError::Cycle { .. }));
    let selfish = robot(&[
        link("r"),
        link("a"),
        hinge("j1", "r", "a"),
        hinge("j2", "a", "a"),
    ]);
    assert!(matches!(
        refuse(&selfish, "a"),
        UrdfError::TwoParents { .. }
    ));
    let alone = robot(&[link("a"), hinge("j", "a", "a")]);
    says(
        &refuse(&alone, "a"),
        &["link \"a\" (line 2): lies on a cycle"],
    );

    let e = refuse(
        &robot(&[link("a"), link("b"), link("c"), hinge("j", "a", "b")]),
        "b",
    );
    assert!(matches!(e, UrdfError::SeveralRoots { .. }), "{e:?}");
    says(&e, &["several root links", "a, c"]);
}

#[test]
fn a_joint_must_name_defined_links() {
    let text = robot(&[link("a"), hinge("j", "a", "nowhere")]);
    let e = refuse(&text, "a");
    assert!(
        matches!(e, UrdfError::MissingLink { role: "child", .. }),
        "{e:?}"
    );
    says(
        &e,
        &[
            "joint \"j\" (line 3)",
            "child link \"nowhere\" is not defined",
        ],
    );
    let e = refuse(&robot(&[link("a"), hinge("j", "ghost", "a")]), "a");
    says(&e, &["parent link \"ghost\""]);
}

#[test]
fn names_are_unique() {
    let e = refuse(&robot(&[link("a"), link("b"), link("a")]), "a");
    assert!(matches!(e, UrdfError::Duplicate { .. }), "{e:?}");
    says(&e, &["link \"a\" (line 4)", "already used at line 2"]);
    let text = robot(&[
        link("a"),
        link("b"),
        link("c"),
        hinge("j", "a", "b"),
        hinge("j", "b", "c"),
    ]);
    says(
        &refuse(&text, "c"),
        &["joint \"j\" (line 6)", "already used at line 5"],
    );
}

#[test]
fn floating_planar_and_mimic_joints_on_the_chain_are_refused() {
    for kind in ["floating", "planar"] {
        let text = robot(&[
            link("a"),
            link("b"),
            joint("free", kind, "a", "b", "0 0 0", "0 0 0", ""),
        ]);
        let e = refuse(&text, "b");
        assert!(matches!(e, UrdfError::Unsupported { .. }), "{e:?}");
        says(&e, &["joint \"free\" (line 4)", kind, "on the chain"]);
        // Off the chain too: locked, it would weld a free body to the arm.
        let off = robot(&[
            link("a"),
            link("b"),
            link("c"),
            hinge("j", "a", "b"),
            joint("free", kind, "b", "c", "0 0 0", "0 0 0", ""),
        ]);
        says(
            &refuse(&off, "b"),
            &["joint \"free\"", kind, "not even off the chain"],
        );
    }
    let mimic = robot(&[
        link("a"),
        link("b"),
        link("c"),
        hinge("j1", "a", "b"),
        joint(
            "j2",
            "revolute",
            "b",
            "c",
            "0 0 0",
            "0 0 0",
            "<mimic joint=\"j1\"/>",
        ),
    ]);
    let e = refuse(&mimic, "c");
    says(
        &e,
        &[
            "joint \"j2\" (line 6)",
            "mimic joints are not supported on the chain",
            // The tip that ends the chain before it (j1 is movable).
            "the chain to link \"b\", before the first mimic joint, has none (tip \"b\")",
        ],
    );
    // Off the chain a mimic joint is locked like any other.
    assert!(parse(&mimic, "b", &Options::default()).is_ok());
}

#[test]
fn inertials_must_be_physical() {
    let with = |mass: f64, i: [f64; 6]| {
        robot(&[
            link("base"),
            body("arm", "0 0 0", "0 0 0", mass, i),
            hinge("j", "base", "arm"),
        ])
    };
    let cases: [(f64, [f64; 6], &str); 4] = [
        (-1.0, [1.0, 0.0, 0.0, 1.0, 0.0, 1.0], "negative mass -1 kg"),
        (
            0.0,
            [0.0, 0.0, 0.0, 0.0, 0.0, 1e-6],
            "zero mass with a nonzero inertia",
        ),
        (
            1.0,
            [1.0, 2.0, 0.0, 1.0, 0.0, 1.0],
            "not positive semi-definite",
        ),
        (1.0, [1.0, 0.0, 0.0, 1.0, 0.0, 2.5], "triangle inequality"),
    ];
    for (mass, i, reason) in cases {
        let e = refuse(&with(mass, i), "arm");
        assert!(matches!(e, UrdfError::Inertia { .. }), "{e:?}");
        says(&e, &["link \"arm\" (line 3): <inertial>: ", reason]);
    }
    // Accepted: a massless frame with a zero tensor, a point mass, a thin rod, round-off.
    for (mass, i) in [
        (0.0, [0.0; 6]),
        (2.0, [0.0; 6]),
        (1.0, [0.0, 0.0, 0.0, 1.0, 0.0, 1.0]),
        (1.0, [1.0, 0.0, 0.0, 1.0, 0.0, 2.0 + 1e-12]),
    ] {
        assert!(
            parse(&with(mass, i), "arm", &Options::default()).is_ok(),
            "{mass} {i:?}"
        );
    }
    // Off the chain as well.
    let hanging = robot(&[
        link("base"),
        link("arm"),
        body("bad", "0 0 0", "0 0 0", -2.0, [0.0; 6]),
        hinge("j", "base", "arm"),
        joint("f", "fixed", "arm", "bad", "0 0 0", "0 0 0", ""),
    ]);
    says(&refuse(&hanging, "arm"), &["link \"bad\"", "negative mass"]);
    let no_mass = robot(&[link("base"), "<link name=\"arm\"><inertial><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>".into(), hinge("j", "base", "arm")]);
    says(
        &refuse(&no_mass, "arm"),
        &["link \"arm\" (line 3): <mass>: missing"],
    );
    let no_izz = robot(&[link("base"), "<link name=\"arm\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\"/></inertial></link>".into(), hinge("j", "base", "arm")]);
    says(&refuse(&no_izz, "arm"), &["<inertia izz>: missing"]);
}

#[test]
fn a_movable_axis_must_be_nonzero() {
    let text = |kind: &str| {
        robot(&[
            link("a"),
            link("b"),
            link("c"),
            hinge("j", "a", "b"),
            joint(
                "k",
                kind,
                "b",
                "c",
                "0 0 0",
                "0 0 0",
                "<axis xyz=\"0 0 0\"/>",
            ),
        ])
    };
    for kind in ["revolute", "continuous", "prismatic"] {
        let e = refuse(&text(kind), "c");
        assert!(matches!(e, UrdfError::ZeroAxis { .. }), "{e:?}");
        says(&e, &["joint \"k\" (line 6): <axis xyz>", "is zero"]);
    }
    // A fixed joint has no use for its axis.
    assert!(parse(&text("fixed"), "c", &Options::default()).is_ok());
}

#[test]
fn numbers_must_parse_and_be_finite() {
    let at = |xyz: &str| {
        robot(&[
            link("a"),
            link("b"),
            joint("j", "revolute", "a", "b", xyz, "0 0 0", ""),
        ])
    };
    for (xyz, reason) in [
        ("nan 0 0", "\"nan\" is not finite"),
        ("0 inf 0", "\"inf\" is not finite"),
        ("0 0 1e999", "\"1e999\" is not finite"),
        ("0 0 abc", "\"abc\" is not a number"),
        ("1 2", "\"1 2\" has 2 numbers, expected 3"),
        ("", "\"\" has 0 numbers"),
        ("1,2,3", "has 1 numbers"),
    ] {
        let e = refuse(&at(xyz), "b");
        assert!(matches!(e, UrdfError::Invalid { .. }), "{e:?}");
        says(&e, &["joint \"j\" (line 4): <origin xyz>: ", reason]);
    }
    assert!(parse(&at("-0 +1 .5e-3"), "b", &Options::default()).is_ok());
    let mass = robot(&[
        link("base"),
        body("arm", "0 0 0", "0 0 0", f64::NAN, [0.0; 6]),
        hinge("j", "base", "arm"),
    ]);
    says(
        &refuse(&mass, "arm"),
        &["link \"arm\" (line 3): <mass value>: \"NaN\" is not finite"],
    );
    // Finite values whose composition overflows: refused, not passed on as inf.
    let far = |xyz: &str| joint("far", "fixed", "a", "b", xyz, "0 0 0", "");
    let overflow = robot(&[
        link("a"),
        link("b"),
        link("c"),
        far("1e308 0 0"),
        joint("j", "revolute", "b", "c", "1e308 0 0", "0 0 0", ""),
    ]);
    says(
        &refuse(&overflow, "c"),
        &["joint \"j\" (line 6)", "overflows f64"],
    );
    let heavy = robot(&[
        link("a"),
        link("b"),
        body("c", "1e300 0 0", "0 0 0", 1e300, [0.0; 6]),
        hinge("j", "a", "b"),
        joint("f", "fixed", "b", "c", "0 0 0", "0 0 0", ""),
    ]);
    says(
        &refuse(&heavy, "b"),
        &["joint \"j\" (line 5)", "overflows f64"],
    );
    let limit = robot(&[
        link("a"),
        link("b"),
        joint(
            "j",
            "revolute",
            "a",
            "b",
            "0 0 0",
            "0 0 0",
            "<limit lower=\"-1\" upper=\"x\" effort=\"1\" velocity=\"1\"/>",
        ),
    ]);
    says(
        &refuse(&limit, "b"),
        &["<limit upper>: \"x\" is not a number"],
    );
}

#[test]
fn joint_elements_are_checked() {
    let with = |kind: &str, extra: &str| {
        robot(&[
            link("a"),
            link("b"),
            joint("j", kind, "a", "b", "0 0 0", "0 0 0", extra),
        ])
    };
    let e = refuse(
        &with(
            "revolute",
            "<limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/>",
        ),
        "b",
    );
    assert!(matches!(e, UrdfError::Limits { .. }), "{e:?}");
    says(&e, &["joint \"j\" (line 4): <limit>: lower 1 > upper -1"]);
    says(
        &refuse(
            &with("revolute", "<limit effort=\"-1\" velocity=\"1\"/>"),
            "b",
        ),
        &["<limit effort>: -1 is negative"],
    );
    says(
        &refuse(&with("revolute", "<dynamics damping=\"-0.5\"/>"), "b"),
        &["<dynamics damping>: -0.5 is negative"],
    );
    says(
        &refuse(&with("hinge", ""), "b"),
        &["joint \"j\" (line 4): <joint type>: \"hinge\" is not a URDF joint type"],
    );
    says(
        &refuse(&with("revolute", "<origin xyz=\"1 0 0\"/>"), "b"),
        &["<origin>: a second <origin>"],
    );
    says(
        &refuse(&with("revolute", "<axis/>"), "b"),
        &["<axis xyz>: missing"],
    );
    let orphan = robot(&[
        link("a"),
        "<joint name=\"j\" type=\"fixed\"><child link=\"a\"/></joint>".into(),
    ]);
    says(
        &refuse(&orphan, "a"),
        &["joint \"j\" (line 3): <parent>: missing"],
    );
    let unnamed = robot(&[link("a"), "<joint type=\"fixed\"/>".into()]);
    says(
        &refuse(&unnamed, "a"),
        &["<joint> (line 3): <joint name>: missing"],
    );
}

#[test]
fn the_chain_must_move() {
    let fixed = robot(&[
        link("a"),
        link("b"),
        joint("f", "fixed", "a", "b", "0 0 0", "0 0 0", ""),
    ]);
    let e = refuse(&fixed, "b");
    assert!(matches!(e, UrdfError::NoMovableJoint { .. }), "{e:?}");
    says(
        &e,
        &["from the root link \"a\" to the tip link \"b\" has no movable joint"],
    );
    assert!(matches!(
        refuse(&two_links(), "base"),
        UrdfError::NoMovableJoint { .. }
    ));
}

#[test]
fn options_are_checked() {
    let armature = |values: Vec<f64>| Options {
        armature: Some(values),
        ..Options::default()
    };
    let e = refuse_with(&two_links(), "tip", &armature(vec![0.1]));
    assert!(matches!(e, UrdfError::Option { .. }), "{e:?}");
    says(
        &e,
        &["option armature: 1 values, but the chain has 2 movable joints (j1, j2)"],
    );
    says(
        &refuse_with(&two_links(), "tip", &armature(vec![0.1, -1.0])),
        &["option armature[1]: -1 for joint \"j2\""],
    );
    says(
        &refuse_with(&two_links(), "tip", &armature(vec![f64::NAN, 0.0])),
        &["armature[0]: NaN"],
    );
    let gravity = Options {
        gravity: [0.0, f64::INFINITY, 0.0],
        ..Options::default()
    };
    says(
        &refuse_with(&two_links(), "tip", &gravity),
        &["option gravity[1]: inf is not finite"],
    );
}
