//! The C ABI of a robot crate's controller (issue 24): `src/capi.rs`, the `extern "C"` surface
//! over [`crate::controller`]'s `Controller`, the header `include/<crate>.h` that declares it
//! (written here, beside the Rust it declares, from the same table of fields), and the C++17
//! wrapper `include/<crate>.hpp`. `tvsmc generate` writes them into its crate (with C and C++
//! self-checks of its own, `src/cli/generate/capi.rs`); a build script
//! ([`crate::ControllerBuilder`]) writes the same surface as a `capi` module beside its
//! `controller` module, and the two headers, into `OUT_DIR` ([`Route`]).
//!
//! The surface: memory the caller owns (`<p>_controller_size`, `<p>_controller_align`,
//! `<p>_init`), the config's values as a plain struct (`<p>_params`, `<p>_default_params`),
//! `<p>_reset`, `<p>_step`, `<p>_gains`, status codes with `<p>_strerror`; no allocation, no
//! lock, no panic across the boundary (every pointer is checked, the arrays have the lengths
//! the header defines, and the controller answers bad numbers with a latched fault and zero
//! torque). `<p>` is the package name without `-controller`, in snake case (`tvsmc_panda`).

use crate::{Route, BUILD_SCRIPT};
use std::fmt::Write as _;
use tvsmc_codegen::builder::GenerationInfo;
use tvsmc_codegen::chain::Inertials;
use tvsmc_codegen::Precision;
use tvsmc_runtime::config::RobotConfig;

/// Where the header goes, relative to the crate (`<crate>` is the package in snake case).
pub fn header_path(krate: &str) -> String {
    format!("include/{krate}.h")
}

/// The Rust file of the C ABI, relative to the crate.
pub const CAPI_FILE: &str = "src/capi.rs";

/// Where the C++17 wrapper goes, relative to the crate.
pub fn wrapper_path(krate: &str) -> String {
    format!("include/{krate}.hpp")
}

/// Bytes that always hold an `n`-joint controller, f64 or f32, inertia input or not: the
/// header's `<P>_CONTROLLER_SIZE`, for static storage (the C++ wrapper's). Layouts are Rust's,
/// known only when the crate compiles, so this is a bound the crate asserts at compile time
/// (`src/capi.rs`), not the size: 8 (64 + 64 n + 4 n²) bytes, about 1.4× the f64 controller's
/// (measured for n = 1 … 20: 784 B at n = 1, 4328 B at n = 7, 15992 B at n = 20).
pub fn controller_size_bound(n: usize) -> usize {
    8 * (64 + 64 * n + 4 * n * n)
}

/// The header's `<P>_CONTROLLER_ALIGN`: an alignment bound (the controller's is 8), asserted
/// with the size.
pub const CONTROLLER_ALIGN_BOUND: usize = 16;

/// `tvsmc_panda` for `tvsmc-panda-controller`.
pub fn prefix(package: &str) -> String {
    package
        .strip_suffix("-controller")
        .unwrap_or(package)
        .replace('-', "_")
}

/// Status codes: (name, the Rust constant's and the C macro's suffix; value; message).
/// Negative: the caller's errors; positive: the supervisor's faults
/// ([`tvsmc_controller::FaultKind`]), latched until reset.
const STATUS: [(&str, i32, &str); 14] = [
    ("OK", 0, "ok"),
    ("ERR_NULL", -1, "a required pointer is NULL"),
    (
        "ERR_MEMORY",
        -2,
        "the controller memory is too small or misaligned (controller_size, controller_align)",
    ),
    ("ERR_HANDLE", -3, "not a controller initialized by init"),
    (
        "ERR_PARAMS",
        -4,
        "invalid parameters: an unknown code, or a value the law or the observer refuses",
    ),
    (
        "FAULT_NOT_FINITE",
        1,
        "fault: t, a position or a rate is NaN or infinite",
    ),
    (
        "FAULT_TIME_BACKWARDS",
        2,
        "fault: t is before the last accepted tick",
    ),
    (
        "FAULT_TIME_REPEATED",
        3,
        "fault: t repeats the last accepted tick",
    ),
    (
        "FAULT_GAP",
        4,
        "fault: more than max_gap control periods since the last accepted tick",
    ),
    (
        "FAULT_ANGLE_ERROR",
        5,
        "fault: |q_i - q*_i| above max_angle_error",
    ),
    ("FAULT_RATE", 6, "fault: |qd_i| above max_rate"),
    ("FAULT_GAINS", 7, "fault: the gains at t are not finite"),
    ("FAULT_OUTPUT", 8, "fault: the law's output is not finite"),
    (
        "FAULT_NO_RATES",
        9,
        "fault: no rates given (qd NULL) and no observer configured",
    ),
];

/// What the generated files need to know of the crate.
pub struct Surface<'a> {
    /// `tvsmc-<robot>-controller`: the C names' prefix ([`prefix`]) and the headers' file names.
    pub package: String,
    pub n: usize,
    pub joints: Vec<String>,
    /// Whether `Params` has the `inertia` input (inertials `input`).
    pub inertia: bool,
    pub precision: Precision,
    /// Who writes the files, and where the Rust goes.
    pub route: Route<'a>,
}

impl<'a> Surface<'a> {
    /// The surface of `config`'s controller as `info` traced it: the package
    /// [`package_name`](crate::package_name) of the robot, the config's joints, an `inertia`
    /// input with inertials `input`.
    pub fn new(
        config: &RobotConfig,
        info: &GenerationInfo,
        precision: Precision,
        route: Route<'a>,
    ) -> Self {
        Surface {
            package: crate::package_name(&info.robot_name),
            n: info.n,
            joints: config.joints.iter().map(|j| j.name.clone()).collect(),
            inertia: info.inertials == Inertials::Input,
            precision,
            route,
        }
    }

