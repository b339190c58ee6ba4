"""Type stubs of the native module (hand-written; docs/python.md)."""

from os import PathLike
from typing import Any, Dict, List, Literal, Optional, Sequence, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, "PathLike[str]"]
_Vector = Union[npt.NDArray[np.float64], Sequence[float]]
_GainPath = Literal["numeric", "generated"]

class FaultError(ValueError):
    """A tick the supervisor refused, or a fault latched since (``reset()`` clears it)."""

COMPILED_ROBOTS: Tuple[str, ...]
"""The robots whose generated controllers this build compiled in (``("panda", "ur5")`` with the
default ``shipped-robots`` feature, ``()`` without): ``path="generated"`` serves a robot config
with their kinematics. The paper's arm's generated code is always in."""

class Config:
    """A validated tvsmc config: the paper's arm or a URDF robot (a ``[robot]`` table).

    Keys are dotted paths as the CLI's messages name them (``"sliding.law"``,
    ``"disturbance[0].amplitude"``, or a table ``"sliding"``). Reading gives the value as
    written (``KeyError`` when not written: its default applies); assigning or deleting
    validates the whole config again (``ValueError`` naming the key, config unchanged).
    """

    @staticmethod
    def from_file(path: _Path) -> "Config": ...
    @staticmethod
    def for_robot(
        urdf: _Path, tip: str, inertia: Literal["strict", "balance"] = "strict"
    ) -> "Config": ...
    @staticmethod
    def from_toml(text: str, base_dir: Optional[_Path] = None) -> "Config": ...
    @staticmethod
    def default() -> "Config": ...
    def to_toml(self) -> str: ...
    @property
    def kind(self) -> Literal["arm", "robot"]: ...
    @property
    def n_joints(self) -> int: ...
    def __getitem__(self, key: str) -> Any: ...
    def __setitem__(self, key: str, value: Any) -> None: ...
    def __delitem__(self, key: str) -> None: ...
    def __contains__(self, key: object) -> bool: ...
    def get(self, key: str, default: Any = None) -> Any: ...
    def keys(self) -> List[str]: ...
    def copy(self) -> "Config": ...
    @property
    def base_dir(self) -> str:
        """The directory relative paths in the config (``[robot] urdf``) are resolved from."""
    def __reduce__(self) -> Tuple[Any, Tuple[str, str]]: ...

class Controller:
    """The controller of a config, as ``tvsmc serve --path PATH`` runs it: ``path="numeric"``
    (tvsmc-core's gains at run time) or ``"generated"`` (the compiled-in generated code: the
    arm's always, Panda's and UR5's with the default ``shipped-robots`` feature; another robot
    raises ``ValueError`` with the CLI's message); ``None``, the default: the config's
    ``[scenario] path``, as ``serve`` without ``--path``."""

    def __init__(self, config: Config, path: Optional[_GainPath] = None) -> None: ...
    @property
    def path(self) -> _GainPath: ...
    @property
    def n_joints(self) -> int: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def observes(self) -> bool: ...
    def reset(self, q0: Optional[_Vector] = None) -> None: ...
    def compute(
        self,
        t: float,
        q: _Vector,
        qd: Optional[_Vector] = None,
        out: Optional[npt.NDArray[np.float64]] = None,
    ) -> npt.NDArray[np.float64]: ...
    @property
    def sigma(self) -> npt.NDArray[np.float64]: ...
    @property
    def status(self) -> str: ...
    @property
    def fault(self) -> Optional[str]: ...
    @property
    def gains(self) -> Optional[Dict[str, Any]]:
        """The gains of the last tick that answered, as ``tvsmc.gains(config, [t])`` gives them
        without the leading axis: ``t`` (float), ``xs`` (2n,), ``us`` (n,), ``A`` (2n, 2n),
        ``B`` (2n, n), ``T`` (2n, 2n), ``D`` (n, 2n), ``Lambda`` (n, n) (float64 copies);
        None before the first answer and after ``reset()``."""
    def _time_steps(
        self,
        times: npt.NDArray[np.float64],
        q: npt.NDArray[np.float64],
        qd: Optional[npt.NDArray[np.float64]] = None,
        per_step: bool = True,
    ) -> npt.NDArray[np.float64]:
        """The benchmark's native loop (python/bench/overhead.py), not an API: the steps of
        ``compute`` on the rows of ``times`` (k,), ``q`` and ``qd`` (k, n) in Rust, the GIL
        released; ns per step (k,), or the loop's total (1,) with ``per_step=False``. Resets the
        controller before and after."""

def gains(
    config: Config,
    times: Union[npt.NDArray[np.float64], Sequence[float], float],
    path: Optional[_GainPath] = None,
) -> Dict[str, npt.NDArray[np.float64]]:
    """x*, u*, A, B, T, D, Lambda at ``times``, as ``tvsmc gains --path PATH`` (to the last
    bit; ``path=None``: the config's ``[scenario] path``, as the CLI without ``--path``)."""

class CheckReport(TypedDict):
    """What ``tvsmc check`` measures (each worst value with the time ``<name>_t`` where it is)."""

    samples: int
    over: str
    mu: List[int]
    margin: float
    margin_t: float
    residual: float
    residual_t: float
    cond_M: float
    cond_M_t: float
    cond_R: float
    cond_R_t: float
    cond_T: float
    cond_T_t: float
    ok: bool
    failure: Optional[str]

def check(config: Config, samples: Optional[int] = None) -> CheckReport:
    """STEP 1 along the reference (``mu``, the smallest STEP-1 ``margin``), the largest relative
    ``residual`` of identity (26), the largest ``cond_M``, ``cond_R``, ``cond_T``, each with its
    time, at ``samples`` times (default: 1000 over the arm's period, 101 over a robot's
    horizon), as ``tvsmc check [--samples N]``; ``ok``/``failure``: the CLI's verdict (its
    message when a bound is exceeded). The GIL is released."""

# The pieces of tvsmc.simulate and tvsmc.study (tvsmc/_runs.py).
def _simulate(config: Config, path: Optional[_GainPath] = None) -> Tuple[Dict[str, npt.NDArray[np.float64]], str]: ...

_Metrics = Tuple[float, float, float, float, float, int, bool]

def _study_run(
    text: str, base_dir: _Path, seed: int, run: int, path: Optional[str] = ...
) -> List[_Metrics]: ...
def _study_local(
    text: str, base_dir: _Path, seed: int, runs: int, path: Optional[str] = ...
) -> List[List[_Metrics]]: ...
def _study_report(
    text: str, base_dir: _Path, seed: int, results: Sequence[Sequence[_Metrics]]
) -> Tuple[str, str, str]: ...
