#!/usr/bin/python3
"""Self-test of plot_run.py and plot_bench.py on synthetic run and bench folders.

usage: selftest_plots.py [--keep DIR]

Builds, in a temporary folder (or DIR, kept), run folders in the format `harmex explore`
writes: a 3D run in a two-room world with walls, a door, a pillar and a table, a wiggly
path and two field snapshots whose phi is a real harmonic solution on the slice (frontier
0, sensor 1, mirrored walls); a 2D run; a run with a single scan and no snapshots; and a
bench folder (two worlds x three planners x three seeds). Runs both plot scripts and
checks each PNG: PNG signature, IHDR width and height >= 400 px, read back by matplotlib
and not one flat colour, plus the colours each figure must contain (the frontier red of
Fig. 2(c), the start and end markers). Usage errors must exit 2 with one stderr line.
Exit status 0 when every check passes, 1 otherwise.
"""

import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
PLOT_RUN = os.path.join(HERE, "plot_run.py")
PLOT_BENCH = os.path.join(HERE, "plot_bench.py")

RES = 0.2  # metres per cell, as the paper's 20 cm voxels


# ============================================================================ synthetic worlds


class World:
    """A box world on a RES lattice: solid[i, j, k] (x, y, z cells), waypoints for paths."""

    def __init__(self, name, size_m, boxes, waypoints, start_yaw_deg=0.0):
        self.name = name
        self.size = np.asarray(size_m, dtype=float)
        self.dims = np.round(self.size / RES).astype(int)
        nx, ny, nz = self.dims
        s = np.zeros((nx, ny, nz), dtype=bool)
        s[0, :, :] = s[-1, :, :] = True
        s[:, 0, :] = s[:, -1, :] = True
        s[:, :, 0] = s[:, :, -1] = True
        for (x0, y0, z0), (x1, y1, z1) in boxes:
            i0, j0, k0 = (int(round(v / RES)) for v in (x0, y0, z0))
            i1, j1, k1 = (int(round(v / RES)) for v in (x1, y1, z1))
            s[i0:i1, j0:j1, k0:k1] = True
        self.solid = s
        self.waypoints = np.asarray(waypoints, dtype=float)
        self.start_yaw_deg = start_yaw_deg

    def surface_points(self):
        """Centres of solid cells with a free 6-neighbour: what a complete map holds."""
        s = self.solid
        free_nb = np.zeros_like(s)
        for axis in range(3):
            for shift in (1, -1):
                rolled = np.roll(~s, shift, axis=axis)
                idx = [slice(None)] * 3
                idx[axis] = 0 if shift == 1 else -1
                rolled[tuple(idx)] = False
                free_nb |= rolled
        i, j, k = np.nonzero(s & free_nb)
        return (np.stack([i, j, k], axis=1) + 0.5) * RES

    def blocked_2d(self, z_m):
        k = int(np.clip(z_m / RES, 0, self.dims[2] - 1))
        return self.solid[:, :, k].T  # [y, x]


def room_world():
    # 10 x 8 x 3 m: a wall at x = 4.8 with a door, a short wall, a pillar, a low table.
    boxes = [
        ((4.8, 0.0, 0.0), (5.0, 3.0, 3.0)),
        ((4.8, 4.2, 0.0), (5.0, 8.0, 3.0)),
        ((5.0, 5.0, 0.0), (7.0, 5.2, 3.0)),
        ((2.0, 5.0, 0.0), (2.6, 5.6, 3.0)),
        ((7.0, 1.0, 0.0), (8.6, 2.0, 0.8)),
    ]
    wps = [(1.2, 1.4), (3.3, 1.6), (3.8, 3.6), (1.3, 4.0), (1.1, 6.6), (3.6, 6.9),
           (3.9, 4.6), (5.6, 3.6), (8.6, 3.3), (9.0, 6.5), (7.8, 7.0), (6.0, 6.6)]
    return World("room", (10.0, 8.0, 3.0), boxes, wps, start_yaw_deg=0.0)


