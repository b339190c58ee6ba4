"""tvsmc.check against the values `tvsmc check` prints (4 significant digits for the measures,
Rust's shortest round-trip for the times: the times equal to the last bit)."""

import re

import pytest

import tvsmc

ROWS = {"STEP 1 margin": "margin", "identity (26)": "residual", "cond(M)": "cond_M",
        "cond(R)": "cond_R", "cond(T)": "cond_T"}


def rust_exp(x):
    """Rust's `{:.3e}`: 1.234e-5, 1.234e2."""
    m, e = f"{x:.3e}".split("e")
    return f"{m}e{int(e)}"


def printed(cli, *args):
    p = cli("check", *args)
    lines = p.stdout.splitlines()
    out = {"samples": int(lines[0].split()[1]), "over": lines[0].split(None, 2)[2]}
    out["mu"] = [int(v) for v in re.findall(r"\d+", lines[1])]
    for line in lines[2:7]:
        for label, key in ROWS.items():
            if line.startswith(label):
                rest = line[len(label):].split()
                out[key] = rest[0]
                out[key + "_t"] = float(re.search(r"at t = (\S+) s", line).group(1))
    out["ok"] = lines[-1] == "ok"
    return out


@pytest.mark.parametrize(
    "config, samples",
    [(None, None), ("configs/s5-pp-dsmc-eta1.5.toml", 250), ("configs/ur5-joint-sine.toml", 5)],
)
def test_check_equals_the_cli(cli, config, samples):
    args = (["--config", config] if config else []) + (["--samples", samples] if samples else [])
    want = printed(cli, *args)
    cfg = tvsmc.Config.from_file(config) if config else tvsmc.Config.default()
    got = tvsmc.check(cfg, samples=samples)
    assert got["samples"] == want["samples"] and got["over"] == want["over"]
    assert got["mu"] == want["mu"] and got["ok"] == want["ok"] and got["failure"] is None
    for key in ROWS.values():
        assert rust_exp(got[key]) == want[key], key
        assert got[key + "_t"] == want[key + "_t"], key


def test_check_errors():
    cfg = tvsmc.Config.default()
    with pytest.raises(ValueError, match=r"^samples: 0 is too few, at least 1"):
        tvsmc.check(cfg, samples=0)
    with pytest.raises(ValueError, match=r"^samples: 1 is too few, at least 2 \(a robot's horizon"):
        tvsmc.check(tvsmc.Config.from_file("configs/ur5-joint-sine.toml"), samples=1)
    with pytest.raises(ValueError, match="samples: -3 is not a number of samples"):
        tvsmc.check(cfg, samples=-3)
    with pytest.raises(TypeError, match="samples: expected an int, got float"):
        tvsmc.check(cfg, samples=10.0)
    with pytest.raises(TypeError, match="samples: expected an int, got bool"):
        tvsmc.check(cfg, samples=True)
    with pytest.raises(TypeError, match="config: expected a tvsmc.Config"):
        tvsmc.check(None)