    /// The package in snake case: the headers' file names (`include/<krate>.h`).
    pub fn krate(&self) -> String {
        self.package.replace('-', "_")
    }
    /// The static library a C program links: the generated crate's, or the build script's crate.
    fn library(&self) -> String {
        match self.route {
            Route::Generate => self.krate(),
            Route::BuildScript { library } => library.replace('-', "_"),
        }
    }
    /// `double` or `float`.
    pub fn c_real(&self) -> &'static str {
        match self.precision {
            Precision::F64 => "double",
            Precision::F32 => "float",
        }
    }
}

/// The fields of the C params struct, in order: (name, C type, length or 0 for a scalar,
/// comment). `real` is the crate's precision, `double` the law's constants (f64 in either).
fn fields(s: &Surface) -> Vec<(&'static str, &'static str, usize, &'static str)> {
    let n = s.n;
    let mut f = Vec::new();
    if s.inertia {
        f.push((
            "inertia",
            "real",
            11 * n,
            "the `inertia` input: ten per link, then the armatures",
        ));
    }
    f.extend([
        (
            "design",
            "real",
            3 * n,
            "lambda_1..lambda_N, then alpha0_i, alpha1_i per joint (1/s^2, 1/s)",
        ),
        (
            "law",
            "int",
            0,
            "LAW_POLE_PLACEMENT, LAW_CONTINUOUS, LAW_DISCRETE or LAW_SUPER_TWISTING",
        ),
        ("s0", "double", n, "continuous: surface p + s0_i, 1/s"),
        ("q", "double", n, "continuous: q_i"),
        ("k", "double", n, "continuous: k_i"),
        ("boundary_layer", "double", n, "continuous: phi_i (0: sgn)"),
        (
            "xi0",
            "double",
            n,
            "discrete, super-twisting: xi0_i, |xi0_i| < 1",
        ),
        ("eta", "double", n, "discrete: eta_i in (0, 2)"),
        ("k1", "double", n, "super-twisting: k1_i"),
        ("k2", "double", n, "super-twisting: k2_i"),
        (
            "sample_period",
            "double",
            0,
            "discrete, super-twisting: Ts, s",
        ),
        (
            "residual_gain",
            "double",
            0,
            "super-twisting: beta in (0, 1]",
        ),
        (
            "discretization",
            "int",
            0,
            "super-twisting: 0 implicit, 1 explicit",
        ),
        (
            "reaching",
            "int",
            0,
            "super-twisting: 0 integral (no reaching phase), 1 direct",
        ),
        (
            "observer",
            "int",
            0,
            "1: the extended-state observer (qd may be NULL in step), 0: none",
        ),
        ("bandwidth", "double", n, "observer: omega0_i, rad/s"),
        (
            "observer_period",
            "double",
            0,
            "observer: the period the ticks come at, s",
        ),
        (
            "compensate",
            "int",
            0,
            "observer: 1 subtracts the estimated disturbance",
        ),
        (
            "feedforward",
            "int",
            0,
            "1: add coulomb_i sgn(qd*_i) to tau",
        ),
        ("coulomb", "real", n, "feed-forward levels, N m (N)"),
        (
            "torque_limited",
            "int",
            0,
            "1: clip tau_i to +-torque_limit_i",
        ),
        ("torque_limit", "real", n, "N m (N)"),
        (
            "saturation_aware",
            "int",
            0,
            "1: the law sees the torque limits",
        ),
        (
            "torque_rate_limited",
            "int",
            0,
            "1: limit |dtau_i/dt| to max_torque_rate_i",
        ),
        ("max_torque_rate", "real", n, "N m/s (N/s)"),
        (
            "max_angle_error",
            "double",
            0,
            "supervisor: |q_i - q*_i| bound, rad (m)",
        ),
        (
            "max_rate",
            "double",
            0,
            "supervisor: |qd_i| bound, rad/s (m/s)",
        ),
        (
            "max_gap",
            "unsigned",
            0,
            "supervisor: control periods allowed between ticks",
        ),
        ("control_period", "double", 0, "s"),
        (
            "on_fault",
            "int",
            0,
            "ON_FAULT_REJECT (tau = 0), ON_FAULT_ZERO, ON_FAULT_HOLD",
        ),
    ]);
    f
}

