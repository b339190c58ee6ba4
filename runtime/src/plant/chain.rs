//! The simulated serial robot of a [`ChainSpec`]: M(q) q̈ + h(q, q̇) + D(q̇) = τ + d, integrated by
//! the RK4 driver ([`super::rk4`]).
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
//! The joints are coupled through M, so the stuck set is resolved jointly, as the arm
//! ([`super::arm`]) does for two joints: start with every joint inside the band stuck;
//! solve M_FF q̈_F = (τ + d − h − b q̇ − D_Coulomb)_F for the free joints F (q̈ = 0 on the stuck
//! ones, by LDLᵀ on the free block of M); the holding torque of a stuck joint i is then
//! (τ + d − h − b q̇)_i − Σ_{j∈F} M_ij q̈_j. Release the stuck joint whose holding torque exceeds
//! its level by the largest ratio, repeat: at most n + 1 solves. The model is a function of the
//! state alone (no hidden mode), so RK4 stays a fixed-step method on a piecewise-smooth field; a
//! stuck joint keeps its (in-band, tiny) velocity, a drift of at most `stick_velocity`.
//!
//! **Cost.** When no joint is inside the band (the common case), q̈ is the chain's forward
//! dynamics at the input less friction, f(x, τ + d − D(q̇)) ([`tvsmc_core::plant::Plant::f`]: one pass for the body
//! transforms, RNEA for h, CRBA for M, LDLᵀ), one evaluation per RK4 stage. The stick–slip
//! resolution forms M and h separately and is out of line. A shipped robot compiled in gives its
//! generated `forward_dynamics` instead ([`Chain::with_compiled`]: about a third of the cost,
//! no allocation). The plant's own buffers are
//! allocated once ([`Chain::new`]); the chain's dynamics return `Vec`s (they are the generic code
//! the gains are traced from): a step allocates inside them, 4 × 11 times for Panda, and costs
//! about four evaluations of f.

use super::{JointKind, Plant};
use crate::law::sgn;
use crate::recording::Columns;
use tvsmc_core::chain::{ChainParams, SerialChain};
use tvsmc_core::layout::chain_inertia;
use tvsmc_core::linalg::{ldlt_solve, Mat};
use tvsmc_core::plant::Plant as _;

/// The simulated robot's parameters: its chain (the URDF's, with the `[plant]` mismatch applied:
/// payload, mass scale, armature) and its joint friction.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainSpec {
    pub chain: ChainParams,
    /// Coulomb friction level per joint (N·m or N), Karnopp stick–slip below `stick_velocity`.
    pub coulomb: Vec<f64>,
    /// Viscous friction per joint (N·m·s/rad or N·s/m).
    pub viscous: Vec<f64>,
    /// Karnopp zero-velocity band, rad/s or m/s.
    pub stick_velocity: f64,
}

/// A compiled forward dynamics `qdd = f(x, u, inertia)` (the generated `forward_dynamics` of a
/// shipped robot behind slices: x = (q, q̇), u the joint input, `inertia` in the layout of
/// [`tvsmc_core::layout::chain_inertia`]).
pub type ForwardDynamics = fn(x: &[f64], u: &[f64], inertia: &[f64], qdd: &mut [f64]);

/// A compiled forward dynamics and the chain it was generated for (its kinematics; the
/// inertials are the input).
#[derive(Clone, Debug)]
pub struct CompiledDynamics {
    pub f: ForwardDynamics,
    pub chain: ChainParams,
}

/// The robot's dynamics and friction.
#[derive(Clone, Debug)]
struct Dynamics {
    model: SerialChain<f64>,
    /// The compiled forward dynamics with this model's inertial parameters, when one for its
    /// kinematics is at hand ([`Chain::with_compiled`]).
    compiled: Option<(ForwardDynamics, Vec<f64>)>,
    coulomb: Vec<f64>,
    viscous: Vec<f64>,
    stick_velocity: f64,
}

/// The simulated robot and its buffers.
#[derive(Clone, Debug)]
pub struct Chain {
    dynamics: Dynamics,
    kinds: Vec<JointKind>,
    /// The friction and the input less friction, n each.
    friction: Vec<f64>,
    net: Vec<f64>,
}

impl Chain {
    /// The robot of `spec`.
    ///
    /// # Panics
    /// When `coulomb` or `viscous` does not have one value per joint.
    pub fn new(spec: &ChainSpec) -> Self {
        let n = spec.chain.dof();
        assert_eq!(spec.coulomb.len(), n, "plant.coulomb: one value per joint");
        assert_eq!(spec.viscous.len(), n, "plant.viscous: one value per joint");
        Chain {
            dynamics: Dynamics {
                model: spec.chain.model::<f64>(),
                compiled: None,
                coulomb: spec.coulomb.clone(),
                viscous: spec.viscous.clone(),
                stick_velocity: spec.stick_velocity,
            },
            kinds: spec.chain.links.iter().map(|l| l.kind).collect(),
            friction: vec![0.0; n],
            net: vec![0.0; n],
        }
    }

    /// [`Chain::new`] evaluating the forward dynamics (when no joint is in the stick band) by
    /// `compiled` instead of the generic code, when `compiled` was generated for the same
    /// kinematics (joint kinds, placements, axes, gravity); else as [`Chain::new`]. The two agree
    /// to rounding (`tests/generated_robots.rs`); the compiled one has the kinematics folded in.
    pub fn with_compiled(spec: &ChainSpec, compiled: Option<&CompiledDynamics>) -> Self {
        let mut chain = Self::new(spec);
        if let Some(c) = compiled.filter(|c| c.chain.kinematic_difference(&spec.chain).is_none()) {
            chain.dynamics.compiled = Some((c.f, chain_inertia(&chain.dynamics.model)));
        }
        chain
    }

    /// Whether [`Chain::with_compiled`] took the compiled forward dynamics.
    pub fn is_compiled(&self) -> bool {
        self.dynamics.compiled.is_some()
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
}

impl Plant for Chain {
    fn dof(&self) -> usize {
        self.dynamics.dof()
    }

    fn kind(&self, i: usize) -> JointKind {
        self.kinds[i]
    }

    fn columns(&self) -> Columns {
        Columns::CHAIN
    }

    /// The tip link's origin in the root frame.
    fn point(&self, q: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&self.dynamics.model.tip_position(q));
    }

    fn stage(&mut self, _start: &[f64], y: &[f64], input: &[f64], out: &mut [f64]) {
        let n = self.dof();
        let (qd, qdd) = out.split_at_mut(n);
        qd.copy_from_slice(&y[n..]);
        self.dynamics
            .acceleration(y, input, qdd, &mut self.friction, &mut self.net);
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
        match &self.compiled {
            Some((f, inertia)) => f(x, net, inertia, qdd),
            None => qdd.copy_from_slice(&self.model.f(x, net)[n..]),
        }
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
