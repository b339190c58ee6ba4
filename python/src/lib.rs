//! `tvsmc._tvsmc`, the native module of the Python package `tvsmc` (docs/python.md): configs
//! ([`PyConfig`]), the controller of `tvsmc serve` stepped in-process ([`PyController`], on
//! tvsmc-runtime's [`Session`], the very code `serve` runs per line) and the gains along the
//! reference as numpy arrays ([`gains`]).
//!
//! Errors are Python exceptions carrying the CLI's messages: `ValueError` for a bad config, key,
//! value or array (naming it and, for an array, the shape expected), `TypeError` for an argument
//! of the wrong kind, `OSError` for a file that cannot be read, `FaultError` (a `ValueError`) for
//! a tick the supervisor refuses, `RuntimeError` for a computation that fails. Nothing here
//! panics on any input: every check happens before the runtime's asserts could fire.

use numpy::npyffi::NPY_ARRAY_WRITEABLE;
use numpy::{
    dtype, PyArray1, PyArrayDescrMethods, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyKeyError, PyOSError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use tvsmc::generated::{GeneratedRobotSource, GeneratedSource, GenerationError, COMPILED_ROBOTS};
use tvsmc_runtime::config::robot::{repair_line, robot_config_for};
use tvsmc_runtime::config::{default_config_text, GainPath, RunConfig};
use tvsmc_runtime::gains::{GainSource, Gains};
use tvsmc_runtime::numeric_source::NumericSource;
use tvsmc_runtime::serve::{arm_controller, robot_controller, Faulted, Session};

pyo3::create_exception!(
    _tvsmc,
    FaultError,
    PyValueError,
    "A tick the controller's supervisor refused (`[limits]`: a non-finite or implausible \
     measurement, a time that does not advance, non-finite gains or output), or a fault latched \
     since: no torque was computed. Raised when `[limits] on_fault = \"reject\"` (the default); \
     `reset()` clears it."
);

mod runs;

fn value_error(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

/// The `config` argument: a `tvsmc.Config`, else `TypeError`.
fn config_arg<'a, 'py>(config: &'a Bound<'py, PyAny>) -> PyResult<&'a Bound<'py, PyConfig>> {
    config.cast::<PyConfig>().map_err(|_| {
        PyTypeError::new_err(format!(
            "config: expected a tvsmc.Config, got {}",
            type_name(config)
        ))
    })
}

/// Emits a Python `UserWarning` (the CLI's `warning: …` lines).
fn warn(py: Python<'_>, msg: &str) -> PyResult<()> {
    let category = py.get_type::<pyo3::exceptions::PyUserWarning>();
    let msg = std::ffi::CString::new(msg.replace('\0', " ")).unwrap_or_default();
    PyErr::warn(py, category.as_any(), &msg, 1)
}

// ---------------------------------------------------------------------------------------------
// Config

/// A validated tvsmc config (the paper's arm, or a URDF robot with a `[robot]` table).
///
/// Keys are dotted paths into the TOML, as the CLI's messages name them: `cfg["sliding.law"]`,
/// `cfg["pole_placement.alpha"]`, `cfg["disturbance[0].amplitude"]`, or a whole table
/// `cfg["sliding"]` (a dict). Reading gives the value as written in the config (a key not written
/// raises `KeyError`: its default applies). Assigning or deleting a key edits the TOML (comments
/// kept) and validates the whole config again, with the CLI's message on refusal (`ValueError`
/// naming the key; the config is then left unchanged).
#[pyclass(frozen, module = "tvsmc._tvsmc", name = "Config")]
struct PyConfig {
    state: Mutex<ConfigState>,
}

#[derive(Clone)]
struct ConfigState {
    /// The TOML as edited (comments kept).
    text: String,
    /// The directory relative paths in the config are resolved from.
    dir: PathBuf,
    /// The parsed text (values for reading).
    table: toml::Table,
    /// The validated config.
    run: RunConfig,
}

impl ConfigState {
    fn parse(text: String, dir: PathBuf) -> Result<Self, String> {
        let run = RunConfig::parse(&text, &dir).map_err(|e| e.to_string())?;
        let table: toml::Table = toml::from_str(&text).map_err(|e| e.to_string())?;
        Ok(ConfigState {
            text,
            dir,
            table,
            run,
        })
    }
}

impl PyConfig {
    fn new(py: Python<'_>, state: ConfigState) -> PyResult<Self> {
        if let RunConfig::Robot(c) = &state.run {
            for r in &c.repaired {
                warn(py, &format!("{}: {}", c.urdf.display(), repair_line(r)))?;
            }
        }
        Ok(PyConfig {
            state: Mutex::new(state),
        })
    }

    fn lock(&self) -> PyResult<std::sync::MutexGuard<'_, ConfigState>> {
        self.state
            .lock()
            .map_err(|_| PyRuntimeError::new_err("the config's lock is poisoned"))
    }

    fn run(&self) -> PyResult<RunConfig> {
        Ok(self.lock()?.run.clone())
    }
}

/// One segment of a key path: a table key, with an index into an array (of tables).
struct Segment<'a> {
    key: &'a str,
    index: Option<usize>,
}

