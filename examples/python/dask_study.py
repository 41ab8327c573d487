"""A Dask study: 200 dispersed 3-m drops on a local cluster of two one-thread workers, the same
table as the serial run, and the landing scatter.

Run: python examples/python/dask_study.py [--out DIR]   (writes DIR/dask-footprint.png)
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from dask.distributed import Client, LocalCluster  # noqa: E402

import samara  # noqa: E402
import samara.dask  # noqa: E402

STUDY = """
name = "drops"
preset = "baseline"
set = ["initial.z_m=3", "initial.moving_with_air=true", "run.ground_altitude_m=0",
       "run.duration_s=30", "integrator.rtol=1e-6", "integrator.atol=1e-6",
       "environment.wind=[{kind=\\"steady\\", velocity_m_s=[0.3, 0.0, 0.0]}]"]
samples = 200
seed = 1
sampling = "lhs"
[[disperse]]
key = "initial.theta_deg"
dist = "normal"
mean = 0.0
sd = 5.0
[[disperse]]
key = "environment.wind[0].velocity_m_s"
dist = "normal"
mean = [0.3, 0.0, 0.0]
sd = [0.05, 0.05, 0.0]
"""


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default="out", help="folder for the figure")
    out = Path(parser.parse_args().out)
    out.mkdir(parents=True, exist_ok=True)

    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster, Client(cluster) as client:
        table = samara.dask.run_study(STUDY, client)
    serial = samara.run_batch(STUDY, threads=2)
    same = table.drop_columns(["wall_time_s"]).equals(serial.drop_columns(["wall_time_s"]))
    print(f"{table.num_rows} drops on Dask; identical to the serial run: {same}")
    assert same

    x, y = table.column("impact_x_m").to_numpy(), table.column("impact_y_m").to_numpy()
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.scatter(x, y, s=6)
    ax.set_aspect("equal")
    ax.set_xlabel("impact x (m)")
    ax.set_ylabel("impact y (m)")
    ax.set_title("200 dispersed 3-m drops (Dask)")
    path = out / "dask-footprint.png"
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
