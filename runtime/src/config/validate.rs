//! Validation of a [`Config`] before anything runs ([`Config::validate`]): every range of every
//! key, the mass matrices, the size of the run, and the reference trajectory over the horizon.
//! Each error is a [`ConfigError::Invalid`] naming the field (`sliding.eta[1]`, or the section
//! for a condition on several keys) and saying why. The rules of `[pole_placement]`,
//! `[sliding]`, the timing of `[simulation]` and `[[disturbance]]` are written for any number of
//! channels and shared with the robot configs (`config::robot`).
//!
//! Rules (all numbers must be finite unless a rule says otherwise):
//! - `[plant]`, `[model]`: m, l, j > 0; 0 < r ≤ l; friction ≥ 0; M(θ) positive definite for
//!   every θ2 (for the paper's (57) without `rigid_body`: J1·J2 > h², J_i = j_i + m_i r_i²,
//!   h = m2 r2 l1; otherwise the arm is not physical and M(θ) is singular somewhere).
//! - `[trajectory]`: radius, period > 0; the end point stays within reach and |cos θ2| ≤
//!   [`COS_THETA2_BOUND`] (θ2 at least 8.1° from the singularities θ2 = 0, π where θ̇* blows up)
//!   over the horizon, also alone by [`Config::check_trajectory`] (first time and amount in the
//!   error).
//! - `[pole_placement]`: λ_i ≠ 0; α^i(p) = p² + α1 p + α0 Hurwitz (α0, α1 > 0).
//! - `[sliding]`: s^i(p) = p + s0 Hurwitz (s0 > 0); q, k, boundary_layer ≥ 0; η in (0, 2);
//!   |ξ0| < 1 (root of ξ(z) = z + ξ0 inside the unit circle); Ts > 0 and a whole multiple of the
//!   control period; for the discrete law, Ts · |fastest root of α^i| ≤ [`MAX_POLE_TS`] (else the
//!   discretization e^(A* Ts) underflows).
//! - `[simulation]`: duration, step, control_period > 0; control_period ≥ step and a whole
//!   multiple of it (the simulator substeps); at most [`MAX_TICKS`] control ticks and
//!   [`MAX_STEPS`] integration steps; |initial_offset| of the angles within `max_angle_error`;
//!   torque_limit, stick_velocity, max_angle_error, max_rate > 0.
//! - `[[disturbance]]`: start ≥ 0; end ≥ start (`inf` allowed: never ends; a pulse needs a finite
//!   end); a sine's frequency > 0, others ≥ 0.
//! - `[scenario] name`: a non-empty plain file name (it names an output directory).

use super::law::SlidingGains;
use super::{ArmSection, Config, ConfigError, DisturbanceKind, LawKind};
use tvsmc_core::arm::reach;

/// Trajectory bound on |cos θ2|: θ2 stays at least acos(0.99) = 8.1° away from 0 and π.
pub const COS_THETA2_BOUND: f64 = 0.99;
/// Samples of the trajectory per lap (one every 0.1° of the circle), plus the exact extremes of
/// the distance to the shoulder and a bisection for the first crossing.
pub const SAMPLES_PER_LAP: usize = 3600;
/// Largest |pole| · Ts of the discrete law: e^(−700) ≈ 1e−304 is about the smallest f64, past it
/// the zero-order-hold discretization of the closed loop underflows.
pub const MAX_POLE_TS: f64 = 700.0;
/// Largest number of control ticks (recorded samples) in a run.
pub const MAX_TICKS: f64 = 1e6;
/// Largest number of RK4 steps in a run.
pub const MAX_STEPS: f64 = 1e9;

pub(super) fn invalid(field: impl Into<String>, message: impl Into<String>) -> ConfigError {
    ConfigError::Invalid {
        field: field.into(),
        message: message.into(),
    }
}

pub(super) fn finite(field: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(invalid(field, format!("{v} is not a finite number")))
    }
}

pub(super) fn positive(field: &str, v: f64) -> Result<(), ConfigError> {
    finite(field, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, format!("{v} must be > 0")))
    }
}

pub(super) fn non_negative(field: &str, v: f64) -> Result<(), ConfigError> {
    finite(field, v)?;
    if v >= 0.0 {
        Ok(())
    } else {
        Err(invalid(field, format!("{v} must be ≥ 0")))
    }
}

/// Appends the reason to an [`ConfigError::Invalid`] message.
fn because(e: ConfigError, why: &str) -> ConfigError {
    match e {
        ConfigError::Invalid { field, message } => invalid(field, format!("{message}: {why}")),
        e => e,
    }
}

/// a / b is an integer ≥ 1 to a relative 1e-9.
fn whole_multiple(a: f64, b: f64) -> bool {
    let r = a / b;
    r.is_finite() && r.round() >= 1.0 && (r - r.round()).abs() <= 1e-9 * r.max(1.0)
}

