#!/usr/bin/python3
"""Turns one `harmex explore` run folder into figures, written next to its data.

usage: plot_run.py RUN [--dpi N]

  RUN/paths.png       top and side views of the travelled path over the occupied cells,
                      scan poses with their view direction, start and end (the paper's
                      Fig. 4); a 2D run shows the top view alone, larger.
  RUN/coverage.png    surface and volume coverage and frontier cells left, against path
                      length and against scans (the "Explored" row of Table I over time).
  RUN/field_KKK.png   one per RUN/snapshots/snapshot_KKK.json: the direction of -grad phi
                      on a horizontal slice, coloured by log10 |grad phi|, over the cell
                      states, with the sensor and the chosen streamline (Fig. 2(c)).

A missing RUN or RUN/metrics.json is a usage error: one line on stderr, exit status 2. A
data file that cannot be read is reported the same way; the other figures are still drawn.
"""

import glob
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import harmex_plotlib as hp  # noqa: E402
from harmex_plotlib import FREE, FRONTIER, OCCUPIED, STATE_COLOURS, UNKNOWN  # noqa: E402
import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.patheffects as pe  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

PROG = "plot_run.py"
USAGE = "plot_run.py RUN [--dpi N]"

HATCH_COLOUR = "#c4c4d0"
STREAMLINE_COLOUR = "#ff9f1c"
# Arrow colours: viridis without its pale yellow end.
ARROW_CMAP = mcolors.LinearSegmentedColormap.from_list(
    "harmex_grad", plt.get_cmap("viridis")(np.linspace(0.0, 0.88, 256)))


def main(argv):
    parser = hp.OneLineArgParser(PROG, USAGE, {"dpi": (int, hp.DPI)})
    run_dir, opts = parser.parse(argv)
    if not os.path.isdir(run_dir):
        raise hp.UsageError(f"{run_dir}: no such run folder (usage: {USAGE})")
    metrics_path = os.path.join(run_dir, "metrics.json")
    if not os.path.isfile(metrics_path):
        raise hp.UsageError(f"{metrics_path}: missing; is {run_dir} a harmex run folder?")
    hp.DPI = max(30, opts["dpi"])
    hp.setup_style()
    metrics = hp.load_json(metrics_path)
    if not isinstance(metrics, dict):
        raise hp.DataError(f"{metrics_path}: expected a JSON object")

    # Each figure on its own: a bad file spoils only the figures that need it.
    errors = []
    jobs = [lambda: plot_paths(run_dir, metrics), lambda: plot_coverage(run_dir, metrics)]
    jobs += [lambda t=tag, p=jpath: plot_field(run_dir, metrics, t, p)
             for _, tag, jpath in snapshot_files(run_dir)]
    for job in jobs:
        try:
            print(job())
        except hp.DataError as e:
            errors.append(str(e))
    for e in errors:
        print(f"{PROG}: {e}", file=sys.stderr)
    return 2 if errors else 0


# ----------------------------------------------------------------------------- paths.png


def is_2d(metrics):
    return str(hp.metric(metrics, "mode", "3d")).lower() == "2d"


def suptitle(fig, metrics, extra=""):
    term = hp.metric(metrics, "termination", "?")
    line1 = f"{hp.metric(metrics, 'world', '?')}  —  {hp.metric(metrics, 'planner', '?')}, " \
            f"seed {hp.metric(metrics, 'seed', '?')}  —  {term}"
    if extra:
        line1 += f"  —  {extra}"
    parts = [f"path {hp.fmt_num(metrics.get('path_length_m'), ' m')}",
             hp.plural(metrics.get("scans"), "scan")]
    if metrics.get("explored_surface_fraction") is not None:
        parts.append("surface " + hp.fmt_percent(
            hp.as_percent([metrics["explored_surface_fraction"]])[0]))
    if metrics.get("explored_volume_fraction") is not None:
        parts.append("volume " + hp.fmt_percent(
            hp.as_percent([metrics["explored_volume_fraction"]])[0]))
    if metrics.get("frontier_cells_left") is not None:
        parts.append(f"{metrics['frontier_cells_left']} frontier cells left")
    fig.suptitle(line1 + "\n" + "   ·   ".join(parts), fontsize=11.5, y=0.985, va="top")


