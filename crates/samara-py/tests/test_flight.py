"""One flight: trajectory arrays moved without a copy, the CLI's summary, failures, panics."""

import csv
import json
import subprocess

import numpy as np
import pytest

import samara


def short(name="case2", seconds=2.0):
    return samara.Scenario.preset(name).set("run.duration_s", seconds)


def test_the_trajectory_and_summary_are_the_command_lines(cli, tmp_path):
    s = short().set("run.output_interval_s", 0.01)
    r = samara.run(s)
    (tmp_path / "s.toml").write_text(s.to_toml())
    subprocess.run([str(cli), "run", str(tmp_path / "s.toml"), "--out", str(tmp_path / "o")], check=True, capture_output=True)
    with open(tmp_path / "o" / "trajectory.csv") as f:
        rows = list(csv.reader(f))
    assert list(r.trajectory) == rows[0]
    cli_z = np.array([float(row[rows[0].index("z")]) for row in rows[1:]])
    np.testing.assert_array_equal(r.trajectory["z"], cli_z)
    on_disk = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert list(r.summary) == list(on_disk)
    for k in on_disk:
        if k != "wall_time_s":
            assert r.summary[k] == on_disk[k], k
    assert r.termination == "end-time"


def test_arrays_hold_the_rust_buffers_without_a_copy():
    r = samara.run(short(seconds=1.0))
    for name, a in r.trajectory.items():
        assert a.dtype == np.float64 and a.ndim == 1
        assert not a.flags.owndata, name  # numpy does not own it: the Rust vector is its base
        assert type(a.base).__name__ == "PySliceContainer"
        assert not a.flags.writeable
    # the pandas and Arrow views share the buffer too
    t = r.to_arrow()
    assert t.column("z").chunk(0).buffers()[1].address == r.trajectory["z"].ctypes.data
    assert r.to_pandas()["z"].to_numpy() is not None


def test_to_polars_is_the_trajectory_over_the_same_buffers():
    import polars as pl  # pinned in requirements-test.txt
    r = samara.run(short(seconds=1.0))
    df = r.to_polars()
    assert isinstance(df, pl.DataFrame)
    assert df.columns == list(r.trajectory) and df.height == len(r) > 100
    for name, a in r.trajectory.items():
        assert df.schema[name] == pl.Float64, name
        col = df[name].to_numpy()
        np.testing.assert_array_equal(col, a)
        # numpy -> Arrow -> polars without a copy: the column reads the Rust vector
        assert col.ctypes.data == a.ctypes.data, name


def test_record_false_keeps_no_samples_and_the_same_summary():
    s = short()
    kept, quiet = samara.run(s), samara.run(s, record=False)
    assert len(quiet) == 0 and len(kept) > 1000
    assert quiet.summary["end_state"] == kept.summary["end_state"]


def test_a_failed_flight_returns_its_partial_trajectory():
    r = samara.run(samara.Scenario.preset("baseline").set("integrator.max_steps", 50))
    assert r.termination == "failed"
    assert "integrator.max_steps" in r.error
    t = r.trajectory["t"]
    assert 0.0 < t[-1] < 20.0 and len(t) > 10
    assert t[-1] == pytest.approx(r.summary["t_final_s"])


def test_events_are_located_and_end_the_flight():
    s = short("baseline", 10.0).set("run.ground_altitude_m", -1.0)
    r = samara.run(s)
    assert r.termination == "event" and r.summary["event"] == "ground"
    assert r.trajectory["z"][-1] == pytest.approx(-1.0, abs=1e-9)


def test_a_rust_panic_is_a_python_exception():
    with pytest.raises(samara.SimulationPanic, match="boom"):
        samara._samara._panic_for_test("boom")
    assert isinstance(samara.SimulationPanic("x"), RuntimeError)
    assert samara.run(short(seconds=0.2)).termination == "end-time"  # the interpreter lives on


def test_repr_and_version():
    r = samara.run(short(seconds=0.2))
    assert "end-time" in repr(r)
    assert samara.__version__.count(".") == 2
