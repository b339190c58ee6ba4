//! Input layouts of the generated functions, shared by the generator (which traces symbols in
//! these slots) and the callers (which fill them with f64). All SI units.

use crate::arm::ArmParams;
use crate::chain::SerialChain;
use crate::jet::Jet;
use crate::narm::NLinkArm;
use crate::placement::Design;
use crate::reference::{Circle, JointSine};

/// Jet length the generated arm code is specialized to (joint derivatives 0, 1, 2: enough with the rows of R⁻¹ from the mass matrix).
pub const ARM_JET_LEN: usize = 3;

/// Joint jets as the `q` input of `gains_from_jets`: `q[i·N + k]` = k-th time derivative of
/// joint i.
pub fn joint_jets<const N: usize>(q: &[Jet<f64, N>]) -> Vec<f64> {
    q.iter()
        .flat_map(|j| (0..N).map(move |k| j.derivative(k)))
        .collect()
}

/// Jet length of a serial chain's generated code (`gains_from_jets` reads q*, q̇*, q̈*: the
/// closed form of a mechanical plant, [`crate::closed_form`]).
pub const CHAIN_JET_LEN: usize = 3;

/// Inertial parameters per link in the `inertia` input of a serial chain's generated code.
pub const CHAIN_LINK_PARAMETERS: usize = 10;

/// A serial chain's `inertia` input: per link, root → tip, the ten parameters of
/// [`crate::spatial::Inertia::parameters`] (`[m, m c_x, m c_y, m c_z, I_xx, I_xy, I_yy, I_xz,
/// I_yz, I_zz]` in the joint frame, I about its origin; kg, kg·m, kg·m²), then the n armatures
/// (kg·m², kg for prismatic joints): 11 n values.
pub fn chain_inertia(chain: &SerialChain<f64>) -> Vec<f64> {
    chain
        .joints
        .iter()
        .flat_map(|j| j.inertia.parameters())
        .chain(chain.joints.iter().map(|j| j.armature))
        .collect()
}

/// Arm model: `[J1 + m1 r1², J2 + m2 r2², m2 r2 l1, extra M11 term]` (kg·m²).
pub fn arm_model(p: &ArmParams) -> [f64; 4] {
    let [j1, j2] = p.j_joint();
    [
        j1,
        j2,
        p.h(),
        if p.rigid_body {
            p.m[1] * p.l[0].powi(2)
        } else {
            0.0
        },
    ]
}

/// Arm reference: `[cx, cy, radius, period, l1, l2]` (m, m, m, s, m, m).
pub fn circle(c: &Circle<f64>) -> [f64; 6] {
    [
        c.center[0],
        c.center[1],
        c.radius,
        c.period,
        c.links[0],
        c.links[1],
    ]
}

/// Design: `[λ_1 … λ_m, α^1_0 … α^1_(μ1−1), …]`.
pub fn design(d: &Design<f64>) -> Vec<f64> {
    d.lambda
        .iter()
        .copied()
        .chain(d.alpha.iter().flatten().copied())
        .collect()
}

/// n-link model: `[m_1..n, l_1..n, r_1..n, J_1..n]` (kg, m, m, kg·m², J about the centre).
pub fn nlink_model(a: &NLinkArm<f64>) -> Vec<f64> {
    a.m.iter()
        .chain(&a.l)
        .chain(&a.r)
        .chain(&a.j)
        .copied()
        .collect()
}

/// n-link reference: `[center_1..n, amplitude_1..n, phase_1..n, period]` (rad, rad, rad, s):
/// the traced n-link target shares one period between its joints.
///
/// # Panics
/// When the joints' periods differ (the layout has one).
pub fn nlink_reference(r: &JointSine<f64>) -> Vec<f64> {
    assert!(
        r.period.windows(2).all(|w| w[0] == w[1]),
        "the n-link layout has one period for every joint, got {:?}",
        r.period
    );
    r.center
        .iter()
        .chain(&r.amplitude)
        .chain(&r.phase)
        .copied()
        .chain([r.period[0]])
        .collect()
}

/// The joint-space reference used for the n-link arms.
pub fn nlink_default_reference(n: usize) -> JointSine<f64> {
    JointSine {
        center: (0..n).map(|i| if i == 0 { 0.2 } else { 0.6 }).collect(),
        amplitude: (0..n).map(|i| 0.3 / (i + 1) as f64).collect(),
        period: vec![10.0; n],
        phase: (0..n).map(|i| 0.7 * i as f64).collect(),
    }
}
