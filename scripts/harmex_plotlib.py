#!/usr/bin/python3
"""Shared helpers for the harmex plot scripts (plot_run.py, plot_bench.py).

Reads the files `harmex explore` writes into a run folder (metrics.json, path.csv,
trace.csv, cloud.ply, snapshots/) and draws the pieces the figures share: the occupied
cells projected onto a plane (the grey backdrop of the paper's Fig. 4) and a travelled
path with its scan poses, start and end. Uses only matplotlib (Agg) and numpy.
"""

import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")

import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

DPI = 120

# One colour per planner, the same in every figure.
PLANNER_COLOURS = {
    "harmonic": "#1f77b4",
    "frontier": "#d95f02",
    "nearest-frontier": "#1b9e77",
}
_EXTRA_COLOURS = ["#7570b3", "#e7298a", "#66a61e", "#a6761d", "#666666"]

# Path progress colour map: dark blue -> magenta -> orange. Plasma without its pale yellow
# end, so the last metres stay visible on a white and grey background.
PATH_CMAP = mcolors.LinearSegmentedColormap.from_list(
    "harmex_path", plt.get_cmap("plasma")(np.linspace(0.0, 0.82, 256))
)
# Occupied cells: white (none in the column) to mid grey (a wall seen edge-on).
OCC_CMAP = mcolors.LinearSegmentedColormap.from_list("harmex_occ", ["#ffffff", "#8c8c8c"])

# Cell states in a field snapshot's state csv, and their colours in the field figures
# (plot_run.py; the frontier red of the paper's Fig. 2(c)).
UNKNOWN, FREE, OCCUPIED, FRONTIER = 0, 1, 2, 3
STATE_COLOURS = {
    UNKNOWN: "#ececf2",
    FREE: "#ffffff",
    OCCUPIED: "#8c8c8c",
    FRONTIER: "#e31a1c",
}

START_STYLE = dict(marker="o", markersize=10, markerfacecolor="#2ca02c", markeredgecolor="k",
                   markeredgewidth=1.2, linestyle="none", zorder=6)
END_STYLE = dict(marker="s", markersize=9, markerfacecolor="#d62728", markeredgecolor="k",
                 markeredgewidth=1.2, linestyle="none", zorder=6)


class UsageError(Exception):
    """Bad command line or missing input folder/file: one line, exit status 2."""


class DataError(Exception):
    """A file that exists but cannot be read as the documented format."""


def setup_style():
    plt.rcParams.update({
        "figure.dpi": DPI,
        "savefig.dpi": DPI,
        "font.size": 10,
        "axes.titlesize": 11,
        "axes.labelsize": 10,
        "legend.fontsize": 9,
        "legend.framealpha": 0.92,
        "axes.grid": False,
        "image.interpolation": "nearest",
    })


def run_main(prog, main, argv):
    """Runs main(argv); a UsageError or DataError becomes one stderr line and status 2."""
    try:
        return main(argv)
    except (UsageError, DataError) as e:
        print(f"{prog}: {e}", file=sys.stderr)
        return 2


def warn(prog, message):
    print(f"{prog}: warning: {message}", file=sys.stderr)


class OneLineArgParser:
    """Minimal argv parsing: positional folder plus a few --key value options, one-line errors.

    argparse prints a multi-line usage block on error; the contract here is one line.
    """

    def __init__(self, prog, usage, options):
        self.prog = prog
        self.usage = usage
        self.options = options  # name -> (type, default)

    def parse(self, argv):
        values = {k: v[1] for k, v in self.options.items()}
        positional = []
        i = 0
        while i < len(argv):
            a = argv[i]
            if a in ("-h", "--help"):
                print(f"usage: {self.usage}")
                sys.exit(0)
            if a.startswith("--"):
                key = a[2:]
                if "=" in key:
                    key, val = key.split("=", 1)
                else:
                    if i + 1 >= len(argv):
                        raise UsageError(f"option --{key} needs a value (usage: {self.usage})")
                    i += 1
                    val = argv[i]
                if key not in self.options:
                    raise UsageError(f"unknown option --{key} (usage: {self.usage})")
                try:
                    values[key] = self.options[key][0](val)
                except ValueError:
                    raise UsageError(f"--{key}: cannot read '{val}' (usage: {self.usage})")
            else:
                positional.append(a)
            i += 1
        if len(positional) != 1:
            raise UsageError(f"expected one folder argument (usage: {self.usage})")
        return positional[0], values


