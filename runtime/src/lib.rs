//! tvsmc runtime: the laws of §3 of the paper, and one run pipeline for any mechanical plant
//! (the paper's arm of §5 and URDF robots): plant → RK4 → run loop (reference → measurement →
//! law → torque limit → delay) → recording → metrics → summaries, figures and outputs, and the
//! robustness study on top. Every law consumes a [`gains::GainSource`], implemented by the
//! generated and the numeric path alike.
//!
//! | module | what |
//! |---|---|
//! | [`config`] | the TOML configs (the arm's and a `[robot]`'s), validated, with the CLI's messages |
//! | [`gains`], [`numeric_source`] | the gains A(t), B(t), T(t), D(t), Λ(t), x*, u* of a run |
//! | [`law`], [`baseline`] | the tvsmc laws and the baselines (computed torque, Slotine–Li, PID) |
//! | [`plant`] | the simulated plants ([`plant::arm`], [`plant::chain`]) and the RK4 driver |
//! | [`measurement`], [`disturbance`] | what the law sees (encoder, rate estimate, delay); d(t) |
//! | [`run`] | the one run loop, and the arm's and a robot's runs of it |
//! | [`recording`], [`metrics`] | what a run records (`trajectory.csv`) and its figures of merit |
//! | [`summary`], [`plot`], [`output`], [`atomic`] | summaries, figures, the run's files, atomic writes |
//! | [`scenarios`], [`claims`] | the paper's five experiments and its claims, checked |
//! | [`study`], [`check`], [`serve`] | `tvsmc study`, `tvsmc check`, `tvsmc serve` |
//!
//! [`plot`], [`output`] and [`study`] (plotters, png, rayon) are the default feature `full`; a
//! build script that only reads configs (tvsmc-build) goes without it.

pub mod atomic;
pub mod baseline;
pub mod check;
pub mod claims;
pub mod config;
pub mod control;
pub mod disturbance;
pub mod gains;
pub mod law;
pub mod measurement;
pub mod metrics;
pub mod numeric_source;
#[cfg(feature = "full")]
pub mod output;
pub mod plant;
#[cfg(feature = "full")]
pub mod plot;
pub mod recording;
pub mod run;
pub mod scenarios;
pub mod serve;
#[cfg(feature = "full")]
pub mod study;
pub mod summary;
