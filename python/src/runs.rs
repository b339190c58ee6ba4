//! What runs whole configs: `simulate` (one run, as `tvsmc simulate`), `check` (as `tvsmc
//! check`) and the study's pieces (`tvsmc study`: one run of a study as a pure function of the
//! config's text, the seed and the run index, computed wherever the Python side sends it, then
//! the report of all runs). Each calls the runtime function the CLI calls; the GIL is released
//! while they compute.

use crate::{config_arg, gain_path, gain_source, shape_text, value_error, ConfigState};
use numpy::PyArray1;
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyInt};
use std::cell::RefCell;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use tvsmc_runtime::check::{measure_config, CheckError};
use tvsmc_runtime::config::RunConfig;
use tvsmc_runtime::gains::GainSource;
use tvsmc_runtime::metrics::{self, TRANSIENT_S};
use tvsmc_runtime::run::{simulate_config, RunError};
use tvsmc_runtime::study::draw::Draw;
use tvsmc_runtime::study::report::{
    runs_csv, summary_csv, winners_csv, RunMetrics, Study, StudyRun,
};
use tvsmc_runtime::study::run::{law_names, study_run, study_runs, Base};
use tvsmc_runtime::summary::simulate_csv;

/// The scenario's name of `run` (the CLI's prefix of a run's errors).
fn run_name(run: &RunConfig) -> &str {
    match run {
        RunConfig::Arm(c) => &c.scenario.name,
        RunConfig::Robot(c) => &c.run.spec.name,
    }
}

/// A failed run as the CLI words it (`{scenario}: {error}`): `ValueError` for a config or law
/// that cannot be built, `RuntimeError` for a run that failed while it was simulated (a
/// divergence, a non-finite value, gains failing at a time).
fn run_error(run: &RunConfig, e: RunError) -> PyErr {
    let msg = format!("{}: {e}", run_name(run));
    match e {
        RunError::Config(_) | RunError::Law(_) | RunError::Estimator(_) => {
            PyValueError::new_err(msg)
        }
        _ => PyRuntimeError::new_err(msg),
    }
}

/// A non-negative integer argument (not a bool), naming the argument when refused.
fn count(obj: &Bound<'_, PyAny>, name: &str, what: &str) -> PyResult<u64> {
    if obj.cast::<PyBool>().is_ok() || obj.cast::<PyInt>().is_err() {
        return Err(PyTypeError::new_err(format!(
            "{name}: expected an int, got {}",
            crate::type_name(obj)
        )));
    }
    obj.extract::<u64>()
        .map_err(|_| value_error(format!("{name}: {obj} is not {what}")))
}

/// `tvsmc.simulate`'s native part: the columns of `trajectory.csv` (a dict of (rows,) float64
/// arrays keyed by the CSV's header) and the text of the `summary.csv` the CLI writes.
#[pyfunction]
#[pyo3(signature = (config, path = None))]
pub fn _simulate<'py>(
    py: Python<'py>,
    config: &Bound<'py, PyAny>,
    path: Option<&str>,
) -> PyResult<(Bound<'py, PyDict>, String)> {
    let config = config_arg(config)?;
    let run = config.get().run()?;
    let path = gain_path(path, &run)?;
    // As `tvsmc simulate --path …` builds it: no lap check (a run evaluates the reference over
    // its duration only).
    let source = gain_source(&run, path)?;
    let computed = py.detach(|| {
        let result = simulate_config(&run, source.as_ref())?;
        let m = metrics::compute(&result.record, TRANSIENT_S);
        let csv = simulate_csv(&run, &result, &m);
        let record = &result.record;
        let header = record.header();
        let mut columns: Vec<Vec<f64>> = header
            .iter()
            .map(|_| Vec::with_capacity(record.len()))
            .collect();
        for row in record.iter() {
            for (col, v) in columns.iter_mut().zip(row.values()) {
                col.push(*v);
            }
        }
        Ok::<_, RunError>((header, columns, csv))
    });
    let (header, columns, csv) = computed.map_err(|e| run_error(&run, e))?;
    let out = PyDict::new(py);
    for (name, col) in header.into_iter().zip(columns) {
        out.set_item(name, PyArray1::from_vec(py, col))?;
    }
    Ok((out, csv))
}

