"""Batches and studies: one table, in order, bit-identical to `samara sweep --summaries-only`."""

import subprocess

import numpy as np
import pyarrow as pa
import pytest

import samara
from conftest import cli_sweep, without_wall_time


def test_a_list_of_scenarios_gives_one_row_each_in_order():
    scenarios = [samara.Scenario.preset("case2").set("run.duration_s", d) for d in (0.6, 0.2, 0.4)]
    table = samara.run_batch(scenarios, threads=2)
    assert isinstance(table, pa.Table) and table.num_rows == 3
    assert table.column("t_final_s").to_pylist() == [0.6, 0.2, 0.4]
    assert table.column("case").to_pylist() == [0, 1, 2]
    solo = [samara.run(s, record=False) for s in scenarios]
    # the same flight: batches fly these in SIMD lanes (samara::lanes), whose summaries agree
    # with the scalar path to 1e-7 relative (docs/lanes.md), not bit for bit
    expected = [r.summary["end_state"]["z"] for r in solo]
    assert table.column("final_z_m").to_pylist() == pytest.approx(expected, rel=1e-7, abs=1e-10)


def test_threads_do_not_change_a_bit(study_file):
    one = samara.run_batch(study_file, threads=1)
    two = samara.run_batch(str(study_file), threads=2)
    assert without_wall_time(one).equals(without_wall_time(two))


def test_a_study_equals_the_command_lines_table(cli, study_file, tmp_path):
    import pyarrow.parquet as pq

    table = samara.run_batch(study_file, threads=2)
    out = cli_sweep(cli, study_file, tmp_path / "out")
    theirs = pq.read_table(out / "summaries.parquet")
    assert table.schema.names == theirs.schema.names
    assert without_wall_time(table).equals(without_wall_time(theirs), check_metadata=True)
    # the invalid case is a row with its error, not an exception
    bad = table.filter(pa.compute.equal(table.column("termination"), "invalid"))
    assert bad.num_rows == 3 and "actuator.t1_s" in bad.column("error")[0].as_py()
    assert without_wall_time(samara.load_study(out)).equals(without_wall_time(table))


def test_a_study_with_run_folders_loads_as_the_same_table(cli, study_file, tmp_path):
    # the same study with per-run folders (1-ms samples written) and summaries-only
    full = tmp_path / "full"
    p = subprocess.run(
        [str(cli), "sweep", str(study_file), "--out", str(full), "--quiet"],
        capture_output=True,
    )
    assert p.returncode in (0, 1), p.stderr.decode()
    assert (full / "runs" / "run-0001" / "trajectory.parquet").is_file()
    folders = samara.load_study(full)
    lean = samara.load_study(cli_sweep(cli, study_file, tmp_path / "lean"))
    batch = samara.run_batch(study_file, threads=2)
    assert folders.schema.equals(batch.schema, check_metadata=True)
    assert folders.column_names == lean.column_names
    # run_batch and the summaries-only study fly the same SIMD lanes: bit-identical; the run
    # folders fly the scalar path, so their metrics agree to the lanes' stated 1e-7 of
    # max(|value|, 1e-3) and their text columns exactly. The wall time is measured, and the
    # step and evaluation counts belong to each path.
    measured = ["wall_time_s", "rhs_evaluations", "steps"]
    assert lean.drop_columns(measured).equals(batch.drop_columns(measured))
    for name in folders.drop_columns(measured).column_names:
        a, b = folders.column(name), batch.column(name)
        if pa.types.is_floating(a.type):
            x = np.array(a.to_pylist(), dtype=float)
            y = np.array(b.to_pylist(), dtype=float)
            assert np.array_equal(np.isnan(x), np.isnan(y)), name
            ok = ~np.isnan(x)
            assert np.all(np.abs(x[ok] - y[ok]) <= 1e-7 * np.maximum(np.abs(x[ok]), 1e-3)), name
        else:
            assert a.equals(b), name
    assert folders.column("glide_ratio").null_count < folders.num_rows


def test_a_dispersed_study_carries_seeds_and_drawn_values(cli, monte_carlo_file, tmp_path):
    import pyarrow.parquet as pq

    table = samara.run_batch(monte_carlo_file.read_text(), threads=2)
    assert table.num_rows == 24
    assert table.column("seed").null_count == 0
    theta = table.column("initial.theta_deg").to_numpy()
    assert 2.0 < np.std(theta) < 8.0
    assert table.column("impact_t_s").null_count == 0
    out = cli_sweep(cli, monte_carlo_file, tmp_path / "mc")
    assert without_wall_time(table).equals(without_wall_time(pq.read_table(out / "summaries.parquet")))


def test_load_study_gathers_shards_without_rerunning(cli, monte_carlo_file, tmp_path):
    out = tmp_path / "sharded"
    for i in range(3):
        cli_sweep(cli, monte_carlo_file, out, "--shard", f"{i}/3")
    table = samara.load_study(out)
    assert table.column("case").to_pylist() == list(range(24))
    serial = samara.run_batch(monte_carlo_file, threads=2)
    assert without_wall_time(table).equals(without_wall_time(serial))


def test_a_bad_study_is_a_validation_error(tmp_path):
    with pytest.raises(samara.ValidationError, match="swep"):
        samara.run_batch('name = "x"\npreset = "case2"\nswep = []\n')
    with pytest.raises(TypeError):
        samara.run_batch([1, 2])


def test_trajectories_come_back_on_request():
    scenarios = [samara.Scenario.preset("baseline").set("run.duration_s", d) for d in (0.3, 0.5)]
    table, results = samara.run_batch(scenarios, threads=2, trajectories=True)
    assert [r.trajectory["t"][-1] for r in results] == [0.3, 0.5]
    assert table.num_rows == 2


def test_the_interpreter_is_released_while_a_batch_flies():
    import threading
    import time

    scenarios = [samara.Scenario.preset("baseline").set("run.output_interval_s", 0.0) for _ in range(16)]
    worker = threading.Thread(target=samara.run_batch, args=(scenarios,), kwargs={"threads": 1})
    start = last = time.perf_counter()
    longest = 0.0
    worker.start()
    while worker.is_alive():  # this loop stalls for the whole batch if the batch holds the GIL
        now = time.perf_counter()
        longest, last = max(longest, now - last), now
    elapsed = time.perf_counter() - start
    worker.join()
    assert longest < 0.25 * elapsed, (longest, elapsed)


def test_tasks_cover_every_case_once(study_file):
    import samara.dask

    study = samara.Study.from_toml(study_file.read_text(), str(study_file.parent))
    for chunk in (1, 2, 4, 100, None):
        ranges = samara.dask.plan_chunks(study, workers=2, chunk=chunk)
        covered = [i for a, b in ranges for i in range(a, b)]
        assert covered == list(range(len(study)))
    with pytest.raises(ValueError):
        samara.dask.plan_chunks(study, workers=2, chunk=0)