/// `a.b[2].c` as segments; the error names the key.
fn segments(key: &str) -> PyResult<Vec<Segment<'_>>> {
    let bad = || {
        value_error(format!(
            "{key:?}: not a key path (`section.key`, `disturbance[0].kind`)"
        ))
    };
    key.split('.')
        .map(|s| {
            let (name, index) = match s.find('[') {
                Some(i) if s.ends_with(']') => {
                    let index = s[i + 1..s.len() - 1].parse::<usize>().map_err(|_| bad())?;
                    (&s[..i], Some(index))
                }
                Some(_) => return Err(bad()),
                None => (s, None),
            };
            if name.is_empty() {
                return Err(bad());
            }
            Ok(Segment { key: name, index })
        })
        .collect()
}

/// The value at `path` in `table`, if written.
fn lookup<'a>(table: &'a toml::Table, path: &[Segment<'_>]) -> Option<&'a toml::Value> {
    let mut value: Option<&toml::Value> = None;
    let mut current = table;
    for (k, seg) in path.iter().enumerate() {
        let mut v = current.get(seg.key)?;
        if let Some(i) = seg.index {
            v = v.as_array()?.get(i)?;
        }
        if k + 1 < path.len() {
            current = v.as_table()?;
        }
        value = Some(v);
    }
    value
}

fn toml_to_py<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => PyString::new(py, s).into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => PyFloat::new(py, *f).into_any(),
        toml::Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        toml::Value::Datetime(d) => PyString::new(py, &d.to_string()).into_any(),
        toml::Value::Array(a) => {
            let items = a
                .iter()
                .map(|x| toml_to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        toml::Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, x) in t {
                d.set_item(k, toml_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// A Python value as a TOML item for `key` (tables and arrays of tables as such).
fn py_to_item(key: &str, v: &Bound<'_, PyAny>) -> PyResult<toml_edit::Item> {
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml_edit::Table::new();
        for (k, x) in d.iter() {
            let k: String = k
                .extract()
                .map_err(|_| PyTypeError::new_err(format!("{key}: table keys must be strings")))?;
            t.insert(&k, py_to_item(&format!("{key}.{k}"), &x)?);
        }
        return Ok(toml_edit::Item::Table(t));
    }
    if let Some(items) = sequence(v)? {
        if !items.is_empty() && items.iter().all(|x| x.cast::<PyDict>().is_ok()) {
            let mut a = toml_edit::ArrayOfTables::new();
            for (i, x) in items.iter().enumerate() {
                match py_to_item(&format!("{key}[{i}]"), x)? {
                    toml_edit::Item::Table(t) => a.push(t),
                    _ => unreachable!("a dict gives a table"),
                }
            }
            return Ok(toml_edit::Item::ArrayOfTables(a));
        }
    }
    Ok(toml_edit::Item::Value(py_to_value(key, v)?))
}

/// A list, a tuple or an array (through `tolist()`) as its items; `None` for anything else.
fn sequence<'py>(v: &Bound<'py, PyAny>) -> PyResult<Option<Vec<Bound<'py, PyAny>>>> {
    if v.cast::<PyList>().is_ok() || v.cast::<PyTuple>().is_ok() {
        return Ok(Some(v.try_iter()?.collect::<PyResult<Vec<_>>>()?));
    }
    if v.cast::<PyUntypedArray>().is_ok() {
        let list = v.call_method0("tolist")?;
        return sequence(&list);
    }
    Ok(None)
}

fn py_to_value(key: &str, v: &Bound<'_, PyAny>) -> PyResult<toml_edit::Value> {
    if let Ok(b) = v.cast::<PyBool>() {
        return Ok(b.is_true().into());
    }
    if v.cast::<PyInt>().is_ok() {
        let i: i64 = v
            .extract()
            .map_err(|_| value_error(format!("{key}: the integer {v} is out of range")))?;
        return Ok(i.into());
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(s.to_cow()?.as_ref().into());
    }
    if let Some(items) = sequence(v)? {
        let mut a = toml_edit::Array::new();
        for (i, x) in items.iter().enumerate() {
            a.push(py_to_value(&format!("{key}[{i}]"), x)?);
        }
        return Ok(a.into());
    }
    if v.cast::<PyDict>().is_ok() {
        return Err(PyTypeError::new_err(format!(
            "{key}: a table inside an array is not supported"
        )));
    }
    // Floats, numpy scalars and anything with __float__.
    match v.extract::<f64>() {
        Ok(f) => Ok(f.into()),
        Err(_) => Err(PyTypeError::new_err(format!(
            "{key}: cannot write a {} into a config (a str, bool, int, float, list or dict)",
            type_name(v)
        ))),
    }
}

fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "value".into())
}