/// `src/capi.rs`.
pub fn capi_rs(s: &Surface) -> String {
    let p = prefix(&s.package);
    let ty = s.precision.type_name();
    let header = header_path(&s.krate());
    let mut fields_rs = String::new();
    for (name, c, len, comment) in fields(s) {
        let rust = match c {
            "real" => ty,
            "double" => "f64",
            "int" => "c_int",
            _ => "u32",
        };
        let t = match len {
            0 => rust.to_string(),
            l if l == s.n => format!("[{rust}; N]"),
            l => format!("[{rust}; {l}]"),
        };
        let _ = writeln!(fields_rs, "    /// {comment}\n    pub {name}: {t},");
    }
    let mut status_rs = String::new();
    for (name, value, message) in STATUS {
        let _ = writeln!(
            status_rs,
            "/// {}.\npub const {name}: c_int = {value};",
            capitalized(message)
        );
    }
    let mut strerror = String::new();
    for (name, _, message) in STATUS {
        let _ = writeln!(strerror, "        {name} => c\"{message}\",");
    }
    let (inertia_to, inertia_from) = match s.inertia {
        true => (
            "        inertia: p.inertia,\n",
            "        inertia: c.inertia,\n",
        ),
        false => ("", ""),
    };
    let text = TEMPLATE_RS
        .replace("@ROOT@", s.route.root())
        .replace("@HEADER@", &header)
        .replace("@FIELDS@", &fields_rs)
        .replace("@STATUS@", &status_rs)
        .replace("@STRERROR@", &strerror)
        .replace("@INERTIA_TO@", inertia_to)
        .replace("@INERTIA_FROM@", inertia_from)
        .replace("@P@", &p)
        .replace("@UP@", &p.to_uppercase())
        .replace("@SIZE@", &controller_size_bound(s.n).to_string())
        .replace("@ALIGN@", &CONTROLLER_ALIGN_BOUND.to_string())
        .replace("@T@", ty)
        .replace("@NQ@", &(3 * s.n).to_string())
        .replace(
            "@CAST@",
            match s.precision {
                Precision::F64 => "",
                Precision::F32 => " as f32",
            },
        );
    match s.route {
        Route::Generate => text,
        // A build script's crate may be of edition 2024, where `no_mangle` must be marked
        // unsafe (accepted by every edition since Rust 1.82) and an unsafe fn's body is not an
        // unsafe block (`unsafe_op_in_unsafe_fn` warns; this module's contracts are its docs).
        Route::BuildScript { .. } => text
            .replace("#[no_mangle]", "#[unsafe(no_mangle)]")
            .replacen(
                "#![allow(unsafe_code)]",
                "#![allow(unsafe_code, unsafe_op_in_unsafe_fn)]",
                1,
            ),
    }
}

fn capitalized(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().chain(c).collect())
        .unwrap_or_default()
}

const TEMPLATE_RS: &str = r#"//! The C ABI of [`Controller`], declared by `@HEADER@`: memory the caller owns
//! ([`@P@_controller_size`], [`@P@_controller_align`], [`@P@_init`]), the config's values as a
//! plain struct ([`CParams`], [`@P@_default_params`]), [`@P@_reset`], [`@P@_step`],
//! [`@P@_gains`], and status codes ([`@P@_strerror`]). No allocation and no lock; no panic
//! crosses the boundary: every pointer is checked for NULL, the arrays are copied in and out
//! without an alignment requirement, their lengths are the header's, and bad numbers are the
//! supervisor's faults (a status, τ = 0 or the held τ, latched until [`@P@_reset`]).
#![allow(unsafe_code)] // the C boundary: raw pointers, checked before use

use @ROOT@::controller::{
    reference_jets, Actuation, Bounds, Controller, Discretization, LawParams, ObserverParams, Reaching,
    OnFault, Params, DEFAULT_PARAMS, N,
};
use core::ffi::{c_char, c_int, c_void};
use core::mem::{align_of, size_of};
use tvsmc_controller::FaultKind;

/// Marks a handle that [`@P@_init`] wrote.
const MAGIC: u64 = 0x7476_736d_635f_6162;

/// What the caller's memory holds.
#[repr(C)]
struct Handle {
    magic: u64,
    controller: Controller,
}

/// Bytes that always hold a controller (the header's `@UP@_CONTROLLER_SIZE`, for static
/// storage); [`@P@_controller_size`] is the exact figure.
pub const CONTROLLER_SIZE: usize = @SIZE@;

/// An alignment that always suffices (`@UP@_CONTROLLER_ALIGN`); [`@P@_controller_align`] is the
/// exact figure.
pub const CONTROLLER_ALIGN: usize = @ALIGN@;

const _: () = assert!(
    size_of::<Handle>() <= CONTROLLER_SIZE && align_of::<Handle>() <= CONTROLLER_ALIGN,
    "the controller outgrew the header's CONTROLLER_SIZE or CONTROLLER_ALIGN: raise \
     controller_size_bound in tvsmc's tvsmc-build/src/capi.rs"
);

@STATUS@
/// `law`: pole placement only.
pub const LAW_POLE_PLACEMENT: c_int = 0;
/// `law`: the continuous sliding-mode law.
pub const LAW_CONTINUOUS: c_int = 1;
/// `law`: the discrete sliding-mode law.
pub const LAW_DISCRETE: c_int = 2;
/// `law`: super-twisting.
pub const LAW_SUPER_TWISTING: c_int = 3;

/// The constant inputs of a controller, as a plain C struct (`@P@_params`): [`Params`] with its
/// enums and options as codes and flags. SI units.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CParams {
@FIELDS@}

/// A C flag: 0 or 1.
fn flag(x: c_int) -> Option<bool> {
    match x {
        0 => Some(false),
        1 => Some(true),
        _ => None,
    }
}

