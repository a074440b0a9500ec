#!/usr/bin/python3
"""Turns a harmex bench folder into comparison figures, written into it.

usage: plot_bench.py BENCH [--dpi N] [--worlds A,B,...] [--oracle DIR]

  BENCH/coverage_vs_path.png  surface coverage against path length, one curve per planner:
                              the median over runs (starts x seeds) with the 10-90 % band,
                              each run's trace interpolated onto a common path-length axis
                              (a finished run holds its final coverage); a dot where each
                              run ended. One panel per world. With --oracle DIR, the
                              offline oracle's tour too (DIR/<world>.json, `harmex oracle
                              --json`): the surface its start scan and each view of its
                              tour see against the tour's length, a dashed step line.
  BENCH/path_length_box.png   path length per planner and world as box plots (median,
                              quartiles, whiskers to 1.5 IQR) over the runs that ended
                              `complete`, every run a dot.
  BENCH/paths_<world>.png     the planners' paths through one world side by side, for the
                              first start and seed every planner ran, top view over the
                              occupied cells, path length and scans in each title (the
                              paper's Fig. 4).

Reads BENCH/runs.csv (columns world, planner, seed, start_x, ...) and the run folders under
BENCH/runs, matched by the world, planner, seed and start in their metrics.json. --worlds
keeps only the worlds named (comma-separated). A missing BENCH or runs.csv, a world not in
it or a missing --oracle folder is a usage error: one line on stderr, exit status 2. Runs
without trace.csv or path.csv are left out with a warning.
"""

import glob
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import harmex_plotlib as hp  # noqa: E402
import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

PROG = "plot_bench.py"
USAGE = "plot_bench.py BENCH [--dpi N] [--worlds A,B,...] [--oracle DIR]"


def main(argv):
    parser = hp.OneLineArgParser(PROG, USAGE, {"dpi": (int, hp.DPI), "worlds": (str, ""),
                                               "oracle": (str, "")})
    bench, opts = parser.parse(argv)
    if not os.path.isdir(bench):
        raise hp.UsageError(f"{bench}: no such bench folder (usage: {USAGE})")
    runs_csv = os.path.join(bench, "runs.csv")
    if not os.path.isfile(runs_csv):
        raise hp.UsageError(f"{runs_csv}: missing; is {bench} a harmex bench folder?")
    hp.DPI = max(30, opts["dpi"])
    hp.setup_style()
    runs = load_runs(bench, runs_csv)
    if not runs:
        raise hp.DataError(f"{runs_csv}: no runs listed")
    if opts["worlds"]:
        keep = [w for w in opts["worlds"].split(",") if w]
        missing = [w for w in keep if all(r["world"] != w for r in runs)]
        if missing:
            raise hp.UsageError(f"--worlds: {missing[0]} is not in {runs_csv}")
        runs = [r for r in runs if r["world"] in keep]
    if opts["oracle"] and not os.path.isdir(opts["oracle"]):
        raise hp.UsageError(f"--oracle: {opts['oracle']}: no such folder")
    worlds = list(dict.fromkeys(r["world"] for r in runs))
    planners = list(dict.fromkeys(r["planner"] for r in runs))
    errors = []
    jobs = [lambda: plot_coverage(bench, runs, worlds, planners, opts["oracle"]),
            lambda: plot_path_boxes(bench, runs, worlds, planners)]
    jobs += [lambda w=w: plot_paths(bench, runs, w, planners) for w in worlds]
    for job in jobs:
        try:
            out = job()
            if out:
                print(out)
        except hp.DataError as e:
            errors.append(str(e))
    for e in errors:
        print(f"{PROG}: {e}", file=sys.stderr)
    return 2 if errors else 0


START_KEYS = ("x", "y", "z", "yaw_deg")


def start_of(values):
    """A run's start as a hashable key (rounded, so text and JSON numbers agree); None if
    any coordinate is missing."""
    try:
        return tuple(round(float(v), 6) for v in values)
    except (TypeError, ValueError):
        return None