def corridor_world():
    # 14 x 5 x 2.6 m: a corridor with three alcoves behind partial walls.
    boxes = [
        ((3.4, 0.0, 0.0), (3.6, 2.6, 2.6)),
        ((7.0, 0.0, 0.0), (7.2, 2.6, 2.6)),
        ((10.6, 2.4, 0.0), (10.8, 5.0, 2.6)),
        ((5.0, 3.6, 0.0), (5.6, 4.2, 1.2)),
    ]
    wps = [(1.0, 3.6), (1.6, 1.3), (2.8, 1.2), (2.6, 3.5), (5.3, 2.9), (5.2, 1.1),
           (6.4, 1.4), (8.4, 3.4), (9.0, 1.2), (11.8, 1.6), (12.8, 3.9), (11.6, 4.2)]
    return World("corridor", (14.0, 5.0, 2.6), boxes, wps, start_yaw_deg=-60.0)


# ============================================================================ synthetic paths


def catmull_rom(points, samples_per_seg=40):
    p = np.vstack([points[0], points, points[-1]])
    out = []
    for i in range(1, len(p) - 2):
        t = np.linspace(0, 1, samples_per_seg, endpoint=False)[:, None]
        p0, p1, p2, p3 = p[i - 1], p[i], p[i + 1], p[i + 2]
        out.append(0.5 * ((2 * p1) + (-p0 + p2) * t + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t ** 2
                          + (-p0 + 3 * p1 - 3 * p2 + p3) * t ** 3))
    out.append(points[-1][None, :])
    return np.vstack(out)


def resample(poly, step):
    seg = np.linalg.norm(np.diff(poly, axis=0), axis=1)
    s = np.concatenate([[0], np.cumsum(seg)])
    n = max(2, int(s[-1] / step) + 1)
    t = np.linspace(0, s[-1], n)
    return np.stack([np.interp(t, s, poly[:, d]) for d in range(poly.shape[1])], axis=1)


def make_path(world, planner, seed, mode="3d", z_m=1.3, n_waypoints=None):
    """Path rows like harmex writes: x, y, z, yaw, pitch, scan flag, cumulative length."""
    rng = np.random.default_rng(seed * 7919 + sum(map(ord, planner)) + sum(map(ord, world.name)))
    wps = world.waypoints.copy()
    if n_waypoints is not None:
        wps = wps[:n_waypoints]
    wps[1:] += rng.normal(0.0, 0.12, size=wps[1:].shape)
    if planner == "harmonic":
        xy = resample(catmull_rom(wps), 0.1)
        # A gentle sideways wiggle: streamlines bend round what the map has seen.
        d = np.gradient(xy, axis=0)
        nrm = np.stack([-d[:, 1], d[:, 0]], axis=1)
        nrm /= np.maximum(np.linalg.norm(nrm, axis=1, keepdims=True), 1e-9)
        s = np.arange(len(xy)) * 0.1
        xy += nrm * (0.12 * np.sin(2 * np.pi * s / 2.3 + seed))[:, None]
        spacing = 0.55
    else:
        # Angular paths: A* between hypothesised poses, revisiting some ground.
        extra = []
        for i, w in enumerate(wps):
            extra.append(w)
            if planner == "frontier" and i % 3 == 1 and i + 1 < len(wps):
                extra.append(0.5 * (w + wps[max(0, i - 1)]) + rng.normal(0, 0.2, 2))
        order = np.asarray(extra)
        if planner == "nearest-frontier":
            order = order[np.r_[0, 2, 1, 3:len(order)]] if len(order) > 3 else order
        xy = resample(order, 0.1)
        spacing = 0.4
    xy[:, 0] = np.clip(xy[:, 0], 0.45, world.size[0] - 0.45)
    xy[:, 1] = np.clip(xy[:, 1], 0.45, world.size[1] - 0.45)
    seg = np.linalg.norm(np.diff(xy, axis=0), axis=1)
    length = np.concatenate([[0], np.cumsum(seg)])
    n = len(xy)
    if mode == "2d":
        z = np.full(n, z_m)
        pitch = np.zeros(n)
    else:
        z = 1.2 + 0.3 * np.sin(length / 2.7 + seed) if planner == "harmonic" else \
            np.round(1.2 + 0.3 * np.sin(length / 2.0 + seed), 1)
        pitch = 14.0 * np.sin(length / 1.9 + 0.5 * seed)
    d = np.gradient(xy, axis=0)
    heading = np.degrees(np.arctan2(d[:, 1], d[:, 0]))
    yaw = heading + 28.0 * np.sin(length * 1.3 + seed)
    yaw[0] = world.start_yaw_deg
    yaw = (yaw + 180.0) % 360.0 - 180.0
    scan = np.zeros(n, dtype=int)
    nxt = 0.0
    for i, L in enumerate(length):
        if L >= nxt - 1e-9:
            scan[i] = 1
            nxt += spacing
    scan[-1] = 1
    return {"x": xy[:, 0], "y": xy[:, 1], "z": z, "yaw_deg": yaw, "pitch_deg": pitch,
            "scan": scan, "length_m": length}