impl CParams {
    /// `p` as codes and flags; the fields of the laws it does not use are zeros.
    pub fn of(p: &Params) -> Self {
        let zero = [0.0; N];
        let mut c = CParams {
@INERTIA_TO@            design: p.design,
            law: LAW_POLE_PLACEMENT,
            s0: zero,
            q: zero,
            k: zero,
            boundary_layer: zero,
            xi0: zero,
            eta: zero,
            k1: zero,
            k2: zero,
            sample_period: 0.0,
            residual_gain: 0.0,
            discretization: 0,
            reaching: 0,
            observer: 0,
            bandwidth: zero,
            observer_period: 0.0,
            compensate: 0,
            feedforward: 0,
            coulomb: [0.0; N],
            torque_limited: 0,
            torque_limit: [0.0; N],
            saturation_aware: c_int::from(p.actuation.saturation_aware),
            torque_rate_limited: 0,
            max_torque_rate: [0.0; N],
            max_angle_error: p.bounds.max_angle_error,
            max_rate: p.bounds.max_rate,
            max_gap: p.bounds.max_gap,
            control_period: p.bounds.control_period,
            on_fault: match p.bounds.on_fault {
                OnFault::Reject => 0,
                OnFault::Zero => 1,
                OnFault::Hold => 2,
            },
        };
        match p.law {
            LawParams::PolePlacement => {}
            LawParams::Continuous {
                s0,
                q,
                k,
                boundary_layer,
            } => {
                (c.law, c.s0, c.q, c.k) = (LAW_CONTINUOUS, s0, q, k);
                c.boundary_layer = boundary_layer;
            }
            LawParams::Discrete {
                xi0,
                eta,
                sample_period,
            } => (c.law, c.xi0, c.eta, c.sample_period) = (LAW_DISCRETE, xi0, eta, sample_period),
            LawParams::SuperTwisting {
                xi0,
                k1,
                k2,
                sample_period,
                residual_gain,
                discretization,
                reaching,
            } => {
                (c.law, c.xi0, c.k1, c.k2) = (LAW_SUPER_TWISTING, xi0, k1, k2);
                (c.sample_period, c.residual_gain) = (sample_period, residual_gain);
                c.discretization = match discretization {
                    Discretization::Implicit => 0,
                    Discretization::Explicit => 1,
                };
                c.reaching = match reaching {
                    Reaching::Integral => 0,
                    Reaching::Direct => 1,
                };
            }
        }
        if let Some(o) = p.observer {
            (c.observer, c.bandwidth, c.observer_period) = (1, o.bandwidth, o.period);
            c.compensate = c_int::from(o.compensate);
        }
        if let Some(v) = p.actuation.feedforward {
            (c.feedforward, c.coulomb) = (1, v);
        }
        if let Some(v) = p.actuation.torque_limit {
            (c.torque_limited, c.torque_limit) = (1, v);
        }
        if let Some(v) = p.actuation.max_torque_rate {
            (c.torque_rate_limited, c.max_torque_rate) = (1, v);
        }
        c
    }

    /// The [`Params`] these codes and flags say; `None` for an unknown code or a flag other than
    /// 0 and 1 (the values themselves are the law's and the observer's to refuse).
    pub fn params(&self) -> Option<Params> {
        let c = self;
        let law = match c.law {
            LAW_POLE_PLACEMENT => LawParams::PolePlacement,
            LAW_CONTINUOUS => LawParams::Continuous {
                s0: c.s0,
                q: c.q,
                k: c.k,
                boundary_layer: c.boundary_layer,
            },
            LAW_DISCRETE => LawParams::Discrete {
                xi0: c.xi0,
                eta: c.eta,
                sample_period: c.sample_period,
            },
            LAW_SUPER_TWISTING => LawParams::SuperTwisting {
                xi0: c.xi0,
                k1: c.k1,
                k2: c.k2,
                sample_period: c.sample_period,
                residual_gain: c.residual_gain,
                discretization: match c.discretization {
                    0 => Discretization::Implicit,
                    1 => Discretization::Explicit,
                    _ => return None,
                },
                reaching: match c.reaching {
                    0 => Reaching::Integral,
                    1 => Reaching::Direct,
                    _ => return None,
                },
            },
            _ => return None,
        };
        let observer = match flag(c.observer)? {
            true => Some(ObserverParams {
                bandwidth: c.bandwidth,
                period: c.observer_period,
                compensate: flag(c.compensate)?,
            }),
            false => None,
        };
        let on = |f: c_int, v: [@T@; N]| flag(f).map(|on| on.then_some(v));
        Some(Params {
@INERTIA_FROM@            design: c.design,
            law,
            observer,
            actuation: Actuation {
                feedforward: on(c.feedforward, c.coulomb)?,
                torque_limit: on(c.torque_limited, c.torque_limit)?,
                saturation_aware: flag(c.saturation_aware)?,
                max_torque_rate: on(c.torque_rate_limited, c.max_torque_rate)?,
            },
            bounds: Bounds {
                max_angle_error: c.max_angle_error,
                max_rate: c.max_rate,
                max_gap: c.max_gap,
                control_period: c.control_period,
                on_fault: match c.on_fault {
                    0 => OnFault::Reject,
                    1 => OnFault::Zero,
                    2 => OnFault::Hold,
                    _ => return None,
                },
            },
        })
    }
}

/// The status of a fault.
fn status(kind: FaultKind) -> c_int {
    match kind {
        FaultKind::NotFinite => FAULT_NOT_FINITE,
        FaultKind::TimeBackwards => FAULT_TIME_BACKWARDS,
        FaultKind::TimeRepeated => FAULT_TIME_REPEATED,
        FaultKind::Gap => FAULT_GAP,
        FaultKind::AngleError => FAULT_ANGLE_ERROR,
        FaultKind::Rate => FAULT_RATE,
        FaultKind::Gains => FAULT_GAINS,
        FaultKind::Output => FAULT_OUTPUT,
        FaultKind::NoRates => FAULT_NO_RATES,
    }
}

