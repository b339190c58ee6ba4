//! The defaults of a robot config and `tvsmc config --robot`'s commented default config
//! ([`robot_config_text`]): a joint sine inside the URDF limits, q sized from the effort
//! limits, the torque limits and the initial offset, each with the rule behind it.

use super::*;
use crate::config::estimator::{EstimatorKind, EstimatorSection};
use crate::measurement::Estimation;
use tvsmc_core::chain::ChainParams;
use tvsmc_core::jet::Jet;
use tvsmc_core::linalg::{symmetric_extremes, Ldlt, Mat};
use tvsmc_core::plant::Mechanical;
use tvsmc_core::reference::JointReference;

/// The position range assumed for a joint without both limits, as a half-range: π rad (a turn)
/// for a revolute joint, 0.5 m for a prismatic one.
fn free_half_range(kind: JointKind) -> f64 {
    match kind {
        JointKind::Revolute => std::f64::consts::PI,
        JointKind::Prismatic => 0.5,
    }
}

/// `x` rounded to 4 decimals.
fn round4(x: f64) -> f64 {
    (x * 1e4).round() / 1e4
}

/// (center, half-range) of a joint's position limits; a joint without both limits is centred
/// inside the one it has (or at 0) with [`free_half_range`].
fn range(j: &JointInfo) -> (f64, f64) {
    let free = free_half_range(j.kind);
    match (j.lower, j.upper) {
        (Some(lo), Some(hi)) => {
            let (c, h) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            let r = round4(c);
            // Round the centre only where that keeps the sine well inside.
            let c = if (r - c).abs() <= 0.1 * h { r } else { c };
            (c, h)
        }
        (Some(lo), None) => (lo + free, free),
        (None, Some(hi)) => (hi - free, free),
        (None, None) => (0.0, free),
    }
}

/// The default joint sine: center mid-range, periods 8 s (base) to 4 s (tip) in steps rounded
/// to 0.1 s, phase 0, amplitude by [`default_amplitude`].
pub fn default_sine(joints: &[JointInfo]) -> JointSine<f64> {
    let n = joints.len();
    let period: Vec<f64> = (0..n)
        .map(|i| {
            if n == 1 {
                6.0
            } else {
                (80.0 - 40.0 * i as f64 / (n - 1) as f64).round() / 10.0
            }
        })
        .collect();
    JointSine {
        center: joints.iter().map(|j| range(j).0).collect(),
        amplitude: default_amplitude(joints, &period),
        period,
        phase: vec![0.0; n],
    }
}

/// 20 % of each joint's half-range, capped so that the peak speed 2π a / period is at most half
/// the velocity limit; rounded down to 4 decimals.
pub fn default_amplitude(joints: &[JointInfo], period: &[f64]) -> Vec<f64> {
    joints
        .iter()
        .zip(period)
        .map(|(j, &p)| {
            let mut a = 0.2 * range(j).1;
            if let Some(v) = j.velocity {
                a = a.min(0.5 * v * p / (2.0 * std::f64::consts::PI));
            }
            (a * 1e4).floor() / 1e4
        })
        .collect()
}

/// The rule for the switching gain q of (35): 5 % of each joint's effort limit (the paper's
/// q = 1 N·m against 20 N·m motors), 1 where the URDF gives no effort limit (or 0).
pub fn default_q(joints: &[JointInfo]) -> Vec<f64> {
    joints
        .iter()
        .map(|j| match j.effort {
            Some(e) if e > 0.0 => round4(0.05 * e),
            _ => 1.0,
        })
        .collect()
}

/// The URDF effort limits as torque limits, `inf` for a joint without one (or with 0, which
/// URDF files write for "unspecified"); `None` when no joint has one.
pub fn default_torque_limit(joints: &[JointInfo]) -> Option<Vec<f64>> {
    let l: Vec<f64> = joints
        .iter()
        .map(|j| j.effort.filter(|&e| e > 0.0).unwrap_or(f64::INFINITY))
        .collect();
    l.iter().any(|x| x.is_finite()).then_some(l)
}

/// x(0) − x*(0): the arm's (−0.05, +0.1) repeated over the positions, rates 0.
pub fn default_initial_offset(n: usize) -> Vec<f64> {
    (0..2 * n)
        .map(|k| match k {
            k if k >= n => 0.0,
            k if k % 2 == 0 => -0.05,
            _ => 0.1,
        })
        .collect()
}

/// The integration step of the arm's configs and of a robot whose plant is not stiff, s.
pub const DEFAULT_STEP: f64 = 1e-4;

/// RK4 is stable on ẋ = −r x for step × r below this (the real-axis bound of its stability
/// region, 2.785…); a longer step makes such a mode grow by |R(−step r)| > 1 a step.
pub const RK4_REAL_LIMIT: f64 = 2.785;

/// The default step keeps step × rate at most this, for margin along the reference and for the
/// stick–slip friction: [`default_step`].
pub const STEP_RATE: f64 = 2.0;

/// The fastest decay of the plant's viscous friction along the reference: the largest
/// eigenvalue of M(q*(t))⁻¹ diag(viscous) over samples of [0, horizon], 1/s (0 without
/// viscous friction), with the time and the joint that mode is mostly on (the largest entry of
/// its eigenvector, scaled by √b). A light link behind a damped joint makes this large: an
/// Allegro finger's 10 N·m·s/rad over 1.7·10⁻⁵ kg·m² decays at 10⁶ 1/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViscousRate {
    /// 1/s.
    pub rate: f64,
    /// s.
    pub time: f64,
    /// Zero-based joint index.
    pub joint: usize,
}

