//! The controllers an engineer would write instead of tvsmc, beside its laws: same [`Law`]
//! interface, same control tick, same torque limits and friction feed-forward (the run loop
//! applies τ = u* + Δu (+ F̂ sgn q̇*), clipped). Each is built on the design model (`P`, any
//! [`Mechanical`] plant: the paper's arm in closed form, a URDF chain by RNEA) and the joint
//! reference (`R`), and reports Δu = τ − u*(t).
//!
//! With e = q − q*, ė = q̇ − q̇* (from Δx) and ID(q, q̇, q̈) = M̂(q) q̈ + Ĉ(q, q̇) q̇ + ĝ(q) the
//! design model's inverse dynamics:
//!
//! - **Computed torque with PD** ([`BaselineKind::ComputedTorque`]):
//!   τ = M̂(q)(q̈* − K_d ė − K_p e) + ĥ(q, q̇) = ID(q, q̇, q̈* − K_d ė − K_p e), with K_p = α0 and
//!   K_d = α1 of each joint's `[pole_placement] alpha`, so that its nominal error dynamics
//!   ë + α1 ė + α0 e = 0 has the poles the tvsmc laws place.
//! - **Slotine–Li** ([`BaselineKind::SlotineLi`]): s = ė + Λ_s e, q̇_r = q̇* − Λ_s e,
//!   q̈_r = q̈* − Λ_s ė, τ = M̂(q) q̈_r + Ĉ(q, q̇) q̇_r + ĝ(q) − K s, Ĉ the Christoffel matrix (the
//!   one with Ṁ − 2Ĉ skew-symmetric, which the passivity proof needs). Ĉ(q, q̇) q̇_r is computed
//!   without forming Ĉ: the velocity term Γ(v, w) = Ĉ(q, v) w is symmetric and bilinear, so
//!   Γ(q̇, q̇_r) = ¼[ID(q, q̇ + q̇_r, 0) − ID(q, q̇ − q̇_r, 0)] (polarization; ĝ cancels), and
//!   M̂ q̈_r + ĝ = ID(q, 0, q̈_r): three inverse-dynamics passes (closed form for the arm, RNEA for
//!   a chain). Tuning: Λ_s = α1/2 (1/s) and K = diag(α1/2 · M̂_ii(q*(0))) (N·m·s/rad), so the
//!   nominal loop M̂ ṡ + (Ĉ + K) s = 0, ė = −Λ_s e + s has its poles near −α1/2, −α1/2: those
//!   of α when α0 = α1²/4, as the default (100, 20) is.
//! - **PID with gravity compensation** ([`BaselineKind::Pid`]), independent joints:
//!   τ = ĝ(q) − K_p e − K_i ∫e dt − K_d ė. Tuning rule: each joint as the double integrator
//!   m_i q̈_i = τ_i with m_i = M̂_ii(q*(0)), the PID's three poles all at −ω, ω = √α0 (the tvsmc
//!   loop's natural frequency): K_p = 3ω² m_i, K_i = ω³ m_i, K_d = 3ω m_i. The integral is the
//!   rectangle rule over the control ticks (e at tick k times t_k − t_(k−1)); no anti-windup.
//!
//! Units (revolute joint): e in rad, K_p in N·m/rad, K_d and K in N·m·s/rad, K_i in N·m/(rad·s),
//! Λ_s in 1/s. σ is reported as Slotine–Li's s (rad/s), 0 for the others; v as 0.

use crate::gains::Gains;
use crate::law::{Law, LawOutput};
use tvsmc_core::jet::Jet;
use tvsmc_core::plant::Mechanical;
use tvsmc_core::reference::JointReference;

/// Which baseline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaselineKind {
    /// Computed torque with PD, K_p = α0, K_d = α1.
    ComputedTorque,
    /// Slotine–Li's passivity-based sliding controller.
    SlotineLi,
    /// PID with gravity compensation, independent joints.
    Pid,
}