/// The controller `h` points to, if [`@P@_init`] wrote it there.
///
/// # Safety
/// `h` is NULL or points to at least [`@P@_controller_size`] readable bytes.
unsafe fn controller<'a>(h: *mut c_void) -> Result<&'a mut Controller, c_int> {
    if h.is_null() {
        return Err(ERR_NULL);
    }
    if !(h as *const Handle).is_aligned() {
        return Err(ERR_MEMORY);
    }
    let handle = &mut *(h as *mut Handle);
    if handle.magic != MAGIC {
        return Err(ERR_HANDLE);
    }
    Ok(&mut handle.controller)
}

/// N values from `p` (no alignment required).
///
/// # Safety
/// `p` points to N readable values.
unsafe fn read(p: *const @T@) -> [@T@; N] {
    (p as *const [@T@; N]).read_unaligned()
}

/// Writes `v` to `p` unless it is NULL.
///
/// # Safety
/// `p` is NULL or points to `L` writable values.
unsafe fn write<const L: usize>(p: *mut @T@, v: &[@T@; L]) {
    if !p.is_null() {
        (p as *mut [@T@; L]).write_unaligned(*v);
    }
}

/// Bytes of memory a controller needs.
#[no_mangle]
pub extern "C" fn @P@_controller_size() -> usize {
    size_of::<Handle>()
}

/// The alignment the controller's memory needs, bytes.
#[no_mangle]
pub extern "C" fn @P@_controller_align() -> usize {
    align_of::<Handle>()
}

/// Writes the config's values ([`DEFAULT_PARAMS`]) to `out`: [`OK`], or [`ERR_NULL`].
///
/// # Safety
/// `out` is NULL or points to a writable `@P@_params`.
#[no_mangle]
pub unsafe extern "C" fn @P@_default_params(out: *mut CParams) -> c_int {
    if out.is_null() {
        return ERR_NULL;
    }
    out.write_unaligned(CParams::of(&DEFAULT_PARAMS));
    OK
}

/// Builds a controller in `mem` (`len` bytes, aligned to [`@P@_controller_align`]) from `params`
/// (NULL: the config's values). [`OK`], [`ERR_NULL`], [`ERR_MEMORY`] or [`ERR_PARAMS`]; nothing
/// is written on an error.
///
/// # Safety
/// `mem` is NULL or points to `len` writable bytes; `params` is NULL or points to a readable
/// `@P@_params`.
#[no_mangle]
pub unsafe extern "C" fn @P@_init(mem: *mut c_void, len: usize, params: *const CParams) -> c_int {
    if mem.is_null() {
        return ERR_NULL;
    }
    if len < size_of::<Handle>() || !(mem as *const Handle).is_aligned() {
        return ERR_MEMORY;
    }
    let params = match params.is_null() {
        true => DEFAULT_PARAMS,
        false => match params.read_unaligned().params() {
            Some(p) => p,
            None => return ERR_PARAMS,
        },
    };
    match Controller::new(params) {
        Ok(controller) => {
            (mem as *mut Handle).write(Handle {
                magic: MAGIC,
                controller,
            });
            OK
        }
        Err(_) => ERR_PARAMS,
    }
}

/// Starts over (the law, the observer, the supervisor's latched fault and clock); the observer's
/// rate error starts from `dqd0` (N values; NULL: zeros). [`OK`], [`ERR_NULL`], [`ERR_HANDLE`].
///
/// # Safety
/// `h` as for [`@P@_step`]; `dqd0` is NULL or points to N readable values.
#[no_mangle]
pub unsafe extern "C" fn @P@_reset(h: *mut c_void, dqd0: *const @T@) -> c_int {
    let c = match controller(h) {
        Ok(c) => c,
        Err(e) => return e,
    };
    match dqd0.is_null() {
        true => c.reset(),
        false => c.reset_from(&read(dqd0)),
    }
    OK
}

/// One tick at `t` (s) for the measured positions `q` and rates `qd` (N values each; `qd` may
/// be NULL with the observer): writes τ to `tau` and σ to `sigma` (N values each; `sigma` may be
/// NULL). [`OK`]; a fault status (positive) with τ = 0, or the last good τ under
/// `ON_FAULT_HOLD`, and σ = 0, latched until [`@P@_reset`]; [`ERR_NULL`] (τ = 0 when `tau` is
/// given), [`ERR_MEMORY`], [`ERR_HANDLE`].
///
/// # Safety
/// `h` is NULL or points to [`@P@_controller_size`] bytes that [`@P@_init`] wrote (other bytes
/// are refused by their mark); `q`, `qd`, `tau`, `sigma` are NULL or point to N values.
#[no_mangle]
pub unsafe extern "C" fn @P@_step(
    h: *mut c_void,
    t: f64,
    q: *const @T@,
    qd: *const @T@,
    tau: *mut @T@,
    sigma: *mut @T@,
) -> c_int {
    let zero = [0.0; N];
    let c = match controller(h) {
        Ok(c) => c,
        Err(e) => {
            write(tau, &zero);
            return e;
        }
    };
    if q.is_null() || tau.is_null() {
        write(tau, &zero);
        return ERR_NULL;
    }
    let qd = match qd.is_null() {
        true => None,
        false => Some(read(qd)),
    };
    let answer = c.step(t, &read(q), qd.as_ref());
    write(tau, &answer);
    match c.fault() {
        None => {
            write(sigma, &c.last().sigma);
            OK
        }
        Some(f) => {
            write(sigma, &zero);
            status(f.kind)
        }
    }
}