/// Sets (`Some`) or removes (`None`) the item at `path` in `doc`; an error names the key.
fn edit(
    doc: &mut toml_edit::DocumentMut,
    key: &str,
    path: &[Segment<'_>],
    value: Option<toml_edit::Item>,
) -> PyResult<()> {
    let missing = || PyKeyError::new_err(key.to_string());
    let mut table: &mut toml_edit::Table = doc.as_table_mut();
    let (last, parents) = path.split_last().ok_or_else(missing)?;
    for seg in parents {
        if value.is_some() && !table.contains_key(seg.key) && seg.index.is_none() {
            let mut t = toml_edit::Table::new();
            t.set_implicit(true);
            table.insert(seg.key, toml_edit::Item::Table(t));
        }
        let item = table.get_mut(seg.key).ok_or_else(missing)?;
        let item = match seg.index {
            None => item,
            Some(i) => match item {
                toml_edit::Item::ArrayOfTables(a) => {
                    let t = a.get_mut(i).ok_or_else(missing)?;
                    table = t;
                    continue;
                }
                _ => return Err(missing()),
            },
        };
        table = match item {
            toml_edit::Item::Table(t) => t,
            _ => return Err(value_error(format!("{key}: `{}` is not a table", seg.key))),
        };
    }
    if last.index.is_some() {
        return Err(value_error(format!(
            "{key}: assign the whole array `{}`, not one entry",
            last.key
        )));
    }
    match value {
        None => {
            table.remove(last.key).ok_or_else(missing)?;
        }
        Some(mut item) => {
            // Keep the comment that follows the old value.
            if let (Some(toml_edit::Item::Value(old)), toml_edit::Item::Value(new)) =
                (table.get(last.key), &mut item)
            {
                *new.decor_mut() = old.decor().clone();
            }
            table.insert(last.key, item);
        }
    }
    Ok(())
}

#[pymethods]
impl PyConfig {
    /// The config file `path` (relative paths in it, such as `[robot] urdf`, from its directory),
    /// validated as `tvsmc` validates `--config`.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let text = std::fs::read_to_string(&path).map_err(|e| {
            PyOSError::new_err(format!(
                "--config {}: cannot read the file: {e}",
                path.display()
            ))
        })?;
        let dir = path.parent().unwrap_or(Path::new("")).to_path_buf();
        let state = ConfigState::parse(text, dir)
            .map_err(|e| value_error(format!("{}: {e}", path.display())))?;
        Self::new(py, state)
    }

    /// The default config of the URDF robot `urdf` with the chain ending at link `tip`: the
    /// text of `tvsmc config --robot URDF --tip TIP [--inertia INERTIA]` (`inertia`:
    /// `"strict"` or `"balance"`); a relative `urdf` is from the current directory.
    #[staticmethod]
    #[pyo3(signature = (urdf, tip, inertia = "strict"))]
    fn for_robot(py: Python<'_>, urdf: PathBuf, tip: &str, inertia: &str) -> PyResult<Self> {
        let rule = match inertia {
            "strict" => tvsmc_urdf::InertiaRule::Strict,
            "balance" => tvsmc_urdf::InertiaRule::Balance,
            other => {
                return Err(value_error(format!(
                    "inertia: `{other}` is not \"strict\" or \"balance\""
                )))
            }
        };
        let mut warnings = Vec::new();
        let text = robot_config_for(&urdf, tip, rule, |r| {
            warnings.push(format!("{}: {}", urdf.display(), repair_line(r)));
        })
        .map_err(value_error)?;
        for w in &warnings {
            warn(py, w)?;
        }
        let state = ConfigState::parse(text, PathBuf::new()).map_err(value_error)?;
        // The repairs were warned of above; the config's own are the same bodies.
        Ok(PyConfig {
            state: Mutex::new(state),
        })
    }

    /// A config from TOML text; relative paths in it from `base_dir`.
    #[staticmethod]
    #[pyo3(signature = (text, base_dir = None))]
    fn from_toml(py: Python<'_>, text: String, base_dir: Option<PathBuf>) -> PyResult<Self> {
        let state = ConfigState::parse(text, base_dir.unwrap_or_default()).map_err(value_error)?;
        Self::new(py, state)
    }

    /// The paper's arm: the full default config of `tvsmc config`, every key commented.
    #[staticmethod]
    fn default(py: Python<'_>) -> PyResult<Self> {
        Self::from_toml(py, default_config_text().to_string(), None)
    }

    /// The config as TOML text (with the edits made, comments kept).
    fn to_toml(&self) -> PyResult<String> {
        Ok(self.lock()?.text.clone())
    }

    /// `"arm"` (the paper's arm) or `"robot"` (a URDF robot).
    #[getter]
    fn kind(&self) -> PyResult<&'static str> {
        Ok(match self.lock()?.run {
            RunConfig::Arm(_) => "arm",
            RunConfig::Robot(_) => "robot",
        })
    }

    /// The number of joints (2 for the arm).
    #[getter]
    fn n_joints(&self) -> PyResult<usize> {
        Ok(match &self.lock()?.run {
            RunConfig::Arm(_) => 2,
            RunConfig::Robot(c) => c.dof(),
        })
    }

    fn __getitem__<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        let path = segments(key)?;
        let state = self.lock()?;
        let v = lookup(&state.table, &path).ok_or_else(|| PyKeyError::new_err(key.to_string()))?;
        toml_to_py(py, v)
    }

    fn __contains__(&self, key: &str) -> PyResult<bool> {
        let Ok(path) = segments(key) else {
            return Ok(false);
        };
        Ok(lookup(&self.lock()?.table, &path).is_some())
    }

    /// `cfg[key]`, or `default` when the key is not written.
    #[pyo3(signature = (key, default = None))]
    fn get<'py>(
        &self,
        py: Python<'py>,
        key: &str,
        default: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        match self.__getitem__(py, key) {
            Err(e) if e.is_instance_of::<PyKeyError>(py) => {
                Ok(default.unwrap_or_else(|| py.None().into_bound(py)))
            }
            r => r,
        }
    }

    /// The dotted keys of every value written (`section.key`; an array of tables as
    /// `name[i].key`).
    fn keys(&self) -> PyResult<Vec<String>> {
        fn walk(prefix: &str, t: &toml::Table, out: &mut Vec<String>) {
            for (k, v) in t {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                match v {
                    toml::Value::Table(t) => walk(&key, t, out),
                    toml::Value::Array(a) if !a.is_empty() && a.iter().all(|x| x.is_table()) => {
                        for (i, x) in a.iter().enumerate() {
                            if let toml::Value::Table(t) = x {
                                walk(&format!("{key}[{i}]"), t, out);
                            }
                        }
                    }
                    _ => out.push(key),
                }
            }
        }
        let mut out = Vec::new();
        walk("", &self.lock()?.table, &mut out);
        Ok(out)
    }

    fn __setitem__(&self, key: &str, value: Bound<'_, PyAny>) -> PyResult<()> {
        let path = segments(key)?;
        let item = py_to_item(key, &value)?;
        self.apply(key, &path, Some(item))
    }

    fn __delitem__(&self, key: &str) -> PyResult<()> {
        let path = segments(key)?;
        self.apply(key, &path, None)
    }

    /// The directory relative paths in the config (`[robot] urdf`) are resolved from.
    #[getter]
    fn base_dir(&self) -> PyResult<PathBuf> {
        Ok(self.lock()?.dir.clone())
    }

    /// Pickled as its text and base directory (`Config.from_toml(text, base_dir)`).
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String, PathBuf))> {
        let state = self.lock()?;
        let from_toml = py.get_type::<PyConfig>().getattr("from_toml")?;
        Ok((from_toml, (state.text.clone(), state.dir.clone())))
    }

    /// An independent copy.
    fn copy(&self) -> PyResult<Self> {
        Ok(PyConfig {
            state: Mutex::new(self.lock()?.clone()),
        })
    }

    fn __repr__(&self) -> PyResult<String> {
        let state = self.lock()?;
        Ok(match &state.run {
            RunConfig::Arm(c) => format!("<tvsmc.Config arm, law {:?}>", c.sliding.law.name()),
            RunConfig::Robot(c) => format!(
                "<tvsmc.Config robot {:?}, {} joints, law {:?}>",
                c.robot_name,
                c.dof(),
                c.sliding.law.name()
            ),
        })
    }
}