def single_scan_path(world):
    w = world.waypoints[0]
    return {"x": np.array([w[0]]), "y": np.array([w[1]]), "z": np.array([1.2]),
            "yaw_deg": np.array([world.start_yaw_deg]), "pitch_deg": np.array([0.0]),
            "scan": np.array([1]), "length_m": np.array([0.0])}


def make_trace(path, seed, complete=True, frontier0=900):
    rng = np.random.default_rng(seed + 101)
    idx = np.nonzero(path["scan"])[0]
    L = path["length_m"][idx]
    total = max(L[-1], 1e-6)
    tau = 0.28 * total + 1.0
    final = 0.997 if complete else 0.83
    if len(L) == 1:
        surf = np.array([0.21])
    else:
        surf = final * (1 - np.exp(-(L + 1.2) / tau)) / (1 - np.exp(-(total + 1.2) / tau))
        surf = np.maximum.accumulate(np.clip(surf + rng.normal(0, 0.006, len(L)), 0, 1))
        surf[-1] = max(final, surf[-2])
    vol = np.clip(surf ** 1.25 * 0.985, 0, 1)
    fr = frontier0 * np.exp(-L / (0.35 * total + 1.0)) * (1 + 0.3 * np.sin(L * 1.7 + seed))
    fr = np.round(fr * (1 - surf) / max(1 - surf[0], 1e-3)).astype(int)
    if complete and len(fr) > 1:
        fr[-1] = 0
    iters = rng.integers(300, 2500, len(L))
    return {
        "scan": np.arange(1, len(L) + 1), "length_m": L, "frontier_cells": fr,
        "surface_fraction": surf, "volume_fraction": vol, "solve_iterations": iters,
        "solve_time_s": iters * 2.1e-4, "planning_ops": np.cumsum(iters * 132651),
        "integration_ops": np.arange(1, len(L) + 1) * 200000,
    }


# ============================================================================ synthetic field


def raycast_known(blocked, poses, hfov_deg=65.0, range_m=4.0):
    """2D ray casting of scans into a [y, x] slice: 0 unknown, 1 free, 2 occupied."""
    ny, nx = blocked.shape
    known = np.zeros((ny, nx), dtype=int)
    steps = np.arange(0.0, range_m, 0.04)
    for (px, py, yaw) in poses:
        ang = np.radians(yaw + np.linspace(-hfov_deg / 2, hfov_deg / 2, 120))
        xs = px + np.cos(ang)[:, None] * steps[None, :]
        ys = py + np.sin(ang)[:, None] * steps[None, :]
        ii = np.clip((xs / RES).astype(int), 0, nx - 1)
        jj = np.clip((ys / RES).astype(int), 0, ny - 1)
        hit = blocked[jj, ii]
        first = np.where(hit.any(axis=1), hit.argmax(axis=1), len(steps))
        for r in range(len(ang)):
            f = first[r]
            free_j, free_i = jj[r, :f], ii[r, :f]
            keep = known[free_j, free_i] != 2
            known[free_j[keep], free_i[keep]] = 1
            if f < len(steps):
                known[jj[r, f], ii[r, f]] = 2
    return known