/// The gains along the config's reference at `t` (s) into the non-NULL outputs (row-major, the
/// lengths of the header: x* 2N, u* N, A 2N×2N, B 2N×N, T 2N×2N, D N×2N, Λ N×N). [`OK`],
/// [`FAULT_NOT_FINITE`] (t), [`FAULT_GAINS`] (a value not finite; written as computed),
/// [`ERR_NULL`], [`ERR_MEMORY`], [`ERR_HANDLE`]. No state changes.
///
/// # Safety
/// `h` as for [`@P@_step`]; each output is NULL or points to its length of values.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn @P@_gains(
    h: *mut c_void,
    t: f64,
    xs: *mut @T@,
    us: *mut @T@,
    a: *mut @T@,
    b: *mut @T@,
    t_mat: *mut @T@,
    d: *mut @T@,
    lambda: *mut @T@,
) -> c_int {
    let c = match controller(h) {
        Ok(c) => c,
        Err(e) => return e,
    };
    if !t.is_finite() {
        return FAULT_NOT_FINITE;
    }
    let jets = reference_jets(t);
    let reference: [@T@; @NQ@] = core::array::from_fn(|k| jets[k / 3][k % 3]@CAST@);
    let g = c.gains_at(&reference);
    write(xs, &g.xs);
    write(us, &g.us);
    write(a, &g.a);
    write(b, &g.b);
    write(t_mat, &g.t);
    write(d, &g.d);
    write(lambda, &g.lambda);
    let outputs: [&[@T@]; 7] = [&g.xs, &g.us, &g.a, &g.b, &g.t, &g.d, &g.lambda];
    match outputs.iter().all(|o| o.iter().all(|x| x.is_finite())) {
        true => OK,
        false => FAULT_GAINS,
    }
}

/// A static, NUL-terminated message for a status.
#[no_mangle]
pub extern "C" fn @P@_strerror(status: c_int) -> *const c_char {
    match status {
@STRERROR@        _ => c"unknown status",
    }
    .as_ptr()
}
"#;

/// `include/<crate>.h`.
pub fn header(s: &Surface) -> String {
    let p = prefix(&s.package);
    let up = p.to_uppercase();
    let n = s.n;
    let real = s.c_real();
    let guard = format!("{}_H", s.krate().to_uppercase());
    let preamble = match s.route {
        Route::Generate => format!(
            "/* @generated by tvsmc generate — do not edit.\n\
             *\n\
             * The C ABI of `{package}` (src/capi.rs): the config's controller, one tick from measured\n\
             * positions (and rates) to a clipped torque, as `tvsmc serve` answers. Memory the caller\n\
             * owns, no allocation, no lock, status codes ({p}_strerror). Link the static library\n\
             * (target/release/lib{krate}.a, with -lm -lpthread -ldl on a host, where the crate links\n\
             * std: its default feature) or the shared one. C99 and C++.\n",
            package = s.package,
            krate = s.krate(),
        ),
        Route::BuildScript { .. } => format!(
            "/* @generated by {BUILD_SCRIPT} — do not edit.\n\
             *\n\
             * The C ABI of the controller a build script generated (tvsmc_build::ControllerBuilder,\n\
             * the `capi` module of its OUT_DIR file) for the robot of `{package}`: the config's\n\
             * controller, one tick from measured positions (and rates) to a clipped torque, as\n\
             * `tvsmc serve` answers. Memory the caller owns, no allocation, no lock, status codes\n\
             * ({p}_strerror). Link the crate's static library (lib{library}.a, with -lm -lpthread\n\
             * -ldl on a host where it links std). C99 and C++.\n",
            package = s.package,
            library = s.library(),
        ),
    };
    let mut h = format!(
        "{preamble}\
         *\n\
         *     void *mem = aligned_alloc({p}_controller_align(), {p}_controller_size());\n\
         *     int s = {p}_init(mem, {p}_controller_size(), NULL);   // NULL: the config's values\n\
         *     s = {p}_step(mem, t, q, NULL, tau, sigma);              // every control period\n\
         *\n\
         * Units SI: s, rad or m, N m or N. {real} is the crate's precision; the law's constants\n\
         * are double in either.\n\
         */\n\
         #ifndef {guard}\n#define {guard}\n\n\
         #include <stddef.h>\n\n\
         #ifdef __cplusplus\nextern \"C\" {{\n#endif\n\n\
         /* Joints, states, and the lengths of the arrays. */\n\
         #define {up}_N {n}\n\
         #define {up}_NX {nx}\n\
         #define {up}_DESIGN_LEN {nd}\n",
        nx = 2 * n,
        nd = 3 * n,
    );
    if s.inertia {
        let _ = writeln!(h, "#define {up}_INERTIA_LEN {}", 11 * n);
    }
    let names: Vec<String> = s.joints.iter().map(|j| format!("{j:?}")).collect();
    let _ = write!(
        h,
        "/* The joints, root to tip: `static const char *names[] = {up}_JOINT_NAMES;` */\n\
         #define {up}_JOINT_NAMES {{ {} }}\n\n\
         /* Status codes: 0 ok, negative the caller's errors, positive the supervisor's faults\n\
         * (latched until {p}_reset). */\n",
        names.join(", ")
    );
    for (name, value, message) in STATUS {
        let _ = writeln!(h, "#define {up}_{name} {value} /* {message} */");
    }
    let _ = write!(
        h,
        "\n#define {up}_LAW_POLE_PLACEMENT 0\n#define {up}_LAW_CONTINUOUS 1\n\
         #define {up}_LAW_DISCRETE 2\n#define {up}_LAW_SUPER_TWISTING 3\n\
         #define {up}_ON_FAULT_REJECT 0\n#define {up}_ON_FAULT_ZERO 1\n\
         #define {up}_ON_FAULT_HOLD 2\n\n\
         /* The constant inputs: the config's values by {p}_default_params. */\n\
         typedef struct {{\n"
    );
    for (name, c, len, comment) in fields(s) {
        let c = if c == "real" { real } else { c };
        let dims = match len {
            0 => String::new(),
            l => format!("[{l}]"),
        };
        let _ = writeln!(h, "    {c} {name}{dims}; /* {comment} */");
    }
    let _ = write!(
        h,
        "}} {p}_params;\n\n\
         /* Bytes and alignment that always hold a controller, for static storage (bounds the\n\
         * crate asserts when it compiles; {p}_controller_size and _align are the exact figures):\n\
         *     static _Alignas({up}_CONTROLLER_ALIGN) unsigned char mem[{up}_CONTROLLER_SIZE]; (C11) */\n\
         #define {up}_CONTROLLER_SIZE {size}\n\
         #define {up}_CONTROLLER_ALIGN {align}\n\n\
         /* Bytes and alignment of a controller's memory. */\n\
         size_t {p}_controller_size(void);\n\
         size_t {p}_controller_align(void);\n\
         /* The config's values. */\n\
         int {p}_default_params({p}_params *out);\n\
         /* Builds a controller in mem (len bytes); params NULL: the config's values. */\n\
         int {p}_init(void *mem, size_t len, const {p}_params *params);\n\
         /* Starts over; the observer's rate error from dqd0 (N values, NULL: zeros). */\n\
         int {p}_reset(void *h, const {real} *dqd0);\n\
         /* One tick: q, qd (NULL with the observer) in; tau, sigma (may be NULL) out, N each.\n\
         * On a fault: its status, tau = 0 (or the held tau), latched until reset. */\n\
         int {p}_step(void *h, double t, const {real} *q, const {real} *qd, {real} *tau, {real} *sigma);\n\
         /* The gains along the config's reference at t into the non-NULL outputs (row-major):\n\
         * xs NX, us N, a NX*NX, b NX*N, t_mat NX*NX, d N*NX, lambda N*N. */\n\
         int {p}_gains(void *h, double t, {real} *xs, {real} *us, {real} *a, {real} *b,\n\
         \x20   {real} *t_mat, {real} *d, {real} *lambda);\n\
         /* A static message for a status. */\n\
         const char *{p}_strerror(int status);\n\n\
         #ifndef tvsmc_strerror\n#define tvsmc_strerror {p}_strerror\n#endif\n\n\
         #ifdef __cplusplus\n}}\n#endif\n\n#endif /* {guard} */\n",
        size = controller_size_bound(n),
        align = CONTROLLER_ALIGN_BOUND,
    );
    h
}

