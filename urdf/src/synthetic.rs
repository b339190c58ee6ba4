//! Synthetic URDFs for tests and benches: chains of any length, of the size of a humanoid's
//! waist-and-arm chain (issue 25: G1, TALOS and TIAGo have chains of 10 to 15 joints).

/// A serial chain of `n` ≥ 2 revolute joints `j1` … `jn` (axes cycling y, x, z from the root;
/// 0.1 m apart along z), links `l1` … `ln` whose masses fall from 3 kg at the root to 0.4 kg at
/// the tip (centre 0.05 m along the link, 0.01 m off its axis), limits ±2.5 rad, 80 N·m,
/// 4 rad/s, ending in the link `end` fixed 0.08 m past `ln`. The root link `base` is massless.
pub fn serial_chain(n: usize) -> String {
    assert!(n >= 2, "a chain of at least 2 joints");
    let mut links = String::from("  <link name=\"base\"/>\n");
    let mut joints = String::new();
    for i in 1..=n {
        let m = 3.0 - 2.6 * (i - 1) as f64 / (n - 1) as f64;
        let (ixx, izz) = (0.004 * m, 0.002 * m);
        links += &format!(
            "  <link name=\"l{i}\"><inertial><origin xyz=\"0.01 0 0.05\"/><mass value=\"{m}\"/>\
             <inertia ixx=\"{ixx}\" ixy=\"0\" ixz=\"0\" iyy=\"{ixx}\" iyz=\"0\" izz=\"{izz}\"/>\
             </inertial></link>\n"
        );
        let axis = ["0 0 1", "0 1 0", "1 0 0"][i % 3];
        let (parent, z) = match i {
            1 => ("base".to_string(), 0.0),
            _ => (format!("l{}", i - 1), 0.1),
        };
        joints += &format!(
            "  <joint name=\"j{i}\" type=\"revolute\"><parent link=\"{parent}\"/>\
             <child link=\"l{i}\"/><origin xyz=\"0 0 {z}\"/><axis xyz=\"{axis}\"/>\
             <limit lower=\"-2.5\" upper=\"2.5\" effort=\"80\" velocity=\"4\"/></joint>\n"
        );
    }
    links += "  <link name=\"end\"/>\n";
    joints += &format!(
        "  <joint name=\"flange\" type=\"fixed\"><parent link=\"l{n}\"/><child link=\"end\"/>\
         <origin xyz=\"0 0 0.08\"/></joint>\n"
    );
    format!("<?xml version=\"1.0\"?>\n<robot name=\"chain{n}\">\n{links}{joints}</robot>\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chain_of_n_joints_parses_to_n_links_with_falling_masses() {
        for n in [2, 12, 20] {
            let robot = crate::parse(&serial_chain(n), "end", &Default::default()).unwrap();
            assert_eq!(robot.chain.dof(), n);
            assert_eq!(robot.joints[n - 1].name, format!("j{n}"));
            let masses: Vec<f64> = robot.chain.links.iter().map(|l| l.mass).collect();
            assert!((masses[0] - 3.0).abs() < 1e-12 && (masses[n - 1] - 0.4).abs() < 1e-12);
            assert!(masses.windows(2).all(|w| w[1] < w[0]), "{masses:?}");
        }
    }
}