impl PyConfig {
    fn apply(
        &self,
        key: &str,
        path: &[Segment<'_>],
        value: Option<toml_edit::Item>,
    ) -> PyResult<()> {
        let mut state = self.lock()?;
        let mut doc: toml_edit::DocumentMut = state
            .text
            .parse()
            .map_err(|e| value_error(format!("the config's TOML: {e}")))?;
        edit(&mut doc, key, path, value)?;
        let text = doc.to_string();
        let next = ConfigState::parse(text, state.dir.clone()).map_err(|e| {
            let head = path[0].key;
            if e.contains(key) || e.contains(&format!("{head}.")) || e.contains(&format!("`{head}"))
            {
                value_error(e)
            } else {
                value_error(format!("{key}: {e}"))
            }
        })?;
        *state = next;
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// Arrays

/// `a` checked: dtype float64 and `shape`, else `ValueError` naming `name` and both shapes.
fn check_array(a: &Bound<'_, PyUntypedArray>, name: &str, shape: &[usize]) -> PyResult<()> {
    if !a.dtype().is_equiv_to(&dtype::<f64>(a.py())) || a.shape() != shape {
        return Err(value_error(format!(
            "{name}: expected a float64 array of shape {}, got a {} array of shape {}",
            shape_text(shape),
            a.dtype(),
            shape_text(a.shape())
        )));
    }
    Ok(())
}

/// Copies the 1-D float64 input `obj` of `out.len()` values into `out`: a numpy array of that
/// shape and dtype float64 (any strides, no allocation), or a list or tuple of numbers.
fn read_vector(obj: &Bound<'_, PyAny>, name: &str, out: &mut [f64]) -> PyResult<()> {
    let n = out.len();
    if let Ok(a) = obj.cast::<PyUntypedArray>() {
        check_array(a, name, &[n])?;
        let a = a.cast::<PyArray1<f64>>()?;
        // Safety: the GIL is held and nothing calls into Python while the values are copied; a
        // view of any strides is read element by element.
        let view = unsafe { a.as_array() };
        for (o, x) in out.iter_mut().zip(view.iter()) {
            *o = *x;
        }
        return Ok(());
    }
    if obj.cast::<PyList>().is_ok() || obj.cast::<PyTuple>().is_ok() {
        let v: Vec<f64> = obj.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "{name}: expected {n} numbers, got a sequence of other values"
            ))
        })?;
        if v.len() != n {
            return Err(value_error(format!(
                "{name}: expected {n} values (shape ({n},)), got {}",
                v.len()
            )));
        }
        out.copy_from_slice(&v);
        return Ok(());
    }
    Err(PyTypeError::new_err(format!(
        "{name}: expected a float64 array of shape ({n},), got {}",
        type_name(obj)
    )))
}

