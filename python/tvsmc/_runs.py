"""The Python side of `simulate` and `study` (docs/python.md): the CSV texts the native module
returns as dicts, and the study's unit of work as a top-level function of plain data, so that
any `concurrent.futures.Executor` (a process pool, a Dask cluster) or Ray's pool can pickle it."""

import csv
import io
import math
import os
from typing import Any, Dict, Optional, Sequence, Tuple

import numpy as np

from . import _tvsmc
from ._tvsmc import Config


def _number(text: str, integer: bool) -> Any:
    """A CSV field: an int (for an integer column), else a float (empty: NaN)."""
    if text == "":
        return math.nan
    return int(text) if integer else float(text)


def _columns(text: str, texts: Sequence[str], ints: Sequence[str]) -> Dict[str, Any]:
    """A CSV table as a dict of columns: lists of str for `texts`, int64 arrays for `ints`,
    float64 arrays for the others (an empty field is NaN)."""
    lines = list(csv.reader(io.StringIO(text)))
    header, rows = lines[0], lines[1:]
    out: Dict[str, Any] = {}
    for j, name in enumerate(header):
        values = [r[j] for r in rows]
        if name in texts:
            out[name] = values
        elif name in ints:
            out[name] = np.array([int(v) for v in values], dtype=np.int64)
        else:
            out[name] = np.array([_number(v, False) for v in values], dtype=np.float64)
    return out


def _summary_row(text: str) -> Dict[str, Any]:
    """The one row of a run's ``summary.csv``: ``scenario`` a str, ``samples`` and the
    ``clipped<i>`` counts ints, the rest floats."""
    header, row = list(csv.reader(io.StringIO(text)))[:2]
    return {
        k: v if k == "scenario" else _number(v, k == "samples" or k.startswith("clipped"))
        for k, v in zip(header, row)
    }


def simulate(config: Config, path: Optional[str] = None) -> Dict[str, Any]:
    """One run of ``config``, as ``tvsmc simulate --config C --path PATH`` runs it: ``path`` is
    ``"numeric"``, ``"generated"`` (the generated code compiled into the package: the arm's
    always, Panda's and UR5's with the default ``shipped-robots`` feature) or ``None``, the
    default: the config's ``[scenario] path``, as the CLI without ``--path``.

    Returns a dict with one (rows,) float64 array per column of ``trajectory.csv``, keyed by the
    CSV header (``t``, ``q1`` … or the arm's ``th1`` …, ``q1_ref``, ``x``, ``x_ref``, ``tau1``,
    ``du1``, ``sigma1``, ``dist1``, …), equal to the CSV's values to the last bit, and
    ``"summary"``: the row of the ``summary.csv`` the CLI writes (a dict keyed by its header:
    ``scenario``, ``rms_err_mm`` …, ``samples``; a robot's per-joint columns too). The GIL is
    released while the run is simulated. Errors: ``TypeError`` for a config that is not a
    :class:`Config`, ``ValueError`` for a config or law that cannot be built,
    ``RuntimeError`` for a run that diverged or turned non-finite (the CLI's message,
    ``s2-pp-dsmc: simulation diverged at t = … s: …``).
    """
    columns, summary = _tvsmc._simulate(config, path)
    columns["summary"] = _summary_row(summary)
    return columns


def _study_run(args: Tuple[str, str, int, int, str]) -> list:
    """Run ``index`` of a study: ``args = (config text, base dir, seed, index, path)`` (``path``
    optional; ``None``: the config's ``[scenario] path``); the metrics of every law, as tuples of plain numbers
    (a pure function of ``args``)."""
    return _tvsmc._study_run(*args)


def study(
    config: Config,
    runs: int = 100,
    seed: int = 1,
    executor: Optional[Any] = None,
    path: Optional[str] = None,
) -> Dict[str, Any]:
    """The robustness study of ``tvsmc study --config C --runs N --seed S`` (every law and
    baseline on ``runs`` randomly perturbed plants), its runs computed by ``executor``.

    ``path`` is the gain path of every run, ``"numeric"``, ``"generated"`` (the compiled-in
    code, as :class:`Controller`) or ``None``, the default: the config's ``[scenario] path``,
    as ``tvsmc study`` reads it. Each run is a pure function of (config text, seed, run index, path),
    computed by the top-level
    function ``tvsmc._runs._study_run``, so ``executor`` may be any
    ``concurrent.futures.Executor`` (``ProcessPoolExecutor``, Dask's
    ``Client(...).get_executor()``; only its ``map`` is used, so Ray's
    ``ray.util.multiprocessing.Pool`` serves too): the result is the same whatever computes the
    runs.
    With ``executor=None`` the runs use this machine's cores (threads, the GIL released).

    Returns ``{"runs": …, "summary": …, "winners": …}`` (the tables of ``runs.csv``,
    ``summary.csv`` and ``winners.csv`` as dicts of columns: numpy arrays, lists of str for the
    law, metric and unit names) and ``"runs_csv"``, ``"summary_csv"``, ``"winners_csv"`` (their
    text, equal byte for byte to the files ``tvsmc study`` writes for the config, with
    ``[scenario] path`` = ``path`` when ``path`` is given). Errors as :func:`simulate`, and ``ValueError`` for
    ``runs`` < 1 or a seed outside [0, 2**64).
    """
    if not isinstance(config, Config):
        raise TypeError(f"config: expected a tvsmc.Config, got {type(config).__name__}")
    if path is not None and not isinstance(path, str):
        raise TypeError(f"path: expected a str or None, got {type(path).__name__}")
    if path is not None and path not in ("numeric", "generated"):
        raise ValueError(f'path: `{path}` is not "numeric" or "generated"')
    if isinstance(runs, bool) or not isinstance(runs, int):
        raise TypeError(f"runs: expected an int, got {type(runs).__name__}")
    if runs < 1:
        raise ValueError("runs: must be at least 1")
    if isinstance(seed, bool) or not isinstance(seed, int):
        raise TypeError(f"seed: expected an int, got {type(seed).__name__}")
    if not 0 <= seed < 2**64:
        raise ValueError(f"seed: {seed} is not an integer in [0, 2**64)")
    text = config.to_toml()
    base_dir = os.path.abspath(config.base_dir)
    if executor is None:
        results = _tvsmc._study_local(text, base_dir, seed, runs, path)
    else:
        if not callable(getattr(executor, "map", None)):
            raise TypeError(
                f"executor: expected a concurrent.futures.Executor, got {type(executor).__name__}"
            )
        work = [(text, base_dir, seed, i, path) for i in range(runs)]
        results = list(executor.map(_study_run, work))
    runs_csv, summary_csv, winners_csv = _tvsmc._study_report(text, base_dir, seed, results)
    return {
        "runs": _columns(runs_csv, ["law"], ["run", "encoder_counts", "delay", "diverged"]),
        "summary": _columns(summary_csv, ["law", "metric", "unit"], ["runs", "diverged"]),
        "winners": _columns(winners_csv, ["metric", "unit", "winner", "runner_up"], []),
        "runs_csv": runs_csv,
        "summary_csv": summary_csv,
        "winners_csv": winners_csv,
    }
