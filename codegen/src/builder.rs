//! The build-script API: a robot's controller generated from its URDF by a user's `build.rs`,
//! in the manner of prost-build or bindgen.
//!
//! [`Builder`] reads the URDF (`tvsmc-urdf`), traces the controller of the chain from the URDF's
//! root link to the tip ([`crate::chain`]) and writes `{module}.rs` (the module body: `Gains`,
//! `Control`, `TRate` and the functions `gains_from_jets`, `control_from_jets`,
//! `t_rate_from_jets`; input layouts in [`crate::chain`]'s doc and in the file's header) and
//! `{module}.md` (operation counts, of both [`Inertials`] modes) into a directory, normally
//! `OUT_DIR`. A file whose text would not change is left untouched, so rustc does not rebuild.
//!
//! A build script (`build.rs`; the crate has `tvsmc-codegen` in `[build-dependencies]`):
//!
//! ```no_run
//! use tvsmc_codegen::builder::Inertials;
//!
//! fn main() {
//!     // Builder::generate prints `cargo:rerun-if-changed=<the URDF>`; once a build script
//!     // prints one, cargo watches only what it names, so name the script itself too.
//!     println!("cargo:rerun-if-changed=build.rs");
//!     let out_dir = std::env::var("OUT_DIR").unwrap();
//!     tvsmc_codegen::Builder::new("robots/panda.urdf", "panda_link8") // URDF path, tip link
//!         .gravity([0.0, 0.0, -9.81]) // the default
//!         .inertials(Inertials::Input) // the default: inertial parameters are an input
//!         .armature(vec![0.1; 7]) // baked in with Inertials::Baked; else report values only
//!         .module("panda") // writes panda.rs and panda.md; default: the URDF's file stem
//!         .generate(&out_dir) // or .generate_into_out_dir()
//!         .unwrap_or_else(|e| panic!("{e}"));
//! }
//! ```
//!
//! and the crate (a `#![no_std]` one works: the code needs neither std nor an allocator, only a
//! `libm = "0.2"` dependency for `libm::sincos` and the like):
//!
//! ```ignore
//! #![no_std]
//!
//! pub mod panda {
//!     include!(concat!(env!("OUT_DIR"), "/panda.rs"));
//! }
//!
//! // q: 3 values per joint (q*, q̇*, q̈*); inertia: 11 per joint; design: λ, then α0, α1 per joint.
//! let g = panda::gains_from_jets(&q, &inertia, &design);
//! ```
//!
//! [`Builder::emit`] does the same without writing anything (it only reads the URDF) and also
//! returns a [`GenerationInfo`]: what was generated from what (the URDF's SHA-256 included),
//! for reports; `tvsmc generate` is built on it.
//!
//! The module is the stateless maps. For a config's whole controller (`Controller` with the
//! config's reference, law, estimator and limits) and its C ABI (`extern "C"` functions, a C
//! header and a C++17 wrapper written into `OUT_DIR`, for a crate built as a `staticlib`), a
//! build script uses `tvsmc_build::ControllerBuilder` (the workspace's `tvsmc-build` crate,
//! docs/c.md "The build-script route"), which traces with this `Builder` and writes what `tvsmc
//! generate` writes into its crate, from the same emitters. It lives apart because it reads the
//! config with tvsmc-runtime, which a build script of the gains alone need not compile.

use crate::chain::{robot_traced, RobotTarget};
use crate::emit::{EmitOptions, Emitted, EmittedFn, Precision, TracedModule};
use sha2::{Digest, Sha256};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use tvsmc_core::chain::ChainParams;
use tvsmc_urdf::UrdfError;

/// Where the inertial parameters live ([`crate::chain::Inertials`], re-exported for build scripts).
pub use crate::chain::Inertials;

/// Why [`Builder`] could not generate: each names the file (or the setting) and the reason.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    /// The URDF file could not be read (or is not UTF-8 text).
    #[error("cannot read the URDF {}: {source}", path.display())]
    ReadUrdf {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// `tvsmc-urdf` refused the URDF, the tip, the gravity or the armature (the message names
    /// the file, the element and its line).
    #[error("{0}")]
    Urdf(#[source] UrdfError),
    /// The module name is not usable as a file stem.
    #[error("module name {module:?}: {reason}")]
    Module { module: String, reason: String },
    /// [`Builder::generate_into_out_dir`] outside a build script.
    #[error(
        "OUT_DIR is not set: generate_into_out_dir is for a build script (cargo sets OUT_DIR); \
         elsewhere call generate(dir)"
    )]
    NoOutDir,
    /// An output directory or file could not be created or written.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

