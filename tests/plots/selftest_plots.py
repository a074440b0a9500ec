#!/usr/bin/python3
"""Self-test of plot_run.py and plot_bench.py on folders the real harmex writes.

usage: selftest_plots.py HARMEX SCRIPTS [--keep DIR]

HARMEX is the built harmex binary, SCRIPTS the folder with plot_run.py, plot_bench.py and
harmex_plotlib.py (CMake passes both). In a temporary folder (or DIR, kept) it runs
`harmex explore` on tests/data/tiny_room.yaml: a 3D run with field snapshots, a 2D run with
snapshots, and a run of a single scan without any; a copy of the 3D run with its data cut
away (header-only path.csv and trace.csv, no cloud, snapshots whose phi has no domain); and
a small `harmex bench` (two worlds x three planners x two drawn starts). Runs both plot scripts and
checks each PNG: PNG signature, IHDR width and height >= 400 px, read back by matplotlib and
not one flat colour, plus the colours each figure must contain (the frontier red of
Fig. 2(c), the start and end markers), taken from harmex_plotlib. Usage errors of the plot
scripts must exit 2 with one stderr line.
Exit status 0 when every check passes, 1 otherwise, 2 for a bad command line.
"""

import csv
import glob
import os
import shutil
import struct
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
TINY_ROOM = os.path.join(os.path.dirname(HERE), "data", "tiny_room.yaml")
USAGE = "selftest_plots.py HARMEX SCRIPTS [--keep DIR]"

# The bench: a 3D world from the tests and a shipped 2D one, every planner, two starts.
BENCH_WORLDS = (TINY_ROOM, "office")
BENCH_WORLD_NAMES = ("tiny_room", "office")
BENCH_PLANNERS = "harmonic,frontier,nearest-frontier"
BENCH_SEEDS = 1
BENCH_STARTS = 2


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
    flat = img[:, :, :3].reshape(-1, 3)
    q = (flat * 255).round().astype(np.uint32)
    colours = np.unique((q[:, 0] << 16) | (q[:, 1] << 8) | q[:, 2])
    chk.check(len(colours) >= 32, f"{name}: only {len(colours)} distinct colours")
    not_white = float(np.mean(flat.min(axis=1) < 0.96))
    chk.check(not_white > min_ink, f"{name}: {100 * not_white:.1f} % of pixels are not white")
    for what, c, frac in must_have:
        got = colour_fraction(img, c)
        chk.check(got >= frac, f"{name}: {what} covers {100 * got:.3f} % of pixels, want >= "
                               f"{100 * frac:.3f} %")


def run(argv, env):
    p = subprocess.run(argv, capture_output=True, text=True, env=env, timeout=300)
    return p.returncode, p.stdout, p.stderr


def check_gradient(chk, plot_run):
    """plot_run's masked gradient reproduces a linear phi exactly, also at the domain's edge,
    and is 0 across a cell walled on both sides (zero Neumann)."""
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


def explore(chk, harmex, out, env, *flags):
    """One `harmex explore` run of tiny_room into out; False if it failed."""
    rc, _, err = run([harmex, "explore", "--world", TINY_ROOM, "--quiet", "--out", out,
                      *flags], env)
    chk.check(rc == 0, f"harmex explore {' '.join(flags)}: exit {rc}: {err.strip()}")
    return rc == 0


def snapshot_tags(run_dir):
    """The KKK of each snapshots/snapshot_KKK.json: plot_run draws field_KKK.png for each."""
    names = glob.glob(os.path.join(run_dir, "snapshots", "snapshot_[0-9][0-9][0-9].json"))
    return sorted(os.path.basename(n)[len("snapshot_"):-len(".json")] for n in names)


def cut_data(run_dir):
    """Turns a real run folder into a degenerate one: path.csv and trace.csv keep only their
    header, cloud.ply is gone, and every snapshot's phi is NaN (no domain on the slice)."""
    for name in ("path.csv", "trace.csv"):
        p = os.path.join(run_dir, name)
        with open(p) as f:
            header = f.readline()
        with open(p, "w") as f:
            f.write(header)
    os.remove(os.path.join(run_dir, "cloud.ply"))
    for p in glob.glob(os.path.join(run_dir, "snapshots", "snapshot_*_phi.csv")):
        with open(p) as f:
            rows = [line.count(",") + 1 for line in f if line.strip()]
        with open(p, "w") as f:
            f.writelines(",".join(["nan"] * n) + "\n" for n in rows)


