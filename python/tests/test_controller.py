"""tvsmc.Controller against `tvsmc serve --path numeric|generated --status` on the same lines."""

import numpy as np
import pytest

import tvsmc

TICKS = 300
DT = 1e-3


def measurements(cfg, ticks=TICKS, amplitude=0.3):
    """Lines 1 ms apart: the reference off by a slow wave per joint (up to `amplitude` rad and
    2.1 rad/s), with a 0.5 rad glitch of joint 2 at tick 150."""
    t = np.arange(ticks) * DT
    xs = tvsmc.gains(cfg, t)["xs"]
    n = cfg.n_joints
    phase = np.arange(n)
    q = xs[:, :n] + amplitude * np.sin(7 * t[:, None] + phase)
    qd = xs[:, n:] + 7 * amplitude * np.cos(7 * t[:, None] + phase + 1)
    if ticks > 150:
        q[150, 1] += 0.5
    return t, q, qd


def served(cli, tmp_path, cfg, rows, path="numeric"):
    """serve's answers: (tau, sigma, status) per answered line, and its stderr lines."""
    config_path = tmp_path / "config.toml"
    config_path.write_text(cfg.to_toml())
    text = "".join(
        ("reset" if row is None else " ".join(repr(float(v)) for v in row)) + "\n"
        for row in rows
    )
    p = cli("serve", "--config", config_path, "--path", path, "--status", input=text)
    n = cfg.n_joints
    answers = []
    for line in p.stdout.splitlines():
        words = line.split()
        values = np.array([float(w) for w in words[:-1]])
        answers.append((values[:n], values[n:], words[-1]))
    return answers, p.stderr.splitlines()


def stepped(ctl, rows):
    """The controller's answers to the same rows (None: reset), as serve would print them; a
    FaultError (on_fault = "reject") answers nothing, as serve."""
    n = ctl.n_joints
    answers, errors = [], []
    for row in rows:
        if row is None:
            ctl.reset()
            continue
        t, q = row[0], np.asarray(row[1 : 1 + n])
        qd = np.asarray(row[1 + n :]) if len(row) > 1 + n else None
        try:
            tau = ctl.compute(t, q, qd)
        except tvsmc.FaultError as e:
            errors.append(str(e))
            continue
        answers.append((tau.copy(), ctl.sigma, ctl.status))
    return answers, errors


def assert_same(ours, theirs):
    assert len(ours) == len(theirs)
    for k, ((tau, sigma, status), (tau_s, sigma_s, status_s)) in enumerate(zip(ours, theirs)):
        assert status == status_s, k
        np.testing.assert_allclose(tau, tau_s, rtol=1e-12, atol=1e-12, err_msg=f"tick {k}")
        np.testing.assert_allclose(sigma, sigma_s, rtol=1e-12, atol=1e-12, err_msg=f"tick {k}")


@pytest.fixture(scope="module")
def panda(repo):
    # The absolute URDF path, so that the config's text works from any directory.
    return tvsmc.Config.for_robot(repo / "robots" / "panda.urdf", "panda_link8")


def test_panda_default_on_positions_alone_equals_serve(cli, tmp_path, panda):
    # Super-twisting, saturation-aware, the observer, the URDF's effort limits.
    ctl = tvsmc.Controller(panda)
    assert ctl.n_joints == 7 and ctl.observes
    assert ctl.joint_names == [f"panda_joint{i}" for i in range(1, 8)]
    t, q, _ = measurements(panda)
    rows = [np.concatenate(([t[k]], q[k])) for k in range(TICKS)]
    ours, errors = stepped(ctl, rows)
    theirs, stderr = served(cli, tmp_path, panda, rows)
    assert errors == [] and stderr == []
    assert_same(ours, theirs)
    # The test reaches the torque limits and a non-zero σ.
    limits = np.array(panda["simulation.torque_limit"])
    assert any(np.any(np.abs(tau) == limits) for tau, _, _ in ours)
    assert np.abs(ctl.sigma).max() > 0