impl BaselineKind {
    /// The name in reports and in `[sliding] law`.
    pub fn name(self) -> &'static str {
        match self {
            BaselineKind::ComputedTorque => "computed torque",
            BaselineKind::SlotineLi => "Slotine-Li",
            BaselineKind::Pid => "PID + gravity compensation",
        }
    }
}

/// Per-joint gains of a baseline (n values each; the unused ones are 0).
#[derive(Clone, Debug, PartialEq)]
pub struct BaselineGains {
    /// K_p: computed torque α0 (1/s², an acceleration gain); PID N·m/rad.
    pub kp: Vec<f64>,
    /// K_d: computed torque α1 (1/s); PID N·m·s/rad.
    pub kd: Vec<f64>,
    /// PID K_i, N·m/(rad·s).
    pub ki: Vec<f64>,
    /// Slotine–Li Λ_s, 1/s.
    pub lambda: Vec<f64>,
    /// Slotine–Li K, N·m·s/rad.
    pub k: Vec<f64>,
}

impl BaselineGains {
    /// The documented tuning rules (module doc) from each joint's α = [α0, α1] and the design
    /// model's mass-matrix diagonal at the reference's start.
    pub fn from_rule(kind: BaselineKind, alpha: &[[f64; 2]], m_diag: &[f64]) -> Self {
        let n = alpha.len();
        let zero = vec![0.0; n];
        let mut g = BaselineGains {
            kp: zero.clone(),
            kd: zero.clone(),
            ki: zero.clone(),
            lambda: zero.clone(),
            k: zero,
        };
        for i in 0..n {
            let [a0, a1] = alpha[i];
            match kind {
                BaselineKind::ComputedTorque => {
                    g.kp[i] = a0;
                    g.kd[i] = a1;
                }
                BaselineKind::SlotineLi => {
                    g.lambda[i] = a1 / 2.0;
                    g.k[i] = a1 / 2.0 * m_diag[i];
                }
                BaselineKind::Pid => {
                    let w = a0.sqrt();
                    g.kp[i] = 3.0 * w * w * m_diag[i];
                    g.ki[i] = w * w * w * m_diag[i];
                    g.kd[i] = 3.0 * w * m_diag[i];
                }
            }
        }
        g
    }
}

/// A baseline controller on the design model `P` along the reference `R`.
#[derive(Clone, Debug)]
pub struct Baseline<P, R> {
    kind: BaselineKind,
    model: P,
    reference: R,
    gains: BaselineGains,
    /// PID: ∫e dt per joint, rad·s, and the time of the last tick.
    integral: Vec<f64>,
    last_t: Option<f64>,
}

/// Ĉ(q, v) w for the Christoffel Ĉ of `model`, by polarization of its velocity term:
/// ¼[ID(q, v + w, 0) − ID(q, v − w, 0)] (module doc).
pub fn coriolis_times<P: Mechanical<f64>>(model: &P, q: &[f64], v: &[f64], w: &[f64]) -> Vec<f64> {
    let n = q.len();
    let zero = vec![0.0; n];
    let plus: Vec<f64> = (0..n).map(|i| v[i] + w[i]).collect();
    let minus: Vec<f64> = (0..n).map(|i| v[i] - w[i]).collect();
    let hp = model.inverse_dynamics(q, &plus, &zero);
    let hm = model.inverse_dynamics(q, &minus, &zero);
    (0..n).map(|i| 0.25 * (hp[i] - hm[i])).collect()
}

/// q*(t), q̇*(t), q̈*(t) of `reference`.
fn reference_at<R: JointReference<f64>>(reference: &R, t: f64) -> [Vec<f64>; 3] {
    let jets = reference.joints::<3>(Jet::variable(t));
    [0, 1, 2].map(|k| jets.iter().map(|j| j.derivative(k)).collect())
}

