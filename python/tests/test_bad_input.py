"""Every public function and method fed every kind of bad input (issue 23): a wrong type, a
wrong shape, a wrong dtype, NaN, a non-contiguous or read-only array, an unknown path or key.
Each must raise TypeError, ValueError (FaultError is one) or KeyError, never crash the
interpreter or return garbage, and a refused call must leave the object usable."""

import numpy as np
import pytest

import tvsmc


@pytest.fixture(scope="module")
def arm():
    return tvsmc.Config.default()


WRONG = [None, "x", 3, object(), [1.0, "a"]]


@pytest.mark.parametrize("bad", WRONG + [np.zeros((2, 2))])
def test_config_constructors_refuse_wrong_arguments(bad):
    with pytest.raises((TypeError, ValueError, OSError)):
        tvsmc.Config.from_file(bad if isinstance(bad, str) else bad)
    with pytest.raises((TypeError, ValueError, OSError)):
        tvsmc.Config.for_robot(bad, "panda_link8")
    with pytest.raises((TypeError, ValueError)):
        tvsmc.Config.from_toml(bad if not isinstance(bad, str) else "[[[")


def test_config_keys_refuse_bad_values_and_stay_usable(arm):
    cfg = arm.copy()
    for key, value in [
        ("sliding.law", 3),
        ("sliding.law", "nonsense"),
        ("sliding.sample_period", float("nan")),
        ("sliding.sample_period", -1.0),
        ("model.m", [1.0]),
    ]:
        with pytest.raises((TypeError, ValueError)):
            cfg[key] = value
    with pytest.raises(KeyError):
        cfg["no.such.key"]
    with pytest.raises((TypeError, KeyError)):
        cfg[3]
    assert cfg.to_toml() == arm.to_toml()


@pytest.mark.parametrize("bad", WRONG)
def test_functions_refuse_a_config_of_the_wrong_type(bad):
    for call in [
        lambda: tvsmc.Controller(bad),
        lambda: tvsmc.gains(bad, [0.0]),
        lambda: tvsmc.simulate(bad),
        lambda: tvsmc.check(bad),
        lambda: tvsmc.study(bad, 1, 0),
    ]:
        with pytest.raises((TypeError, ValueError)):
            call()


@pytest.mark.parametrize("path", ["fast", "Generated", "", 3, b"generated"])
def test_functions_refuse_an_unknown_path(arm, path):
    for call in [
        lambda: tvsmc.Controller(arm, path=path),
        lambda: tvsmc.gains(arm, [0.0], path=path),
        lambda: tvsmc.simulate(arm, path=path),
        lambda: tvsmc.study(arm, 1, 0, path=path),
    ]:
        with pytest.raises((TypeError, ValueError)):
            call()


def test_the_generated_path_refuses_what_it_cannot_run(arm):
    # A robot without compiled code (the arm's URDF).
    robot = tvsmc.Config.for_robot("robots/paper-arm.urdf", "end")
    for call in [
        lambda: tvsmc.Controller(robot, path="generated"),
        lambda: tvsmc.gains(robot, [0.0], path="generated"),
        lambda: tvsmc.simulate(robot, path="generated"),
        lambda: tvsmc.study(robot, 1, 0, path="generated"),
    ]:
        with pytest.raises(ValueError, match='path="generated": no generated controller'):
            call()


def test_functions_refuse_bad_counts(arm):
    for call in [
        lambda: tvsmc.check(arm, samples=0),
        lambda: tvsmc.check(arm, samples=-3),
        lambda: tvsmc.check(arm, samples="many"),
        lambda: tvsmc.study(arm, 0, 0),
        lambda: tvsmc.study(arm, -1, 0),
        lambda: tvsmc.study(arm, "two", 0),
    ]:
        with pytest.raises((TypeError, ValueError, OverflowError)):
            call()


@pytest.mark.parametrize(
    "times",
    [np.array([[0.0, 1.0]]), np.array([0.0, np.nan]), np.array(["a"]), "x", [0.0, None]],
)
def test_gains_refuse_bad_times(arm, times):
    with pytest.raises((TypeError, ValueError)):
        tvsmc.gains(arm, times)


@pytest.mark.parametrize("path", ["numeric", "generated"])
def test_compute_refuses_every_bad_array_and_the_controller_stays_usable(arm, path):
    ctl = tvsmc.Controller(arm, path=path)
    n = ctl.n_joints
    q = np.array([0.5, 1.2])
    bad_q = [
        np.zeros(n + 1),
        np.zeros((n, 1)),
        np.array(["a", "b"]),
        "q",
        None,
        np.array([np.nan, 1.0]),
        np.array([np.inf, 1.0]),
    ]
    for bad in bad_q:
        with pytest.raises((TypeError, ValueError)):
            ctl.compute(0.0, bad, np.zeros(n))
        ctl.reset()
    for bad_t in [float("nan"), float("inf"), "t", None]:
        with pytest.raises((TypeError, ValueError)):
            ctl.compute(bad_t, q, np.zeros(n))
        ctl.reset()
    for out in [np.zeros(n + 1), np.zeros(n, dtype=np.float32), np.zeros((n, 1))]:
        with pytest.raises((TypeError, ValueError)):
            ctl.compute(0.0, q, np.zeros(n), out=out)
    ro = np.zeros(n)
    ro.setflags(write=False)
    with pytest.raises((TypeError, ValueError)):
        ctl.compute(0.0, q, np.zeros(n), out=ro)
    # Strided input is read as its values; the controller answers after all of the above.
    ctl.reset()
    strided = np.array([0.5, 9.0, 1.2, 9.0])[::2]
    tau = ctl.compute(0.0, strided, np.zeros(n)[::1])
    assert tau.shape == (n,) and np.all(np.isfinite(tau))
    with pytest.raises((TypeError, ValueError)):
        ctl.reset(np.zeros(n + 3))


@pytest.mark.parametrize("path", ["numeric", "generated"])
def test_the_benchmarks_native_loop_refuses_bad_arrays(arm, path):
    ctl = tvsmc.Controller(arm, path=path)
    t = np.arange(4) * 1e-3
    xs = tvsmc.gains(arm, t)["xs"]
    q, qd = xs[:, :2].copy(), xs[:, 2:].copy()
    for args in [
        (t, q[:3], qd),
        (t, q.T, qd),
        (t, q.astype(np.float32), qd),
        (t, q, None),  # no observer: the rates are needed
        (t, "q", qd),
        (np.array([0.0, np.nan, 0.002, 0.003]), q, qd),
    ]:
        with pytest.raises((TypeError, ValueError)):
            ctl._time_steps(*args)
    bad = q.copy()
    bad[2, 1] = np.nan
    with pytest.raises(tvsmc.FaultError, match="row 2: fault not_finite"):
        ctl._time_steps(t, bad, qd)
    ns = ctl._time_steps(t, q[:, :][::1], qd)
    assert ns.shape == (4,) and np.all(ns > 0)
    assert ctl._time_steps(t, q, qd, per_step=False).shape == (1,)
    # Reset after: the next answers are a fresh controller's.
    fresh = tvsmc.Controller(arm, path=path)
    np.testing.assert_array_equal(ctl.compute(t[0], q[0], qd[0]), fresh.compute(t[0], q[0], qd[0]))