def bench(chk, harmex, out, env):
    """A small `harmex bench`; True if every run ran."""
    rc, _, err = run([harmex, "bench", "--worlds", *BENCH_WORLDS, "--planners", BENCH_PLANNERS,
                      "--starts", str(BENCH_STARTS), "--seeds", str(BENCH_SEEDS),
                      "--max-scans", "6", "--jobs", "2",
                      "--out", out], env)
    chk.check(rc == 0, f"harmex bench: exit {rc}: {err.strip()}")
    runs_csv = os.path.join(out, "runs.csv")
    if not os.path.isfile(runs_csv):
        chk.check(False, "harmex bench wrote no runs.csv")
        return False
    with open(runs_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    want = len(BENCH_WORLDS) * len(BENCH_PLANNERS.split(",")) * BENCH_STARTS * BENCH_SEEDS
    chk.check(len(rows) == want and all(r["status"] == "ok" for r in rows),
              f"runs.csv: {len(rows)} rows, statuses {sorted({r['status'] for r in rows})}")
    return rc == 0


def colours():
    """The figure colours the checks look for, from harmex_plotlib (imported, not copied)."""
    import harmex_plotlib as hp
    import matplotlib.colors as mcolors

    return {
        "start": mcolors.to_rgb(hp.START_STYLE["markerfacecolor"]),
        "end": mcolors.to_rgb(hp.END_STYLE["markerfacecolor"]),
        "frontier": mcolors.to_rgb(hp.STATE_COLOURS[hp.FRONTIER]),
        "occupied": mcolors.to_rgb(hp.STATE_COLOURS[hp.OCCUPIED]),
    }


def check_run_figures(chk, plot_run_py, run_dir, fields, env, c):
    rc, _, err = run([sys.executable, plot_run_py, run_dir], env)
    chk.check(rc == 0, f"plot_run.py {os.path.basename(run_dir)}: exit {rc}: {err.strip()}")
    check_png(chk, os.path.join(run_dir, "paths.png"),
              [("start marker", c["start"], 2e-5), ("end marker", c["end"], 2e-5)])
    check_png(chk, os.path.join(run_dir, "coverage.png"))
    for tag in fields:
        check_png(chk, os.path.join(run_dir, f"field_{tag}.png"),
                  [("frontier red", c["frontier"], 1e-3), ("occupied grey", c["occupied"], 1e-3)])
    made = sorted(n for n in os.listdir(run_dir) if n.startswith("field_"))
    chk.check(made == [f"field_{t}.png" for t in fields],
              f"{os.path.basename(run_dir)}: field PNGs {made}, want one per snapshot {fields}")


def check_oracle_overlay(chk, harmex, scripts, bench_dir, env):
    """plot_bench.py --worlds tiny_room --oracle DIR: the oracle's tour drawn from a real
    `harmex oracle --json` (a cheap 2D one); a world or folder that is not there: exit 2."""
    oracle_dir = os.path.join(bench_dir, "oracle")
    os.makedirs(oracle_dir, exist_ok=True)
    rc, out, err = run([harmex, "oracle", "--world", TINY_ROOM, "--2d", "--ray-stride", "4",
                        "--view-spacing", "1.0", "--json"], env)
    chk.check(rc == 0, f"harmex oracle: exit {rc}: {err.strip()}")
    with open(os.path.join(oracle_dir, "tiny_room.json"), "w") as f:
        f.write(out)
    import matplotlib.image as mpimg

    png = os.path.join(bench_dir, "coverage_vs_path.png")
    plot_bench_py = os.path.join(scripts, "plot_bench.py")
    black = {}
    for extra in ([], ["--oracle", oracle_dir]):
        os.remove(png)
        rc, _, err = run([sys.executable, plot_bench_py, bench_dir, "--worlds", "tiny_room",
                          *extra], env)
        chk.check(rc == 0, f"plot_bench.py --worlds tiny_room {extra}: exit {rc}: {err.strip()}")
        check_png(chk, png)
        if os.path.isfile(png):
            black[bool(extra)] = colour_fraction(mpimg.imread(png), (0, 0, 0))
    if len(black) == 2:  # the text is black in both; the tour's line only with --oracle
        chk.check(black[True] > black[False] + 5e-4,
                  f"coverage_vs_path.png: black {100 * black[True]:.3f} % with the oracle, "
                  f"{100 * black[False]:.3f} % without")
    for args in (["--worlds", "nope"], ["--oracle", os.path.join(bench_dir, "nope")]):
        rc, _, err = run([sys.executable, plot_bench_py, bench_dir, *args], env)
        lines = [ln for ln in err.splitlines() if ln.strip()]
        chk.check(rc == 2 and len(lines) == 1, f"plot_bench.py {args}: exit {rc}, stderr {lines}")


def check_usage_errors(chk, scripts, root, env):
    """Usage errors: one line on stderr, exit status 2."""
    plot_run_py = os.path.join(scripts, "plot_run.py")
    plot_bench_py = os.path.join(scripts, "plot_bench.py")
    empty = os.path.join(root, "empty")
    os.makedirs(empty)
    nope = os.path.join(root, "nope")
    for script, args in ((plot_run_py, [nope]), (plot_run_py, [empty]), (plot_run_py, []),
                         (plot_bench_py, [nope]), (plot_bench_py, [empty])):
        rc, _, err = run([sys.executable, script, *args], env)
        lines = [ln for ln in err.splitlines() if ln.strip()]
        chk.check(rc == 2 and len(lines) == 1,
                  f"{os.path.basename(script)} {args}: exit {rc}, stderr {lines}")


def run_checks(chk, harmex, scripts, root, env):
    import plot_run

    check_gradient(chk, plot_run)
    c = colours()
    plot_run_py = os.path.join(scripts, "plot_run.py")
    runs = {
        "run3d": ("--max-scans", "8", "--snapshot-every", "3"),
        "run2d": ("--2d", "--max-scans", "6", "--snapshot-every", "4"),
        "run1scan": ("--max-scans", "1", "--snapshot-every", "0"),
    }
    for name, flags in runs.items():
        out = os.path.join(root, name)
        if not explore(chk, harmex, out, env, *flags):
            continue
        fields = snapshot_tags(out)
        chk.check(bool(fields) == (name != "run1scan"), f"{name}: snapshots {fields}")
        check_run_figures(chk, plot_run_py, out, fields, env, c)

    # Degenerate run: the 3D run with its data cut away; every figure is still drawn.
    bare = os.path.join(root, "run_bare")
    if os.path.isdir(os.path.join(root, "run3d")):
        shutil.copytree(os.path.join(root, "run3d"), bare,
                        ignore=shutil.ignore_patterns("*.png"))
        cut_data(bare)
        rc, _, err = run([sys.executable, plot_run_py, bare], env)
        chk.check(rc == 0, f"plot_run.py run_bare: exit {rc}: {err.strip()}")
        for f in ["paths.png", "coverage.png"] + [f"field_{t}.png" for t in snapshot_tags(bare)]:
            check_png(chk, os.path.join(bare, f), min_ink=0.01)

    bench_dir = os.path.join(root, "bench")
    if bench(chk, harmex, bench_dir, env):
        rc, _, err = run([sys.executable, os.path.join(scripts, "plot_bench.py"), bench_dir], env)
        chk.check(rc == 0, f"plot_bench.py: exit {rc}: {err.strip()}")
        check_png(chk, os.path.join(bench_dir, "coverage_vs_path.png"))
        check_png(chk, os.path.join(bench_dir, "path_length_box.png"))
        for w in BENCH_WORLD_NAMES:
            check_png(chk, os.path.join(bench_dir, f"paths_{w}.png"),
                      [("start marker", c["start"], 2e-5)])
        check_oracle_overlay(chk, harmex, scripts, bench_dir, env)

    check_usage_errors(chk, scripts, root, env)


def parse_args(argv):
    """(harmex, scripts, keep or None); None on a bad command line."""
    if len(argv) not in (2, 4) or (len(argv) == 4 and argv[2] != "--keep"):
        return None
    harmex, scripts = os.path.abspath(argv[0]), os.path.abspath(argv[1])
    if not os.access(harmex, os.X_OK) or not os.path.isfile(os.path.join(scripts, "plot_run.py")):
        return None
    return harmex, scripts, (argv[3] if len(argv) == 4 else None)


def main(argv):
    args = parse_args(argv)
    if args is None:
        print(f"selftest_plots.py: usage: {USAGE} (HARMEX an executable, SCRIPTS holding "
              "plot_run.py)", file=sys.stderr)
        return 2
    harmex, scripts, keep = args
    sys.path.insert(0, scripts)
    import matplotlib

    matplotlib.use("Agg")
    root = os.path.abspath(keep) if keep else tempfile.mkdtemp(prefix="harmex_plots_")
    if keep:
        shutil.rmtree(root, ignore_errors=True)
        os.makedirs(root)
    env = dict(os.environ)
    env.setdefault("MPLCONFIGDIR", os.path.join(root, ".mplconfig"))
    chk = Checker()
    try:
        run_checks(chk, harmex, scripts, root, env)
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