/// What `tvsmc check` measures, as a dict (docs/python.md).
#[pyfunction]
#[pyo3(signature = (config, samples = None))]
pub fn check<'py>(
    py: Python<'py>,
    config: &Bound<'py, PyAny>,
    samples: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let config = config_arg(config)?;
    let samples: Option<usize> = samples
        .filter(|s| !s.is_none())
        .map(|s| count(s, "samples", "a number of samples").map(|n| n as usize))
        .transpose()?;
    let run = config.get().run()?;
    if let RunConfig::Arm(c) = &run {
        // As `tvsmc check` loads an arm's config: its trajectory over a whole lap.
        c.check_trajectory(c.trajectory.period)
            .map_err(|e| value_error(e.to_string()))?;
    }
    let (r, over) = py
        .detach(|| measure_config(&run, samples))
        .map_err(|e| match e {
            CheckError::Samples { .. } => {
                value_error(e.to_string().trim_start_matches("--").to_string())
            }
            e => PyRuntimeError::new_err(e.to_string()),
        })?;
    let d = PyDict::new(py);
    d.set_item("samples", r.samples)?;
    d.set_item("over", over)?;
    d.set_item("mu", r.mu.clone())?;
    for (name, w) in [
        ("margin", r.margin),
        ("residual", r.residual),
        ("cond_M", r.cond_m),
        ("cond_R", r.cond_r),
        ("cond_T", r.cond_t),
    ] {
        d.set_item(name, w.value)?;
        d.set_item(format!("{name}_t"), w.t)?;
    }
    let verdict = r.verdict();
    d.set_item("ok", verdict.is_ok())?;
    d.set_item("failure", verdict.err())?;
    Ok(d)
}

/// A study's base: the config parsed from its text, and its numeric gains, built once per
/// thread for the last config seen (a worker process computes many runs of one study).
type Prepared = Arc<(RunConfig, Box<dyn GainSource + Send + Sync>)>;

/// The config and gain source a worker last prepared, by (config text, base dir, path
/// argument).
type Key = (String, PathBuf, Option<String>);

thread_local! {
    static PREPARED: RefCell<Option<(Key, Prepared)>> = const { RefCell::new(None) };
}

/// The config `text` (relative paths from `dir`) and its gain source on `path`, parsed once per
/// worker thread for the runs of one study.
fn prepare(text: &str, dir: &PathBuf, path: Option<&str>) -> PyResult<Prepared> {
    if let Some(p) = PREPARED.with_borrow(|c| {
        c.as_ref()
            .filter(|((t, d, g), _)| t == text && d == dir && g.as_deref() == path)
            .map(|(_, p)| Arc::clone(p))
    }) {
        return Ok(p);
    }
    let state = ConfigState::parse(text.to_string(), dir.clone()).map_err(value_error)?;
    let source = gain_source(&state.run, gain_path(path, &state.run)?)?;
    let p: Prepared = Arc::new((state.run, source));
    let key = (text.to_string(), dir.clone(), path.map(str::to_string));
    PREPARED.with_borrow_mut(|c| *c = Some((key, Arc::clone(&p))));
    Ok(p)
}

fn base(run: &RunConfig) -> Base<'_> {
    match run {
        RunConfig::Arm(c) => Base::Arm(c),
        RunConfig::Robot(c) => Base::Robot(c),
    }
}

/// One law's metrics of one run, as plain data (picklable): (rms_error, max_error, chattering,
/// rms_torque, peak_torque, clipped_ticks, diverged).
type Metrics = (f64, f64, f64, f64, f64, usize, bool);

fn to_tuple(m: &RunMetrics) -> Metrics {
    (
        m.rms_error,
        m.max_error,
        m.chattering,
        m.rms_torque,
        m.peak_torque,
        m.clipped_ticks,
        m.diverged,
    )
}