impl<P: Mechanical<f64>, R: JointReference<f64>> Baseline<P, R> {
    /// `kind` with the gains of the tuning rule (module doc) from `alpha` (one [α0, α1] per
    /// joint) and M̂(q*(0)).
    ///
    /// # Panics
    /// When `alpha` does not have one pair per joint of the model and the reference.
    pub fn new(kind: BaselineKind, model: P, reference: R, alpha: &[[f64; 2]]) -> Self {
        let n = model.dof();
        assert_eq!(reference.dof(), n, "reference and model joints");
        assert_eq!(alpha.len(), n, "one α per joint");
        let [q0, ..] = reference_at(&reference, 0.0);
        let m = model.mass_matrix(&q0);
        let diag: Vec<f64> = (0..n).map(|i| m.get(i, i)).collect();
        let gains = BaselineGains::from_rule(kind, alpha, &diag);
        Self::with_gains(kind, model, reference, gains)
    }

    /// `kind` with the given gains.
    pub fn with_gains(kind: BaselineKind, model: P, reference: R, gains: BaselineGains) -> Self {
        let n = model.dof();
        Baseline {
            kind,
            model,
            reference,
            gains,
            integral: vec![0.0; n],
            last_t: None,
        }
    }

    /// The gains in use.
    pub fn gains(&self) -> &BaselineGains {
        &self.gains
    }

    /// τ at time t for the state x = x* + Δx (n joints: Δx = (e, ė)).
    pub fn torque(&mut self, t: f64, dx: &[f64]) -> Vec<f64> {
        let n = self.model.dof();
        let [qs, qds, qdds] = reference_at(&self.reference, t);
        let (e, ed) = dx.split_at(n);
        let q: Vec<f64> = (0..n).map(|i| qs[i] + e[i]).collect();
        let qd: Vec<f64> = (0..n).map(|i| qds[i] + ed[i]).collect();
        let zero = vec![0.0; n];
        let g = &self.gains;
        match self.kind {
            BaselineKind::ComputedTorque => {
                let a: Vec<f64> = (0..n)
                    .map(|i| qdds[i] - g.kd[i] * ed[i] - g.kp[i] * e[i])
                    .collect();
                self.model.inverse_dynamics(&q, &qd, &a)
            }
            BaselineKind::SlotineLi => {
                let qd_r: Vec<f64> = (0..n).map(|i| qds[i] - g.lambda[i] * e[i]).collect();
                let qdd_r: Vec<f64> = (0..n).map(|i| qdds[i] - g.lambda[i] * ed[i]).collect();
                let mg = self.model.inverse_dynamics(&q, &zero, &qdd_r);
                let c = coriolis_times(&self.model, &q, &qd, &qd_r);
                (0..n)
                    .map(|i| mg[i] + c[i] - g.k[i] * (ed[i] + g.lambda[i] * e[i]))
                    .collect()
            }
            BaselineKind::Pid => {
                let dt = self.last_t.map_or(0.0, |last| t - last);
                self.last_t = Some(t);
                let grav = self.model.inverse_dynamics(&q, &zero, &zero);
                (0..n)
                    .map(|i| {
                        self.integral[i] += e[i] * dt;
                        grav[i] - g.kp[i] * e[i] - g.ki[i] * self.integral[i] - g.kd[i] * ed[i]
                    })
                    .collect()
            }
        }
    }
}