def run_folders(bench):
    """(world, planner, seed, start) -> run folder, from every metrics.json under runs/."""
    by_id = {}
    for mp in glob.glob(os.path.join(bench, "runs", "*", "metrics.json")):
        try:
            m = hp.load_json(mp)
        except hp.DataError:
            continue
        start = m.get("start") if isinstance(m.get("start"), dict) else {}
        key = (str(m.get("world")), str(m.get("planner")), str(m.get("seed")),
               start_of(start.get(k) for k in START_KEYS))
        by_id[key] = os.path.dirname(mp)
    return by_id


def load_runs(bench, runs_csv):
    """One dict per runs.csv row: world, planner, seed (str), start, row (all columns), dir."""
    header, rows = hp.read_table(runs_csv)
    for col in ("world", "planner", "seed"):
        if col not in header:
            raise hp.DataError(f"{runs_csv}: missing column {col}")
    by_id = run_folders(bench)
    runs = []
    for r in rows:
        row = dict(zip(header, (c.strip() for c in r)))
        w, p, s = row["world"], row["planner"], row["seed"]
        start = start_of(row.get("start_" + k) for k in START_KEYS)
        d = by_id.get((w, p, s, start))
        if d is None:
            # A runs.csv from before starts were recorded: the folder by its name.
            guess = os.path.join(bench, "runs", f"{w}-{p}-{s}")
            d = guess if os.path.isdir(guess) else None
        if d is None and row.get("status", "ok") == "ok":
            hp.warn(PROG, f"no run folder for {w}/{p}/seed {s} under {bench}/runs")
        metrics = {}
        if d is not None and os.path.isfile(os.path.join(d, "metrics.json")):
            metrics = hp.load_json(os.path.join(d, "metrics.json"))
        runs.append({"world": w, "planner": p, "seed": s, "start": start, "row": row, "dir": d,
                     "metrics": metrics if isinstance(metrics, dict) else {}})
    return runs


def value(run, key):
    """A number from runs.csv, else from the run's metrics.json; NaN if neither has it."""
    for src in (run["row"], run["metrics"]):
        v = src.get(key)
        try:
            if v is not None and v != "":
                return float(v)
        except (TypeError, ValueError):
            pass
    return math.nan


# ----------------------------------------------------------------------------- coverage


def oracle_curve(oracle_dir, world):
    """(path_m, surface %) after the oracle's start scan and each view of its tour, or None."""
    path = os.path.join(oracle_dir, f"{world}.json")
    if not oracle_dir or not os.path.isfile(path):
        return None
    try:
        with open(path) as f:
            o = json.load(f)
        total = float(o["surface_cells"])
        seen = float(o["start_scan_cells"])
        xs, ys = [0.0], [100.0 * seen / total]
        for view in o["tour"]:
            seen += float(view["new_cells"])
            xs.append(float(view["path_m"]))
            ys.append(100.0 * seen / total)
    except (OSError, ValueError, KeyError, TypeError, ZeroDivisionError) as e:
        raise hp.DataError(f"{path}: not a harmex oracle --json file ({e})")
    return np.asarray(xs), np.asarray(ys)