/// What [`Builder::emit`] generated, and from what.
#[derive(Clone, Debug, PartialEq)]
pub struct GenerationInfo {
    /// The URDF's `<robot name>`.
    pub robot_name: String,
    /// The URDF file, as given to [`Builder::new`].
    pub urdf: PathBuf,
    /// SHA-256 of the URDF file's bytes, lowercase hex.
    pub urdf_sha256: String,
    /// The chain's root link and tip link.
    pub root: String,
    pub tip: String,
    /// Gravity in the root frame, m/s².
    pub gravity: [f64; 3],
    /// Number of movable joints.
    pub n: usize,
    /// The armature per joint (zeros unless [`Builder::armature`]): constants of the code with
    /// [`Inertials::Baked`], default values of the `inertia` input with [`Inertials::Input`].
    pub armature: Vec<f64>,
    /// The model the code was traced from (kinematics, inertials, armatures, gravity).
    pub chain: ChainParams,
    /// The mode of the emitted code.
    pub inertials: Inertials,
    /// The other mode, emitted for its operation counts only.
    pub other: OtherMode,
}

/// The operation counts of the [`Inertials`] mode that was not asked for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OtherMode {
    pub inertials: Inertials,
    /// Its Markdown table ([`Emitted::report`]).
    pub report: String,
    /// Its functions' counts ([`Emitted::fns`]).
    pub fns: Vec<EmittedFn>,
}

/// `input` or `baked`, as in reports and on `tvsmc generate --inertials`.
pub fn inertials_name(mode: Inertials) -> &'static str {
    match mode {
        Inertials::Input => "input",
        Inertials::Baked => "baked",
    }
}

/// `(0.0, 0.0, -9.81)`: shortest round-trip values.
pub fn tuple(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("({})", parts.join(", "))
}

impl GenerationInfo {
    /// The URDF's file name (the whole path if it has none).
    pub fn urdf_file_name(&self) -> String {
        self.urdf
            .file_name()
            .unwrap_or(self.urdf.as_os_str())
            .to_string_lossy()
            .into_owned()
    }

    /// Markdown: the robot and the model (name, URDF path and SHA-256, root, tip, gravity, n,
    /// armature), the structure (μ, the rows of R⁻¹), and the operation-count table of each
    /// inertials mode, `emitted`'s first. Headings are of level 2.
    pub fn markdown(&self, emitted: &Emitted) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "## Robot\n");
        let _ = writeln!(s, "| | |\n|---|---|");
        let _ = writeln!(s, "| robot | `{}` |", self.robot_name);
        let _ = writeln!(s, "| URDF | `{}` |", self.urdf.display());
        let _ = writeln!(s, "| URDF SHA-256 | `{}` |", self.urdf_sha256);
        let _ = writeln!(s, "| root link | `{}` |", self.root);
        let _ = writeln!(s, "| tip link | `{}` |", self.tip);
        let _ = writeln!(
            s,
            "| gravity (root frame) | {} m/s² |",
            tuple(&self.gravity)
        );
        let _ = writeln!(s, "| joints n | {} |", self.n);
        let _ = writeln!(
            s,
            "| armature | {} kg·m² (kg for a prismatic joint){} |",
            tuple(&self.armature),
            match self.inertials {
                Inertials::Baked => ": constants of the code",
                Inertials::Input => ": the default of the `inertia` input's last n values",
            }
        );
        let _ = writeln!(s, "| inertials | `{}` |", inertials_name(self.inertials));
        let _ = writeln!(
            s,
            "\n## Structure\n\n\
             μ = (2, …, 2): a mechanical plant, x = (q, q̇), B = [0; M⁻¹]. The rows of R⁻¹ that \
             the pole placement (8) reads are the rows of the mass matrix, [M_i, 0]: \
             c̃_i = λ_i [M_i(q*), 0], without forming an inverse, so no elimination order is \
             needed (the general path solves Rᵀy = e with a frozen elimination order). Jets of \
             length 3 (q*, q̇*, q̈*)."
        );
        for (mode, report, note) in [
            (self.inertials, &emitted.report, "this code"),
            (
                self.other.inertials,
                &self.other.report,
                "the other mode, for comparison",
            ),
        ] {
            let _ = write!(
                s,
                "\n## Operation counts, inertials `{}` ({note})\n\n{report}",
                inertials_name(mode)
            );
        }
        s
    }
}