/// `x` to `digits` significant digits, for messages.
fn sig(x: f64, digits: usize) -> f64 {
    format!("{:.*e}", digits.saturating_sub(1), x)
        .parse()
        .unwrap_or(x)
}

/// `x` to 4 significant digits, in scientific notation when very small or large.
fn num(x: f64) -> String {
    let a = x.abs();
    if x != 0.0 && x.is_finite() && !(1e-3..1e6).contains(&a) {
        format!("{x:.3e}")
    } else {
        format!("{}", sig(x, 4))
    }
}

/// Every rule of the module doc; the trajectory over `horizon` seconds from t = 0.
pub(super) fn config(c: &Config, horizon: f64) -> Result<(), ConfigError> {
    scenario_name(&c.scenario.name)?;
    arm("plant", &c.plant)?;
    arm("model", &c.model)?;
    let t = &c.trajectory;
    finite("trajectory.center[0]", t.center[0])?;
    finite("trajectory.center[1]", t.center[1])?;
    positive("trajectory.radius", t.radius)?;
    positive("trajectory.period", t.period)?;
    pole_placement(c)?;
    sliding(c)?;
    simulation(c)?;
    disturbance(c)?;
    trajectory(c, horizon)
}

pub(super) fn scenario_name(name: &str) -> Result<(), ConfigError> {
    let bad = if name.is_empty() {
        Some("must not be empty")
    } else if name == "." || name == ".." {
        Some("must not be `.` or `..`")
    } else if name.contains(['/', '\\']) {
        Some("must not contain `/` or `\\`")
    } else if name.chars().any(char::is_control) {
        Some("must not contain control characters")
    } else {
        None
    };
    match bad {
        Some(why) => Err(invalid(
            "scenario.name",
            format!("{name:?} {why} (it names an output directory)"),
        )),
        None => Ok(()),
    }
}

/// The ranges of one arm, and M(θ) positive definite for every θ2.
fn arm(sec: &str, arm: &ArmSection) -> Result<(), ConfigError> {
    for i in 0..2 {
        positive(&format!("{sec}.m[{i}]"), arm.m[i])?;
        positive(&format!("{sec}.l[{i}]"), arm.l[i])?;
        positive(&format!("{sec}.j[{i}]"), arm.j[i])?;
        let f = format!("{sec}.r[{i}]");
        finite(&f, arm.r[i])?;
        if !(arm.r[i] > 0.0 && arm.r[i] <= arm.l[i]) {
            return Err(invalid(
                f,
                format!(
                    "{} m is not within the link: need 0 < r ≤ l = {} m",
                    arm.r[i], arm.l[i]
                ),
            ));
        }
        non_negative(&format!("{sec}.friction[{i}]"), arm.friction[i])?;
    }
    // M = [[J1 + J2 + 2h c2 (+ m2 l1²), J2 + h c2], [J2 + h c2, J2]] (docs/conventions.md §1): M22 = J2 > 0,
    // det M = (J1 (+ m2 l1²)) J2 − h² cos² θ2, smallest at θ2 = 0, π.
    let p = arm.params();
    let [j1, j2] = p.j_joint();
    let h = p.h();
    let extra = if arm.rigid_body {
        arm.m[1] * arm.l[0] * arm.l[0]
    } else {
        0.0
    };
    let det = (j1 + extra) * j2 - h * h;
    if !(det.is_finite() && det > 0.0 && j1.is_finite() && j2.is_finite()) {
        return Err(invalid(
            sec,
            format!(
                "the mass matrix M(θ) is not positive definite at θ2 = 0: det M = J1·J2 − h² = {} \
                 ≤ 0 (J1 = j1 + m1 r1² = {}, J2 = j2 + m2 r2² = {}, h = m2 r2 l1 = {} kg·m²): not a \
                 physical arm; raise j[0] or m[0], lower m[1] r[1], or set rigid_body = true",
                num(det),
                num(j1),
                num(j2),
                num(h)
            ),
        ));
    }
    Ok(())
}

fn pole_placement(c: &Config) -> Result<(), ConfigError> {
    let pp = &c.pole_placement;
    lambda_alpha(&pp.lambda, &pp.alpha)
}

