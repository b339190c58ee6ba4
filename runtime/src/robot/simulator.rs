//! The simulated serial robot of a [`PlantSpec`]: M(q) q̈ + h(q, q̇) + D(q̇) = τ + d, integrated by
//! classical RK4 at a fixed step.
//!
//! M is the chain's mass matrix (CRBA, armature on the diagonal), h(q, q̇) = rnea(q, q̇, 0) its
//! Coriolis, centrifugal and gravity forces ([`tvsmc_core::chain`]), τ the applied input and d
//! the input disturbance (their sum is the `input` the functions below take). The joint friction
//! is D_i = b_i q̇_i (viscous, `viscous`) plus a Karnopp Coulomb term of level F_i (`coulomb`):
//!
//! - **Slipping**, |q̇_i| ≥ `stick_velocity`: F_i sgn q̇_i.
//! - **Stuck**, |q̇_i| < `stick_velocity`: whatever torque holds q̈_i = 0, as long as its magnitude
//!   does not exceed F_i (static level = Coulomb level); if it would, the joint slips with
//!   friction F_i sgn(holding torque), opposing the motion that starts.
//!
//! The joints are coupled through M, so the stuck set is resolved jointly, as the arm simulator
//! ([`crate::simulator`]) does for two joints: start with every joint inside the band stuck;
//! solve M_FF q̈_F = (τ + d − h − b q̇ − D_Coulomb)_F for the free joints F (q̈ = 0 on the stuck
//! ones, by LDLᵀ on the free block of M); the holding torque of a stuck joint i is then
//! (τ + d − h − b q̇)_i − Σ_{j∈F} M_ij q̈_j. Release the stuck joint whose holding torque exceeds
//! its level by the largest ratio, repeat: at most n + 1 solves. The model is a function of the
//! state alone (no hidden mode), so RK4 stays a fixed-step method on a piecewise-smooth field; a
//! stuck joint keeps its (in-band, tiny) velocity, a drift of at most `stick_velocity`.
//!
//! **Cost.** When no joint is inside the band (the common case), q̈ is the chain's forward
//! dynamics at the input less friction, f(x, τ + d − D(q̇)) ([`Plant::f`]: one pass for the body
//! transforms, RNEA for h, CRBA for M, LDLᵀ), one evaluation per RK4 stage. The stick–slip
//! resolution forms M and h separately and is out of line. The integrator's own buffers are
//! allocated once ([`Robot::new`]); the chain's dynamics return `Vec`s (they are the generic code
//! the gains are traced from): a step allocates inside them, 4 × 11 times for Panda, and costs
//! about four evaluations of f.

use super::PlantSpec;
use crate::law::sgn;
use tvsmc_core::chain::SerialChain;
use tvsmc_core::linalg::{ldlt_solve, Mat};
use tvsmc_core::plant::Plant;

/// The robot's dynamics and friction.
#[derive(Clone, Debug)]
struct Dynamics {
    model: SerialChain<f64>,
    coulomb: Vec<f64>,
    viscous: Vec<f64>,
    stick_velocity: f64,
}

/// The simulated robot and the buffers of its integrator.
#[derive(Clone, Debug)]
pub struct Robot {
    dynamics: Dynamics,
    /// RK4 stage derivatives k1 … k4 and the stage state, 2n each.
    k: [Vec<f64>; 4],
    y: Vec<f64>,
    /// The input at a stage time, the friction, and the input less friction, n each.
    input: Vec<f64>,
    friction: Vec<f64>,
    net: Vec<f64>,
}

impl Robot {
    /// The robot of `spec`.
    ///
    /// # Panics
    /// When `coulomb` or `viscous` does not have one value per joint.
    pub fn new(spec: &PlantSpec) -> Self {
        let n = spec.chain.dof();
        assert_eq!(spec.coulomb.len(), n, "plant.coulomb: one value per joint");
        assert_eq!(spec.viscous.len(), n, "plant.viscous: one value per joint");
        Robot {
            dynamics: Dynamics {
                model: spec.chain.model::<f64>(),
                coulomb: spec.coulomb.clone(),
                viscous: spec.viscous.clone(),
                stick_velocity: spec.stick_velocity,
            },
            k: std::array::from_fn(|_| vec![0.0; 2 * n]),
            y: vec![0.0; 2 * n],
            input: vec![0.0; n],
            friction: vec![0.0; n],
            net: vec![0.0; n],
        }
    }

    /// Number of joints n.
    pub fn dof(&self) -> usize {
        self.dynamics.model.dof()
    }

    /// The chain's dynamics (f64).
    pub fn model(&self) -> &SerialChain<f64> {
        &self.dynamics.model
    }

    /// (q̈, D): the acceleration for the state x = (q, q̇) under `input` = τ + d (n values), and
    /// the friction D(q̇) acting (viscous plus Karnopp Coulomb).
    pub fn acceleration(&self, x: &[f64], input: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let n = self.dof();
        let (mut qdd, mut friction, mut net) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        self.dynamics
            .acceleration(x, input, &mut qdd, &mut friction, &mut net);
        (qdd, friction)
    }