fn from_tuple(m: &Metrics) -> RunMetrics {
    RunMetrics {
        rms_error: m.0,
        max_error: m.1,
        chattering: m.2,
        rms_torque: m.3,
        peak_torque: m.4,
        clipped_ticks: m.5,
        diverged: m.6,
    }
}

fn seed_of(seed: &Bound<'_, PyAny>) -> PyResult<u64> {
    count(seed, "seed", "an integer in [0, 2**64)")
}

/// Run `run` of the study of the config `text` (relative paths from `base_dir`) seeded by
/// `seed`, its gains on `path` (`None`: the config's `[scenario] path`): every law's metrics, in the study's law order. A pure function
/// of its arguments.
#[pyfunction]
#[pyo3(signature = (text, base_dir, seed, run, path = None))]
pub fn _study_run(
    py: Python<'_>,
    text: String,
    base_dir: PathBuf,
    seed: &Bound<'_, PyAny>,
    run: &Bound<'_, PyAny>,
    path: Option<&str>,
) -> PyResult<Vec<Metrics>> {
    let seed = seed_of(seed)?;
    let index = count(run, "run", "a run index")? as usize;
    let p = prepare(&text, &base_dir, path)?;
    let (config, source) = (&p.0, p.1.as_ref());
    let r = py
        .detach(|| study_run(base(config), source, seed, index))
        .map_err(|e| run_error(config, e))?;
    Ok(r.metrics.iter().map(to_tuple).collect())
}

/// Runs 0 … runs − 1 of the study on this machine's cores (the runtime's rayon loop, as `tvsmc
/// study` runs it; the GIL released).
#[pyfunction]
#[pyo3(signature = (text, base_dir, seed, runs, path = None))]
pub fn _study_local(
    py: Python<'_>,
    text: String,
    base_dir: PathBuf,
    seed: &Bound<'_, PyAny>,
    runs: usize,
    path: Option<&str>,
) -> PyResult<Vec<Vec<Metrics>>> {
    let seed = seed_of(seed)?;
    let p = prepare(&text, &base_dir, path)?;
    let (config, source) = (&p.0, p.1.as_ref());
    let stop = AtomicBool::new(false);
    let finished = py
        .detach(|| study_runs(base(config), source, runs, seed, &stop, &|| {}))
        .map_err(|e| run_error(config, e))?;
    Ok(finished
        .iter()
        .map(|r| r.metrics.iter().map(to_tuple).collect())
        .collect())
}

/// The study's tables from every run's metrics (run i at index i): the text of `runs.csv`,
/// `summary.csv` and `winners.csv`, as `tvsmc study` writes them.
#[pyfunction]
pub fn _study_report(
    text: String,
    base_dir: PathBuf,
    seed: &Bound<'_, PyAny>,
    results: Vec<Vec<Metrics>>,
) -> PyResult<(String, String, String)> {
    let seed = seed_of(seed)?;
    // The tables need the config's laws and ranges only, not its gains.
    let state = ConfigState::parse(text, base_dir).map_err(value_error)?;
    let b = base(&state.run);
    let laws = law_names(b);
    let runs = results
        .iter()
        .enumerate()
        .map(|(i, m)| {
            if m.len() != laws.len() {
                return Err(value_error(format!(
                    "results[{i}]: expected the metrics of {} laws (shape ({}, 7)), got {}",
                    laws.len(),
                    laws.len(),
                    shape_text(&[m.len(), 7])
                )));
            }
            Ok(StudyRun {
                draw: Draw::for_run(seed, i, b.links(), b.ranges()),
                metrics: m.iter().map(from_tuple).collect(),
            })
        })
        .collect::<PyResult<Vec<_>>>()?;
    let study = Study::new(seed, results.len(), b.ranges().clone(), laws, runs)
        .map_err(|e| value_error(e.to_string()))?;
    Ok((runs_csv(&study), summary_csv(&study), winners_csv(&study)))
}