/// The 2-D float64 input `obj` of shape (k, n), row-major in a new vector (any strides).
fn read_matrix(obj: &Bound<'_, PyAny>, name: &str, k: usize, n: usize) -> PyResult<Vec<f64>> {
    let a = obj.cast::<PyUntypedArray>().map_err(|_| {
        PyTypeError::new_err(format!(
            "{name}: expected a float64 array of shape ({k}, {n}), got {}",
            type_name(obj)
        ))
    })?;
    check_array(a, name, &[k, n])?;
    let a = a.cast::<numpy::PyArray2<f64>>()?;
    // Safety: the GIL is held and nothing calls into Python while the values are copied.
    Ok(unsafe { a.as_array() }.iter().copied().collect())
}

fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        s => format!(
            "({})",
            s.iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// `out`, checked: a writeable float64 array of shape (n,).
fn output_array<'py>(out: &Bound<'py, PyAny>, n: usize) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let a = out.cast::<PyUntypedArray>().map_err(|_| {
        PyTypeError::new_err(format!(
            "out: expected a float64 array of shape ({n},), got {}",
            type_name(out)
        ))
    })?;
    check_array(a, "out", &[n])?;
    // Safety: a valid array object; only its flags are read.
    let flags = unsafe { (*a.as_array_ptr()).fields.flags };
    if flags & NPY_ARRAY_WRITEABLE == 0 {
        return Err(value_error("out: the array is read-only"));
    }
    Ok(a.cast::<PyArray1<f64>>()?.clone())
}

// ---------------------------------------------------------------------------------------------
// Controller

/// The `path` argument: `"numeric"` (tvsmc-core on dual numbers at run time) or
/// `"generated"` (the code the root crate's build.rs emitted and this package compiled in,
/// [`tvsmc::generated`]), as `--path` chooses them; `None`: the config's `[scenario] path`, as
/// the CLI's `--path` defaults to it.
pub(crate) fn gain_path(path: Option<&str>, run: &RunConfig) -> PyResult<GainPath> {
    match path {
        None => Ok(run.path()),
        Some("numeric") => Ok(GainPath::Numeric),
        Some("generated") => Ok(GainPath::Generated),
        Some(other) => Err(value_error(format!(
            "path: `{other}` is not \"numeric\" or \"generated\""
        ))),
    }
}

/// `path`'s value as the argument names it.
fn path_name(path: GainPath) -> &'static str {
    match path {
        GainPath::Numeric => "numeric",
        GainPath::Generated => "generated",
    }
}

/// The robots whose generated controllers this package compiled in (`shipped-robots`, a
/// default feature: Panda and UR5), by name.
fn compiled_robot_names() -> Vec<&'static str> {
    COMPILED_ROBOTS.iter().map(|c| c.robot.name).collect()
}

/// An arm's trajectory checked over a whole lap, as `tvsmc gains` and `serve` load a config
/// (`setup::load_lap`); a robot's was checked over its duration when it was parsed.
fn lap_checked(run: &RunConfig) -> PyResult<()> {
    if let RunConfig::Arm(c) = run {
        c.check_trajectory(c.trajectory.period)
            .map_err(|e| value_error(e.to_string()))?;
    }
    Ok(())
}

/// The gain source of `run` on `path`, as the CLI's `setup::gain_source` (the arm) and
/// `setup::robot_gain_source` (a robot) build it for `--path numeric` / `--path generated`.
/// Errors as the CLI's: a design the path cannot serve `ValueError` (`config: …`); a robot
/// without compiled code `ValueError` with the CLI's message (`path="generated": no generated
/// controller for this robot is compiled in: …`); generated gains that disagree with the
/// numeric path at t = 0 (a stale build) `RuntimeError`.
pub(crate) fn gain_source(
    run: &RunConfig,
    path: GainPath,
) -> PyResult<Box<dyn GainSource + Send + Sync>> {
    let design = |e: tvsmc_runtime::gains::GainError| value_error(format!("config: {e}"));
    Ok(match (run, path) {
        (RunConfig::Arm(c), GainPath::Numeric) => Box::new(
            NumericSource::new(&c.model_params(), &c.circle(), &c.design()).map_err(design)?,
        ),
        (RunConfig::Arm(c), GainPath::Generated) => Box::new(
            GeneratedSource::new(&c.model_params(), &c.circle(), &c.design()).map_err(design)?,
        ),
        (RunConfig::Robot(c), GainPath::Numeric) => Box::new(c.gain_source().map_err(design)?),
        (RunConfig::Robot(c), GainPath::Generated) => {
            Box::new(GeneratedRobotSource::new(c).map_err(|e| match e {
                GenerationError::NotCompiled(e) => {
                    let mut msg = format!("path=\"generated\": {e}");
                    if COMPILED_ROBOTS.is_empty() {
                        msg.push_str(
                            " (this package was built without its `shipped-robots` feature, \
                             which `pip install ./python` turns on by default)",
                        );
                    }
                    value_error(msg)
                }
                GenerationError::Gains(e) => design(e),
                e @ GenerationError::Disagrees { .. } => PyRuntimeError::new_err(e.to_string()),
            })?)
        }
    })
}

