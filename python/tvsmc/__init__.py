"""tvsmc in Python: time-varying sliding-mode trajectory tracking of robot arms.

The native module (``tvsmc._tvsmc``, Rust through PyO3) gives:

- :class:`Config` -- a validated tvsmc config, the paper's 2-link arm or a URDF robot:
  ``Config.from_file(path)``, ``Config.for_robot(urdf, tip)`` (the text of
  ``tvsmc config --robot URDF --tip TIP``), ``Config.from_toml(text)``, ``Config.default()``,
  ``to_toml()``, and dict-like access by dotted key, ``cfg["sliding.law"] = "discrete"``,
  validated with the CLI's messages (``ValueError`` naming the key); picklable.
- :class:`Controller` -- the controller of ``tvsmc serve`` stepped in-process:
  ``Controller(config, path=None | "numeric" | "generated")``,
  ``compute(t, q, qd=None, out=None) -> tau``, ``sigma``, ``gains`` (the last tick's, as
  arrays), ``reset()``; the same numbers as ``serve --path PATH`` for the same input.
- :func:`gains` -- x*, u*, A, B, T, D and Lambda along the reference at given times, as
  ``tvsmc gains`` computes them, as arrays shaped ``(len(times), ...)``.
- :func:`simulate` -- one run, as ``tvsmc simulate --path PATH``: the columns of
  ``trajectory.csv`` as arrays and the summary.
- :func:`check` -- what ``tvsmc check`` measures: mu, the STEP-1 margin, the residual of
  identity (26), cond(M), cond(R), cond(T), each with its time.
- :func:`study` -- the robustness study of ``tvsmc study``, its runs fanned out by any
  ``concurrent.futures.Executor`` (a process pool, a Dask cluster), the same bytes whatever
  the executor.
- :class:`FaultError` -- a ``ValueError``: a tick the controller's supervisor refused.

``path`` chooses the gains as ``--path`` does: ``"numeric"``, or ``"generated"``, the code
build.rs generated, compiled into the package: the paper's arm always, Panda and UR5
(``COMPILED_ROBOTS``) with the package's default ``shipped-robots`` feature. Without ``path``
(or ``path=None``) the config's ``[scenario] path`` chooses, as the CLI's default does: the
arm's default is ``"generated"``, a robot's ``"numeric"``. :func:`check` has no path, as
``tvsmc check``; docs/python.md in the repository lists what is not done yet.
"""

from ._runs import simulate, study
from ._tvsmc import COMPILED_ROBOTS, Config, Controller, FaultError, check, gains

__all__ = [
    "COMPILED_ROBOTS", "Config", "Controller", "FaultError", "check", "gains", "simulate", "study",
]
__version__ = "0.1.0"