def harmonic_slice(state, sensor_ji):
    """Laplace on the sensor's free component: frontier 0, sensor 1, mirrored walls (SOR)."""
    ny, nx = state.shape
    passable = (state == 1) | (state == 3)
    dom = np.zeros_like(passable)
    stack = [sensor_ji]
    dom[sensor_ji] = True
    while stack:
        j, i = stack.pop()
        for dj, di in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            a, b = j + dj, i + di
            if 0 <= a < ny and 0 <= b < nx and passable[a, b] and not dom[a, b]:
                dom[a, b] = True
                if state[a, b] != 3:  # frontier cells are sinks: the domain ends there
                    stack.append((a, b))
    phi = np.where(dom, 0.0, np.nan)
    fixed = dom & (state == 3)
    fixed[sensor_ji] = True
    phi[sensor_ji] = 1.0
    p = np.where(dom, phi, 0.0)
    d = dom.astype(float)

    def shifted(a):
        """Sum of the four neighbours' values (0 beyond the slice)."""
        out = np.zeros_like(a)
        out[:-1] += a[1:]
        out[1:] += a[:-1]
        out[:, :-1] += a[:, 1:]
        out[:, 1:] += a[:, :-1]
        return out

    nb = shifted(d)
    jj, ii = np.mgrid[0:ny, 0:nx]
    colours = [((jj + ii) % 2 == c) & dom & ~fixed & (nb > 0) for c in (0, 1)]
    for it in range(20000):
        delta = 0.0
        for upd in colours:
            # Neumann by mirroring: a wall neighbour takes the cell's own value, i.e. the
            # average runs over the domain neighbours only (Eqs. (8), (9)).
            new = shifted(p * d) / np.maximum(nb, 1)
            change = 1.9 * (new[upd] - p[upd])
            p[upd] += change
            delta = max(delta, float(np.max(np.abs(change))) if change.size else 0.0)
        if delta < 1e-7:
            break
    return np.where(dom, p, np.nan)


def trace_streamline(phi, sensor_xy, z_m, state):
    """Steepest descent of phi from the sensor until a frontier cell (bilinear gradient)."""
    ny, nx = phi.shape
    p = np.where(np.isfinite(phi), phi, np.nan)
    # Outside the domain: walls read high so descent slides along them, unknown reads 0
    # like the frontier cells in front of it.
    filled = np.where(np.isfinite(p), p, np.where(state == 2, np.nanmax(p), 0.0))
    gy, gx = np.gradient(filled, RES)
    pts = [np.asarray(sensor_xy, dtype=float)]
    for _ in range(4000):
        x, y = pts[-1]
        i, j = int(x / RES), int(y / RES)
        if not (0 <= i < nx and 0 <= j < ny) or state[j, i] == 3 or not np.isfinite(p[j, i]):
            break
        fx, fy = x / RES - 0.5, y / RES - 0.5
        i0, j0 = int(np.clip(np.floor(fx), 0, nx - 2)), int(np.clip(np.floor(fy), 0, ny - 2))
        tx, ty = np.clip(fx - i0, 0, 1), np.clip(fy - j0, 0, 1)

        def bil(g):
            return ((1 - tx) * (1 - ty) * g[j0, i0] + tx * (1 - ty) * g[j0, i0 + 1]
                    + (1 - tx) * ty * g[j0 + 1, i0] + tx * ty * g[j0 + 1, i0 + 1])

        v = -np.array([bil(gx), bil(gy)])
        nv = np.linalg.norm(v)
        if nv < 1e-12:
            break
        pts.append(pts[-1] + 0.04 * v / nv)
    pts = np.asarray(pts)
    z = z_m + np.linspace(0.0, 0.25, len(pts))
    return np.column_stack([pts, z])