# ----------------------------------------------------------------------------- reading


def load_json(path):
    try:
        with open(path, "r", encoding="utf-8") as f:
            return json.load(f)
    except json.JSONDecodeError as e:
        raise DataError(f"{path}: not valid JSON ({e.msg} at line {e.lineno})")
    except OSError as e:
        raise DataError(f"{path}: cannot read ({e.strerror})")


def _to_float(s):
    s = s.strip()
    if s == "" or s.lower() in ("nan", "-nan", "null", "none"):
        return math.nan
    try:
        return float(s)
    except ValueError:
        return None


def read_table(path):
    """A CSV file with a header as (header list, list of row lists of strings)."""
    try:
        with open(path, "r", encoding="utf-8", newline="") as f:
            rows = [r for r in csv.reader(f) if r and any(c.strip() for c in r)]
    except OSError as e:
        raise DataError(f"{path}: cannot read ({e.strerror})")
    if not rows:
        raise DataError(f"{path}: empty file, expected a header line")
    header = [h.strip() for h in rows[0]]
    for n, r in enumerate(rows[1:], start=2):
        if len(r) != len(header):
            raise DataError(f"{path}: line {n}: {len(r)} fields, header has {len(header)}")
    return header, rows[1:]


def read_columns(path, required=()):
    """A numeric CSV file as {column name: float array}; required columns must be present."""
    header, rows = read_table(path)
    missing = [c for c in required if c not in header]
    if missing:
        raise DataError(f"{path}: missing column(s) {', '.join(missing)}")
    cols = {}
    for j, name in enumerate(header):
        vals = []
        for n, r in enumerate(rows, start=2):
            v = _to_float(r[j])
            if v is None:
                if name in required:
                    raise DataError(f"{path}: line {n}: column {name}: '{r[j]}' is not a number")
                v = math.nan
            vals.append(v)
        cols[name] = np.asarray(vals, dtype=float)
    return cols


def read_grid_csv(path, shape=None):
    """A headerless CSV of numbers (phi or states of a slice) as a 2D float array."""
    try:
        with open(path, "r", encoding="utf-8") as f:
            lines = [ln for ln in f if ln.strip()]
    except OSError as e:
        raise DataError(f"{path}: cannot read ({e.strerror})")
    data = []
    for n, ln in enumerate(lines, start=1):
        row = []
        for tok in ln.split(","):
            v = _to_float(tok)
            if v is None:
                raise DataError(f"{path}: line {n}: '{tok.strip()}' is not a number")
            row.append(v)
        if data and len(row) != len(data[0]):
            raise DataError(f"{path}: line {n}: {len(row)} values, line 1 has {len(data[0])}")
        data.append(row)
    arr = np.asarray(data, dtype=float)
    if arr.ndim != 2 or arr.size == 0:
        raise DataError(f"{path}: expected rows of comma-separated numbers")
    if shape is not None and arr.shape != tuple(shape):
        raise DataError(f"{path}: {arr.shape[0]} rows x {arr.shape[1]} columns, "
                        f"expected ny={shape[0]} x nx={shape[1]}")
    return arr


_PLY_TYPES = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2", "int16": "i2",
    "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8",
}


