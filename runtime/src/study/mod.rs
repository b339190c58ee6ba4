//! Building blocks of `tvsmc study` (issue 14): a Monte Carlo robustness study that runs every
//! tvsmc law and every baseline on the same randomly perturbed plants and compares them run by
//! run.
//!
//! A study draws N [`draw::Draw`]s (what goes wrong in one run: model error of mass and
//! inertia, a tip payload, Coulomb and viscous friction, a scaled input disturbance, encoder
//! quantization with the velocity estimated from it, one tick of delay, an initial offset),
//! simulates every law on each, reduces each simulation to a [`report::RunMetrics`], summarizes
//! the runs per law and compares the laws pairwise ([`stats`]), and writes the tables and the
//! figures ([`report`], [`plot`]).
//!
//! This module holds only the parts that do not depend on how a law or a simulator is called:
//!
//! | submodule | issue 14 item |
//! |---|---|
//! | [`draw`] | "Monte Carlo over what goes wrong in practice, each with a documented default range"; "encoder quantization … and velocity from the quantized positions"; "one control tick of delay; initial offset"; "results identical for any thread count (seeded per run)" |
//! | [`stats`] | "per law: median, p95, worst, divergence rate"; "a paired statistic (e.g. the fraction of runs in which law X beats law Y, with a confidence interval)" |
//! | [`report`] | "`runs.csv` (one row per run and law …)", "`summary.md` / `summary.csv`", "the summary names the winner per metric and says by how much"; "same seed → same bytes" |
//! | [`plot`] | "box plots (PNG + SVG) of error and chattering per law" |
//!
//! Not here (they need the laws and the simulator): the baselines, the per-run simulation and
//! its metrics, the `rayon` loop, the progress bar, Ctrl-C, the `tvsmc study` command and its
//! `tvsmc bench` figure.

pub mod draw;
pub mod plot;
pub mod report;
pub mod run;
pub mod stats;
