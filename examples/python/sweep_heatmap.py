"""A sweep with a heat map: Case 2's lateral displacement over trigger time and mass fraction.

Run: python examples/python/sweep_heatmap.py [--out DIR]   (writes DIR/sweep-heatmap.png)
"""

import argparse
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import samara  # noqa: E402

T1 = [3.4263, 3.9, 4.4, 4.9, 5.4]
FRACTIONS = [0.2, 0.3, 0.4, 0.5, 0.6]

STUDY = f"""
name = "case2-heat"
preset = "case2"
set = ["run.duration_s=10", "integrator.rtol=1e-8", "integrator.atol=1e-8"]
[[sweep]]
key = "actuator.t1_s"
values = {T1}
[[sweep]]
key = "vehicle.moving_mass_fraction"
values = {FRACTIONS}
"""


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default="out", help="folder for the figure")
    out = Path(parser.parse_args().out)
    out.mkdir(parents=True, exist_ok=True)

    table = samara.run_batch(STUDY, threads=2)  # one row per case, grid order
    df = table.to_pandas()
    grid = df.pivot(index="actuator.t1_s", columns="vehicle.moving_mass_fraction",
                    values="horizontal_displacement_m")
    print(grid.round(3))

    fig, ax = plt.subplots(figsize=(6, 4.5))
    im = ax.imshow(grid.to_numpy(), origin="lower", aspect="auto", cmap="viridis",
                   extent=(min(FRACTIONS) - 0.05, max(FRACTIONS) + 0.05, 0, len(T1)))
    ax.set_yticks(np.arange(len(T1)) + 0.5, [f"{t:.2f}" for t in grid.index])
    ax.set_xlabel("moving-mass fraction m_m / m")
    ax.set_ylabel("trigger time t1 (s)")
    ax.set_title("Case 2: horizontal displacement after 10 s")
    fig.colorbar(im, ax=ax, label="displacement (m)")
    path = out / "sweep-heatmap.png"
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
