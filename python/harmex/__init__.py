"""harmex: autonomous 3D exploration with harmonic functions (Shade & Newman, ICRA 2011).

The C++ library's parts as Python objects (the extension ``harmex._harmex``):

* ``OccupancyMap``: load a .bt/.ot file, integrate a depth image (a numpy array) taken at a
  pose, query voxels (``UNKNOWN``, ``FREE``, ``OCCUPIED``), resample as a ``DenseGrid``, save.
* ``DenseGrid``: cell states as an (nx, ny, nz) uint8 array, indexed [x, y, z], and its
  frontier cells as (N, 3) arrays.
* ``harmonic_plan(grid, sensor)``: phi over the grid and the streamline from the sensor.
* ``World``: a world file; ``render_depth`` gives the camera's (H, W) float32 depth image.
* ``explore(world, planner=..., seed=...)``: the exploration loop, with a C++ planner by
  name or a Python callable; the result's ``metrics`` (metrics.json's keys) and ``path``.

Errors are ``harmex.Error`` (``InvalidArgument`` and ``ParseError`` are ValueErrors too,
``IoError`` an OSError), with the library's one-line messages.
"""

import os

from ._harmex import *  # noqa: F401,F403
from ._harmex import _explore

__all__ = [
    "Error", "InvalidArgument", "IoError", "ParseError",
    "UNKNOWN", "FREE", "OCCUPIED",
    "ROLE_WALL", "ROLE_UNKNOWN", "ROLE_INTERIOR", "ROLE_FRONTIER", "ROLE_SOURCE",
    "Intrinsics", "camera_pose", "OccupancyMap", "DenseGrid",
    "HarmonicPlan", "harmonic_plan",
    "World", "load_world", "worlds_dir", "planner_names",
    "PlanRequest", "Exploration", "explore",
]


def _setting_text(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def explore(world, planner="frontier-tour", seed=0, *, settings=None, preset=None, config=None,
            sensor="depth", pose="true", start=None, yaw_deg=None, pitch_deg=None,
            out=None, progress=None, planner_name=None, **keys):
    """Explores a simulated world until no reachable frontier is left, as ``harmex explore``.

    world: a ``World``, a world file or a shipped world's name.
    planner: a C++ planner's name (``planner_names()``: harmonic, frontier,
        nearest-frontier, gain-field, frontier-tour; the default is ``harmex explore``'s),
        or a Python planner: a callable (or an object with a ``plan``
        method) taking a ``PlanRequest`` and returning a target cell (3 integers; the loop
        goes there by A* and looks into its unknown side), a path ((N, 3) floats from the
        sensor, in free cells) or None (no target: the run ends ``unreachable_frontiers``).
    seed: every random choice.
    settings: run settings by key, ``{"explorer.max_scans": 50}`` (``harmex config dump``
        lists them); keyword arguments are keys too, with ``__`` for the dots
        (``explorer__max_scans=50``). Applied after the world's, ``preset`` (a name in
        configs/ or a file) and ``config`` (a settings file), as the CLI layers them.
    sensor, pose: "depth" or "stereo"; "true" or "vo" (visual odometry, with stereo).
    start, yaw_deg, pitch_deg: another start pose than the world's.
    out: also write the run folder there (metrics.json, path.csv, ...).
    progress: called after every scan with a dict (scans, path_length_m, ...).

    Returns an ``Exploration``: ``metrics`` (a dict, metrics.json's keys), ``path`` ((N, 3)),
    ``scan_positions``, ``termination``, ``map``, ``write(dir)``.
    """
    pairs = []
    for key, value in dict(settings or {}).items():
        pairs.append(f"{key}={_setting_text(value)}")
    for key, value in keys.items():
        pairs.append(f"{key.replace('__', '.')}={_setting_text(value)}")
    if isinstance(planner, str):
        name = planner
    else:
        fn = planner if callable(planner) else getattr(planner, "plan", None)
        if not callable(fn):
            raise InvalidArgument(  # noqa: F405
                "planner: expected a planner's name, a callable or an object with a plan method")
        name = planner_name or getattr(planner, "name", None) or getattr(
            planner, "__name__", None) or type(planner).__name__
        if callable(name):
            name = name()
        name = f"python:{name}"
        planner = fn
    preset = os.fspath(preset) if preset is not None else ""
    config = os.fspath(config) if config is not None else ""
    result = _explore(world, planner, name, seed, pairs, preset, config, sensor, pose, start,
                      yaw_deg, pitch_deg, progress)
    if out is not None:
        result.write(out)
    return result