def plot_paths(run_dir, metrics):
    path = hp.load_path(run_dir, PROG)
    cloud = hp.load_cloud(run_dir, PROG)
    lo, hi = hp.bounds_of(metrics, cloud, path)
    cell = float(hp.metric(metrics, "resolution_m", 0.2) or 0.2)
    two_d = is_2d(metrics)
    lmax = float(path["length_m"][-1]) if path is not None and len(path["length_m"]) else 0.0
    norm = mcolors.Normalize(0.0, max(lmax, 1e-6))
    ext = hi - lo
    pad = max(cell, 0.02 * float(max(ext[0], ext[1])))

    # Panels: the top view (x, y) and, in 3D, a side view (h, z) where h is the longer
    # horizontal axis, at one metric scale so heights read against widths.
    panels = [(0, 1, "top view")]
    if not two_d:
        h = 0 if ext[0] >= ext[1] else 1
        other = "y" if h == 0 else "x"
        panels.append((h, 2, f"side view (looking along {other})"))
    widths = [ext[a0] + 2 * pad for a0, _, _ in panels]
    heights = [ext[a1] + 2 * pad for _, a1, _ in panels]

    # Layout in inches: panel area sized to ~1400x700 px (3D) or ~7 in tall (2D).
    left, gap, right, top, bottom = 0.8, 0.85, 1.25, 0.95, 0.9
    if two_d:
        avail_w, avail_h = 9.0, 6.2
    else:
        avail_w, avail_h = 11.67 - left - gap - right, 5.83 - top - bottom
    s = min(avail_w / sum(widths), avail_h / max(heights))
    pw = [w * s for w in widths]
    ph = [h * s for h in heights]
    natural_w = left + sum(pw) + gap * (len(panels) - 1) + right
    fig_w = max(natural_w, 7.5)
    fig_h = max(top + max(ph) + bottom, 4.5)
    fig = plt.figure(figsize=(fig_w, fig_h))
    x0 = left + (fig_w - natural_w) / 2
    lc = None
    for i, (a0, a1, title) in enumerate(panels):
        y0 = bottom + (max(ph) - ph[i]) / 2 if not two_d else bottom
        ax = fig.add_axes([x0 / fig_w, y0 / fig_h, pw[i] / fig_w, ph[i] / fig_h])
        x0 += pw[i] + gap
        hp.draw_occupied(ax, cloud, a0, a1, lo, hi, cell)
        arrow = hp.arrow_length(lo, hi, cell)
        lc = hp.draw_path(ax, path, a0, a1, norm, arrow) or lc
        hp.set_limits(ax, lo, hi, a0, a1, pad)
        ax.set_xlabel(f"{hp.AXIS_NAMES[a0]} (m)")
        ax.set_ylabel(f"{hp.AXIS_NAMES[a1]} (m)")
        ax.set_title(title)
        if path is None or len(path["xyz"]) == 0:
            ax.text(0.5, 0.5, "no path recorded", transform=ax.transAxes, ha="center",
                    va="center", color="0.4")
    if lc is not None:
        cax = fig.add_axes([(x0 - gap + 0.25) / fig_w, bottom / fig_h, 0.16 / fig_w,
                            max(ph) / fig_h])
        fig.colorbar(lc, cax=cax, label="path length (m)")
    fig.legend(handles=hp.path_legend_handles(len(cloud) > 0), loc="lower center", ncol=5,
               bbox_to_anchor=(0.5, 0.01), frameon=False)
    suptitle(fig, metrics)
    out = os.path.join(run_dir, "paths.png")
    hp.save(fig, out)
    return out


# ----------------------------------------------------------------------------- coverage.png