def write_snapshot(run, world, path, scan_index, mode):
    z_m = (int(1.3 / RES) + 0.5) * RES
    blocked = world.blocked_2d(z_m)
    idx = np.nonzero(path["scan"])[0][:scan_index]
    poses = [(path["x"][i], path["y"][i], path["yaw_deg"][i]) for i in idx]
    known = raycast_known(blocked, poses)
    sx, sy = path["x"][idx[-1]], path["y"][idx[-1]]
    sji = (int(sy / RES), int(sx / RES))
    known[sji] = 1
    unknown = known == 0
    nbu = np.zeros_like(unknown)
    nbu[:-1] |= unknown[1:]
    nbu[1:] |= unknown[:-1]
    nbu[:, :-1] |= unknown[:, 1:]
    nbu[:, 1:] |= unknown[:, :-1]
    state = known.copy()
    state[(known == 1) & nbu] = 3
    state[sji] = 1
    phi = harmonic_slice(state, sji)
    sl = trace_streamline(phi, (sx, sy), z_m, state)
    tag = f"{scan_index:03d}"
    snap_dir = os.path.join(run, "snapshots")
    os.makedirs(snap_dir, exist_ok=True)
    ny, nx = state.shape
    with open(os.path.join(snap_dir, f"snapshot_{tag}.json"), "w") as f:
        json.dump({"scan": scan_index, "z_m": z_m, "origin_m": [0.0, 0.0], "cell_m": RES,
                   "nx": nx, "ny": ny, "sensor": [float(sx), float(sy), float(z_m)],
                   "mode": mode}, f, indent=1)
    with open(os.path.join(snap_dir, f"snapshot_{tag}_phi.csv"), "w") as f:
        for row in phi:
            f.write(",".join("nan" if not np.isfinite(v) else f"{v:.6g}" for v in row) + "\n")
    np.savetxt(os.path.join(snap_dir, f"snapshot_{tag}_state.csv"), state, fmt="%d",
               delimiter=",")
    np.savetxt(os.path.join(snap_dir, f"snapshot_{tag}_streamline.csv"), sl, fmt="%.4f",
               delimiter=",", header="x,y,z", comments="")


# ============================================================================ run folders


def write_csv(path, cols, order):
    with open(path, "w") as f:
        f.write(",".join(order) + "\n")
        for r in range(len(cols[order[0]])):
            vals = []
            for c in order:
                v = cols[c][r]
                vals.append(str(int(v)) if isinstance(v, (np.integer, int)) else f"{v:.6g}")
            f.write(",".join(vals) + "\n")


def write_ply(path, pts):
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\ncomment harmex occupied cell centres\n")
        f.write(f"element vertex {len(pts)}\nproperty float x\nproperty float y\n"
                "property float z\nend_header\n")
        for p in pts:
            f.write(f"{p[0]:.3f} {p[1]:.3f} {p[2]:.3f}\n")


def write_run(run, world, planner, seed, mode="3d", one_scan=False, snapshots=(),
              complete=True):
    os.makedirs(run, exist_ok=True)
    z_m = (int(1.3 / RES) + 0.5) * RES
    path = single_scan_path(world) if one_scan else make_path(world, planner, seed, mode, z_m)
    trace = make_trace(path, seed, complete=complete)
    rng = np.random.default_rng(seed)
    pts = world.surface_points()
    if mode == "2d":
        pts = pts[np.abs(pts[:, 2] - z_m) < 1e-6]
        # keep only the cells bordering the free plane (the 2D map's obstacle outline)
        b = world.blocked_2d(z_m)
        ii, jj = (pts[:, 0] / RES).astype(int), (pts[:, 1] / RES).astype(int)
        pad = np.pad(~b, 1)
        edge = pad[jj + 2, ii + 1] | pad[jj, ii + 1] | pad[jj + 1, ii + 2] | pad[jj + 1, ii]
        pts = pts[edge]
    if one_scan:
        d = pts[:, :2] - np.array([path["x"][0], path["y"][0]])
        ang = np.degrees(np.arctan2(d[:, 1], d[:, 0])) - path["yaw_deg"][0]
        ang = (ang + 180) % 360 - 180
        pts = pts[(np.abs(ang) < 32.5) & (np.linalg.norm(d, axis=1) < 4.0)]
    pts = pts[rng.random(len(pts)) > 0.03]
    write_ply(os.path.join(run, "cloud.ply"), pts)
    write_csv(os.path.join(run, "path.csv"), path,
              ["x", "y", "z", "yaw_deg", "pitch_deg", "scan", "length_m"])
    write_csv(os.path.join(run, "trace.csv"), trace,
              ["scan", "length_m", "frontier_cells", "surface_fraction", "volume_fraction",
               "solve_iterations", "solve_time_s", "planning_ops", "integration_ops"])
    lo = [0.0, 0.0, 0.0] if mode == "3d" else [0.0, 0.0, z_m - RES / 2]
    hi = list(map(float, world.size)) if mode == "3d" else \
        [float(world.size[0]), float(world.size[1]), z_m + RES / 2]
    n_scans = int(path["scan"].sum())
    metrics = {
        "world": world.name, "planner": planner, "seed": seed, "mode": mode,
        "termination": "complete" if complete and not one_scan else "max_scans",
        "termination_message": "no frontier cell left" if complete else "scan limit",
        "path_length_m": float(path["length_m"][-1]), "scans": n_scans,
        "integration_ops": int(trace["integration_ops"][-1]),
        "planning_ops": int(trace["planning_ops"][-1]),
        "explored_surface_fraction": float(trace["surface_fraction"][-1]),
        "explored_volume_fraction": float(trace["volume_fraction"][-1]),
        "frontier_cells_left": int(trace["frontier_cells"][-1]),
        "unreachable_frontier_cells": 0, "fallbacks": 0, "replans": 1,
        "resolution_m": RES, "bounds": {"min": lo, "max": hi},
        "time_s": {"sense": 1.0, "integrate": 2.0, "grid": 0.5, "solve": 3.0, "plan": 0.2,
                   "total": 6.7},
    }
    with open(os.path.join(run, "metrics.json"), "w") as f:
        json.dump(metrics, f, indent=2)
    for k in snapshots:
        write_snapshot(run, world, path, min(k, n_scans), mode)
    return metrics