def test_measured_rates_and_the_discrete_law_equal_serve(cli, tmp_path, panda):
    cfg = panda.copy()
    cfg["estimator.kind"] = "none"
    cfg["sliding.law"] = "discrete"
    ctl = tvsmc.Controller(cfg)
    assert not ctl.observes
    t, q, qd = measurements(cfg)
    rows = [np.concatenate(([t[k]], q[k], qd[k])) for k in range(TICKS)]
    ours, _ = stepped(ctl, rows)
    theirs, _ = served(cli, tmp_path, cfg, rows)
    assert_same(ours, theirs)
    # qd is required without an observer, and nothing changes when it is missing.
    with pytest.raises(ValueError, match=r"qd: .*shape \(7,\)"):
        ctl.compute(1.0, q[0])


@pytest.mark.parametrize("path", ["numeric", "generated"])
@pytest.mark.parametrize("name", ["s1-pp-csmc", "s2-pp-dsmc", "s3-pp-dsmc-dist"])
def test_the_arm_equals_serve(cli, tmp_path, repo, name, path):
    # The arm's generated code is always compiled in, in the package as in the CLI.
    cfg = tvsmc.Config.from_file(repo / "configs" / f"{name}.toml")
    ctl = tvsmc.Controller(cfg, path=path)
    assert ctl.n_joints == 2 and ctl.joint_names == ["theta1", "theta2"]
    assert ctl.path == path and f"{path} path" in repr(ctl)
    t, q, qd = measurements(cfg, amplitude=0.05)
    q[150, 1] -= 0.45  # a smaller glitch: within the arm's max_angle_error
    rows = [np.concatenate(([t[k]], q[k], qd[k])) for k in range(TICKS)]
    ours, _ = stepped(ctl, rows)
    theirs, _ = served(cli, tmp_path, cfg, rows, path=path)
    assert_same(ours, theirs)


@pytest.fixture(scope="module")
def cli_robots(cli):
    """Whether the CLI has Panda's generated controller compiled in (`--features
    shipped-robots`, as CI's second step builds target/debug/tvsmc); else the Panda tests on the
    generated path skip, naming why. The package must have it (its default feature)."""
    p = cli("serve", "--config", "configs/panda-joint-sine.toml", "--path", "generated", input="", ok=False)
    if p.returncode != 0:
        assert "no generated controller for this robot is compiled in" in p.stderr, p.stderr
        return False
    return True


def need_cli_robots(cli_robots):
    if not cli_robots:
        pytest.skip(
            "the CLI (target/debug/tvsmc, or $TVSMC_BIN) was built without `--features "
            "shipped-robots`: no `serve --path generated` for Panda to compare with"
        )


def test_the_package_compiles_panda_and_ur5_in():
    # The default `shipped-robots` feature (python/Cargo.toml): what pip install ./python builds.
    assert set(tvsmc.COMPILED_ROBOTS) == {"panda", "ur5"}


@pytest.mark.parametrize("law", ["super_twisting", "discrete"])
def test_panda_generated_equals_serve(cli, cli_robots, tmp_path, panda, law):
    need_cli_robots(cli_robots)
    cfg = panda.copy()
    cfg["sliding.law"] = law
    if law == "discrete":  # on measured rates, no observer
        cfg["estimator.kind"] = "none"
    ctl = tvsmc.Controller(cfg, path="generated")
    assert ctl.path == "generated"
    t, q, qd = measurements(cfg)
    rows = [np.concatenate(([t[k]], q[k], qd[k])) for k in range(TICKS)]
    ours, errors = stepped(ctl, rows)
    theirs, stderr = served(cli, tmp_path, cfg, rows, path="generated")
    assert errors == [] and stderr == []
    assert_same(ours, theirs)
    # The last tick's gains are the generated path's, as tvsmc.gains(path="generated") gives them.
    g = tvsmc.gains(cfg, [t[-1]], path="generated")
    np.testing.assert_array_equal(ctl.gains["T"], g["T"][0])