    /// One classical RK4 step of length `h` from time `t`, in place on x = (q, q̇); `input(s, u)`
    /// writes τ + d at time s into u (n values): the held control input plus the disturbance,
    /// evaluated once at each of the stage times t, t + h/2, t + h.
    pub fn rk4_step(
        &mut self,
        x: &mut [f64],
        t: f64,
        h: f64,
        mut input: impl FnMut(f64, &mut [f64]),
    ) {
        let Robot {
            dynamics,
            k,
            y,
            input: u,
            friction,
            net,
        } = self;
        let n = dynamics.model.dof();
        let [k1, k2, k3, k4] = k;
        // ẋ = (q̇, q̈) at the stage state `s` into `out`.
        let mut stage = |s: &[f64], u: &[f64], out: &mut [f64]| {
            let (qd, qdd) = out.split_at_mut(n);
            qd.copy_from_slice(&s[n..]);
            dynamics.acceleration(s, u, qdd, friction, net);
        };
        let axpy = |y: &mut [f64], x: &[f64], k: &[f64], a: f64| {
            for ((y, x), k) in y.iter_mut().zip(x).zip(k) {
                *y = x + a * k;
            }
        };
        input(t, u);
        stage(x, u, k1);
        axpy(y, x, k1, h / 2.0);
        input(t + h / 2.0, u);
        stage(y, u, k2);
        axpy(y, x, k2, h / 2.0);
        stage(y, u, k3);
        axpy(y, x, k3, h);
        input(t + h, u);
        stage(y, u, k4);
        for i in 0..2 * n {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
}

impl Dynamics {
    fn dof(&self) -> usize {
        self.model.dof()
    }

    /// q̈ into `qdd` and D(q̇) into `friction`; `net` is scratch (n values).
    fn acceleration(
        &self,
        x: &[f64],
        input: &[f64],
        qdd: &mut [f64],
        friction: &mut [f64],
        net: &mut [f64],
    ) {
        let n = self.dof();
        let qd = &x[n..];
        if qd.iter().any(|v| v.abs() < self.stick_velocity) {
            return self.stick_slip(x, input, qdd, friction);
        }
        for i in 0..n {
            friction[i] = self.viscous[i] * qd[i] + self.coulomb[i] * sgn(qd[i]);
            net[i] = input[i] - friction[i];
        }
        qdd.copy_from_slice(&self.model.f(x, net)[n..]);
    }

    /// Karnopp's stick–slip resolution when a joint is inside the band (see the module docs).
    #[cold]
    #[inline(never)]
    fn stick_slip(&self, x: &[f64], input: &[f64], qdd: &mut [f64], friction: &mut [f64]) {
        let n = self.dof();
        let (q, qd) = x.split_at(n);
        let m = self.model.mass(q);
        let h = self.model.bias(q, qd);
        // The net input before Coulomb friction; the Coulomb friction of each joint (slipping:
        // F sgn q̇; stuck: its holding torque, set below; released in the band: F sgn(hold)).
        let net: Vec<f64> = (0..n)
            .map(|i| input[i] - h[i] - self.viscous[i] * qd[i])
            .collect();
        let mut coulomb: Vec<f64> = (0..n).map(|i| self.coulomb[i] * sgn(qd[i])).collect();
        let mut stuck: Vec<bool> = qd.iter().map(|v| v.abs() < self.stick_velocity).collect();
        for _ in 0..=n {
            let free: Vec<usize> = (0..n).filter(|&i| !stuck[i]).collect();
            let mff = Mat::from_fn(free.len(), free.len(), |a, b| m.get(free[a], free[b]));
            let rhs: Vec<f64> = free.iter().map(|&i| net[i] - coulomb[i]).collect();
            qdd.fill(0.0);
            for (&i, a) in free.iter().zip(ldlt_solve(&mff, &rhs)) {
                qdd[i] = a;
            }
            // The stuck joint whose holding torque exceeds its level by the largest ratio.
            let mut worst: Option<(usize, f64)> = None;
            for i in (0..n).filter(|&i| stuck[i]) {
                let hold = net[i] - free.iter().map(|&j| m.get(i, j) * qdd[j]).sum::<f64>();
                coulomb[i] = hold;
                if hold.abs() > self.coulomb[i] {
                    let ratio = if self.coulomb[i] > 0.0 {
                        hold.abs() / self.coulomb[i]
                    } else {
                        f64::INFINITY
                    };
                    if worst.is_none_or(|(_, r)| ratio > r) {
                        worst = Some((i, ratio));
                    }
                }
            }
            let Some((i, _)) = worst else {
                for i in 0..n {
                    friction[i] = coulomb[i] + self.viscous[i] * qd[i];
                }
                return;
            };
            stuck[i] = false;
            coulomb[i] = self.coulomb[i] * sgn(coulomb[i]);
        }
        unreachable!("at most n joints can be released")
    }
}