/// λ_i ≠ 0 and α^i Hurwitz, channel after channel (`pole_placement.lambda[i]`, `.alpha[i][k]`).
pub(super) fn lambda_alpha(lambda: &[f64], alpha: &[[f64; 2]]) -> Result<(), ConfigError> {
    for (i, (&l, a)) in lambda.iter().zip(alpha).enumerate() {
        let f = format!("pole_placement.lambda[{i}]");
        finite(&f, l)?;
        if l == 0.0 {
            return Err(invalid(f, "must be nonzero (9)"));
        }
        // p² + α1 p + α0 is Hurwitz iff α0 > 0 and α1 > 0.
        for (k, &ak) in a.iter().enumerate() {
            positive(&format!("pole_placement.alpha[{i}][{k}]"), ak)
                .map_err(|e| because(e, "α^i(p) = p² + α1 p + α0 must be Hurwitz (α0, α1 > 0)"))?;
        }
    }
    Ok(())
}

fn sliding(c: &Config) -> Result<(), ConfigError> {
    sliding_gains(&c.sliding_gains(), &c.pole_placement.alpha)
}

/// The `[sliding]` rules channel after channel (`sliding.s0[i]` …), then Ts, then (discrete
/// law) Ts against the fastest root of each α^i.
pub(super) fn sliding_gains(s: &SlidingGains, alpha: &[[f64; 2]]) -> Result<(), ConfigError> {
    for i in 0..s.s0.len() {
        positive(&format!("sliding.s0[{i}]"), s.s0[i])
            .map_err(|e| because(e, "s^i(p) = p + s0 must be Hurwitz (s0 > 0)"))?;
        non_negative(&format!("sliding.q[{i}]"), s.q[i])?;
        non_negative(&format!("sliding.k[{i}]"), s.k[i])?;
        non_negative(&format!("sliding.boundary_layer[{i}]"), s.boundary_layer[i])?;
        let f = format!("sliding.eta[{i}]");
        finite(&f, s.eta[i])?;
        if !(s.eta[i] > 0.0 && s.eta[i] < 2.0) {
            return Err(invalid(
                f,
                format!(
                    "{} is not in (0, 2) (48): σ(k+1) = (1 − η) σ(k) must contract",
                    s.eta[i]
                ),
            ));
        }
        let f = format!("sliding.xi0[{i}]");
        finite(&f, s.xi0[i])?;
        if s.xi0[i].abs() >= 1.0 {
            return Err(invalid(
                f,
                format!(
                    "{}: the root of ξ(z) = z + ξ0 must lie inside the unit circle (|ξ0| < 1)",
                    s.xi0[i]
                ),
            ));
        }
    }
    for i in 0..s.lipschitz.len() {
        positive(&format!("sliding.lipschitz[{i}]"), s.lipschitz[i])
            .map_err(|e| because(e, "L bounds the disturbance's rate as σ sees it (N·m/s)"))?;
        for (name, k) in [("k1", s.k1), ("k2", s.k2)] {
            if let Some(k) = k {
                positive(&format!("sliding.{name}[{i}]"), k[i])?;
            }
        }
    }
    let f = "sliding.residual_gain";
    finite(f, s.residual_gain)?;
    if !(s.residual_gain > 0.0 && s.residual_gain <= 1.0) {
        return Err(invalid(
            f,
            format!(
                "{} is not in (0, 1]: the share of the last residual the super-twisting law \
                 cancels",
                s.residual_gain
            ),
        ));
    }
    positive("sliding.sample_period", s.sample_period)?;
    if matches!(s.law, LawKind::Discrete | LawKind::SuperTwisting) {
        for (i, &a) in alpha.iter().enumerate() {
            let p = fastest_pole(a);
            if (p * s.sample_period).is_nan() || p * s.sample_period > MAX_POLE_TS {
                return Err(invalid(
                    "sliding.sample_period",
                    format!(
                        "{} s times the fastest root |p| = {} 1/s of α^{}(p) is {}, beyond \
                         {MAX_POLE_TS}: the zero-order-hold discretization e^(A* Ts) of (42) \
                         underflows; lower Ts or pole_placement.alpha[{i}]",
                        s.sample_period,
                        num(p),
                        i + 1,
                        num(p * s.sample_period)
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// The largest |root| of p² + α1 p + α0 (α0, α1 > 0).
fn fastest_pole(alpha: [f64; 2]) -> f64 {
    let [a0, a1] = alpha;
    let disc = a1 * a1 - 4.0 * a0;
    if disc >= 0.0 {
        0.5 * (a1 + disc.sqrt())
    } else {
        a0.sqrt()
    }
}

fn simulation(c: &Config) -> Result<(), ConfigError> {
    let sim = &c.simulation;
    timing(
        sim.duration,
        sim.step,
        sim.control_period,
        c.sliding.sample_period,
    )?;
    for k in 0..4 {
        finite(
            &format!("simulation.initial_offset[{k}]"),
            sim.initial_offset[k],
        )?;
        if let Some(x0) = sim.initial_state {
            finite(&format!("simulation.initial_state[{k}]"), x0[k])?;
        }
    }
    if let Some(lim) = sim.torque_limit {
        for (i, l) in lim.iter().enumerate() {
            positive(&format!("simulation.torque_limit[{i}]"), *l)?;
        }
    }
    positive("simulation.stick_velocity", sim.stick_velocity)?;
    positive("simulation.max_angle_error", sim.max_angle_error)?;
    positive("simulation.max_rate", sim.max_rate)?;
    let limits = c.limits()?;
    if sim.initial_state.is_none() {
        for i in 0..2 {
            if sim.initial_offset[i].abs() > limits.max_angle_error {
                return Err(invalid(
                    format!("simulation.initial_offset[{i}]"),
                    format!(
                        "|{}| rad exceeds max_angle_error = {} rad: the run would stop at t = 0",
                        sim.initial_offset[i], limits.max_angle_error
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// `[simulation]` duration, step and control period (> 0, Tc ≥ step and a whole multiple of
/// it), Ts a whole multiple of Tc, and the size of the run.
pub(super) fn timing(
    duration: f64,
    step: f64,
    control_period: f64,
    ts: f64,
) -> Result<(), ConfigError> {
    positive("simulation.duration", duration)?;
    positive("simulation.step", step)?;
    positive("simulation.control_period", control_period)?;
    if control_period < step * (1.0 - 1e-9) {
        return Err(invalid(
            "simulation.control_period",
            format!(
                "{control_period} s is shorter than the integration step {step} s (simulation.step)"
            ),
        ));
    }
    if !whole_multiple(control_period, step) {
        return Err(invalid(
            "simulation.control_period",
            format!(
                "{control_period} s is not a whole multiple of the integration step {step} s \
                 (simulation.step)"
            ),
        ));
    }
    if !whole_multiple(ts, control_period) {
        return Err(invalid(
            "sliding.sample_period",
            format!(
                "{ts} s is not a whole multiple of the control period {control_period} s \
                 (simulation.control_period)"
            ),
        ));
    }
    let ticks = duration / control_period;
    if ticks.is_nan() || ticks > MAX_TICKS {
        return Err(invalid(
            "simulation.duration",
            format!(
                "{} s is {} control ticks of {} s, more than the limit {MAX_TICKS:e}",
                duration,
                num(ticks),
                control_period
            ),
        ));
    }
    let steps = duration / step;
    if steps.is_nan() || steps > MAX_STEPS {
        return Err(invalid(
            "simulation.duration",
            format!(
                "{} s is {} integration steps of {} s, more than the limit {MAX_STEPS:e}",
                duration,
                num(steps),
                step
            ),
        ));
    }
    Ok(())
}

fn disturbance(c: &Config) -> Result<(), ConfigError> {
    for (n, d) in c.disturbance.iter().enumerate() {
        disturbance_component(
            n,
            d.kind,
            &d.amplitude,
            [d.start, d.end, d.frequency, d.phase],
        )?;
    }
    Ok(())
}

/// The rules of `[[disturbance]]` number `n`, given (start, end, frequency, phase).
pub(super) fn disturbance_component(
    n: usize,
    kind: DisturbanceKind,
    amplitude: &[f64],
    [start, end, frequency, phase]: [f64; 4],
) -> Result<(), ConfigError> {
    for (i, &a) in amplitude.iter().enumerate() {
        finite(&format!("disturbance[{n}].amplitude[{i}]"), a)?;
    }
    non_negative(&format!("disturbance[{n}].start"), start)?;
    if end.is_nan() || end < start {
        return Err(invalid(
            format!("disturbance[{n}].end"),
            format!("{end} is before start {start}"),
        ));
    }
    if kind == DisturbanceKind::Pulse && !end.is_finite() {
        return Err(invalid(
            format!("disturbance[{n}].end"),
            "a pulse needs a finite end",
        ));
    }
    finite(&format!("disturbance[{n}].phase"), phase)?;
    if kind == DisturbanceKind::Sine {
        positive(&format!("disturbance[{n}].frequency"), frequency)
    } else {
        non_negative(&format!("disturbance[{n}].frequency"), frequency)
    }
}

/// What is wrong with the reference at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Fault {
    /// The inverse kinematics is not computable (overflow, NaN).
    NotFinite,
    /// |p| > l1 + l2 (`outer`) or |p| < |l1 − l2|.
    OutOfReach { outer: bool },
    /// |cos θ2| > [`COS_THETA2_BOUND`] within the reach; `stretched` is θ2 near 0.
    NearSingular { stretched: bool },
}

/// The trajectory over [0, `horizon`] s (a whole lap is checked when `horizon` ≥ the period,
/// the circle being periodic): the end point within reach of the design model's links and
/// |cos θ2| ≤ [`COS_THETA2_BOUND`]. The error names the first time the condition fails (to
/// 1e-9 of the lap by bisection) and by how much at worst (and where).
///
/// The grid has [`SAMPLES_PER_LAP`] points per lap plus the two exact extremes of the distance to
/// the shoulder, |p|² = |c|² + ρ² + 2ρ|c| cos(ωt − φ), so the worst value is exact and no
/// excursion between samples is missed.
pub(super) fn trajectory(c: &Config, horizon: f64) -> Result<(), ConfigError> {
    let circle = c.circle();
    let l = c.model.l;
    let period = c.trajectory.period;
    let horizon = horizon.min(period);
    if horizon.is_nan() || horizon < 0.0 {
        return Ok(());
    }
    let fault = |t: f64| -> Option<Fault> {
        let c2 = reach(l, circle.point(t));
        if !c2.is_finite() {
            Some(Fault::NotFinite)
        } else if c2.abs() > 1.0 {
            Some(Fault::OutOfReach { outer: c2 > 0.0 })
        } else if c2.abs() > COS_THETA2_BOUND {
            Some(Fault::NearSingular {
                stretched: c2 > 0.0,
            })
        } else {
            None
        }
    };
    // The grid, with the extremes of |p| (ωt = φ and φ + π).
    let n = ((horizon / period * SAMPLES_PER_LAP as f64).ceil() as usize).max(1);
    let mut times: Vec<f64> = (0..=n).map(|k| horizon * k as f64 / n as f64).collect();
    let w = 2.0 * core::f64::consts::PI / period;
    let phi = c.trajectory.center[1].atan2(c.trajectory.center[0]);
    for a in [phi, phi + core::f64::consts::PI] {
        let te = (a / w).rem_euclid(period);
        if te.is_finite() && te <= horizon {
            times.push(te);
        }
    }
    times.sort_by(f64::total_cmp);
    let faults: Vec<Option<Fault>> = times.iter().map(|&t| fault(t)).collect();
    // Report the worst kind present: not finite, then out of reach, then near-singular.
    let kinds: [fn(&Fault) -> bool; 3] = [
        |f| matches!(f, Fault::NotFinite),
        |f| matches!(f, Fault::OutOfReach { .. }),
        |f| matches!(f, Fault::NearSingular { .. }),
    ];
    for is_kind in kinds {
        let Some(k) = faults.iter().position(|f| f.as_ref().is_some_and(is_kind)) else {
            continue;
        };
        let first = if k == 0 {
            times[0]
        } else {
            // Bisect (times[k−1], times[k]] for the first time of this kind of fault.
            let (mut a, mut b) = (times[k - 1], times[k]);
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                if fault(m).as_ref().is_some_and(is_kind) {
                    b = m;
                } else {
                    a = m;
                }
                if b - a <= 1e-9 * period {
                    break;
                }
            }
            b
        };
        return Err(invalid(
            "trajectory",
            describe(c, faults[k].expect("a fault"), first, &times),
        ));
    }
    Ok(())
}

/// The message of a trajectory fault first seen at `first`: the worst amount over `times`.
fn describe(c: &Config, fault: Fault, first: f64, times: &[f64]) -> String {
    let circle = c.circle();
    let l = c.model.l;
    let ts = |t: f64| sig(t, 6);
    match fault {
        Fault::NotFinite => format!(
            "at t = {} s the inverse kinematics is not finite (center {:?} m, radius {} m, \
             period {} s, model.l = {:?} m)",
            ts(first),
            c.trajectory.center,
            c.trajectory.radius,
            c.trajectory.period,
            l
        ),
        Fault::OutOfReach { outer } => {
            let dist = |t: f64| {
                let p = circle.point(t);
                p[0].hypot(p[1])
            };
            let (limit, amount): (f64, Box<dyn Fn(f64) -> f64>) = if outer {
                let r = l[0] + l[1];
                (r, Box::new(move |t| dist(t) - r))
            } else {
                let r = (l[0] - l[1]).abs();
                (r, Box::new(move |t| r - dist(t)))
            };
            let (worst, at) =
                times
                    .iter()
                    .map(|&t| (amount(t), t))
                    .fold(
                        (f64::NEG_INFINITY, 0.0),
                        |w, x| if x.0 > w.0 { x } else { w },
                    );
            let what = if outer {
                format!("beyond the reach l1 + l2 = {} m", sig(limit, 6))
            } else {
                format!("inside the inner limit |l1 − l2| = {} m", sig(limit, 6))
            };
            format!(
                "at t = {} s the end point leaves the workspace of model.l: it is up to {} m {what} \
                 (at t = {} s)",
                ts(first),
                num(worst),
                ts(at)
            )
        }
        Fault::NearSingular { stretched } => {
            let c2 = |t: f64| reach(l, circle.point(t));
            let (worst, at) = times
                .iter()
                .map(|&t| (c2(t).abs(), t))
                .filter(|(a, _)| *a <= 1.0)
                .fold(
                    (f64::NEG_INFINITY, 0.0),
                    |w, x| if x.0 > w.0 { x } else { w },
                );
            let signed = if stretched { worst } else { -worst };
            format!(
                "at t = {} s the reference comes within {} of a kinematic singularity: cos θ2 \
                 reaches {} (at t = {} s), {} from the singularity at θ2 = {} where θ̇* blows up \
                 (bound |cos θ2| ≤ {COS_THETA2_BOUND}, θ2 at least {:.1}° from 0 and π)",
                ts(first),
                num(1.0 - COS_THETA2_BOUND),
                sig(signed, 6),
                ts(at),
                num(1.0 - worst),
                if stretched { "0" } else { "π" },
                COS_THETA2_BOUND.acos().to_degrees()
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validate_names_the_field() {
        let cases: [(&str, &str); 8] = [
            ("[sliding]\neta = [1.0, 2.0]", "sliding.eta[1]"),
            ("[sliding]\nxi0 = [1.0, 0.0]", "sliding.xi0[0]"),
            ("[plant]\nm = [0.0, 1.0]", "plant.m[0]"),
            ("[model]\nr = [0.1, 0.3]", "model.r[1]"),
            (
                "[pole_placement]\nlambda = [1.0, 0.0]",
                "pole_placement.lambda[1]",
            ),
            (
                "[pole_placement]\nalpha = [[100.0, -1.0], [100.0, 20.0]]",
                "pole_placement.alpha[0][1]",
            ),
            ("[sliding]\nsample_period = 0.0105", "sliding.sample_period"),
            ("[trajectory]\nradius = 0.3", "trajectory"),
        ];
        for (text, field) in cases {
            let e = Config::parse_and_validate(text).unwrap_err();
            assert_eq!(e.field(), Some(field), "{text}: {e}");
        }
    }

    /// The error of `text` (which must be refused), its field and message.
    fn refused(text: &str) -> (String, String) {
        match Config::parse_and_validate(text) {
            Ok(_) => panic!("accepted:\n{text}"),
            Err(e) => (e.field().unwrap_or_default().to_string(), e.to_string()),
        }
    }

    /// Each rule of this module, one representative value (and the message's reason).
    #[test]
    fn every_range_class_is_refused_with_field_and_reason() {
        let cases: &[(&str, &str, &str)] = &[
            // Arms: masses, lengths, inertias > 0; 0 < r ≤ l; friction ≥ 0.
            ("[plant]\nm = [3.43, -1.0]", "plant.m[1]", "must be > 0"),
            ("[model]\nl = [0.0, 0.2]", "model.l[0]", "must be > 0"),
            ("[plant]\nj = [0.208, 0.0]", "plant.j[1]", "must be > 0"),
            ("[plant]\nr = [0.25, 0.1]", "plant.r[0]", "not within the link"),
            ("[model]\nr = [0.1, 0.0]", "model.r[1]", "0 < r ≤ l"),
            ("[plant]\nfriction = [2.0, -0.25]", "plant.friction[1]", "must be ≥ 0"),
            ("[model]\nfriction = [-1.0, 0.25]", "model.friction[0]", "must be ≥ 0"),
            // Pole placement: λ ≠ 0, α Hurwitz.
            ("[pole_placement]\nlambda = [0.0, 1.0]", "pole_placement.lambda[0]", "nonzero"),
            (
                "[pole_placement]\nalpha = [[100.0, 20.0], [0.0, 20.0]]",
                "pole_placement.alpha[1][0]",
                "Hurwitz",
            ),
            (
                "[pole_placement]\nalpha = [[100.0, -20.0], [100.0, 20.0]]",
                "pole_placement.alpha[0][1]",
                "Hurwitz",
            ),
            // Sliding: s Hurwitz, q, k ≥ 0, η in (0, 2), |ξ0| < 1, Ts > 0 and a multiple of Tc.
            ("[sliding]\ns0 = [10.0, -1.0]", "sliding.s0[1]", "Hurwitz"),
            ("[sliding]\nq = [-1.0, 1.0]", "sliding.q[0]", "must be ≥ 0"),
            ("[sliding]\nk = [10.0, -0.5]", "sliding.k[1]", "must be ≥ 0"),
            ("[sliding]\nlipschitz = [0.0, 1.0]", "sliding.lipschitz[0]", "must be > 0"),
            ("[sliding]\nk1 = [1.0, -2.0]", "sliding.k1[1]", "must be > 0"),
            ("[sliding]\nk2 = [0.0, 1.0]", "sliding.k2[0]", "must be > 0"),
            ("[sliding]\nresidual_gain = 1.5", "sliding.residual_gain", "not in (0, 1]"),
            ("[sliding]\nboundary_layer = [-0.1, 0.0]", "sliding.boundary_layer[0]", "≥ 0"),
            ("[sliding]\neta = [1.0, 2.0]", "sliding.eta[1]", "not in (0, 2)"),
            ("[sliding]\neta = [0.0, 1.0]", "sliding.eta[0]", "not in (0, 2)"),
            ("[sliding]\nxi0 = [-0.9, 1.0]", "sliding.xi0[1]", "unit circle"),
            ("[sliding]\nxi0 = [-1.5, 0.0]", "sliding.xi0[0]", "unit circle"),
            ("[sliding]\nsample_period = 0.0", "sliding.sample_period", "must be > 0"),
            ("[sliding]\nsample_period = 0.0105", "sliding.sample_period", "whole multiple"),
            ("[sliding]\nsample_period = 0.0005", "sliding.sample_period", "whole multiple"),
            (
                "[pole_placement]\nalpha = [[1e308, 20.0], [100.0, 20.0]]\n[sliding]\nsample_period = 5.0",
                "sliding.sample_period",
                "discretization",
            ),
            // Simulation: duration > 0, Tc ≥ step and a multiple of it, bounded size.
            ("[simulation]\nduration = 0.0", "simulation.duration", "must be > 0"),
            ("[simulation]\nstep = -1e-4", "simulation.step", "must be > 0"),
            (
                "[simulation]\nstep = 0.002\ncontrol_period = 0.001\n[sliding]\nsample_period = 0.01",
                "simulation.control_period",
                "shorter than the integration step",
            ),
            (
                "[simulation]\nstep = 0.0003",
                "simulation.control_period",
                "whole multiple of the integration step",
            ),
            ("[simulation]\nduration = 1e9", "simulation.duration", "control ticks"),
            (
                "[simulation]\nduration = 100.0\nstep = 1e-8\ncontrol_period = 1e-3",
                "simulation.duration",
                "integration steps",
            ),
            ("[simulation]\ntorque_limit = [20.0, 0.0]", "simulation.torque_limit[1]", "> 0"),
            ("[simulation]\nmax_rate = -1.0", "simulation.max_rate", "> 0"),
            (
                "[simulation]\ninitial_offset = [2.0, 0.0, 0.0, 0.0]",
                "simulation.initial_offset[0]",
                "max_angle_error",
            ),
            // Disturbance.
            (
                "[[disturbance]]\nkind = \"step\"\namplitude = [1.0, 0.0]\nstart = -1.0",
                "disturbance[0].start",
                "≥ 0",
            ),
            (
                "[[disturbance]]\nkind = \"pulse\"\namplitude = [1.0, 0.0]\nstart = 1.0",
                "disturbance[0].end",
                "finite end",
            ),
            (
                "[[disturbance]]\nkind = \"sine\"\namplitude = [1.0, 0.0]",
                "disturbance[0].frequency",
                "> 0",
            ),
            // Scenario name (an output directory).
            ("[scenario]\nname = \"../x\"", "scenario.name", "must not contain"),
            ("[scenario]\nname = \"\"", "scenario.name", "empty"),
        ];
        for (text, field, why) in cases {
            let (f, msg) = refused(text);
            assert_eq!(&f, field, "{text}: {msg}");
            assert!(msg.starts_with(&format!("{field}: ")), "{msg}");
            assert!(msg.contains(why), "{text}: `{msg}` lacks `{why}`");
        }
    }

    #[test]
    fn non_finite_numbers_are_refused_except_a_disturbance_end() {
        for (text, field) in [
            ("[plant]\nm = [nan, 1.55]", "plant.m[0]"),
            ("[model]\nr = [0.1, inf]", "model.r[1]"),
            ("[trajectory]\ncenter = [-inf, 0.05]", "trajectory.center[0]"),
            ("[trajectory]\nperiod = inf", "trajectory.period"),
            ("[pole_placement]\nlambda = [nan, 1.0]", "pole_placement.lambda[0]"),
            ("[sliding]\nxi0 = [nan, 0.0]", "sliding.xi0[0]"),
            ("[sliding]\nq = [inf, 1.0]", "sliding.q[0]"),
            ("[sliding]\nlipschitz = [nan, 1.0]", "sliding.lipschitz[0]"),
            ("[simulation]\nduration = inf", "simulation.duration"),
            ("[simulation]\ninitial_state = [0.0, 1.5, nan, 0.0]", "simulation.initial_state[2]"),
            (
                "[[disturbance]]\nkind = \"sine\"\namplitude = [1.0, 0.0]\nfrequency = 1.0\nphase = nan",
                "disturbance[0].phase",
            ),
            (
                "[[disturbance]]\nkind = \"step\"\namplitude = [1.0, 0.0]\nend = nan",
                "disturbance[0].end",
            ),
        ] {
            let (f, msg) = refused(text);
            assert_eq!(f, field, "{text}: {msg}");
            assert!(msg.contains("not a finite number") || msg.contains("before start"), "{msg}");
        }
        // Documented exception: a step that never ends.
        Config::parse_and_validate(
            "[[disturbance]]\nkind = \"step\"\namplitude = [1.0, 0.0]\nstart = 5.0\nend = inf",
        )
        .unwrap();
    }

    #[test]
    fn non_physical_mass_matrix_is_refused() {
        // Link 1 almost without inertia under a heavy link 2: J1·J2 < h², so M(θ) of (57) is
        // singular at some θ2 and indefinite at θ2 = 0 (all values pass their own ranges).
        let text = "[model]\nm = [0.01, 10.0]\nr = [0.01, 0.2]\nj = [1e-4, 1e-4]";
        let (f, msg) = refused(text);
        assert_eq!(f, "model", "{msg}");
        assert!(
            msg.contains("not positive definite") && msg.contains("det M"),
            "{msg}"
        );
        // The rigid-body arm (M11 += m2 l1²) has det M > 0 for every θ2.
        Config::parse_and_validate(&format!("{text}\nrigid_body = true")).unwrap();
        let (f, _) = refused("[plant]\nm = [0.01, 10.0]\nr = [0.01, 0.2]\nj = [1e-4, 1e-4]");
        assert_eq!(f, "plant");
    }

    #[test]
    fn trajectory_out_of_reach_names_first_time_and_amount() {
        // Centre (0, 0.3), radius 0.12: |p|² = 0.1044 + 0.072 sin(ωt), ω = π/5. It leaves the
        // reach 0.4 m when sin(ωt) = 0.7722 (t = 1.404 s); at worst |p| = 0.42 m at t = 2.5 s.
        let text = "[trajectory]\ncenter = [0.0, 0.3]\nradius = 0.12";
        let e = Config::parse_and_validate(text).unwrap_err();
        let ConfigError::Invalid { field, message } = &e else {
            panic!("{e:?}")
        };
        assert_eq!(field, "trajectory");
        let first = ((0.16 - 0.1044) / 0.072f64).asin() / (core::f64::consts::PI / 5.0);
        assert!((first - 1.404).abs() < 1e-3);
        let first = format!("at t = {} s", sig6(first));
        assert!(message.starts_with(&first), "{message} / {first}");
        assert!(
            message.contains("up to 0.02 m beyond the reach l1 + l2 = 0.4 m"),
            "{message}"
        );
        assert!(message.contains("(at t = 2.5 s)"), "{message}");
        // A simulation shorter than the first crossing does not use that part of the circle.
        let short = format!("{text}\n[simulation]\nduration = 1.0");
        let c = Config::parse_and_validate(&short).unwrap();
        let lap = c.check_trajectory(c.trajectory.period).unwrap_err();
        assert_eq!(lap, e);
        // Inside the inner limit |l1 − l2| of unequal links.
        let (f, msg) = refused("[model]\nl = [0.35, 0.1]\nr = [0.1, 0.05]");
        assert_eq!(f, "trajectory");
        assert!(
            msg.contains("inside the inner limit |l1 − l2| = 0.25 m"),
            "{msg}"
        );
    }

    fn sig6(x: f64) -> f64 {
        format!("{x:.5e}").parse().unwrap()
    }

    #[test]
    fn trajectory_near_a_singularity_names_first_time_and_distance() {
        // Radius 0.0995: at worst |p| = 0.3995 m, cos θ2 = 0.995 at t = 2.5 s.
        let (f, msg) = refused("[trajectory]\ncenter = [0.0, 0.3]\nradius = 0.0995");
        assert_eq!(f, "trajectory");
        assert!(msg.contains("kinematic singularity"), "{msg}");
        assert!(msg.contains("cos θ2 reaches 0.995"), "{msg}");
        assert!(msg.contains("(at t = 2.5 s)"), "{msg}");
        assert!(msg.contains("singularity at θ2 = 0"), "{msg}");
        let t: f64 = msg["trajectory: at t = ".len()..]
            .split(' ')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(t > 1.0 && t < 2.5, "{msg}");
        // Folded: the circle passes close to the shoulder (θ2 near π).
        let (f, msg) = refused("[trajectory]\ncenter = [0.05, 0.0]\nradius = 0.04");
        assert_eq!(f, "trajectory");
        assert!(msg.contains("singularity at θ2 = π"), "{msg}");
    }
}