def plot_coverage(run_dir, metrics):
    trace = hp.load_trace(run_dir, PROG)
    fig, axes = plt.subplots(1, 2, figsize=(12.5, 5.0))
    fig.subplots_adjust(left=0.07, right=0.92, top=0.80, bottom=0.13, wspace=0.42)
    empty = trace is None or len(trace["scan"]) == 0
    for k, (ax, xkey, xlabel) in enumerate(zip(
            axes, ("length_m", "scan"), ("path length (m)", "scans taken"))):
        if empty:
            ax.text(0.5, 0.5, "no scans in trace.csv" if trace is not None else
                    "no trace.csv", transform=ax.transAxes, ha="center", va="center",
                    color="0.4")
            ax.set_xlabel(xlabel)
            continue
        x = trace[xkey]
        few = len(x) <= 25
        mk = dict(marker="o", markersize=4 if len(x) > 1 else 7) if few else {}
        handles = []
        if "surface_fraction" in trace:
            handles += ax.plot(x, hp.as_percent(trace["surface_fraction"]), color="#1f4e9c",
                               lw=2.2, label="surface explored", **mk)
        if "volume_fraction" in trace:
            handles += ax.plot(x, hp.as_percent(trace["volume_fraction"]), color="#5fa2dd",
                               lw=1.8, ls="--", label="volume explored", **mk)
        ax.set_ylim(0, 104)
        ax.set_ylabel("explored (%)")
        ax.set_xlabel(xlabel)
        ax.grid(True, color="0.9", lw=0.8)
        ax.set_axisbelow(True)
        if "frontier_cells" in trace:
            tw = ax.twinx()
            handles += tw.plot(x, trace["frontier_cells"], color=STATE_COLOURS[FRONTIER], lw=1.6,
                               label="frontier cells", **mk)
            fmax = np.nanmax(trace["frontier_cells"]) if len(x) else 0
            tw.set_ylim(0, max(1.0, 1.08 * fmax if math.isfinite(fmax) else 1.0))
            tw.set_ylabel("frontier cells", color="#b01010")
            tw.tick_params(axis="y", colors="#b01010")
        xmax = float(np.nanmax(x)) if np.isfinite(x).any() else 1.0
        if xkey == "length_m":
            # A small margin left of 0, so the first scan's marker is off the spine.
            span = max(xmax, 1.0)
            ax.set_xlim(-0.015 * span, 1.03 * span)
        else:
            ax.set_xlim(0.5, max(xmax, 1.0) + 0.5)
            ax.xaxis.set_major_locator(MaxNLocator(integer=True, min_n_ticks=1))
        if k == 0 and handles:
            ax.legend(handles=handles, loc="center right")
    axes[0].set_title("against path length")
    axes[1].set_title("against scans")
    suptitle(fig, metrics, "coverage")
    out = os.path.join(run_dir, "coverage.png")
    hp.save(fig, out)
    return out


# ----------------------------------------------------------------------------- field_KKK.png


def masked_gradient(phi, cell_m):
    """d phi / dx, d phi / dy on the slice, using only cells inside the domain.

    np.gradient's central difference where both neighbours are in the domain, a one-sided
    one next to the domain's edge, and 0 across a cell walled on both sides (the zero
    Neumann condition of Eq. (5)); NaN outside the domain.
    """
    ok = np.isfinite(phi)
    p = np.where(ok, phi, 0.0)
    grads = []
    for axis in (1, 0):  # x runs along columns, y along rows
        g_central = np.gradient(p, cell_m, axis=axis)
        fwd = np.zeros_like(p)
        bwd = np.zeros_like(p)
        okf = np.zeros_like(ok)
        okb = np.zeros_like(ok)
        sl_hi = [slice(None)] * 2
        sl_lo = [slice(None)] * 2
        sl_hi[axis] = slice(1, None)
        sl_lo[axis] = slice(None, -1)
        sl_hi, sl_lo = tuple(sl_hi), tuple(sl_lo)
        fwd[sl_lo] = (p[sl_hi] - p[sl_lo]) / cell_m
        okf[sl_lo] = ok[sl_hi] & ok[sl_lo]
        bwd[sl_hi] = (p[sl_hi] - p[sl_lo]) / cell_m
        okb[sl_hi] = ok[sl_hi] & ok[sl_lo]
        # np.gradient's one-sided edges already match fwd/bwd; interior needs both sides.
        g = np.where(okf & okb, g_central, np.where(okf, fwd, np.where(okb, bwd, 0.0)))
        grads.append(np.where(ok, g, np.nan))
    return grads[0], grads[1]


def state_image(state, upsample):
    """RGB image of the cell states, unknown hatched with thin diagonal lines."""
    ny, nx = state.shape
    rgb = np.ones((ny, nx, 3))
    for s, c in STATE_COLOURS.items():
        rgb[state == s] = mcolors.to_rgb(c)
    rgb[(state < 0) | (state > 3)] = mcolors.to_rgb(STATE_COLOURS[UNKNOWN])
    big = np.repeat(np.repeat(rgb, upsample, axis=0), upsample, axis=1)
    unk = np.repeat(np.repeat((state == UNKNOWN) | (state < 0) | (state > 3), upsample,
                              axis=0), upsample, axis=1)
    j, i = np.mgrid[0:ny * upsample, 0:nx * upsample]
    period = max(4, int(round(upsample * 1.5)))
    stripe = ((i + j) % period) == 0
    big[unk & stripe] = mcolors.to_rgb(HATCH_COLOUR)
    return big


