//! The paper's §5 experiments as shipped configs (`configs/*.toml`), name → TOML text. The
//! comments in each file say why its gains, sampling period and disturbance were chosen.

/// (directory name, config text), in the paper's order.
pub const SCENARIOS: [(&str, &str); 5] = [
    ("s1-pp-csmc", include_str!("../../configs/s1-pp-csmc.toml")),
    ("s2-pp-dsmc", include_str!("../../configs/s2-pp-dsmc.toml")),
    (
        "s3-pp-dsmc-dist",
        include_str!("../../configs/s3-pp-dsmc-dist.toml"),
    ),
    ("s4-pp-dist", include_str!("../../configs/s4-pp-dist.toml")),
    (
        "s5-pp-dsmc-eta1.5",
        include_str!("../../configs/s5-pp-dsmc-eta1.5.toml"),
    ),
];

/// The config text of a scenario by name.
pub fn scenario(name: &str) -> Option<&'static str> {
    SCENARIOS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}