/// Generates a robot's controller from its URDF (module doc).
#[derive(Clone, Debug)]
pub struct Builder {
    urdf: PathBuf,
    tip: String,
    gravity: [f64; 3],
    inertials: Inertials,
    armature: Option<Vec<f64>>,
    module: Option<String>,
    generated_by: &'static str,
    precision: Precision,
    inertia: tvsmc_urdf::InertiaRule,
}

impl Builder {
    /// The chain of the URDF file `urdf` from its root link to the link `tip`; gravity
    /// (0, 0, −9.81) m/s², [`Inertials::Input`], no armature, the module named after the URDF
    /// file's stem.
    pub fn new(urdf: impl AsRef<Path>, tip: impl Into<String>) -> Self {
        Builder {
            urdf: urdf.as_ref().to_path_buf(),
            tip: tip.into(),
            gravity: [0.0, 0.0, -9.81],
            inertials: Inertials::Input,
            armature: None,
            module: None,
            generated_by: "tvsmc-codegen Builder",
            precision: Precision::F64,
            inertia: tvsmc_urdf::InertiaRule::Strict,
        }
    }

    /// Gravity in the root frame, m/s² (finite).
    pub fn gravity(mut self, gravity: [f64; 3]) -> Self {
        self.gravity = gravity;
        self
    }

    /// Where the inertial parameters live: an input array (default) or constants.
    pub fn inertials(mut self, inertials: Inertials) -> Self {
        self.inertials = inertials;
        self
    }

    /// Reflected rotor inertia per joint, root → tip (kg·m², kg for a prismatic joint; n
    /// finite values ≥ 0). Constants of the code with [`Inertials::Baked`]; with
    /// [`Inertials::Input`] the armatures are inputs and these values appear only in reports.
    pub fn armature(mut self, armature: Vec<f64>) -> Self {
        self.armature = Some(armature);
        self
    }

    /// The file stem of the output: `{module}.rs` and `{module}.md` (letters, digits, `_`,
    /// `-`). Default: the URDF file's stem, other characters replaced by `_`.
    pub fn module(mut self, module: impl Into<String>) -> Self {
        self.module = Some(module.into());
        self
    }

    /// How a moving body whose merged inertia is not physical is handled: refused
    /// ([`tvsmc_urdf::InertiaRule::Strict`], the default) or repaired (`Balance`).
    pub fn inertia(mut self, rule: tvsmc_urdf::InertiaRule) -> Self {
        self.inertia = rule;
        self
    }

    /// The floating-point type of the code ([`Precision`]; default f64): with
    /// `Precision::F32` every input, output and constant is f32 and libm's f32 functions are
    /// called, for targets without double-precision hardware.
    pub fn precision(mut self, precision: Precision) -> Self {
        self.precision = precision;
        self
    }

    /// Who the first line of the file says wrote it: `// @generated by {by} — do not edit.`
    /// Default `"tvsmc-codegen Builder"`.
    pub fn generated_by(mut self, by: &'static str) -> Self {
        self.generated_by = by;
        self
    }