def read_ply_points(path):
    """Vertex x, y, z of a PLY file (ascii, or binary without list properties before vertex)."""
    try:
        f = open(path, "rb")
    except OSError as e:
        raise DataError(f"{path}: cannot read ({e.strerror})")
    with f:
        if f.readline().strip() != b"ply":
            raise DataError(f"{path}: not a PLY file (first line is not 'ply')")
        fmt = None
        elements = []  # (name, count, [(prop name, dtype or None for list)])
        while True:
            line = f.readline()
            if not line:
                raise DataError(f"{path}: header has no end_header")
            tok = line.decode("ascii", "replace").split()
            if not tok or tok[0] in ("comment", "obj_info"):
                continue
            if tok[0] == "format":
                fmt = tok[1] if len(tok) > 1 else None
            elif tok[0] == "element" and len(tok) >= 3:
                elements.append((tok[1], int(tok[2]), []))
            elif tok[0] == "property" and elements:
                if tok[1] == "list":
                    elements[-1][2].append((tok[-1], None))
                else:
                    elements[-1][2].append((tok[-1], _PLY_TYPES.get(tok[1])))
            elif tok[0] == "end_header":
                break
        vidx = [i for i, e in enumerate(elements) if e[0] == "vertex"]
        if not vidx:
            raise DataError(f"{path}: no 'element vertex' in the header")
        _, count, props = elements[vidx[0]]
        names = [p[0] for p in props]
        for axis in ("x", "y", "z"):
            if axis not in names:
                raise DataError(f"{path}: vertex has no property {axis}")
        if count == 0:
            return np.zeros((0, 3))
        cols = [names.index("x"), names.index("y"), names.index("z")]
        if fmt == "ascii":
            # Skip elements written before the vertices (rare) line by line.
            for e in elements[: vidx[0]]:
                for _ in range(e[1]):
                    f.readline()
            text = [f.readline() for _ in range(count)]
            try:
                pts = np.loadtxt(text, usecols=cols, ndmin=2, dtype=float)
            except ValueError as e:
                raise DataError(f"{path}: bad vertex line ({e})")
            if pts.shape[0] != count:
                raise DataError(f"{path}: {pts.shape[0]} vertices, header says {count}")
            return pts
        if fmt in ("binary_little_endian", "binary_big_endian"):
            if any(e[0] != "vertex" for e in elements[: vidx[0]]) or any(
                    p[1] is None for p in props):
                raise DataError(f"{path}: binary PLY with list properties is not supported")
            end = "<" if fmt == "binary_little_endian" else ">"
            dt = np.dtype([(p[0], end + p[1]) for p in props])
            raw = np.frombuffer(f.read(dt.itemsize * count), dtype=dt)
            if raw.shape[0] != count:
                raise DataError(f"{path}: file ends after {raw.shape[0]} of {count} vertices")
            return np.stack([raw["x"], raw["y"], raw["z"]], axis=1).astype(float)
        raise DataError(f"{path}: unknown PLY format '{fmt}'")


def subsample(points, max_points, seed=0):
    if len(points) <= max_points:
        return points
    rng = np.random.default_rng(seed)
    return points[rng.choice(len(points), max_points, replace=False)]


def as_percent(values):
    """Fractions in [0, 1] as percent; values already above 1.5 are taken as percent."""
    v = np.asarray(values, dtype=float)
    finite = v[np.isfinite(v)]
    if finite.size and np.nanmax(finite) > 1.5:
        return v
    return 100.0 * v


def planner_colour(name, order=()):
    if name in PLANNER_COLOURS:
        return PLANNER_COLOURS[name]
    others = [p for p in order if p not in PLANNER_COLOURS]
    i = others.index(name) if name in others else abs(hash(name))
    return _EXTRA_COLOURS[i % len(_EXTRA_COLOURS)]


# ----------------------------------------------------------------------------- run data


def metric(metrics, key, default=None):
    v = metrics.get(key, default)
    return default if v is None else v


def fmt_num(v, unit="", digits=1):
    try:
        return f"{float(v):.{digits}f}{unit}"
    except (TypeError, ValueError):
        return "?"


def fmt_percent(v):
    """One decimal, rounded down: 99.97 % of the surface is not "100.0 %"."""
    try:
        v = float(v)
    except (TypeError, ValueError):
        return "?"
    if not math.isfinite(v):
        return "?"
    return f"{math.floor(v * 10 + 1e-9) / 10:.1f} %"


