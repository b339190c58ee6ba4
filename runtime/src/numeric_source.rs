//! The numeric path as a [`GainSource`]: `tvsmc_core` evaluated on f64 jets at run time.
//!
//! Slower than the generated path but general and independent of the build: it is the
//! reference the generated code is checked against, and `--path numeric` runs any law on it.
//! It allocates inside `tvsmc_core` (its matrices and jets are `Vec`-backed), unlike the
//! generated path; [`GainSource::gains_into`] itself only copies into the caller's buffer.

use crate::gains::{GainError, GainSource, Gains};
use tvsmc_core::arm::{ArmModel, ArmParams};
use tvsmc_core::linalg::Mat;
use tvsmc_core::numeric::{
    analyze, check_design, closed_form_at, gains_at, r_at, GainsAt, RowsMethod, Structure,
};
use tvsmc_core::placement::Design;
use tvsmc_core::plant::Mechanical;
use tvsmc_core::reference::{Circle, JointReference};

/// Gains of a mechanical plant `P` along a joint reference `R`, computed numerically: by
/// default the paper's arm along its circle.
#[derive(Clone, Debug)]
pub struct NumericSource<P = ArmModel<f64>, R = Circle<f64>> {
    model: P,
    reference: R,
    design: Design<f64>,
    structure: Structure,
    /// Gains by the closed form of a mechanical plant ([`closed_form_at`]) rather than the
    /// recursion on jets ([`gains_at`]).
    closed_form: bool,
}

impl NumericSource {
    /// The paper's arm along a circle: STEP 1 and the elimination order at t = 0; the design is
    /// checked against μ.
    pub fn new(
        model: &ArmParams,
        circle: &Circle<f64>,
        design: &Design<f64>,
    ) -> Result<Self, GainError> {
        Ok(Self {
            model: model.model::<f64>(),
            reference: *circle,
            design: design.clone(),
            structure: arm_structure(model, circle, design, "the runtime is built for")?,
            closed_form: false,
        })
    }
}

impl NumericSource {
    /// [`NumericSource::new`] behind the trait object the run loop takes. Made here, so that
    /// the trait's methods for the arm are compiled once, in this crate, not again in each
    /// caller that boxes it.
    pub fn boxed(
        model: &ArmParams,
        circle: &Circle<f64>,
        design: &Design<f64>,
    ) -> Result<Box<dyn GainSource + Sync>, GainError> {
        Ok(Box::new(Self::new(model, circle, design)?))
    }
}

impl<P: Mechanical<f64>, R: JointReference<f64>> NumericSource<P, R> {
    /// Any mechanical plant along any joint reference: STEP 1 at t = `t0`, which must give
    /// μ = (2, …, 2) (what the laws are built for), and the design checked against μ. The gains
    /// come from the closed form of a mechanical plant when its rows apply (the paper's arm
    /// through [`NumericSource::new`] keeps the recursion on jets that its generated code traces).
    pub fn mechanical(
        plant: P,
        reference: R,
        design: &Design<f64>,
        t0: f64,
    ) -> Result<Self, GainError> {
        let s = analyze(&plant, &reference, t0)?;
        if s.mu.iter().any(|&m| m != 2) {
            return Err(GainError::Structure {
                mu: s.mu,
                built: "the laws are built for",
            });
        }
        check_design(design, &s.mu)?;
        Ok(Self {
            model: plant,
            reference,
            design: design.clone(),
            closed_form: s.rows == RowsMethod::MassMatrix,
            structure: s,
        })
    }

    /// The plant.
    pub fn plant(&self) -> &P {
        &self.model
    }

    /// The reference.
    pub fn reference(&self) -> &R {
        &self.reference
    }

    /// The structure found by STEP 1.
    pub fn structure(&self) -> &Structure {
        &self.structure
    }

    /// The full result at t (with Ṫ; its identity residual is [`GainsAt::residual`]).
    pub fn detail(&self, t: f64) -> Result<GainsAt, GainError> {
        let at = if self.closed_form {
            closed_form_at
        } else {
            gains_at
        };
        Ok(at(
            &self.model,
            &self.reference,
            &self.design,
            &self.structure,
            t,
        )?)
    }

    /// R(t) of (7), for the conditioning check of `tvsmc check`.
    pub fn r_at(&self, t: f64) -> Result<Mat<f64>, GainError> {
        Ok(r_at(&self.model, &self.reference, &self.structure, t)?)
    }
}

/// STEP 1 at t = 0 for the arm along the circle, required to give μ = (2, 2) (what the laws,
/// and the generated code, are built for), and the design checked against it. `built` says who
/// needs (2, 2), for the message.
pub fn arm_structure(
    model: &ArmParams,
    circle: &Circle<f64>,
    design: &Design<f64>,
    built: &'static str,
) -> Result<Structure, GainError> {
    let s = analyze(&model.model::<f64>(), circle, 0.0)?;
    if s.mu != [2, 2] {
        return Err(GainError::Structure { mu: s.mu, built });
    }
    check_design(design, &s.mu)?;
    Ok(s)
}

impl<P: Mechanical<f64>, R: JointReference<f64>> GainSource for NumericSource<P, R> {
    fn dims(&self) -> (usize, usize) {
        let mu = &self.structure.mu;
        (mu.iter().sum(), mu.len())
    }

    fn gains_into(&self, t: f64, out: &mut Gains) -> Result<(), GainError> {
        if !t.is_finite() {
            return Err(GainError::NonFinite(format!("t = {t}")));
        }
        let g = self.detail(t)?;
        out.copy_from_row_major(
            &g.xs,
            &g.us,
            &g.a.values(),
            &g.b.values(),
            &g.t_mat.values(),
            &g.d.values(),
            &g.lambda.values(),
        );
        Ok(())
    }

    fn name(&self) -> &'static str {
        "numeric"
    }
}
