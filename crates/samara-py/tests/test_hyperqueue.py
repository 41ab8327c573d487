"""The HyperQueue job script on a real local HyperQueue (the `hyperqueue` wheel's server and
worker), sharding a study by HQ_TASK_ID; skipped where the wheel is not installed."""

import os
import subprocess

import pytest

import samara
from conftest import ROOT, without_wall_time


def test_hyperqueue_tasks_shard_a_study(cli, monte_carlo_file, tmp_path):
    hq = pytest.importorskip("hyperqueue")
    from hyperqueue.cluster import LocalCluster, WorkerConfig

    out = tmp_path / "out"
    script = ROOT / "examples" / "slurm" / "study-hyperqueue.sh"
    env = {"STUDY": str(monte_carlo_file), "OUT": str(out), "SHARDS": "3", "SAMARA": str(cli)}
    with LocalCluster(server_dir=str(tmp_path / "hq"), worker_config=WorkerConfig(cores=2)) as cluster:
        client = cluster.client()
        job = hq.Job()
        for _ in range(3):  # tasks 0, 1, 2: HQ_TASK_ID is each one's shard
            job.program(["bash", str(script)], env=env, cwd=str(tmp_path))
        submitted = client.submit(job)
        client.wait_for_jobs([submitted])
    parts = sorted((out / "parts").glob("*.parquet"))
    assert len(parts) >= 3  # every shard wrote its cases
    subprocess.run(
        [str(cli), "sweep", str(monte_carlo_file), "--out", str(out), "--summaries-only", "--resume"],
        check=True, capture_output=True,
    )
    assert sorted((out / "parts").glob("*.parquet")) == parts  # the gather reran nothing
    table = samara.load_study(out)
    assert table.column("case").to_pylist() == list(range(24))
    assert without_wall_time(table).equals(without_wall_time(samara.run_batch(monte_carlo_file, threads=2)))
