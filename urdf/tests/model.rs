//! Each rule of the URDF → chain transformation, against values computed by hand.

mod common;

use common::*;
use tvsmc_core::arm::ArmParams;
use tvsmc_core::chain::JointKind;
use tvsmc_urdf::{parse, parse_file, Options, Robot, UrdfError};

fn parse_ok(text: &str, tip: &str) -> Robot {
    parse(text, tip, &Options::default()).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

const PI_2: &str = "1.5707963267948966";

#[test]
fn rpy_is_roll_about_x_then_pitch_about_y_then_yaw_about_z() {
    let text = robot(&[
        link("base"),
        link("a"),
        joint(
            "j",
            "revolute",
            "base",
            "a",
            "1 2 3",
            &format!("{PI_2} {PI_2} 0"),
            "",
        ),
    ]);
    let robot = parse_ok(&text, "a");
    let p = robot.chain.links[0].placement;
    // By hand: Rx(π/2) takes y → z, z → −y; Ry(π/2) takes z → x, x → −z. So the columns
    // R e_x = −z, R e_y = x, R e_z = −y. (Rx·Ry·Rz would give R e_x = y.)
    assert_close(
        &flat(&p.rotation),
        &[0.0, 1.0, 0.0, 0.0, 0.0, -1.0, -1.0, 0.0, 0.0],
        1e-15,
        "rotation",
    );
    assert_eq!(p.translation, [1.0, 2.0, 3.0]);
    assert_eq!(
        robot.chain.links[0].axis,
        [1.0, 0.0, 0.0],
        "the default axis"
    );
}

#[test]
fn fixed_joints_fold_into_the_next_placement_and_the_tip() {
    let text = robot(&[
        link("base"),
        body(
            "mount",
            "0 0 0",
            "0 0 0",
            7.0,
            [1.0, 0.0, 0.0, 1.0, 0.0, 1.0],
        ),
        link("a"),
        link("flange"),
        link("b"),
        link("tool"),
        joint(
            "base_mount",
            "fixed",
            "base",
            "mount",
            "0 0 1",
            &format!("0 0 {PI_2}"),
            "",
        ),
        joint(
            "j1",
            "revolute",
            "mount",
            "a",
            "1 0 0",
            "0 0 0",
            "<axis xyz=\"0 0 1\"/>",
        ),
        joint(
            "a_flange",
            "fixed",
            "a",
            "flange",
            "0 0 2",
            &format!("{PI_2} 0 0"),
            "",
        ),
        joint(
            "j2",
            "revolute",
            "flange",
            "b",
            "0 3 0",
            "0 0 0",
            "<axis xyz=\"0 0 1\"/>",
        ),
        joint("b_tool", "fixed", "b", "tool", "0 0 0.5", "0 0 0", ""),
    ]);
    let robot = parse_ok(&text, "tool");
    assert_eq!(robot.root, "base");
    assert_eq!(robot.chain.dof(), 2);
    let [l1, l2] = &robot.chain.links[..] else {
        panic!()
    };
    // j1 in the root: Rz(π/2), (0, 0, 1) + Rz(π/2)·(1, 0, 0) = (0, 1, 1).
    assert_close(
        &flat(&l1.placement.rotation),
        &[0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        1e-15,
        "R1",
    );
    assert_close(&l1.placement.translation, &[0.0, 1.0, 1.0], 1e-15, "p1");
    // j2 in j1's frame: Rx(π/2), (0, 0, 2) + Rx(π/2)·(0, 3, 0) = (0, 0, 5).
    assert_close(
        &flat(&l2.placement.rotation),
        &[1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0],
        1e-15,
        "R2",
    );
    assert_close(&l2.placement.translation, &[0.0, 0.0, 5.0], 1e-15, "p2");
    assert_eq!(robot.chain.tip.translation, [0.0, 0.0, 0.5]);
    assert_eq!(
        robot.chain.tip.rotation,
        tvsmc_core::chain::Placement::IDENTITY.rotation
    );
    // The mount is fixed to the root: it does not move, its 7 kg count nowhere.
    assert_eq!((l1.mass, l2.mass), (0.0, 0.0));
}

#[test]
fn fixed_children_merge_by_the_parallel_axis_theorem_in_the_joint_frame() {
    let text = robot(&[
        link("base"),
        body(
            "a",
            "0.1 0 0",
            &format!("0 0 {PI_2}"),
            2.0,
            [1.0, 0.0, 0.0, 2.0, 0.0, 3.0],
        ),
        body("b", "0 0.2 0", "0 0 0", 1.0, [0.4, 0.0, 0.0, 0.5, 0.0, 0.6]),
        hinge("j", "base", "a"),
        joint(
            "a_b",
            "fixed",
            "a",
            "b",
            "0 0 0.5",
            &format!("{PI_2} 0 0"),
            "",
        ),
    ]);
    let link = &parse_ok(&text, "a").chain.links[0];
    // a in its own frame: com (0.1, 0, 0), Rz(π/2) swaps the x and y moments: diag(2, 1, 3).
    // b in a's frame: com (0, 0, 0.5) + Rx(π/2)·(0, 0.2, 0) = (0, 0, 0.7), Rx(π/2) swaps the y
    // and z moments: diag(0.4, 0.6, 0.5). Union: m = 3, c = (0.2, 0, 0.7) / 3, and with
    // Δ = c_a − c_b = (0.1, 0, −0.7) and the reduced mass μ = 2·1/3 the parallel-axis terms are
    // μ (|Δ|² E − Δ Δᵀ): xx = μ 0.49, yy = μ 0.5, zz = μ 0.01, xz = −μ (0.1)(−0.7).
    let mu = 2.0 / 3.0;
    assert_eq!(link.mass, 3.0);
    assert_close(&link.com, &[0.2 / 3.0, 0.0, 0.7 / 3.0], 1e-15, "com");
    let (xx, yy, zz, xz) = (2.4 + mu * 0.49, 1.6 + mu * 0.5, 3.5 + mu * 0.01, mu * 0.07);
    assert_close(
        &flat(&link.inertia),
        &[xx, 0.0, xz, 0.0, yy, 0.0, xz, 0.0, zz],
        1e-14,
        "inertia",
    );
}

#[test]
fn locked_side_branches_add_their_mass_and_hanging_from_the_root_they_are_dropped() {
    let point = |name: &str, xyz: &str, m: f64| body(name, xyz, "0 0 0", m, [0.0; 6]);
    let text = robot(&[
        link("base"),
        point("a", "0 0 0", 1.0),
        point("b", "0 0 0", 2.0),
        link("tip"),
        point("finger", "0.2 0 0", 0.5),
        point("twin", "0 0 0", 0.25),
        point("hand", "0 0 0", 0.3),
        point("stand", "0 0 0", 5.0),
        hinge("j1", "base", "a"),
        joint(
            "j2",
            "prismatic",
            "a",
            "b",
            "0 0 1",
            "0 0 0",
            "<axis xyz=\"1 0 0\"/>",
        ),
        joint("tip_joint", "fixed", "b", "tip", "0 0 0.1", "0 0 0", ""),
        // Off the chain: a revolute finger on a (at q = 0: Rz(π/2) about its origin (0, 0.5, 0),
        // so its centre (0.2, 0, 0) is at (0, 0.7, 0) in a), a mimic twin on the finger, a hand
        // below the tip, a stand on the root.
        joint(
            "finger_joint",
            "revolute",
            "a",
            "finger",
            "0 0.5 0",
            &format!("0 0 {PI_2}"),
            "<axis xyz=\"0 0 1\"/><limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/>",
        ),
        joint(
            "twin_joint",
            "prismatic",
            "finger",
            "twin",
            "0 0 0.4",
            "0 0 0",
            "<axis xyz=\"0 1 0\"/><mimic joint=\"finger_joint\"/>",
        ),
        joint(
            "hand_joint",
            "continuous",
            "tip",
            "hand",
            "0 0 0.2",
            "0 0 0",
            "<axis xyz=\"0 0 1\"/>",
        ),
        joint(
            "stand_joint",
            "revolute",
            "base",
            "stand",
            "1 0 0",
            "0 0 0",
            "<axis xyz=\"0 0 1\"/>",
        ),
    ]);
    let robot = parse_ok(&text, "tip");
    let names: Vec<&str> = robot.chain.links.iter().map(|l| l.joint.as_str()).collect();
    assert_eq!(names, ["j1", "j2"]);
    let [l1, l2] = &robot.chain.links[..] else {
        panic!()
    };
    // Body 1: a (1 kg at 0), finger (0.5 kg at (0, 0.7, 0)), twin (0.25 kg at the finger's
    // (0, 0, 0.4), in a: (0, 0.5, 0.4)). Mass 1.75, centre (0, 0.35 + 0.125, 0.1) / 1.75.
    assert_eq!(l1.mass, 1.75);
    assert_close(
        &l1.com,
        &[0.0, (0.35 + 0.125) / 1.75, 0.1 / 1.75],
        1e-15,
        "com 1",
    );
    // Body 2: b (2 kg at 0) and the hand (0.3 kg at (0, 0, 0.3)); the stand (5 kg) is dropped.
    assert_eq!(l2.mass, 2.3);
    assert_close(&l2.com, &[0.0, 0.0, 0.09 / 2.3], 1e-15, "com 2");
    assert_eq!(l2.kind, JointKind::Prismatic);
    assert_eq!(robot.chain.tip.translation, [0.0, 0.0, 0.1]);
    // Three point masses on body 1: Ixx = Σ m (y² + z²) about the centre.
    let c = l1.com;
    let ixx: f64 = [(1.0, 0.0, 0.0), (0.5, 0.7, 0.0), (0.25, 0.5, 0.4)]
        .iter()
        .map(|&(m, y, z)| m * ((y - c[1]).powi(2) + (z - c[2]).powi(2)))
        .sum();
    assert!(
        (l1.inertia[0][0] - ixx).abs() < 1e-15,
        "{} vs {ixx}",
        l1.inertia[0][0]
    );
}

#[test]
fn axes_are_normalized() {
    let text = robot(&[
        link("base"),
        link("a"),
        link("b"),
        joint(
            "j1",
            "continuous",
            "base",
            "a",
            "0 0 0",
            "0 0 0",
            "<axis xyz=\"0 3 4\"/>",
        ),
        joint(
            "j2",
            "prismatic",
            "a",
            "b",
            "0 0 0",
            "0 0 0",
            "<axis xyz=\"-2e-3 0 0\"/>",
        ),
    ]);
    let robot = parse_ok(&text, "b");
    assert_eq!(robot.chain.links[0].axis, [0.0, 0.6, 0.8]);
    assert_eq!(robot.chain.links[1].axis, [-1.0, 0.0, 0.0]);
}

#[test]
fn prismatic_joints_and_limits() {
    let text = robot(&[
        link("base"),
        body("slider", "0 0 0.05", "0 0 0", 4.0, [0.01, 0.0, 0.0, 0.01, 0.0, 0.02]),
        link("a"),
        link("b"),
        link("c"),
        joint("slide", "prismatic", "base", "slider", "0 0 0.1", "0 0 0",
              "<axis xyz=\"0 0 1\"/><limit lower=\"-0.2\" upper=\"0.3\" effort=\"100\" velocity=\"0.5\"/>\
               <dynamics damping=\"2.5\" friction=\"1.5\"/>"),
        joint("spin", "continuous", "slider", "a", "0 0 0", "0 0 0",
              "<limit lower=\"-1\" upper=\"1\" effort=\"5\" velocity=\"6\"/>"),
        joint("bare", "revolute", "a", "b", "0 0 0", "0 0 0", ""),
        joint("zero", "revolute", "b", "c", "0 0 0", "0 0 0", "<limit effort=\"1\" velocity=\"2\"/>"),
    ]);
    let robot = parse_ok(&text, "c");
    let slide = &robot.chain.links[0];
    assert_eq!(slide.kind, JointKind::Prismatic);
    assert_eq!(
        (slide.axis, slide.mass, slide.com),
        ([0.0, 0.0, 1.0], 4.0, [0.0, 0.0, 0.05])
    );
    assert_eq!(slide.placement.translation, [0.0, 0.0, 0.1]);
    let j = &robot.joints;
    assert_eq!(j[0].name, "slide");
    assert_eq!((j[0].lower, j[0].upper), (Some(-0.2), Some(0.3)));
    assert_eq!((j[0].effort, j[0].velocity), (Some(100.0), Some(0.5)));
    assert_eq!((j[0].damping, j[0].friction), (2.5, 1.5));
    // Continuous: no position limits (URDF ignores them), the others kept.
    assert_eq!(
        (j[1].kind, j[1].lower, j[1].upper),
        (JointKind::Revolute, None, None)
    );
    assert_eq!((j[1].effort, j[1].velocity), (Some(5.0), Some(6.0)));
    // No <limit>: nothing known; a <limit> without lower and upper: 0 and 0, as URDF says.
    assert_eq!(
        (j[2].lower, j[2].upper, j[2].effort, j[2].damping),
        (None, None, None, 0.0)
    );
    assert_eq!((j[3].lower, j[3].upper), (Some(0.0), Some(0.0)));
}

#[test]
fn options_give_gravity_and_armature() {
    let options = Options {
        gravity: [0.0, -9.81, 0.0],
        armature: Some(vec![0.5, 0.25]),
        ..Options::default()
    };
    let robot = parse(&two_links(), "tip", &options).unwrap();
    assert_eq!(robot.chain.gravity, [0.0, -9.81, 0.0]);
    let armature: Vec<f64> = robot.chain.links.iter().map(|l| l.armature).collect();
    assert_eq!(armature, [0.5, 0.25]);
    let default = parse(&two_links(), "tip", &Options::default()).unwrap();
    assert_eq!(default.chain.gravity, [0.0, 0.0, -9.81]);
    assert!(default.chain.links.iter().all(|l| l.armature == 0.0));
}

#[test]
fn a_tip_inside_the_chain_ends_it_there() {
    let robot = parse_ok(&two_links(), "a");
    assert_eq!(robot.chain.dof(), 1);
    assert_eq!(robot.tip, "a");
    // b, below the tip, is locked at 0 and counts in body 1: 1 kg at 0.1, 2 kg at 0.2 + 0.1.
    assert_eq!(robot.chain.links[0].mass, 3.0);
    assert_close(
        &robot.chain.links[0].com,
        &[0.7 / 3.0, 0.0, 0.0],
        1e-15,
        "com",
    );
}

#[test]
fn the_paper_arm() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/paper-arm.urdf");
    let robot = parse_file(path, "end", &Options::default()).unwrap();
    let p = ArmParams::paper();
    assert_eq!(
        (robot.name.as_str(), robot.root.as_str()),
        ("paper-arm", "base")
    );
    let [l1, l2] = &robot.chain.links[..] else {
        panic!()
    };
    assert_eq!(l1.placement, tvsmc_core::chain::Placement::IDENTITY);
    assert_eq!(
        l2.placement.rotation,
        tvsmc_core::chain::Placement::IDENTITY.rotation
    );
    assert_eq!(l2.placement.translation, [p.l[0], 0.0, 0.0]);
    assert_eq!(robot.chain.tip.translation, [p.l[1], 0.0, 0.0]);
    for (i, link) in [l1, l2].into_iter().enumerate() {
        assert_eq!(link.kind, JointKind::Revolute);
        assert_eq!(link.axis, [0.0, 0.0, 1.0]);
        assert_eq!(link.mass, p.m[i]);
        assert_close(&link.com, &[p.r[i], 0.0, 0.0], 1e-16, "com");
        assert_eq!(link.inertia[2][2], p.j[i], "J_i about the centre of mass");
        assert_eq!(
            flat(&link.inertia),
            [p.j[i], 0.0, 0.0, 0.0, p.j[i], 0.0, 0.0, 0.0, p.j[i]]
        );
        assert_eq!(robot.joints[i].effort, Some(20.0));
        assert_eq!((robot.joints[i].lower, robot.joints[i].upper), (None, None));
    }
    // About joint i: J_i + m_i r_i², the J_i of (57) (docs/conventions.md §1).
    let about_joint = l1.inertia[2][2] + l1.mass * l1.com[0].powi(2);
    assert!((about_joint - p.j_joint()[0]).abs() < 1e-15);
}

#[test]
fn parse_file_names_the_file() {
    let missing = parse_file("/nonexistent/robot.urdf", "tip", &Options::default()).unwrap_err();
    assert!(matches!(missing, UrdfError::Read { .. }));
    assert!(
        missing
            .to_string()
            .starts_with("cannot read /nonexistent/robot.urdf: "),
        "{missing}"
    );
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/paper-arm.urdf");
    let err = parse_file(path, "hand", &Options::default()).unwrap_err();
    assert!(
        err.to_string()
            .starts_with(&format!("{path}: tip link \"hand\"")),
        "{err}"
    );
    let UrdfError::File { error, .. } = err else {
        panic!("{err:?}")
    };
    assert!(matches!(*error, UrdfError::TipNotFound { .. }));
}

/// The inertial rules apply to the bodies the dynamics use, merged (issue 25): a placeholder
/// inertial welded to the root (ANYmal's, HyQ's: mass 1e-6, every entry 1e-6, which violates the
/// triangle inequality) is listed and ignored; a massless frame with a tiny tensor fixed to a
/// massive link (Bolt's foot) is part of a valid body; a real violation in a merged body is
/// refused naming every link in it.
#[test]
fn inertials_are_checked_on_the_bodies_the_dynamics_use() {
    let placeholder = [1e-6; 6];
    let text = robot(&[
        body("base", "0 0 0", "0 0 0", 1e-6, placeholder),
        body(
            "antenna",
            "0 0 0",
            "0 0 0",
            1e-6,
            [-3.5e-8, 0.0, 0.0, 3.5e-8, 0.0, 9.1e-8],
        ),
        joint("weld", "fixed", "base", "antenna", "0 0 0.1", "0 0 0", ""),
        body(
            "lower",
            "0.1 0 0",
            "0 0 0",
            1.0,
            [0.01, 0.0, 0.0, 0.01, 0.0, 0.01],
        ),
        hinge("j", "base", "lower"),
        body(
            "foot",
            "0 0 0",
            "0 0 0",
            0.0,
            [1e-9, 0.0, 0.0, 1e-9, 0.0, 1e-9],
        ),
        joint("ankle", "fixed", "lower", "foot", "0.2 0 0", "0 0 0", ""),
    ]);
    let r = parse_ok(&text, "foot");
    assert_eq!(r.welded, ["base", "antenna"]);
    assert_eq!(r.chain.links.len(), 1);
    assert!((r.chain.links[0].mass - 1.0).abs() < 1e-15);

    // The placeholder on a moving body is refused, naming it.
    let moving = robot(&[
        link("base"),
        body("arm", "0 0 0", "0 0 0", 1e-6, placeholder),
        hinge("j", "base", "arm"),
    ]);
    let e = parse(&moving, "arm", &Options::default()).unwrap_err();
    assert!(
        e.to_string().starts_with("link \"arm\" (line 3): <inertial>: the inertia tensor violates the triangle inequality"),
        "{e}"
    );

    // A violation in a merged body names every link of it.
    let merged = robot(&[
        link("base"),
        body("arm", "0 0 0", "0 0 0", 1.0, [1.0, 0.0, 0.0, 1.0, 0.0, 2.5]),
        hinge("j", "base", "arm"),
        body("flange", "0 0 0", "0 0 0", 0.0, [0.0; 6]),
        joint("f", "fixed", "arm", "flange", "0 0 0", "0 0 0", ""),
    ]);
    let e = parse(&merged, "flange", &Options::default()).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, UrdfError::Inertia { .. }), "{e:?}");
    assert!(
        msg.contains("the body of links \"arm\", \"flange\" merged by fixed joints: the inertia tensor violates the triangle inequality"),
        "{msg}"
    );
}