/// `include/<crate>.hpp`: the header-only C++17 wrapper over the C ABI.
pub fn wrapper(s: &Surface) -> String {
    let p = prefix(&s.package);
    let up = p.to_uppercase();
    let mut statuses = String::new();
    for (name, _, message) in STATUS {
        let _ = writeln!(
            statuses,
            "    {} = {up}_{name}, ///< {message}",
            name.to_lowercase()
        );
    }
    let by = match s.route {
        Route::Generate => "tvsmc generate",
        Route::BuildScript { .. } => BUILD_SCRIPT,
    };
    TEMPLATE_HPP
        .replacen("tvsmc generate", by, 1)
        .replace("@STATUSES@", &statuses)
        .replace("@PACKAGE@", &s.package)
        .replace("@KRATE@", &s.krate())
        .replace("@GUARD@", &format!("{}_HPP", s.krate().to_uppercase()))
        .replace("@REAL@", s.c_real())
        .replace("@UP@", &up)
        .replace("@P@", &p)
}

const TEMPLATE_HPP: &str = r#"/* @generated by tvsmc generate — do not edit.
 *
 * The C++17 wrapper of `@PACKAGE@`'s C ABI (@KRATE@.h), header-only: @P@::Controller owns
 * its controller's memory inside the object (@UP@_CONTROLLER_SIZE bytes, a bound the crate
 * asserts when it compiles; the constructor checks the linked library's exact size against
 * it), so building one allocates nothing, and nothing is freed: the controller holds no
 * resource. step() is noexcept and returns a Status; no exception, allocation or lock anywhere.
 * Link as for the C header (the static library, -lm -lpthread -ldl on a host).
 *
 * The ros2_control pattern: build in on_configure, step in update().
 *
 *     #include "@KRATE@.hpp"
 *     class TvsmcController : public controller_interface::ControllerInterface {
 *       std::optional<@P@::Controller> ctrl_;  // storage in the object, no heap
 *       rclcpp::Time t0_;
 *       CallbackReturn on_configure(const rclcpp_lifecycle::State &) override {
 *         @P@::Params p = @P@::Controller::default_params();  // then ROS parameters
 *         ctrl_.emplace(p);
 *         return ctrl_->ok() ? CallbackReturn::SUCCESS : CallbackReturn::ERROR;
 *       }
 *       CallbackReturn on_activate(const rclcpp_lifecycle::State &) override {
 *         ctrl_->reset();
 *         t0_ = get_node()->now();
 *         return CallbackReturn::SUCCESS;
 *       }
 *       controller_interface::return_type update(const rclcpp::Time &time,
 *                                                const rclcpp::Duration &) override {
 *         @P@::Joints q, qd, tau;
 *         for (std::size_t i = 0; i < @P@::N; i++) {
 *           q[i] = state_interfaces_[2 * i].get_value();
 *           qd[i] = state_interfaces_[2 * i + 1].get_value();
 *         }
 *         @P@::Status s = ctrl_->step((time - t0_).seconds(), q, qd, tau);  // or step(t, q, tau)
 *         for (std::size_t i = 0; i < @P@::N; i++) command_interfaces_[i].set_value(tau[i]);
 *         return s == @P@::Status::ok ? controller_interface::return_type::OK
 *                                     : controller_interface::return_type::ERROR;
 *       }
 *     };
 *
 * On a fault, step writes τ = 0 (or the held τ with ON_FAULT_HOLD) and the fault's status,
 * latched until reset().
 */