def load_path(run_dir, prog):
    """path.csv as dict with xyz (N,3), yaw_deg, pitch_deg, scan (bool), length_m; or None."""
    p = os.path.join(run_dir, "path.csv")
    if not os.path.isfile(p):
        warn(prog, f"{p} is missing: no path drawn")
        return None
    c = read_columns(p, required=("x", "y", "z"))
    n = len(c["x"])
    xyz = np.stack([c["x"], c["y"], c["z"]], axis=1) if n else np.zeros((0, 3))
    if "length_m" in c and n and np.all(np.isfinite(c["length_m"])):
        length = c["length_m"]
    else:
        seg = np.linalg.norm(np.diff(xyz, axis=0), axis=1) if n > 1 else np.zeros(0)
        length = np.concatenate([[0.0], np.cumsum(seg)]) if n else np.zeros(0)
    zeros = np.zeros(n)
    scan = c.get("scan", zeros)
    return {
        "xyz": xyz,
        "yaw_deg": np.nan_to_num(c.get("yaw_deg", zeros)),
        "pitch_deg": np.nan_to_num(c.get("pitch_deg", zeros)),
        "scan": np.nan_to_num(scan) > 0.5,
        "length_m": length,
    }


def load_trace(run_dir, prog, quiet=False):
    p = os.path.join(run_dir, "trace.csv")
    if not os.path.isfile(p):
        if not quiet:
            warn(prog, f"{p} is missing")
        return None
    return read_columns(p, required=("scan", "length_m"))


def load_cloud(run_dir, prog, quiet=False):
    p = os.path.join(run_dir, "cloud.ply")
    if not os.path.isfile(p):
        if not quiet:
            warn(prog, f"{p} is missing: no occupied cells drawn")
        return np.zeros((0, 3))
    return read_ply_points(p)


def bounds_of(metrics, cloud, path):
    """(lo, hi) of the world: metrics bounds if given, grown to hold the cloud and the path."""
    pts = [a for a in (cloud, path["xyz"] if path is not None else None)
           if a is not None and len(a)]
    b = metrics.get("bounds") or {}
    lo = hi = None
    try:
        lo = np.asarray(b["min"], dtype=float)
        hi = np.asarray(b["max"], dtype=float)
        if lo.shape != (3,) or hi.shape != (3,):
            lo = hi = None
    except (KeyError, TypeError, ValueError):
        lo = hi = None
    if pts:
        allp = np.concatenate(pts)
        plo, phi = np.nanmin(allp, axis=0), np.nanmax(allp, axis=0)
        lo = plo if lo is None else np.minimum(lo, plo)
        hi = phi if hi is None else np.maximum(hi, phi)
    if lo is None:
        lo, hi = np.zeros(3), np.ones(3)
    hi = np.where(hi - lo < 1e-6, lo + 1.0, hi)
    return lo, hi


# ----------------------------------------------------------------------------- drawing


def draw_occupied(ax, cloud, a0, a1, lo, hi, cell_m, max_points=400000):
    """Occupied cells projected along the third axis, grey by how many are stacked.

    A point per cell would bury the view under floor and ceiling: shading each column by
    its count keeps walls (seen edge-on, many cells) dark and floors (one or two) faint.
    """
    if cloud is None or len(cloud) == 0:
        return None
    pts = subsample(cloud, max_points)
    cell = cell_m if cell_m and cell_m > 0 else 0.2
    nx = max(1, int(math.ceil((hi[a0] - lo[a0]) / cell)))
    ny = max(1, int(math.ceil((hi[a1] - lo[a1]) / cell)))
    # Guard against a tiny cell in metrics making a huge image.
    scale = max(1.0, max(nx, ny) / 1500.0)
    nx, ny = max(1, int(nx / scale)), max(1, int(ny / scale))
    h, _, _ = np.histogram2d(pts[:, a0], pts[:, a1], bins=[nx, ny],
                             range=[[lo[a0], hi[a0]], [lo[a1], hi[a1]]])
    nz = h[h > 0]
    if nz.size == 0:
        return None
    # Columns holding no more cells than the typical one (floor and ceiling in a top view)
    # get a light grey; columns with many more (walls seen edge-on) ramp to the full grey.
    # A map where every column holds the same count (a 2D map) is drawn in full grey.
    base = float(np.median(nz))
    ref = float(np.percentile(nz, 95))
    if ref <= base:
        ref = float(nz.max())
    if ref <= base:
        shade = np.where(h > 0, 1.0, 0.0)
    else:
        shade = np.where(h > 0, 0.16 + 0.84 * np.clip((h - base) / (ref - base), 0, 1), 0.0)
    return ax.imshow(shade.T, origin="lower", cmap=OCC_CMAP, vmin=0, vmax=1,
                     extent=[lo[a0], hi[a0], lo[a1], hi[a1]], interpolation="nearest",
                     zorder=0, aspect="equal")