    /// The module's file stem, checked.
    pub fn module_name(&self) -> Result<String, BuildError> {
        let Some(module) = &self.module else {
            let stem = self
                .urdf
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            let stem: String = stem
                .chars()
                .map(|c| {
                    if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                        c
                    } else {
                        '_'
                    }
                })
                .collect();
            return if stem.is_empty() {
                Err(BuildError::Module {
                    module: stem,
                    reason: format!(
                        "the URDF path {} has no file stem: name the module with .module(..)",
                        self.urdf.display()
                    ),
                })
            } else {
                Ok(stem)
            };
        };
        let bad = |reason: &str| {
            Err(BuildError::Module {
                module: module.clone(),
                reason: reason.into(),
            })
        };
        if module.is_empty() {
            return bad("empty");
        }
        if let Some(c) = module
            .chars()
            .find(|c| !(c.is_ascii_alphanumeric() || *c == '_' || *c == '-'))
        {
            return bad(&format!(
                "{c:?} is not allowed in a file stem (letters, digits, '_' and '-')"
            ));
        }
        Ok(module.clone())
    }

    /// Traces and emits the controller, in the mode asked for and (for its operation counts)
    /// in the other; reads the URDF, writes nothing.
    pub fn emit(&self) -> Result<(Emitted, GenerationInfo), BuildError> {
        let (traced, info) = self.trace()?;
        Ok((traced.emit(&self.options()), info))
    }

    /// The options [`emit`](Self::emit) writes the code with (who wrote it, the precision).
    pub fn options(&self) -> EmitOptions {
        EmitOptions {
            generated_by: self.generated_by,
            precision: self.precision,
            ..EmitOptions::default()
        }
    }

    /// Traces the controller in the mode asked for, not yet written ([`TracedModule::emit`] with
    /// [`options`](Self::options) is [`emit`](Self::emit); [`TracedModule::emit_c`] writes it in C),
    /// and the other mode for its operation counts; reads the URDF, writes nothing.
    pub fn trace(&self) -> Result<(TracedModule, GenerationInfo), BuildError> {
        let path = &self.urdf;
        let bytes = std::fs::read(path).map_err(|source| BuildError::ReadUrdf {
            path: path.clone(),
            source,
        })?;
        let urdf_sha256 =
            Sha256::digest(&bytes)
                .iter()
                .fold(String::with_capacity(64), |mut s, b| {
                    let _ = write!(s, "{b:02x}");
                    s
                });
        let text = String::from_utf8(bytes).map_err(|e| BuildError::ReadUrdf {
            path: path.clone(),
            source: std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("not UTF-8 text ({e})"),
            ),
        })?;
        let options = tvsmc_urdf::Options {
            gravity: self.gravity,
            armature: self.armature.clone(),
            inertia: self.inertia,
        };
        let parsed = tvsmc_urdf::parse(&text, &self.tip, &options).map_err(|e| {
            BuildError::Urdf(UrdfError::File {
                path: path.clone(),
                error: Box::new(e),
            })
        })?;
        let n = parsed.chain.dof();
        let other_mode = match self.inertials {
            Inertials::Input => Inertials::Baked,
            Inertials::Baked => Inertials::Input,
        };
        let file = path
            .file_name()
            .unwrap_or(path.as_os_str())
            .to_string_lossy()
            .into_owned();
        let armature: Vec<f64> = parsed.chain.links.iter().map(|l| l.armature).collect();
        let trace = |mode: Inertials| {
            let baked = match mode {
                Inertials::Baked => format!(" Armatures {} kg·m², baked in.", tuple(&armature)),
                Inertials::Input => String::new(),
            };
            robot_traced(&RobotTarget {
                    chain: &parsed.chain,
                    description: format!(
                        "`{}` ({file}), the chain from `{}` to `{}`; gravity {} m/s² in the root frame.{baked}",
                        parsed.name,
                        parsed.root,
                        parsed.tip,
                        tuple(&self.gravity)
                    ),
                    inertials: mode,
                    forward_dynamics: false,
            })
        };
        let traced = trace(self.inertials);
        let other = trace(other_mode).emit(&self.options());
        let info = GenerationInfo {
            robot_name: parsed.name.clone(),
            urdf: path.clone(),
            urdf_sha256,
            root: parsed.root.clone(),
            tip: parsed.tip.clone(),
            gravity: self.gravity,
            n,
            armature,
            chain: parsed.chain.clone(),
            inertials: self.inertials,
            other: OtherMode {
                inertials: other_mode,
                report: other.report,
                fns: other.fns,
            },
        };
        Ok((traced, info))
    }

    /// Writes `{dir}/{module}.rs` and `{dir}/{module}.md` (creating `dir`; a file whose text is
    /// unchanged is not rewritten) and returns the path of the `.rs`. Under cargo (`CARGO` or
    /// `OUT_DIR` set) prints `cargo:rerun-if-changed=<the URDF>`.
    pub fn generate(&self, dir: impl AsRef<Path>) -> Result<PathBuf, BuildError> {
        let dir = dir.as_ref();
        let module = self.module_name()?;
        if std::env::var_os("CARGO").is_some() || std::env::var_os("OUT_DIR").is_some() {
            println!("cargo:rerun-if-changed={}", self.urdf.display());
        }
        let (emitted, info) = self.emit()?;
        std::fs::create_dir_all(dir).map_err(|source| BuildError::Write {
            path: dir.to_path_buf(),
            source,
        })?;
        let rs = dir.join(format!("{module}.rs"));
        let report = format!(
            "# `{module}.rs`: the controller of `{}`\n\n@generated by {} — do not edit.\n\n{}",
            info.robot_name,
            self.generated_by,
            info.markdown(&emitted)
        );
        write_if_changed(&rs, &emitted.code)?;
        write_if_changed(&dir.join(format!("{module}.md")), &report)?;
        Ok(rs)
    }

    /// [`generate`](Self::generate) into the directory of the environment variable `OUT_DIR`
    /// (set by cargo for a build script).
    pub fn generate_into_out_dir(&self) -> Result<PathBuf, BuildError> {
        let dir = std::env::var_os("OUT_DIR").ok_or(BuildError::NoOutDir)?;
        self.generate(PathBuf::from(dir))
    }
}