struct ControllerState {
    source: Box<dyn GainSource + Send + Sync>,
    session: Session,
    q: Vec<f64>,
    qd: Vec<f64>,
    /// σ of the last answer (zeros for a fault's answer).
    sigma: Vec<f64>,
    /// The status word of the last answer (`serve --status`).
    status: &'static str,
    /// The time of the last answered tick since construction or `reset()` (its gains are the
    /// session's).
    last_t: Option<f64>,
}

/// The controller of a config, as `tvsmc serve` runs it (docs/python.md).
#[pyclass(frozen, module = "tvsmc._tvsmc", name = "Controller")]
struct PyController {
    state: Mutex<ControllerState>,
    n: usize,
    joint_names: Vec<String>,
    observes: bool,
    path: GainPath,
}

impl PyController {
    fn lock(&self) -> PyResult<std::sync::MutexGuard<'_, ControllerState>> {
        self.state
            .lock()
            .map_err(|_| PyRuntimeError::new_err("the controller's lock is poisoned"))
    }
}

#[pymethods]
impl PyController {
    #[new]
    #[pyo3(signature = (config, path = None))]
    fn new(config: &Bound<'_, PyAny>, path: Option<&str>) -> PyResult<Self> {
        let config = config_arg(config)?;
        let run = config.get().run()?;
        let path = gain_path(path, &run)?;
        lap_checked(&run)?;
        let source = gain_source(&run, path)?;
        let (controller, names) = match &run {
            RunConfig::Arm(c) => (
                arm_controller(c, source.as_ref()),
                vec!["theta1".to_string(), "theta2".to_string()],
            ),
            RunConfig::Robot(c) => (
                robot_controller(c, source.as_ref()),
                c.joints.iter().map(|j| j.name.clone()).collect(),
            ),
        };
        let session = controller
            .and_then(Session::new)
            .map_err(|e| value_error(e.to_string()))?;
        let n = session.joints();
        let observes = session.observes();
        Ok(PyController {
            state: Mutex::new(ControllerState {
                source,
                session,
                q: vec![0.0; n],
                qd: vec![0.0; n],
                sigma: vec![0.0; n],
                status: "ok",
                last_t: None,
            }),
            n,
            joint_names: names,
            observes,
            path,
        })
    }

    /// The number of joints n.
    #[getter]
    fn n_joints(&self) -> usize {
        self.n
    }

