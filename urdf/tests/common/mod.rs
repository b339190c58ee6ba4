//! Small URDF builders for the tests: one element per line, so line numbers are predictable.

#![allow(dead_code)]

/// `<robot name="test">`, then `body`, one element per line: the first element is on line 2.
pub fn robot(body: &[String]) -> String {
    let mut text = String::from("<robot name=\"test\">\n");
    for element in body {
        text.push_str(element);
        text.push('\n');
    }
    text.push_str("</robot>\n");
    text
}

/// A link without `<inertial>` (massless).
pub fn link(name: &str) -> String {
    format!("<link name=\"{name}\"/>")
}

/// A link with an inertial at `xyz rpy`, `mass`, tensor `ixx ixy ixz iyy iyz izz`.
pub fn body(name: &str, xyz: &str, rpy: &str, mass: f64, i: [f64; 6]) -> String {
    format!(
        "<link name=\"{name}\"><inertial><origin xyz=\"{xyz}\" rpy=\"{rpy}\"/><mass value=\"{mass}\"/>\
         <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/></inertial></link>",
        i[0], i[1], i[2], i[3], i[4], i[5]
    )
}

/// A joint with `<origin xyz rpy>`; `extra` is more child elements (`<axis>`, `<limit>`, …).
pub fn joint(
    name: &str,
    kind: &str,
    parent: &str,
    child: &str,
    xyz: &str,
    rpy: &str,
    extra: &str,
) -> String {
    format!(
        "<joint name=\"{name}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
         <origin xyz=\"{xyz}\" rpy=\"{rpy}\"/>{extra}</joint>"
    )
}

/// A revolute joint about z at the parent's origin.
pub fn hinge(name: &str, parent: &str, child: &str) -> String {
    joint(
        name,
        "revolute",
        parent,
        child,
        "0 0 0",
        "0 0 0",
        "<axis xyz=\"0 0 1\"/>",
    )
}

/// A valid two-joint robot: base → j1 → a → j2 → b, `tip` a massless link fixed to b.
pub fn two_links() -> String {
    robot(&[
        link("base"),
        body("a", "0.1 0 0", "0 0 0", 1.0, [0.1, 0.0, 0.0, 0.1, 0.0, 0.1]),
        body("b", "0.1 0 0", "0 0 0", 2.0, [0.2, 0.0, 0.0, 0.2, 0.0, 0.2]),
        link("tip"),
        hinge("j1", "base", "a"),
        joint(
            "j2",
            "revolute",
            "a",
            "b",
            "0.2 0 0",
            "0 0 0",
            "<axis xyz=\"0 0 1\"/>",
        ),
        joint("tip_joint", "fixed", "b", "tip", "0.2 0 0", "0 0 0", ""),
    ])
}

pub fn assert_close(actual: &[f64], expected: &[f64], tol: f64, what: &str) {
    assert_eq!(actual.len(), expected.len(), "{what}");
    for (i, (a, e)) in actual.iter().zip(expected).enumerate() {
        assert!(
            (a - e).abs() <= tol,
            "{what}[{i}]: {a} vs {e} (|Δ| = {:e})",
            (a - e).abs()
        );
    }
}

pub fn flat(m: &[[f64; 3]; 3]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}
