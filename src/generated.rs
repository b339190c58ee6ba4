//! The code `build.rs` emitted into OUT_DIR (the same text is checked in under `generated/`),
//! and the generated path as a [`GainSource`].

use tvsmc_core::arm::ArmParams;
use tvsmc_core::layout;
use tvsmc_core::placement::Design;
use tvsmc_core::reference::Circle;
use tvsmc_runtime::gains::{GainError, GainSource, Gains};
use tvsmc_runtime::numeric_source::arm_structure;

/// The elementary functions the emitted code calls as `libm::…`, here backed by std (the
/// platform's libm, faster than the pure-Rust `libm` crate). The checked-in copy under
/// `generated/` compiles against the real `libm` crate under `#![no_std]`: same text, either
/// backend.
pub mod stdmath {
    #[inline]
    pub fn sincos(x: f64) -> (f64, f64) {
        x.sin_cos()
    }
    #[inline]
    pub fn sqrt(x: f64) -> f64 {
        x.sqrt()
    }
    #[inline]
    pub fn acos(x: f64) -> f64 {
        x.acos()
    }
    #[inline]
    pub fn atan2(y: f64, x: f64) -> f64 {
        y.atan2(x)
    }
    #[inline]
    pub fn copysign(x: f64, y: f64) -> f64 {
        x.copysign(y)
    }
    #[inline]
    pub fn sin(x: f64) -> f64 {
        x.sin()
    }
    #[inline]
    pub fn cos(x: f64) -> f64 {
        x.cos()
    }
    #[inline]
    pub fn fabs(x: f64) -> f64 {
        x.abs()
    }
}

/// The paper's 2-link arm: `gains(t, reference, model, design)`, `control`, `gains_from_jets`,
/// `t_rate_from_jets`.
pub mod arm {
    use super::stdmath as libm;
    include!(concat!(env!("OUT_DIR"), "/arm.rs"));
}

/// A planar 3-link rigid arm (μ = (2, 2, 2)), the generator's second plant.
pub mod arm3 {
    use super::stdmath as libm;
    include!(concat!(env!("OUT_DIR"), "/arm3.rs"));
}

/// The emitted texts, by file name, as build.rs wrote them (for the freshness test).
pub const SOURCES: [(&str, &str); 5] = [
    ("arm.rs", include_str!(concat!(env!("OUT_DIR"), "/arm.rs"))),
    ("arm.md", include_str!(concat!(env!("OUT_DIR"), "/arm.md"))),
    (
        "arm3.rs",
        include_str!(concat!(env!("OUT_DIR"), "/arm3.rs")),
    ),
    (
        "arm3.md",
        include_str!(concat!(env!("OUT_DIR"), "/arm3.md")),
    ),
    (
        "REPORT.md",
        include_str!(concat!(env!("OUT_DIR"), "/REPORT.md")),
    ),
];

/// The generated path for the arm as a [`GainSource`]: [`arm::gains`] with the config's
/// reference, model and design in the input slots.
#[derive(Clone, Debug)]
pub struct GeneratedSource {
    reference: [f64; 6],
    model: [f64; 4],
    design: [f64; 6],
}

impl GeneratedSource {
    /// Checks that the config has the structure the code was specialized to (μ = (2, 2) by
    /// STEP 1 at t = 0) and a valid design.
    pub fn new(
        model: &ArmParams,
        circle: &Circle<f64>,
        design: &Design<f64>,
    ) -> Result<Self, GainError> {
        arm_structure(
            model,
            circle,
            design,
            "the generated code is specialized to",
        )?;
        let mut d = [0.0; 6];
        d.copy_from_slice(&layout::design(design));
        Ok(Self {
            reference: layout::circle(circle),
            model: layout::arm_model(model),
            design: d,
        })
    }
}

impl GainSource for GeneratedSource {
    /// The arm's x = (θ1, θ2, θ̇1, θ̇2) and u = (τ1, τ2).
    fn dims(&self) -> (usize, usize) {
        (4, 2)
    }

    fn gains_into(&self, t: f64, out: &mut Gains) -> Result<(), GainError> {
        if !t.is_finite() {
            return Err(GainError::NonFinite(format!("t = {t}")));
        }
        let g = arm::gains(&[t], &self.reference, &self.model, &self.design);
        let all = [&g.xs[..], &g.us, &g.a, &g.b, &g.t, &g.d, &g.lambda];
        if all.iter().any(|v| v.iter().any(|x| !x.is_finite())) {
            return Err(GainError::NotFinite {
                t,
                what: "the generated gains".into(),
            });
        }
        out.copy_from_row_major(&g.xs, &g.us, &g.a, &g.b, &g.t, &g.d, &g.lambda);
        Ok(())
    }

    fn name(&self) -> &'static str {
        "generated"
    }
}
