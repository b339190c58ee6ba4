//! The numeric path as a [`GainSource`]: `tvsmc_core` evaluated on f64 jets at run time.
//!
//! Slower than the generated path but general and independent of the build: it is the
//! reference the generated code is checked against, and `--path numeric` runs any law on it.

use crate::gains::{GainError, GainSource, Gains, M, N};
use tvsmc_core::arm::{ArmModel, ArmParams};
use tvsmc_core::numeric::{analyze, check_design, gains_at, GainsAt, Structure};
use tvsmc_core::placement::Design;
use tvsmc_core::reference::Circle;

/// Gains of the arm along a circle, computed numerically.
#[derive(Clone, Debug)]
pub struct NumericSource {
    model: ArmModel<f64>,
    circle: Circle<f64>,
    design: Design<f64>,
    structure: Structure,
}

impl NumericSource {
    /// STEP 1 and the elimination order at t = 0; the design is checked against μ.
    pub fn new(
        model: &ArmParams,
        circle: &Circle<f64>,
        design: &Design<f64>,
    ) -> Result<Self, GainError> {
        let arm = model.model::<f64>();
        let structure = analyze(&arm, circle, 0.0).map_err(|e| GainError::Method(e.to_string()))?;
        if structure.mu != [2, 2] {
            return Err(GainError::Method(format!(
                "controllability indices {:?}; the runtime is built for μ = (2, 2)",
                structure.mu
            )));
        }
        check_design(design, &structure.mu).map_err(|e| GainError::Method(e.to_string()))?;
        Ok(Self {
            model: arm,
            circle: *circle,
            design: design.clone(),
            structure,
        })
    }

    /// The structure found by STEP 1.
    pub fn structure(&self) -> &Structure {
        &self.structure
    }

    /// The full result at t (with R, Ṫ and the identity residual), for `tvsmc check`.
    pub fn detail(&self, t: f64) -> Result<GainsAt, GainError> {
        gains_at(&self.model, &self.circle, &self.design, &self.structure, t).map_err(|e| match e {
            tvsmc_core::numeric::MethodError::NotFinite { t, what } => {
                GainError::NotFinite { t, what }
            }
            e => GainError::Method(e.to_string()),
        })
    }
}

fn to_array<const R: usize, const C: usize>(m: &tvsmc_core::linalg::Mat<f64>) -> [[f64; C]; R] {
    let mut out = [[0.0; C]; R];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = m.get(i, j);
        }
    }
    out
}

impl GainSource for NumericSource {
    fn gains(&self, t: f64) -> Result<Gains, GainError> {
        if !t.is_finite() {
            return Err(GainError::NonFinite(format!("t = {t}")));
        }
        let g = self.detail(t)?;
        let mut xs = [0.0; N];
        xs.copy_from_slice(&g.xs);
        let mut us = [0.0; M];
        us.copy_from_slice(&g.us);
        Ok(Gains {
            xs,
            us,
            a: to_array(&g.a),
            b: to_array(&g.b),
            t: to_array(&g.t_mat),
            d: to_array(&g.d),
            lambda: to_array(&g.lambda),
        })
    }

    fn name(&self) -> &'static str {
        "numeric"
    }
}