def write_bare_run(run):
    os.makedirs(os.path.join(run, "snapshots"))
    with open(os.path.join(run, "metrics.json"), "w") as f:
        json.dump({"world": "empty", "planner": "harmonic", "seed": 0, "mode": "3d",
                   "termination": "error", "scans": 0, "resolution_m": RES}, f)
    with open(os.path.join(run, "path.csv"), "w") as f:
        f.write("x,y,z,yaw_deg,pitch_deg,scan,length_m\n")
    with open(os.path.join(run, "trace.csv"), "w") as f:
        f.write("scan,length_m,frontier_cells,surface_fraction,volume_fraction\n")
    with open(os.path.join(run, "snapshots", "snapshot_001.json"), "w") as f:
        json.dump({"scan": 1, "z_m": 1.0, "origin_m": [-1.0, -1.0], "cell_m": 0.5, "nx": 6,
                   "ny": 4, "sensor": [0.0, 0.0, 1.0], "mode": "3d"}, f)
    with open(os.path.join(run, "snapshots", "snapshot_001_phi.csv"), "w") as f:
        f.write("\n".join([",".join(["nan"] * 6)] * 4) + "\n")


def write_bench(bench):
    os.makedirs(os.path.join(bench, "runs"), exist_ok=True)
    rows = []
    for world in (room_world(), corridor_world()):
        for planner in ("harmonic", "frontier", "nearest-frontier"):
            for seed in (1, 2, 3):
                run = os.path.join(bench, "runs", f"{world.name}-{planner}-{seed}")
                m = write_run(run, world, planner, seed)
                rows.append(m)
    cols = ["world", "planner", "seed", "termination", "path_length_m", "scans",
            "integration_ops", "planning_ops", "explored_surface_fraction",
            "explored_volume_fraction", "time_s.total"]
    with open(os.path.join(bench, "runs.csv"), "w") as f:
        f.write(",".join(cols) + "\n")
        for m in rows:
            f.write(",".join(str(m["time_s"]["total"] if c == "time_s.total" else m[c])
                             for c in cols) + "\n")
    with open(os.path.join(bench, "table.md"), "w") as f:
        f.write("| world | planner | path (m) |\n|---|---|---|\n")
        for m in rows:
            f.write(f"| {m['world']} | {m['planner']} | {m['path_length_m']:.1f} |\n")


# ============================================================================ checks


class Checker:
    def __init__(self):
        self.failures = []
        self.passed = 0

    def check(self, ok, what):
        if ok:
            self.passed += 1
        else:
            self.failures.append(what)
            print(f"FAIL: {what}")


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(33)
    if len(head) < 33 or head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