/// [`ViscousRate`] of `plant` along `reference` over [0, horizon] (41 samples, ends included).
pub fn viscous_rate(plant: &ChainSpec, reference: &JointTrajectory, horizon: f64) -> ViscousRate {
    let n = plant.viscous.len();
    let model = plant.chain.model::<f64>();
    let root: Vec<f64> = plant.viscous.iter().map(|b| b.sqrt()).collect();
    let mut worst = ViscousRate {
        rate: 0.0,
        time: 0.0,
        joint: 0,
    };
    if root.iter().all(|&r| r == 0.0) {
        return worst;
    }
    const SAMPLES: usize = 40;
    for k in 0..=SAMPLES {
        let t = horizon * k as f64 / SAMPLES as f64;
        let q: Vec<f64> = reference
            .joints(Jet::<f64, 1>::constant(t))
            .iter()
            .map(|j| j.re())
            .collect();
        let m = Ldlt::new(&model.mass(&q));
        // S = B^½ M⁻¹ B^½, symmetric positive semi-definite: its eigenvalues are M⁻¹B's.
        let mut s = Mat::zeros(n, n);
        for j in 0..n {
            let e: Vec<f64> = (0..n).map(|i| if i == j { root[j] } else { 0.0 }).collect();
            let col = m.solve(&e);
            for i in 0..n {
                s.set(i, j, root[i] * col[i]);
            }
        }
        let [_, (rate, joint)] = symmetric_extremes(&s);
        let rate = rate.max(0.0);
        if rate > worst.rate {
            worst = ViscousRate {
                rate,
                time: t,
                joint,
            };
        }
    }
    worst
}

/// Where the reference needs more torque than the limit allows: the design model's u*_i(t) =
/// τ_i(q*, q̇*, q̈*) against `[simulation] torque_limit`, the joint and time of the largest
/// ratio |u*_i| / limit_i over [0, horizon] when it passes 1. The law cannot follow such a
/// reference: the torque is clipped and the run is likely to diverge (PR2's shoulder lift holds
/// its arm with a counterbalance spring the URDF does not model: 39.6 N·m against 30 N·m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorqueExcess {
    /// Zero-based joint index.
    pub joint: usize,
    /// s.
    pub time: f64,
    /// u*_i there, N·m or N.
    pub tau: f64,
    /// The limit, N·m or N.
    pub limit: f64,
}

/// [`TorqueExcess`] of `run` over [0, duration] at 201 times (ends included); `None` when the
/// reference stays within the limits or there are none.
pub fn reference_torque_excess(run: &RobotRun) -> Option<TorqueExcess> {
    let limit = run.spec.actuation.torque_limit.as_ref()?;
    let (ratio, excess) = torque_ratio(&run.design, &run.reference, run.spec.duration, limit);
    (ratio > 1.0).then_some(excess)
}

/// The largest |u*_i(t)| / limit_i of the design model's reference torque over [0, horizon]
/// at 201 times (ends included), and where it is (the first such joint and time).
fn torque_ratio(
    design: &ChainParams,
    reference: &JointTrajectory,
    horizon: f64,
    limit: &[f64],
) -> (f64, TorqueExcess) {
    let model = design.model::<f64>();
    const SAMPLES: usize = 200;
    let mut worst = (
        0.0,
        TorqueExcess {
            joint: 0,
            time: 0.0,
            tau: 0.0,
            limit: limit[0],
        },
    );
    for k in 0..=SAMPLES {
        let t = horizon * k as f64 / SAMPLES as f64;
        let q = reference.joints(Jet::<f64, 3>::variable(t));
        let (_, us) = tvsmc_core::plant::mechanical_reference(&model, &q);
        for (i, (u, l)) in us.iter().zip(limit).enumerate() {
            let ratio = u.re().abs() / l;
            // A NaN torque counts as the worst: it never fits.
            if ratio > worst.0 || (ratio.is_nan() && !worst.0.is_nan()) {
                let excess = TorqueExcess {
                    joint: i,
                    time: t,
                    tau: u.re(),
                    limit: *l,
                };
                worst = (ratio, excess);
            }
        }
    }
    worst
}

/// The fraction of each torque limit that holding the default centre still at rest may need
/// ([`fit_center`]): half of [`TORQUE_FIT`], the rest for the sine about it.
pub const HOLD_FIT: f64 = 0.5 * TORQUE_FIT;