    /// The joints' names, root to tip (the URDF's; `theta1`, `theta2` for the arm).
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.joint_names.clone()
    }

    /// Whether an observer (`[estimator] kind = "eso"`) estimates the rates: then `qd` may be
    /// omitted (and is not read when given).
    #[getter]
    fn observes(&self) -> bool {
        self.observes
    }

    /// The gain path: `"numeric"` or `"generated"`.
    #[getter]
    fn path(&self) -> &'static str {
        path_name(self.path)
    }

    /// The benchmark's native loop (python/bench/overhead.py), not an API: from a `reset()`,
    /// the steps `compute` runs ([`Session::step`], then its answer: τ into a buffer, σ kept)
    /// on the rows of `times` (k,), `q` (k, n) and `qd` (k, n; None with an observer), in Rust
    /// with the GIL released and no Python between ticks. Returns the wall time of each step in
    /// ns, a (k,) float64 array (`per_step=True`, each step between two `Instant::now()`), or
    /// the whole loop's in a (1,) array (`per_step=False`, no clock read inside). The controller
    /// is reset again after. A tick the supervisor refuses raises `FaultError` naming the row.
    #[pyo3(signature = (times, q, qd = None, per_step = true))]
    fn _time_steps<'py>(
        &self,
        py: Python<'py>,
        times: &Bound<'py, PyAny>,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
        per_step: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let n = self.n;
        let times = read_times(times)?;
        let k = times.len();
        let q = read_matrix(q, "q", k, n)?;
        let qd = match qd {
            Some(qd) => Some(read_matrix(qd, "qd", k, n)?),
            None if self.observes => None,
            None => {
                return Err(value_error(format!(
                    "qd: the rates are needed (shape ({k}, {n})): no observer is configured"
                )))
            }
        };
        let mut guard = self.lock()?;
        let s = &mut *guard;
        let timed = py.detach(|| {
            use std::time::Instant;
            s.session.reset();
            let mut tau = vec![0.0; n];
            let mut ns = Vec::with_capacity(if per_step { k } else { 1 });
            let mut tick = |s: &mut ControllerState, i: usize| {
                let qd = qd.as_ref().map(|v| &v[i * n..(i + 1) * n]);
                let step = s
                    .session
                    .step(s.source.as_ref(), times[i], &q[i * n..(i + 1) * n], qd);
                if step.is_err() {
                    return Err(i);
                }
                let a = s.session.answer();
                tau.copy_from_slice(a.tau);
                s.sigma.copy_from_slice(a.sigma);
                std::hint::black_box(&tau);
                Ok(())
            };
            let result = if per_step {
                (0..k).try_for_each(|i| {
                    let start = Instant::now();
                    tick(s, i)?;
                    ns.push(start.elapsed().as_nanos() as f64);
                    Ok(())
                })
            } else {
                let start = Instant::now();
                let r = (0..k).try_for_each(|i| tick(s, i));
                ns.push(start.elapsed().as_nanos() as f64);
                r
            };
            let fault = s.session.fault().map(|f| f.to_string());
            s.session.reset();
            s.sigma.fill(0.0);
            s.status = "ok";
            s.last_t = None;
            result.map(|()| ns).map_err(|i| (i, fault))
        });
        match timed {
            Ok(ns) => Ok(PyArray1::from_vec(py, ns)),
            Err((i, fault)) => Err(FaultError::new_err(format!(
                "row {i}: fault {}",
                fault.unwrap_or_default()
            ))),
        }
    }

    /// Starts over, as `serve`'s `reset` line: the law, the observer, the clock and any latched
    /// fault. `q0`, if given, is checked (shape (n,)) but not used: the observer's next tick takes
    /// the measurement as it is, as after `serve`'s reset.
    #[pyo3(signature = (q0 = None))]
    fn reset(&self, q0: Option<Bound<'_, PyAny>>) -> PyResult<()> {
        let mut s = self.lock()?;
        if let Some(q0) = q0 {
            let s = &mut *s;
            read_vector(&q0, "q0", &mut s.q)?;
        }
        s.session.reset();
        s.sigma.fill(0.0);
        s.status = "ok";
        s.last_t = None;
        Ok(())
    }

    /// τ at time `t` (s) for the measured positions `q` and rates `qd` (float64 arrays of shape
    /// (n,); `qd` may be omitted with an observer): the answer of `tvsmc serve` to the line
    /// `t q_1 … q_n [qd_1 … qd_n]`, written into `out` (a float64 array of shape (n,)) when given
    /// and returned. A tick the supervisor refuses raises `FaultError` (`[limits] on_fault =
    /// "reject"`, the default) or answers zeros (`"zero"`) or the last τ (`"hold"`).
    #[pyo3(signature = (t, q, qd = None, out = None))]
    fn compute<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        q: &Bound<'py, PyAny>,
        qd: Option<&Bound<'py, PyAny>>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let n = self.n;
        let out = out.map(|o| output_array(o, n)).transpose()?;
        let mut guard = self.lock()?;
        let s = &mut *guard;
        read_vector(q, "q", &mut s.q)?;
        let has_rates = match qd {
            Some(qd) => {
                read_vector(qd, "qd", &mut s.qd)?;
                true
            }
            None if self.observes => false,
            None => {
                return Err(value_error(format!(
                    "qd: the rates are needed (shape ({n},)): no observer is configured \
                     ([estimator] kind = \"none\")"
                )))
            }
        };
        let qd = has_rates.then_some(&s.qd[..]);
        let result = s.session.step(s.source.as_ref(), t, &s.q, qd);
        let (answer, status) = match result {
            Ok(()) => {
                s.last_t = Some(t);
                (s.session.answer(), "ok")
            }
            Err(f) => {
                let kind = f.fault().kind.name();
                match s.session.fault_answer() {
                    Some(a) => (a, kind),
                    None => {
                        s.status = kind;
                        s.sigma.fill(0.0);
                        return Err(FaultError::new_err(match f {
                            Faulted::New(f) => format!("fault {f}"),
                            Faulted::Latched(f) => {
                                format!("latched fault {f}; call reset()")
                            }
                        }));
                    }
                }
            }
        };
        s.sigma.copy_from_slice(answer.sigma);
        let tau = match out {
            Some(out) => {
                // Safety: checked writeable, float64, shape (n,); the GIL is held and no other
                // view of it is read while it is written (q and qd were copied already).
                let mut view = unsafe { out.as_array_mut() };
                for (o, x) in view.iter_mut().zip(answer.tau) {
                    *o = *x;
                }
                out
            }
            None => PyArray1::from_slice(py, answer.tau),
        };
        s.status = status;
        Ok(tau)
    }

    /// The gains of the last tick that answered (`t`, and `xs` (2n,), `us` (n,), `A` (2n, 2n),
    /// `B` (2n, n), `T` (2n, 2n), `D` (n, 2n), `Lambda` (n, n), float64 copies), as
    /// `tvsmc.gains(config, [t])` gives them; None before the first answer (and after `reset()`).
    #[getter]
    fn gains<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let s = self.lock()?;
        let Some(t) = s.last_t else {
            return Ok(None);
        };
        let g = s.session.gains();
        let (n, m) = s.source.dims();
        let out = PyDict::new(py);
        out.set_item("t", t)?;
        let mut values = g.values();
        for (name, shape) in gain_shapes(n, m) {
            let size: usize = shape.iter().product();
            let v: Vec<f64> = values.by_ref().take(size).collect();
            out.set_item(name, PyArray1::from_vec(py, v).reshape(shape)?)?;
        }
        Ok(Some(out))
    }

    /// σ of the last answer ((n,) float64; zeros before the first tick and for a fault's
    /// answer).
    #[getter]
    fn sigma<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(PyArray1::from_slice(py, &self.lock()?.sigma))
    }

    /// The status of the last answer, as `serve --status` prints it: `"ok"` or the fault's name
    /// (`not_finite`, `time_backwards`, `time_repeated`, `gap`, `angle_error`, `rate`, `gains`,
    /// `output`).
    #[getter]
    fn status(&self) -> PyResult<&'static str> {
        Ok(self.lock()?.status)
    }

    /// The latched fault's message (`"angle_error: |q_2 − q*| = … exceeds …"`), or None.
    #[getter]
    fn fault(&self) -> PyResult<Option<String>> {
        Ok(self.lock()?.session.fault().map(|f| f.to_string()))
    }

    fn __repr__(&self) -> String {
        format!(
            "<tvsmc.Controller {} joints, {} path>",
            self.n,
            path_name(self.path)
        )
    }
}

