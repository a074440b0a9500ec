#!/usr/bin/python3
"""Exploring a simulated world from Python, notebook style (each `# %%` is a cell).

Loads a world, explores it with the paper's harmonic planner (C++) and with a planner written
here in Python, compares what each run measured, and draws both paths to a PNG when
matplotlib is there. Run from a build tree:

    PYTHONPATH=build/python /usr/bin/python3 examples/explore_in_python.py [--world paper_room]
        [--out DIR]
"""

# %% Set-up: the module, and which world.
import argparse
import pathlib

import numpy as np

import harmex

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--world", default="paper_room",
                    help="a world file, or a shipped world's name (default paper_room)")
parser.add_argument("--out", default="runs/python-example",
                    help="folder for the figure (default runs/python-example)")
parser.add_argument("--seed", type=int, default=0)
args = parser.parse_args()

# %% The world: its bounds, start and camera; a first look from the start.
world = harmex.load_world(args.world)
lo, hi = world.bounds
print(f"world {world.name}: {world.file}")
print(f"  bounds {lo} to {hi} m, cells of {world.resolution_m} m, start {world.start_position}")
depth = world.render_depth(world.start_position, world.start_yaw_deg, world.start_pitch_deg)
print(f"  the camera's first view: {depth.shape[1]} x {depth.shape[0]}, "
      f"{np.nanmin(depth):.2f} to {np.nanmax(depth):.2f} m")


# %% A planner in Python: the reachable frontier cell nearest in a straight line, reached by
# A* (returning a target cell; returning an (N, 3) path works too). The request carries the
# planning grid and the frontier cells the sensor's free space reaches.
def nearest_frontier_by_distance(request):
    d = np.linalg.norm(request.frontier_centers - request.sensor_position, axis=1)
    return request.frontier[int(np.argmin(d))]


# %% Explore with both planners from the same start and seed.
runs = {
    "harmonic": harmex.explore(world, planner="harmonic", seed=args.seed),
    "python nearest": harmex.explore(world, planner=nearest_frontier_by_distance,
                                     seed=args.seed),
}

# %% Compare what the runs measured (the keys of metrics.json).
keys = ["termination", "scans", "path_length_m", "explored_surface_fraction",
        "explored_volume_fraction", "planning_ops"]
print(f"\n{'':24}" + "".join(f"{name:>18}" for name in runs))
for key in keys:
    cells = []
    for run in runs.values():
        v = run.metrics[key]
        cells.append(f"{v:>18.3f}" if isinstance(v, float) else f"{v!s:>18}")
    print(f"{key:24}" + "".join(cells))
print(f"{'wall time (s)':24}" + "".join(f"{r.metrics['time_s']['total']:>18.2f}"
                                        for r in runs.values()))
for name, run in runs.items():
    if run.termination != "complete":
        raise SystemExit(f"{name}: the run did not complete: {run.metrics['termination_message']}")

# %% The paths from above, if matplotlib is there.
out = pathlib.Path(args.out)
out.mkdir(parents=True, exist_ok=True)
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("\nmatplotlib not found: no figure")
else:
    fig, ax = plt.subplots(figsize=(6, 6 * (hi[1] - lo[1]) / (hi[0] - lo[0])))
    # The walls: the occupied cells of the harmonic run's map at the start's height.
    walls = runs["harmonic"].map.occupied_centers()
    walls = walls[np.abs(walls[:, 2] - world.start_position[2]) < 0.5 * world.resolution_m]
    ax.scatter(walls[:, 0], walls[:, 1], s=4, marker="s", c="0.6",
               label="occupied at the start's height")
    for (name, run), colour in zip(runs.items(), ["tab:red", "tab:blue"]):
        p = run.path
        ax.plot(p[:, 0], p[:, 1], color=colour, lw=1.2,
                label=f"{name}: {run.metrics['path_length_m']:.1f} m, "
                      f"{run.metrics['scans']} scans")
    ax.plot(*world.start_position[:2], "k*", ms=10, label="start")
    ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), xlabel="x (m)", ylabel="y (m)",
           title=f"{world.name}: two planners", aspect="equal")
    ax.legend(loc="upper right", fontsize=7)
    fig.tight_layout()
    figure = out / f"paths_{world.name}.png"
    fig.savefig(figure, dpi=120)
    print(f"\nwrote {figure}")
