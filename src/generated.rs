//! The code `build.rs` emitted into OUT_DIR (the same text is checked in under `generated/`),
//! and the generated path as a [`GainSource`].

use tvsmc_codegen::targets::Shipped;
use tvsmc_core::arm::ArmParams;
use tvsmc_core::jet::Jet;
use tvsmc_core::layout::{self, CHAIN_JET_LEN};
use tvsmc_core::placement::Design;
use tvsmc_core::reference::Circle;
use tvsmc_core::reference::JointReference;
use tvsmc_runtime::config::RobotConfig;
use tvsmc_runtime::gains::{GainError, GainSource, Gains};
use tvsmc_runtime::law::Precision;
use tvsmc_runtime::numeric_source::arm_structure;
use tvsmc_runtime::plant::chain::{CompiledDynamics, ForwardDynamics};
use tvsmc_runtime::run::robot::JointTrajectory;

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

/// The single-precision functions the f32 code calls as `libm::…f`, backed by std like
/// [`stdmath`].
pub mod stdmath_f32 {
    #[inline]
    pub fn sincosf(x: f32) -> (f32, f32) {
        x.sin_cos()
    }
    #[inline]
    pub fn sqrtf(x: f32) -> f32 {
        x.sqrt()
    }
    #[inline]
    pub fn acosf(x: f32) -> f32 {
        x.acos()
    }
    #[inline]
    pub fn atan2f(y: f32, x: f32) -> f32 {
        y.atan2(x)
    }
    #[inline]
    pub fn copysignf(x: f32, y: f32) -> f32 {
        x.copysign(y)
    }
}

/// The generated path for the arm as a [`GainSource`]: [`arm::gains`] (or, in single precision,
/// [`arm_f32::gains`]) with the config's reference, model and design in the input slots.
#[derive(Clone, Debug)]
pub struct GeneratedSource {
    reference: [f64; 6],
    model: [f64; 4],
    design: [f64; 6],
    precision: Precision,
}

impl GeneratedSource {
    /// Checks that the config has the structure the code was specialized to (μ = (2, 2) by
    /// STEP 1 at t = 0) and a valid design.
    pub fn new(
        model: &ArmParams,
        circle: &Circle<f64>,
        design: &Design<f64>,
    ) -> Result<Self, GainError> {
        Self::new_in(model, circle, design, Precision::F64)
    }

    /// [`GeneratedSource::new`] on the code of `precision`: in f32 the inputs (t, reference,
    /// model, design) are rounded to f32, [`arm_f32::gains`] runs, and its outputs are widened
    /// (exactly) into the f64 [`Gains`].
    pub fn new_in(
        model: &ArmParams,
        circle: &Circle<f64>,
        design: &Design<f64>,
        precision: Precision,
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
            precision,
        })
    }
}

/// `v` rounded to f32.
fn f32s<const N: usize>(v: &[f64; N]) -> [f32; N] {
    v.map(|x| x as f32)
}

/// `v` widened to f64.
fn f64s<const N: usize>(v: &[f32; N]) -> [f64; N] {
    v.map(f64::from)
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
        let g = match self.precision {
            Precision::F64 => arm::gains(&[t], &self.reference, &self.model, &self.design),
            Precision::F32 => {
                let g = arm_f32::gains(
                    &[t as f32],
                    &f32s(&self.reference),
                    &f32s(&self.model),
                    &f32s(&self.design),
                );
                arm::Gains {
                    xs: f64s(&g.xs),
                    us: f64s(&g.us),
                    a: f64s(&g.a),
                    b: f64s(&g.b),
                    t: f64s(&g.t),
                    d: f64s(&g.d),
                    lambda: f64s(&g.lambda),
                }
            }
        };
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
        match self.precision {
            Precision::F64 => "generated",
            Precision::F32 => "generated-f32",
        }
    }
}

/// A serial chain whose controller build.rs compiled in: the robot it was generated for
/// ([`tvsmc_codegen::targets::Shipped`]) and its generated `gains_from_jets` behind a slice
/// signature.
pub struct CompiledRobot {
    pub robot: &'static Shipped,
    /// `gains_from_jets(q, inertia, design)` into `out`.
    gains: fn(&[f64], &[f64], &[f64], &mut Gains),
    /// `forward_dynamics(x, u, inertia)` into `qdd`.
    dynamics: ForwardDynamics,
}

/// The entry of `COMPILED_ROBOTS` for the module `$m`, target `$i` of `TARGETS`.
#[cfg_attr(not(feature = "shipped-robots"), allow(unused_macros))]
macro_rules! compiled_robot {
    ($m:ident, $i:expr) => {
        CompiledRobot {
            robot: match tvsmc_codegen::targets::TARGETS[$i].robot {
                Some(robot) => robot,
                None => panic!("COMPILED_ROBOTS names a target that is not a robot"),
            },
            gains: |q, inertia, design, out| {
                let len = "input lengths are checked by GeneratedRobotSource::new";
                let g = $m::gains_from_jets(
                    q.try_into().expect(len),
                    inertia.try_into().expect(len),
                    design.try_into().expect(len),
                );
                out.copy_from_row_major(&g.xs, &g.us, &g.a, &g.b, &g.t, &g.d, &g.lambda);
            },
            dynamics: |x, u, inertia, qdd| {
                let len = "the plant's lengths are the robot's";
                let d = $m::forward_dynamics(
                    x.try_into().expect(len),
                    u.try_into().expect(len),
                    inertia.try_into().expect(len),
                );
                qdd.copy_from_slice(&d.qdd);
            },
        }
    };
}