def colour_fraction(img, rgb, tol=0.04):
    d = np.abs(img[:, :, :3] - np.asarray(rgb)[None, None, :]).max(axis=2)
    return float(np.mean(d < tol))


def check_png(chk, path, must_have=(), min_ink=0.03):
    """must_have: (name, rgb, min fraction of pixels) the figure must show; min_ink: the
    fraction of pixels that must not be white."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image as mpimg

    name = os.path.relpath(path, os.path.dirname(os.path.dirname(path)))
    if not os.path.isfile(path):
        chk.check(False, f"{name} was not written")
        return
    size = png_size(path)
    chk.check(size is not None, f"{name}: PNG signature and IHDR chunk")
    if size is None:
        return
    w, h = size
    chk.check(w >= 400 and h >= 400, f"{name}: {w}x{h} px, want both >= 400")
    img = mpimg.imread(path)
    chk.check(img.shape[0] == h and img.shape[1] == w, f"{name}: read back {img.shape}")
    rgb = img[:, :, :3]
    flat = rgb.reshape(-1, 3)
    q = (flat * 255).round().astype(np.uint32)
    colours = np.unique((q[:, 0] << 16) | (q[:, 1] << 8) | q[:, 2])
    chk.check(len(colours) >= 32, f"{name}: only {len(colours)} distinct colours")
    not_white = float(np.mean(flat.min(axis=1) < 0.96))
    chk.check(not_white > min_ink, f"{name}: {100 * not_white:.1f} % of pixels are not white")
    for what, c, frac in must_have:
        got = colour_fraction(img, c)
        chk.check(got >= frac, f"{name}: {what} covers {100 * got:.3f} % of pixels, want >= "
                               f"{100 * frac:.3f} %")


def run_script(script, *args, env=None):
    p = subprocess.run([sys.executable, script, *args], capture_output=True, text=True,
                       env=env, timeout=300)
    return p.returncode, p.stdout, p.stderr


FRONTIER_RED = (0xe3 / 255, 0x1a / 255, 0x1c / 255)
START_GREEN = (0x2c / 255, 0xa0 / 255, 0x2c / 255)
END_RED = (0xd6 / 255, 0x27 / 255, 0x28 / 255)
OCC_GREY = (0x8c / 255, 0x8c / 255, 0x8c / 255)


def check_gradient(chk):
    """plot_run's masked gradient reproduces a linear phi exactly, also at the domain's edge,
    and is 0 across a cell walled on both sides (zero Neumann)."""
    sys.path.insert(0, HERE)
    import plot_run

    ny, nx, h = 7, 9, 0.25
    jj, ii = np.mgrid[0:ny, 0:nx]
    phi = 2.0 * (ii * h) - 3.0 * (jj * h)
    phi[:, 0] = np.nan
    phi[2, 3:6] = np.nan  # a wall
    phi[4, 2] = np.nan
    phi[4, 4] = np.nan  # cells (4, 1) and (4, 3) have no x neighbour in the domain
    gx, gy = plot_run.masked_gradient(phi, h)
    ok = np.isfinite(phi)
    pad = np.pad(ok, 1)
    x_walled = ok & ~pad[1:-1, :-2] & ~pad[1:-1, 2:]
    y_walled = ok & ~pad[:-2, 1:-1] & ~pad[2:, 1:-1]
    chk.check(x_walled.sum() == 2 and y_walled.sum() == 1, "masked_gradient: test set-up")
    chk.check(np.all(np.isnan(gx[~ok])) and np.all(np.isnan(gy[~ok])),
              "masked_gradient: NaN outside the domain")
    chk.check(np.allclose(gx[ok & ~x_walled], 2.0), "masked_gradient: d/dx of 2x is 2")
    chk.check(np.allclose(gy[ok & ~y_walled], -3.0), "masked_gradient: d/dy of -3y is -3")
    chk.check(np.all(gx[x_walled] == 0.0) and np.all(gy[y_walled] == 0.0),
              "masked_gradient: 0 across a cell walled on both sides")


def main(argv):
    keep = None
    if argv[:1] == ["--keep"] and len(argv) == 2:
        keep = argv[1]
    elif argv:
        print("selftest_plots.py: usage: selftest_plots.py [--keep DIR]", file=sys.stderr)
        return 2
    root = os.path.abspath(keep) if keep else tempfile.mkdtemp(prefix="harmex_plots_")
    if keep:
        shutil.rmtree(root, ignore_errors=True)
        os.makedirs(root)
    env = dict(os.environ)
    env.setdefault("MPLCONFIGDIR", os.path.join(root, ".mplconfig"))
    chk = Checker()
    try:
        check_gradient(chk)
        room = room_world()
        run3d = os.path.join(root, "run3d")
        write_run(run3d, room, "harmonic", 0, snapshots=(5, 22))
        run2d = os.path.join(root, "run2d")
        write_run(run2d, room, "harmonic", 4, mode="2d", snapshots=(9,))
        run1 = os.path.join(root, "run1scan")
        write_run(run1, room, "harmonic", 0, one_scan=True, complete=False)
        bare = os.path.join(root, "run_bare")
        write_bare_run(bare)
        bench = os.path.join(root, "bench")
        write_bench(bench)

        for run, fields in ((run3d, ("field_005.png", "field_022.png")),
                            (run2d, ("field_009.png",)), (run1, ())):
            rc, out, err = run_script(PLOT_RUN, run, env=env)
            chk.check(rc == 0, f"plot_run.py {os.path.basename(run)}: exit {rc}: {err.strip()}")
            check_png(chk, os.path.join(run, "paths.png"),
                      [("start marker", START_GREEN, 2e-5), ("end marker", END_RED, 2e-5)])
            check_png(chk, os.path.join(run, "coverage.png"))
            for f in fields:
                check_png(chk, os.path.join(run, f),
                          [("frontier red", FRONTIER_RED, 1e-3), ("occupied grey", OCC_GREY,
                                                                  1e-3)])
            made = sorted(n for n in os.listdir(run) if n.startswith("field_"))
            chk.check(made == sorted(fields), f"{os.path.basename(run)}: field PNGs {made}")

        # Degenerate run: header-only path and trace, no cloud, a snapshot with no domain.
        rc, out, err = run_script(PLOT_RUN, bare, env=env)
        chk.check(rc == 0, f"plot_run.py run_bare: exit {rc}: {err.strip()}")
        for f in ("paths.png", "coverage.png", "field_001.png"):
            check_png(chk, os.path.join(bare, f), min_ink=0.01)

        rc, out, err = run_script(PLOT_BENCH, bench, env=env)
        chk.check(rc == 0, f"plot_bench.py: exit {rc}: {err.strip()}")
        check_png(chk, os.path.join(bench, "coverage_vs_path.png"))
        for w in ("room", "corridor"):
            check_png(chk, os.path.join(bench, f"paths_{w}.png"),
                      [("start marker", START_GREEN, 2e-5)])

        # Usage errors: one line on stderr, exit status 2.
        empty = os.path.join(root, "empty")
        os.makedirs(empty)
        for script, arg in ((PLOT_RUN, os.path.join(root, "nope")), (PLOT_RUN, empty),
                            (PLOT_BENCH, os.path.join(root, "nope")), (PLOT_BENCH, empty)):
            rc, out, err = run_script(script, arg, env=env)
            lines = [ln for ln in err.splitlines() if ln.strip()]
            chk.check(rc == 2 and len(lines) == 1,
                      f"{os.path.basename(script)} {arg}: exit {rc}, stderr {lines}")
        rc, out, err = run_script(PLOT_RUN, env=env)
        chk.check(rc == 2 and len(err.strip().splitlines()) == 1,
                  f"plot_run.py without argument: exit {rc}")
    finally:
        if not keep:
            shutil.rmtree(root, ignore_errors=True)
    total = chk.passed + len(chk.failures)
    if chk.failures:
        print(f"selftest_plots: {len(chk.failures)} of {total} checks failed")
        return 1
    print(f"selftest_plots: all {total} checks passed" + (f" (output in {root})" if keep else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