def test_panda_study_config_generated_equals_serve(cli, cli_robots, tmp_path, repo):
    need_cli_robots(cli_robots)
    cfg = tvsmc.Config.from_file(repo / "configs" / "panda-study.toml")
    cfg["robot.urdf"] = str(repo / "robots" / "panda.urdf")
    ctl = tvsmc.Controller(cfg, path="generated")
    t, q, qd = measurements(cfg, ticks=120, amplitude=0.05)
    rows = [np.concatenate(([t[k]], q[k], qd[k])) for k in range(120)]
    ours, _ = stepped(ctl, rows)
    theirs, _ = served(cli, tmp_path, cfg, rows, path="generated")
    assert len(ours) == 120
    assert_same(ours, theirs)


def test_generated_on_a_robot_without_compiled_code_is_the_clis_message(cli, tmp_path, repo):
    # The paper's arm as a URDF robot: its kinematics are neither Panda's nor UR5's.
    cfg = tvsmc.Config.for_robot(repo / "robots" / "paper-arm.urdf", "end")
    with pytest.raises(ValueError) as e:
        tvsmc.Controller(cfg, path="generated")
    ours = str(e.value)
    assert ours.startswith('path="generated": no generated controller for this robot is compiled in: ')
    assert "its kinematics differ from each (panda: " in ours
    path = tmp_path / "arm-urdf.toml"
    path.write_text(cfg.to_toml())
    p = cli("serve", "--config", path, "--path", "generated", input="", ok=False)
    assert p.returncode == 2
    theirs = p.stderr.strip().removeprefix("error: ")
    if "kinematics differ" in theirs:  # a CLI with shipped-robots: the very same text
        assert ours.removeprefix('path="generated": ') == theirs.removeprefix("--path generated: ")
    # The same refusal from gains and simulate; the numeric path runs it.
    for call in [lambda: tvsmc.gains(cfg, [0.0], path="generated"), lambda: tvsmc.simulate(cfg, path="generated")]:
        with pytest.raises(ValueError, match="no generated controller for this robot is compiled in"):
            call()
    tvsmc.Controller(cfg).compute(0.0, np.zeros(2), np.zeros(2))


def test_faults_hold_and_reset_equal_serve(cli, tmp_path, panda):
    cfg = panda.copy()
    cfg["limits.on_fault"] = "hold"
    t, q, _ = measurements(cfg, ticks=60)
    rows = [np.concatenate(([t[k]], q[k])) for k in range(60)]
    rows[20] = rows[20].copy()
    rows[20][3] = np.nan  # not_finite on q_3: latched, the last τ held
    rows[40] = None  # reset
    rows[50] = rows[49].copy()  # time_repeated
    ctl = tvsmc.Controller(cfg)
    ours, errors = stepped(ctl, rows)
    theirs, _ = served(cli, tmp_path, cfg, rows)
    assert errors == []
    assert_same(ours, theirs)
    assert [s for _, _, s in ours[20:22]] == ["not_finite"] * 2
    assert ctl.fault is not None and "time_repeated" in ctl.fault


def test_reject_raises_fault_error_with_serves_message(cli, tmp_path, panda):
    t, q, _ = measurements(panda, ticks=30)
    rows = [np.concatenate(([t[k]], q[k])) for k in range(30)]
    rows[10] = rows[10].copy()
    rows[10][2] = np.nan
    rows[20] = None
    ctl = tvsmc.Controller(panda)
    ours, errors = stepped(ctl, rows)
    theirs, stderr = served(cli, tmp_path, panda, rows)
    assert_same(ours, theirs)
    assert len(ours) == 10 + 9  # ticks 0-9, then 21-29 answered
    # serve: "line 11: fault not_finite: q_2 = NaN is not finite", then latched lines.
    assert [e.split(": ", 1)[1] for e in stderr] == [
        e.replace("call reset()", "send `reset`") for e in errors
    ]
    assert errors[0].startswith("fault not_finite: q_2") and "latched" in errors[1]
    assert isinstance(tvsmc.FaultError("x"), ValueError)