/// The default centre moved for the torque limits: `None` when holding `sine`'s centre at rest
/// needs at most [`HOLD_FIT`] of each limit. Otherwise the centre is moved toward a pose of
/// small static torque: projected descent on Φ(q) = ½ Σ r_i², r_i = g_i(q) / limit_i with
/// g(q) the torque that holds q at rest (gravity), each step q ← q − 0.01 · d / max_j |d_j|
/// (rad or m) along d = ∇Φ = Jᵀ r, J = ∂r/∂q exact by jets (the rows of ∂g/∂q, one jet
/// evaluation of the inverse dynamics per joint). Descending Φ rather than the potential
/// energy finds an arm hanging down and a torso upright alike (an inverted pendulum's g
/// vanishes at the top of V). Each joint is kept within [lower_i + a_i, upper_i − a_i], so that
/// the sine stays within the position limits; at most 1000 steps (10 rad of travel), stopping
/// once the ratios are at most HOLD_FIT. Returns the centre with the smallest largest |r_i| met,
/// rounded to 4 decimals inside those bounds (a joint that did not move keeps its value), and
/// that ratio; `None` when no step lowered it.
pub fn fit_center(
    design: &ChainParams,
    joints: &[JointInfo],
    sine: &JointSine<f64>,
    limit: &[f64],
) -> Option<(Vec<f64>, f64)> {
    let model = design.model::<f64>();
    let n = joints.len();
    let ratios = |q: &[f64]| -> Vec<f64> {
        let zero = vec![0.0; n];
        let g = model.inverse_dynamics(q, &zero, &zero);
        g.iter().zip(limit).map(|(g, l)| g / l).collect()
    };
    // d = Jᵀ r, column j of J from the jet q + ε e_j.
    let descent = |q: &[f64], r: &[f64]| -> Vec<f64> {
        let zero = vec![Jet::<f64, 2>::constant(0.0); n];
        (0..n)
            .map(|j| {
                let qj: Vec<Jet<f64, 2>> = (0..n)
                    .map(|i| match i == j {
                        true => Jet::variable(0.0) + Jet::constant(q[i]),
                        false => Jet::constant(q[i]),
                    })
                    .collect();
                let g = model.inverse_dynamics(&qj, &zero, &zero);
                g.iter()
                    .zip(limit)
                    .zip(r)
                    .map(|((g, l), r)| g.derivative(1) / l * r)
                    .sum()
            })
            .collect()
    };
    let largest = |r: &[f64]| r.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let start = largest(&ratios(&sine.center));
    if start.is_nan() || start <= HOLD_FIT {
        return None;
    }
    let bounds: Vec<(f64, f64)> = joints
        .iter()
        .zip(&sine.amplitude)
        .zip(&sine.center)
        .map(|((j, &a), &c)| {
            let lo = j.lower.map_or(f64::NEG_INFINITY, |l| l + a);
            let hi = j.upper.map_or(f64::INFINITY, |u| u - a);
            // No room: the centre stays.
            if lo <= hi {
                (lo, hi)
            } else {
                (c, c)
            }
        })
        .collect();
    let mut q = sine.center.clone();
    let mut best = (start, q.clone());
    for _ in 0..1000 {
        let r = ratios(&q);
        let m = largest(&r);
        if !m.is_finite() || m <= HOLD_FIT {
            break;
        }
        if m < best.0 {
            best = (m, q.clone());
        }
        let d = descent(&q, &r);
        let dm = largest(&d);
        if dm.is_nan() || dm <= 0.0 {
            break;
        }
        for ((qi, di), (lo, hi)) in q.iter_mut().zip(&d).zip(&bounds) {
            *qi = (*qi - 0.01 * di / dm).clamp(*lo, *hi);
        }
    }
    let last = largest(&ratios(&q));
    if last < best.0 {
        best = (last, q);
    }
    // Rounded toward the inside of the bounds where rounding would leave them.
    let center: Vec<f64> = best
        .1
        .iter()
        .zip(&sine.center)
        .zip(&bounds)
        .map(|((&q, &c), &(lo, hi))| match round4(q) {
            _ if q == c => c,
            r if r > hi => (q * 1e4).floor() / 1e4,
            r if r < lo => (q * 1e4).ceil() / 1e4,
            r => r,
        })
        .collect();
    let ratio = largest(&ratios(&center));
    (ratio < start).then_some((center, ratio))
}

/// The fraction of each torque limit that the default amplitudes' reference may need, the rest
/// left to the feedback (the initial offset's transient, the disturbance).
pub const TORQUE_FIT: f64 = 0.8;

/// The default amplitudes of a joint sine scaled to the torque limits: `None` when the
/// reference of `sine` needs at most [`TORQUE_FIT`] of each limit over [0, horizon] (sampled as
/// [`reference_torque_excess`]), or when even holding the centres needs more (no amplitude
/// fits; the commands warn). Otherwise the largest common scale s ∈ (0, 1) found by bisection
/// (30 halvings) with which the reference needs at most that fraction, and the amplitudes
/// a_i·s rounded down to 4 decimals, as [`default_amplitude`]'s.
pub fn fit_amplitude(
    design: &ChainParams,
    sine: &JointSine<f64>,
    horizon: f64,
    limit: &[f64],
) -> Option<(f64, Vec<f64>)> {
    let scaled = |s: f64| -> Vec<f64> {
        sine.amplitude
            .iter()
            .map(|a| (a * s * 1e4).floor() / 1e4)
            .collect()
    };
    let fits = |amplitude: Vec<f64>| {
        let reference = JointTrajectory::Sine(JointSine {
            amplitude,
            ..sine.clone()
        });
        torque_ratio(design, &reference, horizon, limit).0 <= TORQUE_FIT
    };
    if fits(sine.amplitude.clone()) || !fits(vec![0.0; sine.amplitude.len()]) {
        return None;
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if fits(scaled(mid)) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some((lo, scaled(lo)))
}

/// The line that says so, naming the joint.
pub fn torque_excess_line(e: &TorqueExcess, joints: &[JointInfo]) -> String {
    format!(
        "the reference needs u*_{} = {:.4} at t = {} s at joint {} `{}`, beyond its torque limit \
         {} (simulation.torque_limit): the torque is clipped and the run may diverge; slow or \
         shrink the trajectory, move its centre, or raise the limit",
        e.joint + 1,
        e.tau,
        e.time,
        e.joint + 1,
        joints[e.joint].name,
        e.limit
    )
}

/// The default RK4 step for a plant whose fastest viscous decay is `rate` (1/s):
/// [`DEFAULT_STEP`], or, when DEFAULT_STEP × rate > [`STEP_RATE`], the largest 1, 2 or
/// 5 × 10^k s with step × rate ≤ STEP_RATE (such a step divides the default control period 1 ms).
pub fn default_step(rate: f64) -> f64 {
    // A NaN rate (a non-physical plant is refused elsewhere) keeps the default too.
    if rate.is_nan() || rate * DEFAULT_STEP <= STEP_RATE {
        return DEFAULT_STEP;
    }
    let bound = STEP_RATE / rate;
    // m × 10^k as the nearest f64 to the decimal (10^|k| is exact: divide for k < 0).
    let value = |m: f64, k: i32| {
        if k < 0 {
            m / 10f64.powi(-k)
        } else {
            m * 10f64.powi(k)
        }
    };
    let mut k = bound.log10().floor() as i32;
    // Guard the decade against rounding in log10.
    if value(1.0, k) > bound * (1.0 + 1e-12) {
        k -= 1;
    }
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| value(m, k))
        .find(|&h| h <= bound * (1.0 + 1e-12))
        .unwrap_or(value(1.0, k))
}