// The modules build.rs emitted (`arm`, `arm_f32`, `arm3`; `panda` and `ur5` with the
// `shipped-robots` feature), each with `libm` backed by std, `SOURCES` (their texts) and
// `COMPILED_ROBOTS` (the shipped robots among them): derived from
// `tvsmc_codegen::targets::TARGETS` (see build.rs).
include!(concat!(env!("OUT_DIR"), "/modules.rs"));

impl std::fmt::Debug for CompiledRobot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let r = self.robot;
        write!(f, "{} (robots/{}.urdf to {})", r.name, r.name, r.tip)
    }
}

/// Why a robot config has no generated path in this binary.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("no generated controller for this robot is compiled in: {reason}. The compiled ones: {compiled}. The numeric path runs any robot (--path numeric); `tvsmc generate --config C --out DIR` writes this robot's generated controller as a crate of its own; to compile one into tvsmc, add it to `TARGETS` in `codegen/src/targets.rs` (as Panda and UR5 are) and rebuild")]
pub struct NotCompiled {
    pub reason: String,
    pub compiled: String,
}

/// The generated path for a URDF robot as a [`GainSource`]: the compiled-in `gains_from_jets`
/// of a robot with the config's kinematics, fed with the config's reference jets, the inertial
/// parameters of its design model (`[robot] armature` included) and its design.
#[derive(Clone)]
pub struct GeneratedRobotSource {
    compiled: &'static CompiledRobot,
    /// The robot's generated forward dynamics, for a simulated plant of its kinematics.
    dynamics: CompiledDynamics,
    reference: JointTrajectory,
    inertia: Vec<f64>,
    design: Vec<f64>,
}

impl GeneratedRobotSource {
    /// The compiled robot whose kinematics (joint kinds, placements, axes, gravity) are the
    /// config's design model's; the design is checked against μ on the numeric path, and the
    /// generated gains at t = 0 must agree with it to 1e-9 relative.
    pub fn new(config: &RobotConfig) -> Result<Self, GenerationError> {
        let model = &config.run.design;
        let mut reasons = Vec::new();
        let compiled =
            COMPILED_ROBOTS
                .iter()
                .find(|c| match c.robot.chain().kinematic_difference(model) {
                    None => true,
                    Some(d) => {
                        reasons.push(format!("{}: {d}", c.robot.name));
                        false
                    }
                });
        let Some(compiled) = compiled else {
            return Err(GenerationError::NotCompiled(
                if COMPILED_ROBOTS.is_empty() {
                    NotCompiled {
                        reason: "this build compiles no robot's generated code in".into(),
                        compiled: "none (Panda and UR5 compile in with the `shipped-robots` \
                               feature: `cargo run --release --features shipped-robots -- …`)"
                            .into(),
                    }
                } else {
                    NotCompiled {
                        reason: format!("its kinematics differ from each ({})", reasons.join("; ")),
                        compiled: COMPILED_ROBOTS
                            .iter()
                            .map(|r| format!("{r:?}"))
                            .collect::<Vec<_>>()
                            .join(", "),
                    }
                },
            ));
        };
        let numeric = config.boxed_gain_source()?;
        let source = Self {
            compiled,
            // The design model has the compiled robot's kinematics (found above): no second parse.
            dynamics: CompiledDynamics {
                f: compiled.dynamics,
                chain: model.clone(),
            },
            reference: config.reference().clone(),
            inertia: layout::chain_inertia(&config.model()),
            design: layout::design(&config.design()),
        };
        let (n, m) = numeric.dims();
        let (mut a, mut b) = (Gains::zeros(n, m), Gains::zeros(n, m));
        numeric.gains_into(0.0, &mut a)?;
        source.gains_into(0.0, &mut b)?;
        let e = a.relative_difference(&b);
        if e.is_nan() || e > 1e-9 {
            return Err(GenerationError::Disagrees {
                robot: compiled.robot.name,
                relative: e,
            });
        }
        Ok(source)
    }
}

/// Why the generated path cannot serve a robot config.
#[derive(Debug, thiserror::Error)]
pub enum GenerationError {
    #[error(transparent)]
    NotCompiled(#[from] NotCompiled),
    #[error(transparent)]
    Gains(#[from] GainError),
    #[error("the generated gains of `{robot}` differ from the numeric path at t = 0 by {relative:e} (relative; at most 1e-9): the build is stale, rebuild")]
    Disagrees { robot: &'static str, relative: f64 },
}

impl GainSource for GeneratedRobotSource {
    fn dims(&self) -> (usize, usize) {
        let n = self.design.len() / 3;
        (2 * n, n)
    }

    fn gains_into(&self, t: f64, out: &mut Gains) -> Result<(), GainError> {
        if !t.is_finite() {
            return Err(GainError::NonFinite(format!("t = {t}")));
        }
        let q = layout::joint_jets(
            &self
                .reference
                .joints(Jet::<f64, CHAIN_JET_LEN>::variable(t)),
        );
        (self.compiled.gains)(&q, &self.inertia, &self.design, out);
        if !out.is_finite() {
            return Err(GainError::NotFinite {
                t,
                what: format!("the generated gains of `{}`", self.compiled.robot.name),
            });
        }
        Ok(())
    }

    fn name(&self) -> &'static str {
        "generated"
    }

    fn compiled_dynamics(&self) -> Option<&CompiledDynamics> {
        Some(&self.dynamics)
    }
}