// ---------------------------------------------------------------------------------------------
// gains

/// The times of `gains`: a 1-D sequence of finite numbers.
fn read_times(obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let v: Vec<f64> = if let Ok(a) = obj.cast::<PyUntypedArray>() {
        if a.ndim() != 1 {
            return Err(value_error(format!(
                "times: expected a 1-D array of shape (k,), got shape {}",
                shape_text(a.shape())
            )));
        }
        let f64_type = dtype::<f64>(obj.py());
        if !a.dtype().is_equiv_to(&f64_type) {
            return Err(value_error(format!(
                "times: expected a float64 array of shape (k,), got a {} array",
                a.dtype()
            )));
        }
        let a = a.cast::<PyArray1<f64>>()?;
        // Safety: the GIL is held; the values are copied at once.
        unsafe { a.as_array() }.iter().copied().collect()
    } else if let Ok(t) = obj.extract::<f64>() {
        vec![t]
    } else {
        obj.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "times: expected a float64 array of shape (k,), got {}",
                type_name(obj)
            ))
        })?
    };
    if let Some((i, t)) = v.iter().enumerate().find(|(_, t)| !t.is_finite()) {
        return Err(value_error(format!(
            "times[{i}]: must be a finite number of seconds, got {t}"
        )));
    }
    Ok(v)
}

/// The gains along the reference at `times`, as `tvsmc gains --path numeric` (docs/python.md).
#[pyfunction]
#[pyo3(signature = (config, times, path = None))]
fn gains<'py>(
    py: Python<'py>,
    config: &Bound<'py, PyAny>,
    times: &Bound<'py, PyAny>,
    path: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let config = config_arg(config)?;
    let times = read_times(times)?;
    let run = config.get().run()?;
    let path = gain_path(path, &run)?;
    lap_checked(&run)?;
    // Built with the GIL held (its errors are Python's); the times without it.
    let source = gain_source(&run, path)?;
    let (n, m) = source.dims();
    let k = times.len();
    let sizes = [n, m, n * n, n * m, n * n, m * n, m * m];
    let table: Result<Vec<Vec<f64>>, String> = py.detach(|| {
        let mut cols: Vec<Vec<f64>> = sizes.iter().map(|s| Vec::with_capacity(s * k)).collect();
        let mut g = Gains::zeros(n, m);
        for &t in &times {
            source
                .gains_into(t, &mut g)
                .map_err(|e| format!("gains at t = {t} s: {e}"))?;
            let mut values = g.values();
            for (col, size) in cols.iter_mut().zip(sizes) {
                col.extend(values.by_ref().take(size));
            }
        }
        Ok(cols)
    });
    let cols = table.map_err(PyRuntimeError::new_err)?;
    let out = PyDict::new(py);
    out.set_item("t", PyArray1::from_vec(py, times))?;
    for ((name, shape), col) in gain_shapes(n, m).into_iter().zip(cols) {
        let shape: Vec<usize> = std::iter::once(k).chain(shape).collect();
        out.set_item(name, PyArray1::from_vec(py, col).reshape(shape)?)?;
    }
    Ok(out)
}

/// The gains' names and shapes (n states, m inputs), in the order of [`Gains::values`].
fn gain_shapes(n: usize, m: usize) -> [(&'static str, Vec<usize>); 7] {
    [
        ("xs", vec![n]),
        ("us", vec![m]),
        ("A", vec![n, n]),
        ("B", vec![n, m]),
        ("T", vec![n, n]),
        ("D", vec![m, n]),
        ("Lambda", vec![m, m]),
    ]
}

#[pymodule]
fn _tvsmc(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyConfig>()?;
    m.add_class::<PyController>()?;
    m.add_function(wrap_pyfunction!(gains, m)?)?;
    m.add_function(wrap_pyfunction!(runs::check, m)?)?;
    m.add_function(wrap_pyfunction!(runs::_simulate, m)?)?;
    m.add_function(wrap_pyfunction!(runs::_study_run, m)?)?;
    m.add_function(wrap_pyfunction!(runs::_study_local, m)?)?;
    m.add_function(wrap_pyfunction!(runs::_study_report, m)?)?;
    m.add("FaultError", m.py().get_type::<FaultError>())?;
    m.add(
        "COMPILED_ROBOTS",
        PyTuple::new(m.py(), compiled_robot_names())?,
    )?;
    Ok(())
}
