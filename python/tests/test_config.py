import pytest

import tvsmc

PANDA = ("robots/panda.urdf", "panda_link8")


def test_for_robot_is_the_cli_default_config(cli):
    cfg = tvsmc.Config.for_robot(*PANDA)
    expected = cli("config", "--robot", PANDA[0], "--tip", PANDA[1]).stdout
    assert cfg.to_toml() == expected
    assert cfg.kind == "robot" and cfg.n_joints == 7
    assert cfg["robot.tip"] == "panda_link8"
    assert cfg["sliding.law"] == "super_twisting"
    assert cfg["estimator.kind"] == "eso"


def test_for_robot_errors_are_the_cli_messages(cli):
    for urdf, tip in [(PANDA[0], "no_such_link"), ("robots/missing.urdf", "x")]:
        with pytest.raises(ValueError) as e:
            tvsmc.Config.for_robot(urdf, tip)
        p = cli("config", "--robot", urdf, "--tip", tip, ok=False)
        assert p.returncode == 2
        assert p.stderr.strip() == f"error: {e.value}"
    with pytest.raises(ValueError, match="inertia"):
        tvsmc.Config.for_robot(*PANDA, inertia="loose")


def test_from_file_reads_shipped_configs(repo):
    ur5 = tvsmc.Config.from_file(repo / "configs" / "ur5-joint-sine.toml")
    assert (ur5.kind, ur5.n_joints) == ("robot", 6)
    arm = tvsmc.Config.from_file("configs/s2-pp-dsmc.toml")
    assert (arm.kind, arm.n_joints) == ("arm", 2)
    assert arm["sliding.law"] == "discrete"
    assert isinstance(arm.to_toml(), str) and "[sliding]" in arm.to_toml()
    assert tvsmc.Config.default()["sliding.law"] == "discrete"


def test_from_file_errors(tmp_path, cli):
    with pytest.raises(OSError, match="cannot read the file"):
        tvsmc.Config.from_file(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text('[sliding]\netta = 1\n')
    with pytest.raises(ValueError) as e:
        tvsmc.Config.from_file(bad)
    p = cli("check", "--config", bad, ok=False)
    assert p.returncode == 2 and p.stderr.strip() == f"error: {e.value}"
    assert "did you mean `eta`" in str(e.value)


def test_reading_keys():
    cfg = tvsmc.Config.from_file("configs/panda-joint-sine.toml")
    assert len(cfg["sliding.eta"]) == 7 and all(isinstance(x, float) for x in cfg["sliding.eta"])
    assert isinstance(cfg["sliding"], dict) and cfg["sliding"]["law"] == "discrete"
    assert "sliding.law" in cfg and "sliding.nope" not in cfg and "a..b" not in cfg
    assert "robot.urdf" in cfg.keys()
    assert cfg.get("sliding.nope") is None and cfg.get("sliding.nope", 3) == 3
    with pytest.raises(KeyError):
        cfg["sliding.nope"]
    with pytest.raises(ValueError, match="not a key path"):
        cfg["sliding..law"]


def test_edits_are_validated_and_keep_comments():
    cfg = tvsmc.Config.for_robot(*PANDA)
    before = cfg.to_toml()
    cfg["sliding.law"] = "discrete"
    assert cfg["sliding.law"] == "discrete"
    text = cfg.to_toml()
    assert text != before and 'law = "discrete"' in text
    # The comment after the value is kept (the rule behind the default).
    line = next(l for l in text.splitlines() if l.startswith("law ="))
    assert "#" in line
    assert text.count("\n#") >= before.count("\n#") - 1

    cfg["sliding.sample_period"] = 0.005
    assert cfg["sliding.sample_period"] == 0.005
    del cfg["sliding.sample_period"]
    assert "sliding.sample_period" not in cfg
    cfg["feedforward.friction"] = True
    assert cfg["feedforward.friction"] is True

    # Refused edits: ValueError naming the key with the CLI's message; nothing changed.
    good = cfg.to_toml()
    cases = [
        ("sliding.eta", [1.0, 1.0]),  # 2 values, 7 joints
        ("sliding.eta", [3.0] * 7),  # out of range
        ("sliding.law", "sliding_mode"),  # unknown value
        ("sliding.etta", 1.0),  # unknown key
        ("simulation.control_period", -1.0),
    ]
    for key, value in cases:
        with pytest.raises(ValueError) as e:
            cfg[key] = value
        assert key in str(e.value), (key, str(e.value))
        assert cfg.to_toml() == good
    with pytest.raises(TypeError, match="sliding.eta"):
        cfg["sliding.eta"] = object()
    with pytest.raises(KeyError):
        del cfg["sliding.nope"]


def test_edit_messages_equal_the_cli(tmp_path, cli, repo):
    cfg = tvsmc.Config.from_file("configs/s2-pp-dsmc.toml")
    with pytest.raises(ValueError) as e:
        cfg["sliding.eta"] = [2.5, 1.0]
    text = (repo / "configs" / "s2-pp-dsmc.toml").read_text()
    path = tmp_path / "edited.toml"
    path.write_text(text.replace("eta = [", "eta = [2.5, 1.0] # was [", 1))
    p = cli("check", "--config", path, ok=False)
    assert p.returncode == 2
    assert p.stderr.strip() == f"error: {path}: {e.value}"


def test_copy_is_independent():
    a = tvsmc.Config.default()
    b = a.copy()
    b["sliding.law"] = "continuous"
    assert a["sliding.law"] == "discrete" and b["sliding.law"] == "continuous"
