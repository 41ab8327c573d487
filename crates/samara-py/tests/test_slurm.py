"""The Slurm array job script on a real one-node Slurm (scripts/slurm-local.sh start).

Skipped where no Slurm answers, unless SAMARA_REQUIRE_SLURM=1 (CI starts one and sets it).
"""

import os
import shutil
import subprocess

import pytest

import samara
from conftest import ROOT, without_wall_time


def slurm_up() -> bool:
    if not shutil.which("sinfo"):
        return False
    p = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True)
    return p.returncode == 0 and any(s in p.stdout for s in ("idle", "mix", "alloc"))


def test_a_slurm_array_shards_a_study_and_the_gather_reruns_nothing(cli, monte_carlo_file, tmp_path):
    if not slurm_up():
        if os.environ.get("SAMARA_REQUIRE_SLURM") == "1":
            pytest.fail("SAMARA_REQUIRE_SLURM=1 but no Slurm answers (scripts/slurm-local.sh start)")
        pytest.skip("no Slurm here (scripts/slurm-local.sh start brings one up)")
    out = tmp_path / "out"
    env = {**os.environ, "STUDY": str(monte_carlo_file), "OUT": str(out), "SAMARA": str(cli)}
    job = ROOT / "examples" / "slurm" / "study-array.sbatch"
    subprocess.run(
        ["sbatch", "--wait", "--array=0-2", f"--output={tmp_path}/slurm-%A_%a.out", str(job)],
        check=True, env=env, capture_output=True, timeout=300,
    )
    logs = sorted(tmp_path.glob("slurm-*.out"))
    assert len(logs) == 3
    parts = sorted((out / "parts").glob("*.parquet"))
    assert len(parts) >= 3
    # the gather: every case is in, so --resume only merges
    p = subprocess.run(
        [str(cli), "sweep", str(monte_carlo_file), "--out", str(out), "--summaries-only", "--resume"],
        check=True, capture_output=True, text=True,
    )
    assert sorted((out / "parts").glob("*.parquet")) == parts  # no new part: nothing reran
    table = samara.load_study(out)
    assert table.column("case").to_pylist() == list(range(24))
    serial = samara.run_batch(monte_carlo_file, threads=2)
    assert without_wall_time(table).equals(without_wall_time(serial))