def plot_coverage(bench, runs, worlds, planners, oracle_dir=""):
    n = len(worlds)
    ncols = min(3, n)
    nrows = int(math.ceil(n / ncols))
    fig, axes = plt.subplots(nrows, ncols, figsize=(5.6 * ncols + 0.6, 4.4 * nrows + 1.0),
                             squeeze=False)
    fig.subplots_adjust(left=0.08 if ncols > 1 else 0.12, right=0.98, wspace=0.22,
                        hspace=0.42, top=1 - 0.95 / (4.4 * nrows + 1.0),
                        bottom=0.62 / (4.4 * nrows + 1.0))
    drew_any = False
    for wi, world in enumerate(worlds):
        ax = axes[wi // ncols][wi % ncols]
        curves = {}
        for run in runs:
            if run["world"] != world or run["dir"] is None:
                continue
            tr = hp.load_trace(run["dir"], PROG)
            if tr is None or len(tr["scan"]) == 0 or "surface_fraction" not in tr:
                continue
            L = tr["length_m"]
            cov = hp.as_percent(tr["surface_fraction"])
            ok = np.isfinite(L) & np.isfinite(cov)
            if ok.any():
                curves.setdefault(run["planner"], []).append((L[ok], cov[ok]))
        lmax = max((c[0][-1] for cs in curves.values() for c in cs), default=0.0)
        oracle = oracle_curve(oracle_dir, world)
        if oracle is not None:
            ax.step(oracle[0], oracle[1], where="post", color="k", lw=1.6, ls="--",
                    label=f"oracle tour ({oracle[0][-1]:.0f} m, {len(oracle[0]) - 1} views)")
            lmax = max(lmax, float(oracle[0][-1]))
        grid = np.linspace(0.0, max(lmax, 1e-6), 400)
        for planner in planners:
            if planner not in curves:
                continue
            col = hp.planner_colour(planner, planners)
            ys = []
            for L, cov in curves[planner]:
                order = np.argsort(L, kind="stable")
                L, cov = L[order], cov[order]
                # After its last scan a run's coverage stays where it ended.
                ys.append(np.interp(grid, L, cov, left=cov[0], right=cov[-1]))
            ys = np.asarray(ys)
            k = len(ys)
            ax.plot(grid, np.median(ys, axis=0), color=col, lw=2.2,
                    label=f"{planner} (median of {k} run{'s' if k != 1 else ''})")
            if k > 1:
                ax.fill_between(grid, np.percentile(ys, 10, axis=0),
                                np.percentile(ys, 90, axis=0), color=col, alpha=0.18, lw=0)
            ends = np.array([[L[-1], cov[-1]] for L, cov in curves[planner]])
            ax.plot(ends[:, 0], ends[:, 1], "o", color=col, markeredgecolor="k",
                    markeredgewidth=0.6, markersize=5.5, zorder=5)
            drew_any = True
        ax.set_title(world)
        ax.set_xlabel("path length (m)")
        ax.set_ylabel("surface explored (%)")
        ax.set_xlim(0, max(lmax, 1.0) * 1.02)
        ax.set_ylim(0, 104)
        ax.grid(True, color="0.9", lw=0.8)
        ax.set_axisbelow(True)
        if curves:
            handles, labels = ax.get_legend_handles_labels()
            handles.append(Patch(facecolor="0.5", alpha=0.25, label="10-90 % of runs"))
            handles.append(Line2D([], [], marker="o", color="0.5", markeredgecolor="k",
                                  markeredgewidth=0.6, linestyle="none", label="a run ends"))
            ax.legend(handles=handles, loc="lower right")
        else:
            ax.text(0.5, 0.5, "no traces", transform=ax.transAxes, ha="center", va="center",
                    color="0.4")
    for wi in range(n, nrows * ncols):
        axes[wi // ncols][wi % ncols].set_visible(False)
    if not drew_any:
        hp.warn(PROG, "no run has a trace.csv with surface_fraction")
    fig.suptitle("Surface coverage against path length", fontsize=12.5)
    out = os.path.join(bench, "coverage_vs_path.png")
    hp.save(fig, out)
    return out


# ----------------------------------------------------------------------------- box plot


def plot_path_boxes(bench, runs, worlds, planners):
    """Path length per planner, one panel per world, over the runs that ended complete."""
    n = len(worlds)
    ncols = min(4, n)
    nrows = int(math.ceil(n / ncols))
    fig, axes = plt.subplots(nrows, ncols, figsize=(3.2 * ncols + 0.8, 3.6 * nrows + 0.9),
                             squeeze=False)
    fig.subplots_adjust(left=0.09 if ncols > 1 else 0.18, right=0.98, wspace=0.35,
                        hspace=0.55, top=1 - 0.8 / (3.6 * nrows + 0.9),
                        bottom=0.9 / (3.6 * nrows + 0.9))
    drew_any = False
    for wi, world in enumerate(worlds):
        ax = axes[wi // ncols][wi % ncols]
        data, names, colours = [], [], []
        for planner in planners:
            v = [value(r, "path_length_m") for r in runs
                 if r["world"] == world and r["planner"] == planner
                 and (r["row"].get("termination") or r["metrics"].get("termination")) == "complete"]
            v = [x for x in v if math.isfinite(x)]
            if v:
                data.append(v)
                names.append(f"{planner}\n(n={len(v)})")
                colours.append(hp.planner_colour(planner, planners))
        if data:
            box = ax.boxplot(data, widths=0.55, patch_artist=True, showfliers=False,
                             medianprops={"color": "k", "lw": 1.6})
            for patch, col in zip(box["boxes"], colours):
                patch.set_facecolor(col)
                patch.set_alpha(0.35)
            for i, (v, col) in enumerate(zip(data, colours)):
                # A fixed spread of the dots across the box (no random jitter: the same
                # figure every time).
                offsets = np.linspace(-0.18, 0.18, len(v)) if len(v) > 1 else np.zeros(1)
                ax.plot(i + 1 + offsets, v, "o", color=col, markeredgecolor="k",
                        markeredgewidth=0.5, markersize=4.5, zorder=5)
            ax.set_xticks(range(1, len(names) + 1))
            ax.set_xticklabels(names, fontsize=8.5)
            drew_any = True
        else:
            ax.text(0.5, 0.5, "no complete runs", transform=ax.transAxes, ha="center",
                    va="center", color="0.4")
            ax.set_xticks([])
        ax.set_title(world)
        ax.set_ylabel("path length (m)")
        ax.set_ylim(bottom=0)
        ax.grid(True, axis="y", color="0.9", lw=0.8)
        ax.set_axisbelow(True)
    for wi in range(n, nrows * ncols):
        axes[wi // ncols][wi % ncols].set_visible(False)
    if not drew_any:
        hp.warn(PROG, "no run ended complete: the box plot is empty")
    fig.suptitle("Path length of the runs that ended complete", fontsize=12.5)
    out = os.path.join(bench, "path_length_box.png")
    hp.save(fig, out)
    return out


# ----------------------------------------------------------------------------- paths


def plot_paths(bench, runs, world, planners):
    wr = [r for r in runs if r["world"] == world and r["dir"] is not None]
    if not wr:
        hp.warn(PROG, f"{world}: no run folders, paths_{world}.png not drawn")
        return None
    # The first start and seed every planner ran (in runs.csv's order); else each
    # planner's first run.
    have = {}
    for r in wr:
        have.setdefault(r["planner"], []).append(r)
    pair = lambda r: (r["start"], r["seed"])  # noqa: E731
    common = set.intersection(*(set(pair(r) for r in rs) for rs in have.values()))
    first = next((pair(r) for r in wr if pair(r) in common), None)
    chosen = []
    for p in planners:
        if p not in have:
            continue
        pick = [r for r in have[p] if pair(r) == first] if first else have[p]
        chosen.append(pick[0])
    if first:
        starts = len(set(r["start"] for r in wr))
        seed_note = f"seed {first[1]}" + (" from one of the starts" if starts > 1 else "")
    else:
        seed_note = "first run of each planner"

    data = []
    for r in chosen:
        path = hp.load_path(r["dir"], PROG)
        cloud = hp.load_cloud(r["dir"], PROG)
        data.append((r, path, cloud))
    lo = np.full(3, np.inf)
    hi = np.full(3, -np.inf)
    for r, path, cloud in data:
        l, h = hp.bounds_of(r["metrics"], cloud, path)
        lo, hi = np.minimum(lo, l), np.maximum(hi, h)
    cell = value(chosen[0], "resolution_m")
    cell = cell if math.isfinite(cell) and cell > 0 else 0.2
    ext = hi - lo
    pad = max(cell, 0.02 * float(max(ext[0], ext[1])))
    pw_m, ph_m = ext[0] + 2 * pad, ext[1] + 2 * pad
    lmax = max([float(p["length_m"][-1]) for _, p, _ in data
                if p is not None and len(p["length_m"])] or [1e-6])
    norm = mcolors.Normalize(0.0, max(lmax, 1e-6))

    # Panels side by side like Fig. 4 (a), (b); a world much wider than deep would make
    # them flat strips, so those are stacked in a column instead.
    n = len(data)
    gap_x, gap_y = 0.75, 0.95
    s_row = min((13.5 - gap_x * (n - 1)) / (n * pw_m), 6.0 / ph_m, 6.0 / pw_m)
    s_col = min(9.0 / pw_m, (10.5 - gap_y * (n - 1)) / (n * ph_m), 6.0 / ph_m)
    if s_row * ph_m >= 2.8 or s_row >= s_col:
        s, ncols, nrows = s_row, n, 1
    else:
        s, ncols, nrows = s_col, 1, n
    pw, ph = pw_m * s, ph_m * s
    left, right, top, bottom = 0.75, 1.3, 1.05, 0.95
    fig_w = left + ncols * pw + (ncols - 1) * gap_x + right
    fig_h = top + nrows * ph + (nrows - 1) * gap_y + bottom
    fig = plt.figure(figsize=(fig_w, fig_h))
    lc = None
    for k, (r, path, cloud) in enumerate(data):
        ci, ri = k % ncols, k // ncols
        x0 = left + ci * (pw + gap_x)
        y0 = fig_h - top - (ri + 1) * ph - ri * gap_y
        ax = fig.add_axes([x0 / fig_w, y0 / fig_h, pw / fig_w, ph / fig_h])
        hp.draw_occupied(ax, cloud, 0, 1, lo, hi, cell)
        arrow = hp.arrow_length(lo, hi, cell)
        lc = hp.draw_path(ax, path, 0, 1, norm, arrow) or lc
        hp.set_limits(ax, lo, hi, 0, 1, pad)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        L = value(r, "path_length_m")
        scans = value(r, "scans")
        cov = value(r, "explored_surface_fraction")
        term = r["row"].get("termination") or r["metrics"].get("termination") or "?"
        title = f"{r['planner']}" + (f" (seed {r['seed']})" if not first else "")
        scan_text = hp.plural(None if math.isnan(scans) else scans, "scan")
        title += f"\n{hp.fmt_num(L, ' m')},  {scan_text}"
        if math.isfinite(cov):
            title += f"\n{hp.fmt_percent(hp.as_percent([cov])[0])} surface"
        title += f",  {term}"
        ax.set_title(title, color=hp.planner_colour(r["planner"], planners), fontsize=10.5)
    if lc is not None:
        cax = fig.add_axes([(fig_w - right + 0.3) / fig_w,
                            (fig_h - top - nrows * ph - (nrows - 1) * gap_y) / fig_h,
                            0.16 / fig_w, (nrows * ph + (nrows - 1) * gap_y) / fig_h])
        fig.colorbar(lc, cax=cax, label="path length (m)")
    fig.legend(handles=hp.path_legend_handles(any(len(c) for _, _, c in data)),
               loc="lower center", ncol=5, bbox_to_anchor=(0.5, 0.01), frameon=False)
    fig.suptitle(f"{world}  —  paths of {n} planner{'s' if n != 1 else ''}, {seed_note}, "
                 "top view", fontsize=12.5, y=1 - 0.18 / fig_h, va="top")
    out = os.path.join(bench, f"paths_{safe_name(world)}.png")
    hp.save(fig, out)
    return out


def safe_name(s):
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in s)


if __name__ == "__main__":
    sys.exit(hp.run_main(PROG, main, sys.argv[1:]))
