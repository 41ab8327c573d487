"""Studies on real local Dask and Ray clusters: the same table, bit for bit."""

import os
import signal
import time

import pytest

import samara
from conftest import cli_sweep, without_wall_time


@pytest.fixture(scope="module")
def dask_client():
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = distributed.Client(cluster)
    yield client
    client.close()
    cluster.close()


def test_dask_matches_run_batch_and_the_cli(dask_client, study_file, cli, tmp_path):
    import samara.dask
    import pyarrow.parquet as pq

    table = samara.dask.run_study(study_file, dask_client, chunk=2)
    serial = samara.run_batch(study_file, threads=1)
    assert without_wall_time(table).equals(without_wall_time(serial))
    theirs = pq.read_table(cli_sweep(cli, study_file, tmp_path / "o") / "summaries.parquet")
    assert without_wall_time(table).equals(without_wall_time(theirs))


SLOWER = """
name = "py-kill"
preset = "baseline"
set = ["run.duration_s=20", "integrator.rtol=1e-10", "integrator.atol=1e-10"]
samples = 60
seed = 3
[[disperse]]
key = "initial.theta_deg"
dist = "uniform"
low = -5.0
high = 5.0
"""


def test_a_killed_dask_worker_loses_and_repeats_no_run(dask_client, tmp_path):
    import samara.dask

    study = tmp_path / "kill.toml"
    study.write_text(SLOWER)
    before = dask_client.run(os.getpid)
    futures = samara.dask.submit_study(study, dask_client, chunk=2)
    # kill one worker as soon as the study is under way
    deadline = time.time() + 60
    while not any(f.done() for f in futures) and time.time() < deadline:
        time.sleep(0.01)
    victim = sorted(before.values())[0]
    os.kill(victim, signal.SIGKILL)
    assert sum(not f.done() for f in futures) > 0  # killed mid-study
    table = samara.dask.gather_study(dask_client, futures)
    assert table.column("case").to_pylist() == list(range(60))
    serial = samara.run_batch(study, threads=2)
    assert without_wall_time(table).equals(without_wall_time(serial))
    dask_client.wait_for_workers(2, timeout=60)
    assert victim not in dask_client.run(os.getpid).values()


def test_ray_matches_run_batch(study_file):
    ray = pytest.importorskip("ray")
    import samara.ray

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        table = samara.ray.run_study(study_file, chunk=2)
    finally:
        ray.shutdown()
    serial = samara.run_batch(study_file, threads=1)
    assert without_wall_time(table).equals(without_wall_time(serial))