def view_directions(path):
    yaw = np.radians(path["yaw_deg"])
    pitch = np.radians(path["pitch_deg"])
    return np.stack([np.cos(pitch) * np.cos(yaw), np.cos(pitch) * np.sin(yaw), np.sin(pitch)],
                    axis=1)


def arrow_length(lo, hi, cell_m):
    """Scan arrows: a few percent of the world, at least 1.5 cells, at most 0.6 m."""
    ext = float(max(hi[0] - lo[0], hi[1] - lo[1]))
    return float(np.clip(0.035 * ext, 1.5 * cell_m, 0.6))


def plural(n, word):
    try:
        n = int(n)
    except (TypeError, ValueError):
        return f"? {word}s"
    return f"{n} {word}" + ("" if n == 1 else "s")


def draw_path(ax, path, a0, a1, norm, arrow_len_m, linewidth=2.2, arrows=True,
              cmap=PATH_CMAP, solid_colour=None):
    """The path coloured by path length, scan poses as arrows along the view direction."""
    if path is None or len(path["xyz"]) == 0:
        return None
    xyz = path["xyz"]
    p2 = xyz[:, [a0, a1]]
    lc = None
    if len(p2) >= 2:
        segs = np.stack([p2[:-1], p2[1:]], axis=1)
        lc = LineCollection(segs, linewidths=linewidth, capstyle="round", joinstyle="round",
                            zorder=3)
        if solid_colour is None:
            lc.set_array(0.5 * (path["length_m"][:-1] + path["length_m"][1:]))
            lc.set_cmap(cmap)
            lc.set_norm(norm)
        else:
            lc.set_color(solid_colour)
        ax.add_collection(lc)
    if arrows and path["scan"].any():
        if path["scan"].sum() <= 3:
            arrow_len_m *= 2.0  # a lone scan: its arrow must clear the start marker
        d = view_directions(path)[path["scan"]][:, [a0, a1]]
        s = p2[path["scan"]]
        # Arrows keep the projected length: a camera looking steeply down shows a short one.
        ax.quiver(s[:, 0], s[:, 1], d[:, 0] * arrow_len_m, d[:, 1] * arrow_len_m,
                  angles="xy", scale_units="xy", scale=1.0, width=0.0032, headwidth=4.0,
                  headlength=4.5, headaxislength=4.0, color="k", zorder=4)
        ax.plot(s[:, 0], s[:, 1], "o", markersize=2.6, color="k", zorder=4)
    start = dict(START_STYLE)
    end = dict(END_STYLE)
    if np.allclose(p2[0], p2[-1]):
        # Start and end coincide (one pose, or a closed loop): a small end on a big start.
        start["markersize"] = 15
        end["markersize"] = 6.5
    ax.plot(p2[0, 0], p2[0, 1], **start)
    ax.plot(p2[-1, 0], p2[-1, 1], **end)
    return lc


def path_legend_handles(with_cloud=True, solid_colour=None):
    handles = []
    if with_cloud:
        handles.append(Patch(facecolor="#b4b4b4", edgecolor="none", label="occupied cells"))
    handles += [
        Line2D([], [], color=solid_colour or PATH_CMAP(0.45), lw=2.2, label="path"),
        Line2D([], [], marker=r"$\rightarrow$", color="k", markersize=12, linestyle="none",
               label="scan, view direction"),
        Line2D([], [], label="start", **{k: v for k, v in START_STYLE.items() if k != "zorder"}),
        Line2D([], [], label="end", **{k: v for k, v in END_STYLE.items() if k != "zorder"}),
    ]
    return handles


def set_limits(ax, lo, hi, a0, a1, pad_m):
    ax.set_xlim(lo[a0] - pad_m, hi[a0] + pad_m)
    ax.set_ylim(lo[a1] - pad_m, hi[a1] + pad_m)
    ax.set_aspect("equal", adjustable="box")


AXIS_NAMES = ("x", "y", "z")


def save(fig, path):
    fig.savefig(path, dpi=DPI, facecolor="white")
    plt.close(fig)