impl<P: Mechanical<f64>, R: JointReference<f64>> Law for Baseline<P, R> {
    fn channels(&self) -> usize {
        self.model.dof()
    }
    fn control(&mut self, t: f64, g: &Gains, dx: &[f64], out: &mut LawOutput) {
        let n = self.model.dof();
        assert_eq!(g.dims(), (2 * n, n), "gains for a baseline of {n} joints");
        assert_eq!(dx.len(), 2 * n, "Δx for a baseline of {n} joints");
        let tau = self.torque(t, dx);
        for i in 0..n {
            out.du[i] = tau[i] - g.us()[i];
            out.v[i] = 0.0;
            out.sigma[i] = match self.kind {
                BaselineKind::SlotineLi => dx[n + i] + self.gains.lambda[i] * dx[i],
                _ => 0.0,
            };
        }
    }
    fn reset(&mut self) {
        self.integral.fill(0.0);
        self.last_t = None;
    }
    fn name(&self) -> &'static str {
        self.kind.name()
    }

    /// A baseline takes the observer's state, not its d̂.
    fn compensated(&self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual64;
    use tvsmc_core::arm::ArmParams;
    use tvsmc_core::reference::Circle;

    /// zᵀ(Ṁ − 2Ĉ)z = 0 for the Christoffel Ĉ (Ṁ by a dual number along q̇), and Ĉ(q, q̇)q̇
    /// is the model's velocity term.
    fn check_christoffel<P: Mechanical<f64>>(p: &P, q: &[f64], v: &[f64], z: &[f64]) {
        let n = q.len();
        let qd: Vec<Dual64> = (0..n).map(|i| Dual64::new(q[i], v[i])).collect();
        let mdot = p.mass_matrix(&qd);
        let zmz: f64 = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| z[i] * mdot.get(i, j).eps * z[j])
            .sum();
        let cz = coriolis_times(p, q, v, z);
        let zcz: f64 = (0..n).map(|i| z[i] * cz[i]).sum();
        let scale = zmz.abs().max(zcz.abs()).max(1e-12);
        assert!((zmz - 2.0 * zcz).abs() < 1e-10 * scale, "{zmz} vs 2·{zcz}");
        let zero = vec![0.0; n];
        let h = p.inverse_dynamics(q, v, &zero);
        let g = p.inverse_dynamics(q, &zero, &zero);
        let cv = coriolis_times(p, q, v, v);
        for i in 0..n {
            assert!((cv[i] - (h[i] - g[i])).abs() < 1e-10 * (1.0 + h[i].abs()));
        }
    }

    #[test]
    fn polarized_velocity_term_is_the_christoffel_coriolis_matrix() {
        let arm = ArmParams::paper().model::<f64>();
        let mut rng = tvsmc_core::sample::Rng(7);
        for _ in 0..20 {
            let r = |rng: &mut tvsmc_core::sample::Rng| [0, 1].map(|_| 2.0 * rng.next());
            let (q, v, z) = (r(&mut rng), r(&mut rng), r(&mut rng));
            check_christoffel(&arm, &q, &v, &z);
        }
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/panda.urdf");
        let panda = tvsmc_urdf::parse_file(path, "panda_link8", &Default::default()).unwrap();
        let chain = panda.chain.model::<f64>();
        for _ in 0..10 {
            let r = |rng: &mut tvsmc_core::sample::Rng| -> Vec<f64> {
                (0..7).map(|_| 1.5 * rng.next()).collect()
            };
            let (q, v, z) = (r(&mut rng), r(&mut rng), r(&mut rng));
            check_christoffel(&chain, &q, &v, &z);
        }
        // Not zero: the check above is not vacuous.
        let (q, v, z) = ([0.3, 0.9], [1.0, -0.5], [0.7, 0.2]);
        let cz = coriolis_times(&arm, &q, &v, &z);
        assert!(cz.iter().any(|c| c.abs() > 1e-3), "{cz:?}");
    }

    #[test]
    fn computed_torque_on_the_nominal_model_is_the_reference_input_at_zero_error() {
        let arm = ArmParams::paper().model::<f64>();
        let circle = Circle::paper();
        for kind in [
            BaselineKind::ComputedTorque,
            BaselineKind::SlotineLi,
            BaselineKind::Pid,
        ] {
            let mut b = Baseline::new(kind, arm, circle, &[[100.0, 20.0]; 2]);
            let [q, qd, qdd] = reference_at(&circle, 0.7);
            let want = arm.inverse_dynamics(&q, &qd, &qdd);
            let tau = b.torque(0.7, &[0.0; 4]);
            for i in 0..2 {
                match kind {
                    // PID at zero error is gravity compensation only (the arm is horizontal).
                    BaselineKind::Pid => assert!(tau[i].abs() < 1e-12, "{tau:?}"),
                    _ => assert!((tau[i] - want[i]).abs() < 1e-9 * (1.0 + want[i].abs())),
                }
            }
        }
    }
}