#ifndef @GUARD@
#define @GUARD@

#include "@KRATE@.h"

#include <array>
#include <cstddef>

namespace @P@ {

/** The crate's precision. */
using real = @REAL@;
/** Joints. */
inline constexpr std::size_t N = @UP@_N;
/** States: positions, then rates. */
inline constexpr std::size_t NX = @UP@_NX;
/** One value per joint, root to tip. */
using Joints = std::array<real, N>;
/** The constant inputs (the C struct: codes, flags, SI units). */
using Params = @P@_params;
/** The joints' names, root to tip. */
inline constexpr const char *joint_names[N] = @UP@_JOINT_NAMES;

/** The C ABI's status codes: ok, the caller's errors (err_*), the supervisor's faults (fault_*,
 * latched until reset). */
enum class Status : int {
@STATUSES@};

/** A static message for a status. */
inline const char *to_string(Status s) noexcept {
    return @P@_strerror(static_cast<int>(s));
}

/** Whether s is one of the supervisor's faults (latched until reset). */
inline constexpr bool is_fault(Status s) noexcept {
    return static_cast<int>(s) > 0;
}

/** The gains along the config's reference at one instant, row-major. */
struct Gains {
    std::array<real, NX> xs;         ///< x* = (q*, qd*)
    std::array<real, N> us;          ///< u*
    std::array<real, NX * NX> a;     ///< A
    std::array<real, NX * N> b;      ///< B
    std::array<real, NX * NX> t;     ///< T
    std::array<real, N * NX> d;      ///< D
    std::array<real, N * N> lambda;  ///< Lambda
};

/** The config's controller (or one of other Params), in memory the object owns. Neither copied
 * nor moved: hold it in a std::optional (emplace) or a std::unique_ptr to place it. */
class Controller {
  public:
    /** The config's values (default_params). */
    Controller() noexcept : Controller(default_params()) {}

    /** A controller of p; status() says whether p was accepted (ok, or err_params and a
     * controller that answers err_handle, τ = 0, to every step). */
    explicit Controller(const Params &p) noexcept : params_(p) {
        if (@P@_controller_size() > sizeof storage_ || @P@_controller_align() > alignof(Storage)) {
            status_ = Status::err_memory;  // a library built from another crate than this header
        } else {
            status_ = Status(@P@_init(storage_.bytes, sizeof storage_, &params_));
        }
    }

    Controller(const Controller &) = delete;
    Controller &operator=(const Controller &) = delete;

    /** The config's values. */
    static Params default_params() noexcept {
        Params p{};
        @P@_default_params(&p);
        return p;
    }

    /** The Params it was built with. */
    const Params &params() const noexcept { return params_; }
    /** What building it answered: ok, err_params or err_memory. */
    Status status() const noexcept { return status_; }
    /** Whether it was built. */
    bool ok() const noexcept { return status_ == Status::ok; }

    /** Starts over (the law, the observer, the latched fault, the clock). */
    Status reset() noexcept { return Status(@P@_reset(handle(), nullptr)); }
    /** Starts over, the observer's rate error from dqd0. */
    Status reset(const Joints &dqd0) noexcept { return Status(@P@_reset(handle(), dqd0.data())); }

    /** One tick at t (s) from positions q and rates qd: τ into tau (σ into *sigma if given). */
    Status step(double t, const Joints &q, const Joints &qd, Joints &tau,
                Joints *sigma = nullptr) noexcept {
        return step(t, q.data(), qd.data(), tau.data(), sigma ? sigma->data() : nullptr);
    }
    /** One tick from positions alone (the observer estimates the rates; without one: the
     * fault no_rates). */
    Status step(double t, const Joints &q, Joints &tau, Joints *sigma = nullptr) noexcept {
        return step(t, q.data(), nullptr, tau.data(), sigma ? sigma->data() : nullptr);
    }
    /** The C call: N values behind each pointer, qd and sigma may be null. */
    Status step(double t, const real *q, const real *qd, real *tau, real *sigma) noexcept {
        return Status(@P@_step(handle(), t, q, qd, tau, sigma));
    }

    /** The gains along the config's reference at t (no state changes). */
    Status gains(double t, Gains &g) noexcept {
        return Status(@P@_gains(handle(), t, g.xs.data(), g.us.data(), g.a.data(), g.b.data(),
                                g.t.data(), g.d.data(), g.lambda.data()));
    }

    /** The C handle, for the C functions. */
    void *handle() noexcept { return storage_.bytes; }

  private:
    struct Storage {
        alignas(@UP@_CONTROLLER_ALIGN) unsigned char bytes[@UP@_CONTROLLER_SIZE];
    };
    Storage storage_{};  // zeros: a handle init did not write is refused (err_handle)
    Params params_;
    Status status_;
};

}  // namespace @P@

#endif /* @GUARD@ */
"#;