// ---------------------------------------------------------------------------------------------
// The default config of a robot, as commented TOML.

/// `[a, b, …]` with each number in shortest round-trip form (`inf` for infinity).
fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

/// A TOML basic string.
fn quoted(s: &str) -> String {
    let mut q = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => q.push_str("\\\""),
            '\\' => q.push_str("\\\\"),
            c if c.is_control() => q.push_str(&format!("\\u{:04X}", c as u32)),
            c => q.push(c),
        }
    }
    q.push('"');
    q
}

/// One body `[robot] inertia = "balance"` repaired, for a warning and `tvsmc config`'s header:
/// `robot.inertia = "balance": link "a" (merged with "b"): principal moments (…) -> (…) kg m^2`.
pub fn repair_line(r: &tvsmc_urdf::Repair) -> String {
    let moments = |m: &[f64; 3]| format!("({:e}, {:e}, {:e})", m[0], m[1], m[2]);
    let with = match &r.links[1..] {
        [] => String::new(),
        rest => format!(
            " (merged with {})",
            rest.iter()
                .map(|n| format!("\"{n}\""))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    format!(
        "robot.inertia = \"balance\": link \"{}\"{with}: principal moments {} -> {} kg m^2",
        r.links[0],
        moments(&r.before),
        moments(&r.after)
    )
}

/// The full default config of a run on `robot` (parsed from the file `urdf`, as the config is to
/// name it), commented with units and the rule behind every default: what `tvsmc config --robot`
/// prints. It resolves to the same run as a config holding only `[robot] urdf` and `tip`
/// (tested); an error is a default that does not validate for this robot.
pub fn robot_config_text(urdf: &str, robot: &Robot) -> Result<String, ConfigError> {
    // A robot parsed with repairs was parsed with `inertia = "balance"`: the config says so.
    let balance = !robot.repaired.is_empty();
    let minimal = format!(
        "[robot]\nurdf = {}\ntip = {}\n{}",
        quoted(urdf),
        quoted(&robot.tip),
        if balance {
            "inertia = \"balance\"\n"
        } else {
            ""
        }
    );
    let c = parse_toml::<RobotFile>(&minimal)?.resolve_robot(
        robot.clone(),
        urdf.into(),
        Path::new(""),
    )?;
    let (run, joints, n) = (&c.run, &c.joints, c.dof());
    let JointTrajectory::Sine(sine) = &run.reference else {
        unreachable!("the default trajectory is a joint sine")
    };
    let per_link =
        |f: fn(&Link) -> f64| list(&run.plant.chain.links.iter().map(f).collect::<Vec<_>>());
    let design_armature: Vec<f64> = run.design.links.iter().map(|l| l.armature).collect();
    let friction: Vec<f64> = joints.iter().map(|j| j.friction).collect();
    let alpha: Vec<String> = c.alpha.iter().map(|a| list(a)).collect();
    let eso_default = match (EstimatorSection {
        kind: Some(EstimatorKind::Eso),
        ..EstimatorSection::default()
    })
    .resolve(EstimatorKind::Eso, &c.alpha, run.spec.control_period)
    {
        Ok(Estimation::Observer { bandwidth, .. }) => bandwidth,
        _ => Vec::new(),
    };
    let limit = run
        .spec
        .actuation
        .torque_limit
        .clone()
        .unwrap_or_else(|| vec![f64::INFINITY; n]);
    let sl = &c.sliding;
    let v = viscous_rate(&run.plant, &run.reference, run.spec.duration);
    let step_comment = if run.spec.step < DEFAULT_STEP {
        let j = &joints[v.joint];
        format!(
            "RK4 integration step, s: shortened from {DEFAULT_STEP:e} s, the plant is stiff: its \
             viscous friction decays at {:.3e} 1/s (max eig M(q*)^-1 diag(plant.viscous), at t = \
             {} s, mostly joint {} {}: damping {} over a light link), the largest 1, 2 or 5 x \
             10^k s with step x rate <= {STEP_RATE} (RK4 is unstable beyond {RK4_REAL_LIMIT})",
            v.rate,
            v.time,
            v.joint + 1,
            j.name,
            run.plant.viscous[v.joint],
        )
    } else {
        format!(
            "RK4 integration step, s: {DEFAULT_STEP:e}, or shorter when the plant's fastest viscous \
             decay (here {:.3e} 1/s) times it exceeds {STEP_RATE}",
            v.rate
        )
    };
    let mut o = format!(
        "# tvsmc configuration for the robot {} ({urdf}): the chain {} -> {}, {n} joints.\n\
         # Every key except [robot] urdf and tip is optional; a missing key takes the value shown\n\
         # here, derived from the URDF by the rule in its comment. Unknown keys are errors.\n\
         # Per-joint values are arrays in chain order (root -> tip); units are those of each joint:\n\
         # rad, rad/s, N m for a revolute joint, m, m/s, N for a prismatic one. The joints:\n",
        quoted(&c.robot_name),
        c.root,
        c.tip
    );
    for (i, j) in joints.iter().enumerate() {
        let [pos, vel, eff] = units(j.kind).map(|u| u.replace('·', " "));
        let opt = |x: Option<f64>| x.map_or("none".into(), |x| format!("{x}"));
        let kind = match j.kind {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        };
        o.push_str(&format!(
            "#   {:>2} {:<24} {kind:<9} position [{}, {}] {pos}, velocity {} {vel}, effort {} {eff}\n",
            i + 1,
            j.name,
            opt(j.lower),
            opt(j.upper),
            opt(j.velocity),
            opt(j.effort),
        ));
    }
    for r in &robot.repaired {
        o.push_str(&format!("# Repaired: {}\n", repair_line(r)));
    }
    if let Some(e) = reference_torque_excess(run) {
        o.push_str(&format!("# Warning: {}\n", torque_excess_line(&e, joints)));
    }
    if !robot.welded.is_empty() {
        o.push_str(&format!(
            "# Links welded to the root (no joint torque: their inertials are parsed, not validated\n\
             # or used): {}\n",
            robot.welded.join(", ")
        ));
    }
    let sections: [(&str, Vec<(String, String)>); 10] = [
        (
            "[robot]                          # the design model the gains come from",
            vec![
                (format!("urdf = {}", quoted(urdf)), "the URDF, relative to this file's directory (as given to tvsmc config --robot)".into()),
                (format!("tip = {}", quoted(&c.tip)), "the chain runs from the root link to this link".into()),
                (
                    format!("inertia = \"{}\"", if balance { "balance" } else { "strict" }),
                    "\"strict\": refuse a moving body whose inertia is not physical; \"balance\": repair it (header)".into(),
                ),
                (format!("gravity = {}", list(&run.design.gravity)), "m/s^2, in the root frame".into()),
                (
                    format!("armature = {}", list(&design_armature)),
                    "reflected rotor inertia added to M's diagonal, kg m^2 (kg if prismatic)".into(),
                ),
                (
                    format!("coulomb = {}", list(&friction)),
                    "the model's Coulomb friction, N m, for [feedforward] only: the URDF <dynamics friction>".into(),
                ),
            ],
        ),
        (
            "[scenario]",
            vec![
                (format!("name = {}", quoted(&run.spec.name)), "scenario name (output directory name)".into()),
                (
                    "path = \"numeric\"".into(),
                    "gains by dual numbers at run time; \"generated\": the controller compiled into tvsmc for this robot (Panda and UR5 ship)".into(),
                ),
            ],
        ),
        (
            "[trajectory]                     # q*_i(t) = center_i + amplitude_i sin(2 pi t / period_i + phase_i)",
            vec![
                ("kind = \"joint_sine\"".into(), "or \"waypoints\" (times, positions: below)".into()),
                (
                    format!("center = {}", list(&sine.center)),
                    match c.fitted.hold_ratio {
                        None => "mid-range of each joint's <limit lower upper> (0 without limits)".into(),
                        Some(r) => format!(
                            "mid-range of each joint's <limit lower upper> (0 without limits), moved toward a pose \
                             whose holding torque is at most {:.0} % of each torque limit (here {:.0} %)",
                            100.0 * HOLD_FIT,
                            100.0 * r
                        ),
                    },
                ),
                (
                    format!("amplitude = {}", list(&sine.amplitude)),
                    match c.fitted.amplitude_scale {
                        None => "20 % of the half-range (a turn if unlimited), at most so that the peak speed is half the velocity limit".into(),
                        Some(s) => format!(
                            "20 % of the half-range (a turn if unlimited), at most so that the peak speed is half the velocity limit; \
                             here x {s:.4}, so that the reference needs at most {:.0} % of each torque limit",
                            100.0 * TORQUE_FIT
                        ),
                    },
                ),
                (format!("period = {}", list(&sine.period)), "s, from 8 s at the base to 4 s at the tip".into()),
                (format!("phase = {}", list(&sine.phase)), "rad".into()),
            ],
        ),
        (
            "[pole_placement]                 # (9), (12): alpha^i(p) = p^2 + alpha1 p + alpha0",
            vec![
                (format!("lambda = {}", list(&c.lambda)), "lambda_i, nonzero".into()),
                (
                    format!("alpha = [{}]", alpha.join(", ")),
                    "[alpha0 (1/s^2), alpha1 (1/s)] per joint: a double pole at -10 1/s".into(),
                ),
            ],
        ),
        (
            "[sliding]",
            vec![
                (
                    "law = \"super_twisting\"".into(),
                    "\"none\" (pole placement only), \"continuous\" (33)-(41), \"discrete\" (42)-(52), \"super_twisting\"".into(),
                ),
                (format!("s0 = {}", list(&sl.s0)), "continuous surface s(p) = p + s0, 1/s".into()),
                (
                    format!("q = {}", list(&sl.q)),
                    "continuous switching gain of (35): 5 % of each effort limit (the paper: 1 N m for 20 N m), 1 without".into(),
                ),
                (format!("k = {}", list(&sl.k)), "continuous proportional reaching gain of (35), 1/s".into()),
                (
                    format!("boundary_layer = {}", list(&sl.boundary_layer)),
                    "width phi of sat(sigma/phi) replacing sgn(sigma); 0 = off".into(),
                ),
                (format!("eta = {}", list(&sl.eta)), "discrete reaching gain of (46), in (0, 2)".into()),
                (format!("xi0 = {}", list(&sl.xi0)), "discrete surface xi(z) = z + xi0, |xi0| < 1".into()),
                (
                    format!("sample_period = {:?}", sl.sample_period),
                    "Ts of the discrete and super-twisting laws, s; a multiple of control_period".into(),
                ),
                (
                    format!("lipschitz = {}", list(&sl.lipschitz)),
                    "super-twisting: bound L on the disturbance's rate as sigma sees it, N m/s (10 x q); k1 = 1.5 sqrt(L), k2 = 1.1 L unless k1, k2 are given".into(),
                ),
                (
                    "discretization = \"implicit\"".into(),
                    "super-twisting: \"implicit\" (backward Euler, no chattering from Ts) or \"explicit\"".into(),
                ),
                (
                    format!("residual_gain = {:?}", sl.residual_gain),
                    "super-twisting: beta in (0, 1] filtering the disturbance it cancels (1: all of the last period's)".into(),
                ),
                (
                    format!("reaching = \"{}\"", match sl.reaching {
                        ReachingKind::Integral => "integral",
                        ReachingKind::Direct => "direct",
                    }),
                    "super-twisting: \"integral\" (on sigma less the nominal loop's from x(0): no reaching phase) or \"direct\"".into(),
                ),
                (
                    format!("saturation_aware = {}", sl.saturation_aware),
                    "discrete, super-twisting: shorten the reaching step to the torque limit (no windup)".into(),
                ),
            ],
        ),
        (
            "[plant]                          # the simulated robot: the same URDF, with these mismatches\n\
             # urdf = \"other.urdf\"            # another URDF of the robot (same tip, same number of joints)",
            vec![
                ("payload = 0.0".into(), "kg, a point mass at the tip frame's origin".into()),
                ("mass_scale = 1.0".into(), "scale on every link's mass and inertia".into()),
                (
                    format!("coulomb = {}", list(&run.plant.coulomb)),
                    "Coulomb friction, N m (Karnopp stick-slip): the URDF <dynamics friction>".into(),
                ),
                (
                    format!("viscous = {}", list(&run.plant.viscous)),
                    "viscous friction, N m s/rad: the URDF <dynamics damping>".into(),
                ),
                (format!("armature = {}", per_link(|l| l.armature)), "kg m^2: [robot] armature".into()),
                (
                    format!("stick_velocity = {:?}", run.plant.stick_velocity),
                    "Karnopp zero-velocity band, rad/s".into(),
                ),
            ],
        ),
        (
            "[feedforward]",
            vec![(
                "friction = false".into(),
                "add the model's Coulomb friction F sgn(qd*) ([robot] coulomb) to tau".into(),
            )],
        ),
        (
            "[estimator]",
            vec![
                (
                    "kind = \"eso\"".into(),
                    "how the law sees the state: \"eso\" = extended-state observer on A(t), B(t) from the angles (the study's best: docs/robustness.md); \"none\" = as measured".into(),
                ),
                (
                    format!("# bandwidth = {}", list(&eso_default)),
                    "eso: observer bandwidth per joint, rad/s (default 5 x the fastest pole-placement pole); < 0.5 / control_period".into(),
                ),
                (
                    "compensate = true".into(),
                    "eso: subtract the estimated disturbance d^ (N m) from tau".into(),
                ),
            ],
        ),
        (
            "[simulation]",
            vec![
                (
                    format!("duration = {:?}", run.spec.duration),
                    "simulated time, s; the trajectory is checked against the limits over it".into(),
                ),
                (format!("step = {:?}", run.spec.step), step_comment),
                (
                    format!("control_period = {:?}", run.spec.control_period),
                    "s (torque held between ticks); a multiple of step".into(),
                ),
                (
                    format!("initial_offset = {}", list(&run.spec.initial_offset)),
                    "x(0) - x*(0): n positions, then n rates".into(),
                ),
                (
                    format!("torque_limit = {}", list(&limit)),
                    "|tau_i| limit, applied and counted: the URDF effort limits (inf: none)".into(),
                ),
            ],
        ),
        (
            "[limits]                         # the controller's supervisor: serve, generated crates (docs/robots.md)",
            vec![
                (
                    format!("max_angle_error = {:?}", run.spec.max_angle_error),
                    "a line with |q_i - q*_i| above this is a fault; a run stops".into(),
                ),
                (
                    format!("max_rate = {:?}", run.spec.max_rate),
                    "a measured |qd_i| above this is a fault; a run stops".into(),
                ),
                (
                    format!("max_gap = {}", run.spec.max_gap),
                    "more control periods than this between two lines is a fault".into(),
                ),
                (
                    format!("on_fault = \"{}\"", run.spec.on_fault.name()),
                    "\"reject\": no torque; \"zero\": tau = 0; \"hold\": the last tau for max_gap lines".into(),
                ),
                (
                    format!("# max_torque_rate = {}", list(&vec![1000.0; n])),
                    "|d tau_i / dt| limit per joint, N m/s (default: none)".into(),
                ),
            ],
        ),
    ];
    for (header, keys) in sections {
        o.push_str(&format!("\n{header}\n"));
        for (key_value, comment) in keys {
            // The comment at column 34, on the line before when the value is long.
            if key_value.chars().count() > 32 {
                o.push_str(&format!("# {comment}\n{key_value}\n"));
            } else {
                o.push_str(&format!("{key_value:<32} # {comment}\n"));
            }
        }
        if header.starts_with("[trajectory]") {
            let up: Vec<f64> = sine
                .center
                .iter()
                .zip(&sine.amplitude)
                .map(|(c, a)| round4(c + a))
                .collect();
            o.push_str(&format!(
                "# Waypoints instead: quintic segments through the positions (C2), at rest at the first\n\
                 # and last one, velocities at the others by the via-point rule (core::waypoints).\n\
                 # kind = \"waypoints\"\n\
                 # times = [0.0, 5.0, 10.0]       # s, strictly increasing\n\
                 # positions = [{0}, {1}, {0}]   # one row of {n} joint positions per time\n",
                list(&sine.center),
                list(&up),
            ));
        }
    }
    let mut amp = vec![0.0; n];
    amp[0] = 1.0;
    o.push_str(&format!(
        "\n# Input disturbance added to tau at the plant: the sum of any number of components, one\n\
         # amplitude per joint (kinds \"step\", \"pulse\", \"sine\", as for the 2-link arm).\n\
         # [[disturbance]]\n\
         # kind = \"step\"                  # amplitude for start <= t < end\n\
         # amplitude = {0}\n\
         # start = 5.0                    # s\n\
         # end = inf                      # s (inf = never ends)\n\
         #\n\
         # [[disturbance]]\n\
         # kind = \"sine\"                  # amplitude sin(2 pi frequency (t - start) + phase) on [start, end)\n\
         # amplitude = {0}\n\
         # frequency = 0.5                # Hz\n",
        list(&amp)
    ));
    Ok(o)
}

#[cfg(test)]
#[allow(clippy::approx_constant)] // 4-decimal values the configs hold, not approximations of π
mod tests {
    use super::*;
    use crate::config::robot::testing::*;

    #[test]
    fn the_printed_default_config_is_the_default_for_every_shipped_robot() {
        for (file, tip, n) in [
            ("panda.urdf", "panda_link8", 7),
            ("ur5.urdf", "tool0", 6),
            ("paper-arm.urdf", "end", 2),
        ] {
            let robot =
                tvsmc_urdf::parse_file(robots().join(file), tip, &Options::default()).unwrap();
            let text = robot_config_text(file, &robot).unwrap();
            let printed = resolve(&text).unwrap_or_else(|e| panic!("{file}: {e}\n{text}"));
            let minimal =
                resolve(&format!("[robot]\nurdf = \"{file}\"\ntip = \"{tip}\"\n")).unwrap();
            assert_eq!(printed, minimal, "{file}");
            assert_eq!(printed.dof(), n);
            assert_eq!(printed.law().unwrap().channels(), n);
            let d = printed.design();
            assert_eq!((d.lambda.len(), d.alpha.len()), (n, n));
            // The commented-out waypoints are a valid trajectory too.
            let waypoints: String = text
                .lines()
                .map(|l| match l.strip_prefix("# ") {
                    Some(l)
                        if ["kind = \"waypoints", "times =", "positions ="]
                            .iter()
                            .any(|k| l.starts_with(k)) =>
                    {
                        format!("{l}\n")
                    }
                    _ if l.starts_with("kind = \"joint_sine\"")
                        || ["center", "amplitude", "period", "phase"]
                            .iter()
                            .any(|k| l.starts_with(&format!("{k} = "))) =>
                    {
                        String::new()
                    }
                    _ => format!("{l}\n"),
                })
                .collect();
            let w = resolve(&waypoints).unwrap_or_else(|e| panic!("{file}: {e}\n{waypoints}"));
            assert!(matches!(w.run.reference, JointTrajectory::Waypoints(_)));
        }
    }

    /// Panda's reference stays within its URDF efforts; with limits of 1 N·m the gravity load
    /// of the shoulder (joint 2) passes them, named with its time and value.
    #[test]
    fn a_reference_beyond_the_torque_limits_is_found() {
        let mut c = resolve(PANDA).unwrap();
        assert_eq!(reference_torque_excess(&c.run), None);
        c.run.spec.actuation.torque_limit = Some(vec![1.0; 7]);
        let e = reference_torque_excess(&c.run).expect("past 1 N·m");
        assert_eq!((e.joint, e.limit), (1, 1.0), "{e:?}");
        assert!(e.tau.abs() > 10.0 && e.time >= 0.0, "{e:?}");
        let line = torque_excess_line(&e, &c.joints);
        assert!(line.contains("joint 2 `panda_joint2`") && line.contains("torque limit 1"));
        c.run.spec.actuation.torque_limit = None;
        assert_eq!(reference_torque_excess(&c.run), None);
    }

    /// With limits Panda's default reference cannot meet (its shoulder holds ~30 N·m at the
    /// mid-range centre), the default centre moves to a pose whose holding torque fits and the
    /// default amplitudes shrink until the reference fits; given keys are left alone.
    #[test]
    fn the_default_sine_is_fitted_to_tight_torque_limits() {
        let tight = format!(
            "{PANDA}[simulation]\ntorque_limit = [20.0, 20.0, 20.0, 20.0, 5.0, 5.0, 5.0]\n"
        );
        let c = resolve(&tight).unwrap();
        let (hold, scale) = (
            c.fitted.hold_ratio.unwrap(),
            c.fitted.amplitude_scale.unwrap(),
        );
        assert!(hold <= HOLD_FIT, "{hold}");
        assert!(scale > 0.0 && scale < 1.0, "{scale}");
        let limit = c.run.spec.actuation.torque_limit.clone().unwrap();
        let (ratio, _) = torque_ratio(&c.run.design, &c.run.reference, c.run.spec.duration, &limit);
        assert!(ratio <= TORQUE_FIT && ratio > 0.5 * TORQUE_FIT, "{ratio}");
        let JointTrajectory::Sine(fitted) = &c.run.reference else {
            unreachable!()
        };
        let JointTrajectory::Sine(default) = &resolve(PANDA).unwrap().run.reference else {
            unreachable!()
        };
        assert_ne!(fitted.center, default.center);
        assert_eq!(
            resolve(PANDA).unwrap().fitted,
            Fitted::default(),
            "Panda's own limits fit"
        );
        // Given keys are not fitted: the warning is the user's.
        let given = format!(
            "{tight}[trajectory]\ncenter = {}\namplitude = {}\n",
            list(&default.center),
            list(&default.amplitude)
        );
        let g = resolve(&given).unwrap();
        assert_eq!(g.fitted, Fitted::default());
        assert!(reference_torque_excess(&g.run).is_some());
    }

    #[test]
    fn the_default_step_follows_the_plants_viscous_rate() {
        // Not stiff: the arm's step (Panda's fastest viscous decay is 0.52 1/s).
        assert_eq!(default_step(0.0), DEFAULT_STEP);
        assert_eq!(default_step(2e4), DEFAULT_STEP);
        // The largest 1, 2 or 5 x 10^k s with step x rate <= 2.
        assert_eq!(default_step(3e4), 5e-5);
        assert_eq!(default_step(2.517e5), 5e-6); // TIAGo's wrist (arm_7_joint)
        assert_eq!(default_step(1.777e6), 1e-6); // Allegro's fingertip joint
        assert_eq!(default_step(1e6), 2e-6);
        for rate in [3e4, 1e5, 7.7e5, 3.1e6, 1e9, 3e9] {
            let h = default_step(rate);
            assert!(
                h * rate <= STEP_RATE && 2.5 * h * rate > STEP_RATE,
                "{rate}: {h}"
            );
        }
        // Panda keeps the step its shipped configs and results use.
        let c = resolve(PANDA).unwrap();
        assert_eq!(c.run.spec.step, DEFAULT_STEP);
        let v = viscous_rate(&c.run.plant, &c.run.reference, c.run.spec.duration);
        assert!(v.rate > 0.0 && v.rate * DEFAULT_STEP < 1e-3, "{v:?}");
    }

    #[test]
    fn defaults_follow_the_documented_rules() {
        let c = resolve(PANDA).unwrap();
        let JointTrajectory::Sine(s) = &c.run.reference else {
            panic!()
        };
        // Joint 4: [-3.0718, -0.0698] → centre −1.5708, amplitude 20 % of 1.501 rad.
        assert_eq!(s.center[3], -1.5708);
        assert_eq!(s.amplitude[3], 0.3002);
        assert_eq!(s.period, [8.0, 7.3, 6.7, 6.0, 5.3, 4.7, 4.0]);
        assert_eq!(c.sliding.q, [4.35, 4.35, 4.35, 4.35, 0.6, 0.6, 0.6]);
        assert_eq!(
            c.run.spec.actuation.torque_limit.as_deref(),
            Some(&[87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0][..])
        );
        assert_eq!(c.run.plant.viscous, [0.003; 7]);
        assert_eq!(c.run.plant.chain, c.run.design);
        assert_eq!(c.run.spec.name, "panda");
        assert_eq!(c.run.spec.joints[0], "panda_joint1");
        assert_eq!(c.run.spec.actuation.feedforward, None);
        // The velocity cap: a continuous joint (no position limits, half-range π) with a slow
        // velocity limit, 0.5 · 0.5 rad/s · 8 s / 2π = 0.3183 < 0.2 π.
        let j = |velocity| JointInfo {
            name: "j".into(),
            kind: JointKind::Revolute,
            lower: None,
            upper: None,
            velocity,
            effort: None,
            damping: 0.0,
            friction: 0.0,
        };
        assert_eq!(default_amplitude(&[j(Some(0.5))], &[8.0]), [0.3183]);
        assert_eq!(default_amplitude(&[j(None)], &[8.0]), [0.6283]);
        assert_eq!(default_q(&[j(None)]), [1.0]);
        assert_eq!(default_torque_limit(&[j(None)]), None);
        assert_eq!(
            default_initial_offset(3),
            [-0.05, 0.1, -0.05, 0.0, 0.0, 0.0]
        );
    }
}
