//! The simulated plant of a run: a mechanical system M(q) q̈ + h(q, q̇) + D(q̇) = τ + d with state
//! x = (q, q̇), behind one interface ([`Plant`]) that the run loop (`crate::run`) and the RK4
//! driver ([`rk4::Rk4`]) drive for every plant:
//!
//! - [`arm::Arm`]: the paper's 2-link arm (56)–(57), closed-form M and C, Karnopp friction solved
//!   in closed form for two joints, and (sin, cos) θ2 carried from stage to stage;
//! - [`chain::Chain`]: a serial chain from a URDF, CRBA + LDLᵀ, Karnopp friction for n joints.
//!
//! Both are their own (`[plant]`) parameters, possibly different from the design model.

pub mod arm;
pub mod chain;
pub mod rk4;

use crate::recording::Columns;
pub use tvsmc_core::chain::JointKind;

/// A simulated mechanical plant, as the RK4 driver and the run loop see it.
///
/// The driver calls, for each step of length h from x: [`Plant::stage`] at the four RK4 stage
/// states (the first is x itself), then [`Plant::stepped`] with the start and the end state. The
/// run loop calls [`Plant::begin_tick`] before the steps of each control period. A plant may keep
/// what it can hand on between these calls (the arm's sin/cos θ2); its state is x alone.
pub trait Plant {
    /// Number of joints n (x has 2n entries).
    fn dof(&self) -> usize;

    /// Whether joint i (from 0) is revolute (rad, N·m) or prismatic (m, N).
    fn kind(&self, i: usize) -> JointKind;

    /// The names of the recorded columns (`crate::recording`).
    fn columns(&self) -> Columns;

    /// The task-space point of configuration q, m (the arm's end point (X, Y), a chain's tip
    /// (x, y, z) in the root frame), into `out`.
    fn point(&self, q: &[f64], out: &mut [f64]);

    /// ẋ = (q̇, q̈) at the stage state `y` of the step that starts at `start`, under `input` =
    /// τ + d (n values), into `out` (2n values).
    fn stage(&mut self, start: &[f64], y: &[f64], input: &[f64], out: &mut [f64]);

    /// The step that started at `start` ended at `end`.
    fn stepped(&mut self, _start: &[f64], _end: &[f64]) {}

    /// A control period starts at state x (its steps follow).
    fn begin_tick(&mut self, _x: &[f64]) {}
}
