//! From the `[sliding]` and `[pole_placement]` sections to the law object that runs: the one
//! place that knows both the TOML schema and the laws' constructors (for the arm's config and a
//! robot's alike).

use super::{levant_gains, Config, DiscretizationKind, LawKind, ReachingKind};
use crate::baseline::{Baseline, BaselineKind};
use crate::law::{
    ContinuousSmc, DiscreteSmc, Law, LawError, PolePlacement, Precision, SinglePrecision,
    SuperTwisting,
};
use tvsmc_controller as controller;

/// The `[sliding]` values of m channels (one entry per channel in each slice).
pub(crate) struct SlidingGains<'a> {
    pub law: LawKind,
    pub s0: &'a [f64],
    pub q: &'a [f64],
    pub k: &'a [f64],
    pub boundary_layer: &'a [f64],
    pub eta: &'a [f64],
    pub xi0: &'a [f64],
    pub sample_period: f64,
    pub lipschitz: &'a [f64],
    pub k1: Option<&'a [f64]>,
    pub k2: Option<&'a [f64]>,
    pub discretization: DiscretizationKind,
    pub residual_gain: f64,
    pub reaching: ReachingKind,
}

impl SlidingGains<'_> {
    /// These values as the controller crate's [`controller::LawParams`] of M channels, `None`
    /// for a baseline or when the config does not have M channels.
    pub(crate) fn law_params<const M: usize>(&self) -> Option<controller::LawParams<M>> {
        let a = |v: &[f64]| <[f64; M]>::try_from(v).ok();
        Some(match self.law {
            LawKind::None => controller::LawParams::PolePlacement,
            LawKind::Continuous => controller::LawParams::Continuous {
                s0: a(self.s0)?,
                q: a(self.q)?,
                k: a(self.k)?,
                boundary_layer: a(self.boundary_layer)?,
            },
            LawKind::Discrete => controller::LawParams::Discrete {
                xi0: a(self.xi0)?,
                eta: a(self.eta)?,
                sample_period: self.sample_period,
            },
            LawKind::SuperTwisting => {
                let (k1, k2) = self.twisting_gains();
                controller::LawParams::SuperTwisting {
                    xi0: a(self.xi0)?,
                    k1: a(&k1)?,
                    k2: a(&k2)?,
                    sample_period: self.sample_period,
                    residual_gain: self.residual_gain,
                    discretization: self.discretization.law(),
                    reaching: self.reaching.law(),
                }
            }
            LawKind::ComputedTorque | LawKind::SlotineLi | LawKind::Pid => return None,
        })
    }

    /// The super-twisting gains (k1, k2) per channel: as given, or Levant's from L.
    pub(crate) fn twisting_gains(&self) -> (Vec<f64>, Vec<f64>) {
        let levant: Vec<(f64, f64)> = self.lipschitz.iter().map(|l| levant_gains(*l)).collect();
        (
            self.k1
                .map_or_else(|| levant.iter().map(|g| g.0).collect(), <[f64]>::to_vec),
            self.k2
                .map_or_else(|| levant.iter().map(|g| g.1).collect(), <[f64]>::to_vec),
        )
    }

    /// The law these values ask for, with `alpha` (one pair per channel) for A*; a baseline
    /// is built by `baseline` (it needs the design model and the reference, which the caller
    /// has) and always runs in f64.
    pub(crate) fn law_in(
        &self,
        alpha: &[[f64; 2]],
        precision: Precision,
        baseline: impl FnOnce(BaselineKind) -> Box<dyn Law + Send>,
    ) -> Result<Box<dyn Law + Send>, LawError> {
        if let Some(kind) = self.law.baseline() {
            return Ok(baseline(kind));
        }
        Ok(match (precision, self.law) {
            (Precision::F64, LawKind::None) => Box::new(PolePlacement::with_channels(alpha.len())),
            (Precision::F64, LawKind::Continuous) => Box::new(ContinuousSmc::from_slices(
                alpha,
                self.s0,
                self.q,
                self.k,
                self.boundary_layer,
            )),
            (Precision::F64, LawKind::Discrete) => Box::new(DiscreteSmc::from_slices(
                alpha,
                self.xi0,
                self.eta,
                self.sample_period,
            )?),
            (Precision::F64, LawKind::SuperTwisting) => {
                let (k1, k2) = self.twisting_gains();
                Box::new(
                    SuperTwisting::from_slices(
                        alpha,
                        self.xi0,
                        (&k1, &k2),
                        self.sample_period,
                        self.discretization.law(),
                    )?
                    .with_residual_gain(self.residual_gain)?
                    .with_reaching(self.reaching.law()),
                )
            }
            (Precision::F32, LawKind::SuperTwisting) => {
                let (k1, k2) = self.twisting_gains();
                Box::new(SinglePrecision::new(
                    controller::SuperTwisting::<Vec<_>, Vec<f32>>::from_slices(
                        alpha,
                        self.xi0,
                        (&k1, &k2),
                        self.sample_period,
                        self.discretization.law(),
                    )?
                    .with_residual_gain(self.residual_gain)?
                    .with_reaching(self.reaching.law()),
                ))
            }
            (Precision::F32, LawKind::None) => Box::new(SinglePrecision::new(
                controller::PolePlacement::<Vec<f32>>::with_channels(alpha.len()),
            )),
            (Precision::F32, LawKind::Continuous) => {
                Box::new(SinglePrecision::new(controller::ContinuousSmc::<
                    Vec<_>,
                    Vec<f32>,
                >::from_slices(
                    alpha,
                    self.s0,
                    self.q,
                    self.k,
                    self.boundary_layer,
                )))
            }
            (Precision::F32, LawKind::Discrete) => {
                Box::new(SinglePrecision::new(controller::DiscreteSmc::<
                    Vec<_>,
                    Vec<f32>,
                >::from_slices(
                    alpha,
                    self.xi0,
                    self.eta,
                    self.sample_period,
                )?))
            }
            (_, LawKind::ComputedTorque | LawKind::SlotineLi | LawKind::Pid) => {
                unreachable!("a baseline is built by the caller's closure, above")
            }
        })
    }
}

impl Config {
    /// The `[sliding]` section as slices.
    pub(crate) fn sliding_gains(&self) -> SlidingGains<'_> {
        let s = &self.sliding;
        SlidingGains {
            law: s.law,
            s0: &s.s0,
            q: &s.q,
            k: &s.k,
            boundary_layer: &s.boundary_layer,
            eta: &s.eta,
            xi0: &s.xi0,
            sample_period: s.sample_period,
            lipschitz: &s.lipschitz,
            k1: s.k1.as_ref().map(|k| k.as_slice()),
            k2: s.k2.as_ref().map(|k| k.as_slice()),
            discretization: s.discretization,
            residual_gain: s.residual_gain,
            reaching: s.reaching,
        }
    }

    /// The law this config asks for (`[sliding] law`, with `[pole_placement] alpha` for A*),
    /// one channel per entry of `alpha`.
    pub fn law(&self) -> Result<Box<dyn Law + Send>, LawError> {
        self.law_in(Precision::F64)
    }

    /// [`Config::law`] run in `precision` (a baseline runs in f64 whatever `precision`).
    pub fn law_in(&self, precision: Precision) -> Result<Box<dyn Law + Send>, LawError> {
        let alpha = &self.pole_placement.alpha;
        self.sliding_gains().law_in(alpha, precision, |kind| {
            let model = self.model_params().model::<f64>();
            Box::new(Baseline::new(kind, model, self.circle(), alpha))
        })
    }
}