/// Writes `text` to `path` unless it already holds exactly that (then rustc sees no change): to a
/// temporary sibling first, renamed into place, so a reader never sees half a file.
pub fn write_if_changed(path: &Path, text: &str) -> Result<(), BuildError> {
    if std::fs::read(path).ok().as_deref() == Some(text.as_bytes()) {
        return Ok(());
    }
    let name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let result = std::fs::write(&tmp, text).and_then(|()| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(|source| BuildError::Write {
        path: path.to_path_buf(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const PENDULUM: &str = r#"<robot name="pendulum">
      <link name="base"/>
      <link name="rod">
        <inertial>
          <origin xyz="0 0 -0.5"/>
          <mass value="2"/>
          <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.01"/>
        </inertial>
      </link>
      <link name="end"/>
      <joint name="hinge" type="revolute">
        <parent link="base"/> <child link="rod"/>
        <origin xyz="0 0 1"/> <axis xyz="0 1 0"/>
        <limit lower="-1.5" upper="1.5" effort="10" velocity="3"/>
      </joint>
      <joint name="end_joint" type="fixed">
        <parent link="rod"/> <child link="end"/> <origin xyz="0 0 -1"/>
      </joint>
    </robot>"#;

    /// A fresh directory under the system temp dir, removed when dropped.
    struct Temp(PathBuf);
    impl Temp {
        fn new(tag: &str) -> Temp {
            let dir =
                std::env::temp_dir().join(format!("tvsmc-builder-{tag}-{}", std::process::id()));
            let _ = std::fs::remove_dir_all(&dir);
            std::fs::create_dir_all(&dir).unwrap();
            Temp(dir)
        }
    }
    impl Drop for Temp {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    #[test]
    fn writes_both_files_and_leaves_identical_ones_untouched() {
        let tmp = Temp::new("write");
        let urdf = tmp.0.join("pendulum.urdf");
        std::fs::write(&urdf, PENDULUM).unwrap();
        let out = tmp.0.join("out");
        let rs = Builder::new(&urdf, "end").generate(&out).unwrap();
        assert_eq!(rs, out.join("pendulum.rs"));
        let code = std::fs::read_to_string(&rs).unwrap();
        assert!(code.starts_with("// @generated by tvsmc-codegen Builder — do not edit.\n"));
        assert!(code.contains(
            "// `pendulum` (pendulum.urdf), the chain from `base` to `end`; gravity (0.0, 0.0, -9.81)"
        ));
        for f in [
            "pub fn gains_from_jets(",
            "pub fn control_from_jets(",
            "pub fn t_rate_from_jets(",
        ] {
            assert!(code.contains(f), "{f}");
        }
        let md = std::fs::read_to_string(out.join("pendulum.md")).unwrap();
        assert!(md.contains("inertials `input` (this code)"));
        assert!(md.contains("inertials `baked` (the other mode"));
        // The SHA-256 of the file's bytes.
        let sha: String = Sha256::digest(PENDULUM.as_bytes())
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        assert!(md.contains(&sha));
        // A second run leaves the files alone (same modification time).
        let before = std::fs::metadata(&rs).unwrap().modified().unwrap();
        std::thread::sleep(std::time::Duration::from_millis(20));
        Builder::new(&urdf, "end").generate(&out).unwrap();
        assert_eq!(std::fs::metadata(&rs).unwrap().modified().unwrap(), before);
        let names: Vec<String> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names.len(), 2, "{names:?}");
    }

    #[test]
    fn single_precision_code_is_f32_throughout() {
        let tmp = Temp::new("f32");
        let urdf = tmp.0.join("pendulum.urdf");
        std::fs::write(&urdf, PENDULUM).unwrap();
        let single = Builder::new(&urdf, "end")
            .precision(Precision::F32)
            .emit()
            .unwrap()
            .0;
        let double = Builder::new(&urdf, "end").emit().unwrap().0;
        assert!(single.code.contains("pub fn gains_from_jets(q: &[f32; 3]"));
        assert!(!single.code.contains("f64"));
        assert!(single.code.contains("libm::sincosf("));
        for (a, b) in single.fns.iter().zip(&double.fns) {
            assert_eq!(a.counts, b.counts, "{}", a.name);
        }
    }

    #[test]
    fn baked_code_has_no_inertia_input_and_reports_both_modes() {
        let tmp = Temp::new("baked");
        let urdf = tmp.0.join("pendulum.urdf");
        std::fs::write(&urdf, PENDULUM).unwrap();
        let (e, info) = Builder::new(&urdf, "end")
            .inertials(Inertials::Baked)
            .armature(vec![0.25])
            .emit()
            .unwrap();
        assert!(e
            .code
            .contains("pub fn gains_from_jets(q: &[f64; 3], design: &[f64; 3])"));
        assert!(e.code.contains("Armatures (0.25) kg·m², baked in."));
        assert_eq!((info.n, info.inertials), (1, Inertials::Baked));
        assert_eq!(info.other.inertials, Inertials::Input);
        assert_eq!(info.armature, vec![0.25]);
        assert_eq!((info.root.as_str(), info.tip.as_str()), ("base", "end"));
        assert_eq!(info.robot_name, "pendulum");
        assert_eq!(info.other.fns.len(), 3);
    }

    #[test]
    fn errors_name_the_file_and_the_reason() {
        let tmp = Temp::new("errors");
        let missing = tmp.0.join("missing.urdf");
        let e = Builder::new(&missing, "end").emit().unwrap_err();
        assert!(matches!(e, BuildError::ReadUrdf { .. }));
        assert!(e.to_string().contains("missing.urdf"), "{e}");

        let urdf = tmp.0.join("pendulum.urdf");
        std::fs::write(&urdf, PENDULUM).unwrap();
        let e = Builder::new(&urdf, "hand").emit().unwrap_err();
        assert!(
            e.to_string().contains("pendulum.urdf") && e.to_string().contains("\"hand\""),
            "{e}"
        );
        let e = Builder::new(&urdf, "end")
            .armature(vec![0.1, 0.2])
            .emit()
            .unwrap_err();
        assert!(e.to_string().contains("armature"), "{e}");

        let e = Builder::new(&urdf, "end")
            .module("../x")
            .generate(tmp.0.join("out"))
            .unwrap_err();
        assert!(e.to_string().starts_with("module name \"../x\""), "{e}");
        assert!(!tmp.0.join("out").exists(), "nothing written on error");
    }

    #[test]
    fn generate_into_out_dir_needs_out_dir() {
        if std::env::var_os("OUT_DIR").is_none() {
            let e = Builder::new("x.urdf", "tip")
                .generate_into_out_dir()
                .unwrap_err();
            assert!(matches!(e, BuildError::NoOutDir));
        }
    }

    #[test]
    fn default_module_is_the_urdf_stem() {
        assert_eq!(
            Builder::new("robots/ur5.urdf", "tool0")
                .module_name()
                .unwrap(),
            "ur5"
        );
        assert_eq!(
            Builder::new("a/my robot.v2.urdf", "t")
                .module_name()
                .unwrap(),
            "my_robot_v2"
        );
        assert!(Builder::new("r.urdf", "t")
            .module("")
            .module_name()
            .is_err());
    }
}