def test_out_and_strided_inputs_give_the_same_tau(panda):
    t, q, _ = measurements(panda, ticks=3)
    a, b = tvsmc.Controller(panda), tvsmc.Controller(panda)
    out = np.empty(7)
    for k in range(3):
        expected = a.compute(t[k], q[k])
        wide = np.zeros((7, 3))
        wide[:, 1] = q[k]
        strided = wide[:, 1]
        assert not strided.flags["C_CONTIGUOUS"]
        got = b.compute(t[k], strided, out=out)
        assert got is out
        np.testing.assert_array_equal(got, expected)
    # A list works too.
    c = tvsmc.Controller(panda)
    np.testing.assert_array_equal(c.compute(t[0], list(q[0])), tvsmc.Controller(panda).compute(t[0], q[0]))


def test_bad_input_raises_and_changes_nothing(panda):
    ctl = tvsmc.Controller(panda)
    ref = tvsmc.Controller(panda)
    t, q, _ = measurements(panda, ticks=2)
    bad = [
        ((t[0], q[0][:6]), ValueError, r"q: expected a float64 array of shape \(7,\), got a float64 array of shape \(6,\)"),
        ((t[0], q[0].reshape(7, 1)), ValueError, r"shape \(7, 1\)"),
        ((t[0], q[0].astype(np.float32)), ValueError, "float32"),
        ((t[0], q[0].astype(np.int64)), ValueError, "int64"),
        ((t[0], "1 2 3"), TypeError, "q: expected a float64 array"),
        ((t[0], None), TypeError, "q: "),
        ((t[0], [1.0] * 6), ValueError, "q: expected 7 values"),
        ((t[0], ["a"] * 7), TypeError, "q: "),
        (("now", q[0]), TypeError, "t"),
        ((t[0], q[0], q[0][:3]), ValueError, r"qd: .*\(7,\)"),
    ]
    for args, error, match in bad:
        with pytest.raises(error, match=match):
            ctl.compute(*args)
    for out, error, match in [
        (np.empty(6), ValueError, r"out: .*shape \(7,\)"),
        (np.empty(7, dtype=np.float32), ValueError, "out: .*float32"),
        ([0.0] * 7, TypeError, "out: "),
    ]:
        with pytest.raises(error, match=match):
            ctl.compute(t[0], q[0], out=out)
    ro = np.empty(7)
    ro.flags.writeable = False
    with pytest.raises(ValueError, match="read-only"):
        ctl.compute(t[0], q[0], out=ro)
    with pytest.raises(ValueError, match=r"q0: .*\(7,\)"):
        ctl.reset(q0=np.zeros(3))
    # Nothing above ticked: the next answers are a fresh controller's.
    for k in range(2):
        np.testing.assert_array_equal(ctl.compute(t[k], q[k]), ref.compute(t[k], q[k]))


def test_constructor_errors(panda):
    with pytest.raises(ValueError, match="path: `fast`"):
        tvsmc.Controller(panda, path="fast")
    with pytest.raises(TypeError, match="config: expected a tvsmc.Config"):
        tvsmc.Controller("configs/s1-pp-csmc.toml")


def test_gains_of_the_last_tick_equal_tvsmc_gains(panda):
    ctl = tvsmc.Controller(panda)
    assert ctl.gains is None
    t, q, qd = measurements(panda, ticks=3)
    for k in range(3):
        ctl.compute(t[k], q[k], qd[k])
    g = ctl.gains
    want = tvsmc.gains(panda, [t[2]])
    assert g["t"] == t[2]
    for name in ["xs", "us", "A", "B", "T", "D", "Lambda"]:
        assert g[name].shape == want[name].shape[1:] and g[name].dtype == np.float64
        np.testing.assert_array_equal(g[name], want[name][0], err_msg=name)
    g["A"][0, 0] = 99.0  # a copy: the controller's state is not touched
    assert ctl.gains["A"][0, 0] == want["A"][0, 0, 0]
    ctl.reset()
    assert ctl.gains is None


def test_config_pickles():
    import pickle

    cfg = tvsmc.Config.from_file("configs/panda-joint-sine.toml")
    cfg["sliding.law"] = "discrete"
    copy = pickle.loads(pickle.dumps(cfg))
    assert copy.to_toml() == cfg.to_toml() and copy.base_dir == cfg.base_dir
    assert copy["sliding.law"] == "discrete" and copy.n_joints == 7
