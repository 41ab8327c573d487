"""Quick start: one flight of Case 2, its summary, and a 3-D plot of the path.

Run: python examples/python/quickstart.py [--out DIR]   (writes DIR/quickstart-3d.png)
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import samara  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default="out", help="folder for the figure")
    out = Path(parser.parse_args().out)
    out.mkdir(parents=True, exist_ok=True)

    scenario = samara.Scenario.preset("case2").set("run.output_interval_s", 0.005)
    result = samara.run(scenario)
    tr = result.trajectory  # numpy arrays, moved from Rust without a copy
    s = result.summary
    print(f"{scenario}: {result.termination} at t = {s['t_final_s']} s")
    print(f"  rotation {s['mean_rotation_rate_rev_s']:.2f} rev/s, coning {s['mean_coning_angle_deg']:.1f} deg,"
          f" descent {s['descent_rate_m_s']:.3f} m/s, lateral {s['horizontal_displacement_m']:.3f} m")

    fig = plt.figure(figsize=(6, 6))
    ax = fig.add_subplot(projection="3d")
    ax.plot(tr["x"], tr["y"], tr["z"], lw=0.8)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title("Case 2: path of Q over 20 s")
    path = out / "quickstart-3d.png"
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