def snapshot_files(run_dir):
    found = []
    for p in glob.glob(os.path.join(run_dir, "snapshots", "snapshot_*.json")):
        m = re.match(r"snapshot_(\d+)\.json$", os.path.basename(p))
        if m:
            found.append((int(m.group(1)), m.group(1), p))
    return sorted(found)


def plot_field(run_dir, metrics, tag, jpath):
    snap = hp.load_json(jpath)
    base = jpath[: -len(".json")]
    try:
        nx, ny = int(snap["nx"]), int(snap["ny"])
        cell = float(snap["cell_m"])
        x0, y0 = (float(v) for v in snap["origin_m"][:2])
    except (KeyError, TypeError, ValueError, IndexError) as e:
        raise hp.DataError(f"{jpath}: needs nx, ny, cell_m and origin_m [x0, y0] ({e})")
    if nx < 1 or ny < 1 or not cell > 0:
        raise hp.DataError(f"{jpath}: nx, ny must be >= 1 and cell_m > 0")
    phi = hp.read_grid_csv(base + "_phi.csv", (ny, nx))
    state_path = base + "_state.csv"
    if os.path.isfile(state_path):
        state = np.nan_to_num(hp.read_grid_csv(state_path, (ny, nx)), nan=0).astype(int)
    else:
        hp.warn(PROG, f"{state_path} is missing: cell states inferred from phi")
        state = np.where(np.isfinite(phi), np.where(phi == 0, FRONTIER, FREE), UNKNOWN)
    streamline = None
    sl_path = base + "_streamline.csv"
    if os.path.isfile(sl_path):
        c = hp.read_columns(sl_path, required=("x", "y"))
        if len(c["x"]):
            streamline = np.stack([c["x"], c["y"]], axis=1)
    # View: the known part of the slice (plus a margin of unknown), so an early snapshot in
    # a big world is not a speck in the middle of hatching.
    known = (state != UNKNOWN) | np.isfinite(phi)
    i0, i1, j0, j1 = 0, nx, 0, ny
    if known.any():
        jj, ii = np.nonzero(known)
        m = max(4, int(round(0.06 * max(nx, ny))))
        i0, i1 = max(0, ii.min() - m), min(nx, ii.max() + 1 + m)
        j0, j1 = max(0, jj.min() - m), min(ny, jj.max() + 1 + m)
    view = [x0 + i0 * cell, x0 + i1 * cell, y0 + j0 * cell, y0 + j1 * cell]
    ex, ey = view[1] - view[0], view[3] - view[2]
    vx = int(round(ex / cell))
    vy = int(round(ey / cell))

    # Layout in inches: the slice at equal aspect, colour bar to its right, legend below.
    s = min(7.6 / ex, 6.0 / ey)
    pw, ph = ex * s, ey * s
    left, right, top, bottom = 0.8, 1.5, 0.95, 1.25
    fig_w, fig_h = max(left + pw + right, 6.5), top + ph + bottom
    fig = plt.figure(figsize=(fig_w, fig_h))
    ax = fig.add_axes([left / fig_w, bottom / fig_h, pw / fig_w, ph / fig_h])
    up = int(np.clip(round(900 / max(vx, vy)), 1, 12))
    ax.imshow(state_image(state[j0:j1, i0:i1], up), origin="lower", extent=view,
              interpolation="nearest", zorder=0)

    gx, gy = masked_gradient(phi, cell)
    mag = np.hypot(gx, gy)
    good = np.isfinite(mag) & (mag > 0)
    qv = None
    if good.any():
        # One arrow per stride x stride block, about 40 across the long side; arrows all the
        # same length so the direction shows where |grad phi| is tiny (far from the sensor).
        stride = max(1, int(round(max(vx, vy) / 42)))
        off = stride // 2
        jj, ii = np.mgrid[j0 + off:j1:stride, i0 + off:i1:stride]
        sel = good[jj, ii]
        jj, ii = jj[sel], ii[sel]
        xs = x0 + (ii + 0.5) * cell
        ys = y0 + (jj + 0.5) * cell
        u = -gx[jj, ii] / mag[jj, ii]
        v = -gy[jj, ii] / mag[jj, ii]
        logm = np.log10(mag[jj, ii])
        lo_c, hi_c = np.percentile(np.log10(mag[good]), [2, 99.5])
        if hi_c - lo_c < 1e-9:
            lo_c, hi_c = lo_c - 0.5, hi_c + 0.5
        alen = 0.78 * stride * cell
        qv = ax.quiver(xs, ys, u * alen, v * alen, logm, cmap=ARROW_CMAP,
                       norm=mcolors.Normalize(lo_c, hi_c), angles="xy", scale_units="xy",
                       scale=1.0, pivot="mid", width=0.0028, headwidth=3.6, headlength=4.0,
                       headaxislength=3.6, zorder=2)
    if streamline is not None:
        ax.plot(streamline[:, 0], streamline[:, 1], color=STREAMLINE_COLOUR, lw=3.4,
                solid_capstyle="round", zorder=4,
                path_effects=[pe.Stroke(linewidth=5.6, foreground="k"), pe.Normal()])
        ax.plot(streamline[-1, 0], streamline[-1, 1], marker="*", markersize=15,
                color=STREAMLINE_COLOUR, markeredgecolor="k", markeredgewidth=1.0, zorder=5)
    sensor = snap.get("sensor")
    if isinstance(sensor, (list, tuple)) and len(sensor) >= 2:
        ax.plot(float(sensor[0]), float(sensor[1]), "o", markersize=11, color="k",
                markeredgecolor="w", markeredgewidth=1.5, zorder=6)
    ax.set_xlim(view[0], view[1])
    ax.set_ylim(view[2], view[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    if qv is not None:
        cax = fig.add_axes([(left + pw + 0.25) / fig_w, bottom / fig_h, 0.16 / fig_w,
                            ph / fig_h])
        fig.colorbar(qv, cax=cax, label=r"$\log_{10}\,|\nabla\phi|$  (1/m)")
    else:
        ax.text(0.5, 0.5, "phi has no gradient in this slice", transform=ax.transAxes,
                ha="center", va="center", color="0.3")

    handles = [
        Patch(facecolor=STATE_COLOURS[FREE], edgecolor="0.5", label="free"),
        Patch(facecolor=STATE_COLOURS[UNKNOWN], edgecolor="0.5", hatch="////",
              label="unknown"),
        Patch(facecolor=STATE_COLOURS[OCCUPIED], edgecolor="0.5", label="occupied"),
        Patch(facecolor=STATE_COLOURS[FRONTIER], edgecolor="0.5", label=r"frontier ($\phi$=0)"),
        Line2D([], [], marker=r"$\rightarrow$", color=ARROW_CMAP(0.45), markersize=13,
               linestyle="none", label=r"direction of $-\nabla\phi$"),
        Line2D([], [], marker="o", markersize=10, color="k", markeredgecolor="w",
               linestyle="none", label=r"sensor ($\phi$=1)"),
        Line2D([], [], color=STREAMLINE_COLOUR, lw=3.4, label="chosen streamline",
               path_effects=[pe.Stroke(linewidth=5.6, foreground="k"), pe.Normal()]),
    ]
    fig.legend(handles=handles, loc="lower center", ncol=4, bbox_to_anchor=(0.5, 0.005),
               frameon=False, handlelength=2.0, columnspacing=1.4)

    scan = snap.get("scan", int(tag))
    mode = str(snap.get("mode", hp.metric(metrics, "mode", "3d"))).lower()
    where = "the 2D map" if mode == "2d" else f"slice z = {hp.fmt_num(snap.get('z_m'), ' m', 2)}"
    fig.suptitle(f"{hp.metric(metrics, 'world', '?')}  —  {hp.metric(metrics, 'planner', '?')}, "
                 f"seed {hp.metric(metrics, 'seed', '?')}  —  scan {scan}\n"
                 rf"harmonic field: $-\nabla\phi$ on {where}", fontsize=11.5, y=0.985,
                 va="top")
    out = os.path.join(run_dir, f"field_{tag}.png")
    hp.save(fig, out)
    return out


if __name__ == "__main__":
    sys.exit(hp.run_main(PROG, main, sys.argv[1:]))
