"""tvsmc.study against `tvsmc study` (runs.csv, summary.csv, winners.csv byte for byte), on
this machine's threads and through a ProcessPoolExecutor of 2 processes. The study is tiny
(the arm's disturbance scenario cut to 2.2 s, 3 runs of its 7 laws) as the package's tests run
on its dev build."""

from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import tvsmc

RUNS, SEED = 3, 7


@pytest.fixture(scope="module")
def study_config():
    cfg = tvsmc.Config.from_file("configs/s3-pp-dsmc-dist.toml")
    cfg["scenario.path"] = "numeric"  # read by the CLI and, without `path=`, by tvsmc.study
    cfg["simulation.duration"] = 2.2
    return cfg


@pytest.fixture(scope="module")
def cli_files(cli, study_config, tmp_path_factory):
    d = tmp_path_factory.mktemp("study")
    path = d / "config.toml"
    path.write_text(study_config.to_toml())
    cli("study", "--config", path, "--runs", RUNS, "--seed", SEED, "--out", d / "out")
    return {k: (d / "out" / f"{k}.csv").read_text() for k in ["runs", "summary", "winners"]}


def check_equal(r, files):
    for k, text in files.items():
        assert r[k + "_csv"] == text, k


def test_study_on_threads_equals_the_cli(study_config, cli_files):
    r = tvsmc.study(study_config, RUNS, SEED)
    check_equal(r, cli_files)
    runs, summary = r["runs"], r["summary"]
    assert len(runs["law"]) == RUNS * 7 and runs["law"][:2] == ["pole_placement", "pp_continuous_smc"]
    assert runs["run"].dtype == np.int64 and list(runs["run"][::7]) == [0, 1, 2]
    assert runs["rms_error"].dtype == np.float64 and summary["metric"][0] == "rms_error"
    assert set(r["winners"]["metric"]) >= {"rms_error", "chattering"}


def test_study_through_a_process_pool_equals_the_cli(study_config, cli_files):
    with ProcessPoolExecutor(2) as pool:
        r = tvsmc.study(study_config, RUNS, SEED, executor=pool)
    check_equal(r, cli_files)


def test_study_errors(study_config):
    with pytest.raises(ValueError, match="runs: must be at least 1"):
        tvsmc.study(study_config, 0, SEED)
    with pytest.raises(TypeError, match="runs: expected an int, got float"):
        tvsmc.study(study_config, 2.0, SEED)
    with pytest.raises(ValueError, match=r"seed: -1 is not an integer in \[0, 2\*\*64\)"):
        tvsmc.study(study_config, 1, -1)
    with pytest.raises(TypeError, match="config: expected a tvsmc.Config, got dict"):
        tvsmc.study({}, 1, 1)
    with pytest.raises(TypeError, match="executor: expected a concurrent.futures.Executor"):
        tvsmc.study(study_config, 1, 1, executor=object())
    with pytest.raises(ValueError, match='path: `fast` is not "numeric" or "generated"'):
        tvsmc.study(study_config, 1, 1, path="fast")
    with pytest.raises(TypeError, match="path: expected a str or None, got int"):
        tvsmc.study(study_config, 1, 1, path=3)
    # The worker's function refuses what it is sent with the CLI's messages.
    with pytest.raises(ValueError, match="`sliding.etta`: unknown key `etta`; did you mean `eta`"):
        tvsmc._runs._study_run(("[sliding]\netta = 1\n", ".", SEED, 0))
    with pytest.raises(ValueError, match="run: -1 is not a run index"):
        tvsmc._runs._study_run((study_config.to_toml(), ".", SEED, -1))
    # Results of the wrong shape (not from `_study_run`) are refused by the report.
    with pytest.raises(ValueError, match="results"):
        tvsmc._tvsmc._study_report(study_config.to_toml(), ".", 1, [[(0.0,) * 5 + (0, False)]])


def test_study_on_a_dask_cluster_equals_the_cli(study_config, cli_files):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        r = tvsmc.study(study_config, RUNS, SEED, executor=client.get_executor())
    check_equal(r, cli_files)


def test_study_through_ray_equals_the_cli(study_config, cli_files):
    """Ray (not installed by CI: `pip install ray`) has no `concurrent.futures` executor as of
    2.61; its `multiprocessing.Pool` has the `map` tvsmc.study uses."""
    pytest.importorskip("ray")
    from ray.util.multiprocessing import Pool

    with Pool(2) as pool:
        r = tvsmc.study(study_config, RUNS, SEED, executor=pool)
    check_equal(r, cli_files)


def test_study_on_the_generated_path_equals_the_cli(cli, study_config, tmp_path):
    """The arm's generated code (always compiled in) in every run: equal to `tvsmc study` with
    `[scenario] path = "generated"`, on threads and through a process pool."""
    cfg = study_config.copy()
    cfg["scenario.path"] = "generated"
    path = tmp_path / "config.toml"
    path.write_text(cfg.to_toml())
    cli("study", "--config", path, "--runs", RUNS, "--seed", SEED, "--out", tmp_path / "out")
    files = {k: (tmp_path / "out" / f"{k}.csv").read_text() for k in ["runs", "summary", "winners"]}
    check_equal(tvsmc.study(study_config, RUNS, SEED, path="generated"), files)
    with ProcessPoolExecutor(2) as pool:
        check_equal(tvsmc.study(study_config, RUNS, SEED, executor=pool, path="generated"), files)
        # Without `path`, each worker reads the config's `[scenario] path`, as the CLI does.
        check_equal(tvsmc.study(cfg, RUNS, SEED, executor=pool), files)
    # The tables print 7 digits, the same on either path here; that the worker takes the path
    # shows on a robot without compiled code, refused by name.
    robot = tvsmc.Config.for_robot("robots/paper-arm.urdf", "end")
    robot["simulation.duration"] = 0.05
    work = (robot.to_toml(), robot.base_dir, SEED, 0, "generated")
    with pytest.raises(ValueError, match='path="generated": no generated controller'):
        tvsmc._runs._study_run(work)
    assert len(tvsmc._runs._study_run(work[:4] + ("numeric",))) == 14  # 7 laws, 2 sensings
    assert len(tvsmc._runs._study_run(work[:4] + (None,))) == 14  # a robot's default: numeric
    robot["scenario.path"] = "generated"
    with pytest.raises(ValueError, match='path="generated": no generated controller'):
        tvsmc._runs._study_run((robot.to_toml(),) + work[1:4] + (None,))