/// `InertiaRule::Balance` repairs a body that violates the triangle inequality (the two smaller
/// principal moments raised to sum to the largest, clamped negatives to 0), lists it, and the
/// repaired tensor passes; `Strict` refuses it naming the option; a negative mass is refused
/// under either rule.
#[test]
fn balance_repairs_and_strict_names_the_option() {
    use tvsmc_urdf::InertiaRule;
    let text = |mass: f64, i: [f64; 6]| {
        robot(&[
            link("base"),
            body("arm", "0 0 0", "0 0 0", mass, i),
            hinge("j", "base", "arm"),
        ])
    };
    let balance = Options {
        inertia: InertiaRule::Balance,
        ..Options::default()
    };
    let bad = text(1.0, [1e-3, 0.0, 0.0, 1e-3, 0.0, 1e-2]);
    let e = parse(&bad, "arm", &Options::default()).unwrap_err();
    assert!(
        e.to_string()
            .contains("`[robot] inertia = \"balance\"` repairs it"),
        "{e}"
    );
    let r = parse(&bad, "arm", &balance).unwrap();
    assert_eq!(r.repaired.len(), 1);
    let fix = &r.repaired[0];
    assert_eq!(fix.links, ["arm"]);
    assert_close(&fix.before, &[1e-3, 1e-3, 1e-2], 1e-15, "before");
    assert_close(&fix.after, &[5e-3, 5e-3, 1e-2], 1e-15, "after");
    assert_close(
        &flat(&r.chain.links[0].inertia),
        &[5e-3, 0.0, 0.0, 0.0, 5e-3, 0.0, 0.0, 0.0, 1e-2],
        1e-15,
        "the repaired tensor",
    );
    // Rounding-level moments (iCub's head: −2.4e-35, 0, 2.4e-35): the negative one clamped to 0,
    // then both raised to the triangle inequality.
    let r = parse(
        &text(0.5, [-2.4e-35, 0.0, 0.0, 0.0, 0.0, 2.4e-35]),
        "arm",
        &balance,
    )
    .unwrap();
    let fix = &r.repaired[0];
    assert!(fix.before[0] < 0.0, "{fix:?}");
    assert_close(&fix.after, &[1.2e-35, 1.2e-35, 2.4e-35], 1e-50, "after");
    // A valid body is not touched, and a negative mass is refused either way.
    assert!(parse(&two_links(), "tip", &balance)
        .unwrap()
        .repaired
        .is_empty());
    let e = parse(&text(-1.0, [1.0, 0.0, 0.0, 1.0, 0.0, 1.0]), "arm", &balance).unwrap_err();
    assert!(e.to_string().contains("negative mass"), "{e}");
}
