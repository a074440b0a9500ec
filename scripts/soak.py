#!/usr/bin/python3
"""The soak (issue #19): explore generated worlds of every kind with every planner, 2D and 3D,
several seeds, and check each run against the true world.

Each run is `harmex explore` on a world from `harmex world generate` (the CLI is the
interface), once with OMP_NUM_THREADS=1 and once with 2; build/bin/harmex_soak_check
(tests/soak/checker) measures the first against the world. A run passes when
- it ends `complete` with at least --min-coverage (0.99) of the observable surface held
  occupied (the checker's observable_fraction: the surface cells some candidate view of the
  offline oracle sees; metrics.json's explored_surface_fraction counts every surface cell),
  or `unreachable_frontiers` with none of its given-up cells (given_up_cells.csv) still
  unknown and observable;
- not `max_scans` (nor a time limit or a crash);
- no path.csv sample lies inside a true solid;
- its metrics.json with 1 and with 2 threads are the same, time_s* keys aside.

Writes OUT/soak.md (the table: kind x planner x mode), OUT/soak.csv (one row per run) and
OUT/failures.md (each failed run with the command that reproduces it); exits 1 if any run
failed. Python's standard library only.
"""

import argparse
import concurrent.futures
import csv
import json
import os
import re
import shlex
import subprocess
import sys
import time
from collections import OrderedDict, defaultdict

KINDS = ["rooms", "maze", "cave", "hall", "corridors", "outdoor"]
# Small worlds (the generator's minimum footprint is 4 m, height 2 m, outdoor 3 m), so a run
# takes seconds; rooms is tall enough for two floors and the shaft between them.
SIZES = {
    "rooms": (6.0, 6.0, 5.0),
    "maze": (6.0, 6.0, 2.4),
    "cave": (6.0, 6.0, 3.2),
    "hall": (6.0, 6.0, 2.4),
    "corridors": (7.0, 6.0, 2.4),
    "outdoor": (7.0, 7.0, 4.0),
}


def planner_names(harmex):
    """The planners `harmex explore --help` lists (plan::planner_names())."""
    text = subprocess.run([harmex, "explore", "--help"], capture_output=True, text=True,
                          check=True).stdout
    match = re.search(r"One of:((?:\s+[a-z][a-z-]*)+)", text)
    if not match:
        raise SystemExit("soak: no planner list ('One of: ...') in harmex explore --help")
    return match.group(1).split()


def run_logged(cmd, env=None, timeout=None):
    """Runs cmd; returns (exit code, seconds, output tail). A timeout is exit code 124."""
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=timeout)
        code, out = p.returncode, (p.stdout + p.stderr)[-2000:]
    except subprocess.TimeoutExpired:
        code, out = 124, "timed out"
    return code, time.monotonic() - t0, out


def comparable(metrics):
    """metrics.json without its timings (time_s and any time_s* key)."""
    return {k: v for k, v in metrics.items() if not k.startswith("time_s")}


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--harmex", default="build/bin/harmex")
    ap.add_argument("--checker", default="build/bin/harmex_soak_check")
    ap.add_argument("--out", default="build/soak")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--kinds", nargs="+", default=KINDS)
    ap.add_argument("--planners", nargs="+", help="default: every planner harmex lists")
    ap.add_argument("--modes", nargs="+", default=["2d", "3d"], choices=["2d", "3d"])
    ap.add_argument("--seeds", nargs="+", type=int, default=[1, 2, 3])
    ap.add_argument("--size-scale", type=float, default=1.0,
                    help="scale every kind's footprint (x, y) by this")
    ap.add_argument("--max-scans", type=int, default=1000,
                    help="a run this long on a world this small is a loop (failure)")
    ap.add_argument("--run-timeout", type=float, default=900.0)
    ap.add_argument("--min-coverage", type=float, default=0.99)
    ap.add_argument("--thread-pairs", choices=["all", "first"], default="all",
                    help="rerun every run with 2 threads, or only the first")
    ap.add_argument("--reuse", action="store_true",
                    help="keep the run folders OUT/runs already holds (check them again)")
    ap.add_argument("--slice", action="store_true",
                    help="make test's slice: maze and hall, every planner, 2D and 3D, seed 1, "
                         "small footprint, one 1-vs-2-thread pair")
    args = ap.parse_args()
    if args.slice:
        args.kinds, args.seeds, args.size_scale, args.thread_pairs = (
            ["maze", "hall"], [1], 0.75, "first")

    harmex = os.path.abspath(args.harmex)
    checker = os.path.abspath(args.checker)
    out = os.path.abspath(args.out)
    planners = args.planners or planner_names(harmex)
    os.makedirs(os.path.join(out, "worlds"), exist_ok=True)

    # The worlds.
    worlds = OrderedDict()
    for kind in args.kinds:
        sx, sy, sz = SIZES[kind]
        size = [max(4.0, sx * args.size_scale), max(4.0, sy * args.size_scale), sz]
        for seed in args.seeds:
            path = os.path.join(out, "worlds", f"{kind}-{seed}.yaml")
            cmd = [harmex, "world", "generate", "--kind", kind, "--seed", str(seed), "--size",
                   *[f"{v:g}" for v in size], "--out", path]
            code, _, tail = run_logged(cmd)
            if code != 0:
                raise SystemExit(f"soak: {shlex.join(cmd)} failed:\n{tail}")
            worlds[(kind, seed)] = (path, cmd)

    # The runs: (kind, planner, mode, seed) with 1 thread, and its 2-thread twin.
    runs = []
    for (kind, seed), (world, _) in worlds.items():
        for planner in planners:
            for mode in args.modes:
                name = f"{kind}-{seed}-{planner}-{mode}"
                runs.append({"kind": kind, "seed": seed, "planner": planner, "mode": mode,
                             "world": world, "name": name})
    jobs = []
    # "first" pairs the first 3D run (OpenMP splits the 3D solves and casts the most).
    paired = next((i for i, r in enumerate(runs) if r["mode"] == "3d"), 0)
    for i, r in enumerate(runs):
        threads = [1, 2] if args.thread_pairs == "all" or i == paired else [1]
        for t in threads:
            d = os.path.join(out, "runs", f"{r['name']}-t{t}")
            cmd = [harmex, "explore", "--world", r["world"], "--planner", r["planner"],
                   "--seed", str(r["seed"]), f"--{r['mode']}", "--max-scans",
                   str(args.max_scans), "--set", "explorer.record_scans=false",
                   "--snapshot-every", "0", "--quiet", "--out", d]
            r[f"dir_t{t}"] = d
            r[f"cmd_t{t}"] = f"OMP_NUM_THREADS={t} " + shlex.join(cmd)
            jobs.append((r, t, cmd))

    t_start = time.monotonic()
    done = 0

    def explore(job):
        r, t, cmd = job
        if args.reuse and os.path.exists(os.path.join(r[f"dir_t{t}"], "metrics.json")):
            return job, (0, 0.0, "reused")
        env = dict(os.environ, OMP_NUM_THREADS=str(t))
        return job, run_logged(cmd, env=env, timeout=args.run_timeout)

    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for (r, t, _), (code, secs, tail) in pool.map(explore, jobs):
            r[f"exit_t{t}"], r[f"secs_t{t}"], r[f"tail_t{t}"] = code, secs, tail
            done += 1
            if done % 10 == 0 or done == len(jobs):
                print(f"soak: {done}/{len(jobs)} runs, {time.monotonic() - t_start:.0f} s",
                      flush=True)

    # The checker, once per world and mode (the candidate views' visibility is per world).
    groups = defaultdict(list)
    for r in runs:
        r["metrics"] = read_json(os.path.join(r["dir_t1"], "metrics.json"))
        if r["metrics"] is not None:
            groups[(r["world"], r["mode"])].append(r)

    def check(key):
        world, mode = key
        cmd = [checker, "--world", world] + (["--2d"] if mode == "2d" else [])
        cmd += [r["dir_t1"] for r in groups[key]]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            raise SystemExit(f"soak: {shlex.join(cmd)} failed:\n{p.stderr}")
        return {c["run"]: c for c in map(json.loads, p.stdout.splitlines())}

    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for result in pool.map(check, list(groups)):
            for r in runs:
                if r["dir_t1"] in result:
                    r["check"] = result[r["dir_t1"]]

    # Judge each run.
    for r in runs:
        m, c = r["metrics"], r.get("check")
        problems = []
        term = m["termination"] if m else "crashed"
        r["termination"] = term
        r["coverage"] = c["observable_fraction"] if c else float("nan")
        r["surface_fraction"] = m["explored_surface_fraction"] if m else float("nan")
        r["unreachable_valid"] = None
        if m is None:
            problems.append(f"no metrics.json (exit {r['exit_t1']}: {r['tail_t1'][-300:]})")
        elif term == "complete":
            if r["coverage"] < args.min_coverage:
                problems.append(f"complete with {r['coverage']:.4f} of the observable surface "
                                f"({c['observable_unseen']} observable cells unseen)")
        elif term == "unreachable_frontiers":
            r["unreachable_valid"] = c["given_up_observable"] == 0
            if not r["unreachable_valid"]:
                problems.append(f"{c['given_up_observable']} of {c['given_up']} given-up cells "
                                "are observable and still unknown")
        else:
            problems.append(f"ended {term}: {m.get('termination_message', '')}")
        r["in_solid"] = c["path_in_solid"] if c else 0
        r["on_surface"] = c["path_on_surface"] if c else 0
        if r["in_solid"]:
            problems.append(f"{r['in_solid']} path samples inside a true solid")
        r["free_in_solid"] = c["map_free_in_solid"] if c else 0
        if r["free_in_solid"]:
            problems.append(f"{r['free_in_solid']} cells inside a true solid held free")
        r["mismatch"] = None
        if "dir_t2" in r:
            m2 = read_json(os.path.join(r["dir_t2"], "metrics.json"))
            r["mismatch"] = m is None or m2 is None or comparable(m) != comparable(m2)
            if r["mismatch"]:
                keys = sorted(k for k in set(comparable(m or {})) | set(comparable(m2 or {}))
                              if (m or {}).get(k) != (m2 or {}).get(k))
                problems.append("metrics.json differs with 1 and 2 threads: " + ", ".join(keys))
        r["problems"] = problems

    write_outputs(out, runs, worlds, args)
    failed = [r for r in runs if r["problems"]]
    print(f"soak: {len(runs)} runs, {len(failed)} failed, "
          f"{time.monotonic() - t_start:.0f} s; {os.path.join(out, 'soak.md')}")
    return 1 if failed else 0


def write_outputs(out, runs, worlds, args):
    with open(os.path.join(out, "soak.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["kind", "planner", "mode", "seed", "termination", "scans", "path_length_m",
                    "observable_fraction", "explored_surface_fraction", "given_up",
                    "given_up_observable", "path_in_solid", "path_on_surface",
                    "map_free_in_solid", "thread_mismatch",
                    "seconds",
                    "problems"])
        for r in runs:
            m, c = r["metrics"] or {}, r.get("check") or {}
            w.writerow([r["kind"], r["planner"], r["mode"], r["seed"], r["termination"],
                        m.get("scans", ""), m.get("path_length_m", ""),
                        f"{r['coverage']:.6f}", m.get("explored_surface_fraction", ""),
                        c.get("given_up", ""), c.get("given_up_observable", ""),
                        r["in_solid"], r["on_surface"], r["free_in_solid"],
                        "" if r["mismatch"] is None else int(r["mismatch"]),
                        f"{r['secs_t1']:.1f}", "; ".join(r["problems"])])

    rows = OrderedDict()
    for r in runs:
        rows.setdefault((r["kind"], r["planner"], r["mode"]), []).append(r)
    seeds = " ".join(str(s) for s in args.seeds)
    lines = [f"Soak: {len(runs)} runs, seeds {seeds}, --max-scans {args.max_scans}; coverage is "
             "the observable surface held occupied (harmex_soak_check), min over the row's "
             "runs; unreachable valid/invalid: the given-up cells still unknown are all "
             "unobservable / some are observable; in solid: path samples inside a true "
             "solid (on surface: samples on a solid's face or edge, not failures); free in "
             "solid: cells inside a true solid that map.bt holds free; threads: "
             "metrics.json differs with 1 and 2 OpenMP threads "
             "(pairs compared).", "",
             "| kind | planner | mode | runs | complete | unreachable (valid/invalid) | "
             "max_scans | other | in solid | on surface | free in solid | min coverage | "
             "threads (differ/pairs) | mean scans |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for (kind, planner, mode), rs in rows.items():
        n = len(rs)
        complete = sum(r["termination"] == "complete" for r in rs)
        valid = sum(r["unreachable_valid"] is True for r in rs)
        invalid = sum(r["unreachable_valid"] is False for r in rs)
        max_scans = sum(r["termination"] == "max_scans" for r in rs)
        other = n - complete - valid - invalid - max_scans
        in_solid = sum(r["in_solid"] for r in rs)
        on_surface = sum(r["on_surface"] for r in rs)
        free_in_solid = sum(r["free_in_solid"] for r in rs)
        cov = min(r["coverage"] for r in rs)
        pairs = [r for r in rs if r["mismatch"] is not None]
        differ = sum(r["mismatch"] for r in pairs)
        scans = [r["metrics"]["scans"] for r in rs if r["metrics"]]
        mean_scans = sum(scans) / len(scans) if scans else float("nan")
        lines.append(f"| {kind} | {planner} | {mode} | {n} | {complete} | {valid}/{invalid} | "
                     f"{max_scans} | {other} | {in_solid} | {on_surface} | {free_in_solid} | {cov:.4f} | "
                     f"{differ}/{len(pairs)} | "
                     f"{mean_scans:.0f} |")
    table = "\n".join(lines) + "\n"
    with open(os.path.join(out, "soak.md"), "w") as f:
        f.write(table)
    print(table)

    failed = [r for r in runs if r["problems"]]
    with open(os.path.join(out, "failures.md"), "w") as f:
        f.write(f"{len(failed)} of {len(runs)} runs failed.\n")
        for r in failed:
            world_cmd = shlex.join(worlds[(r["kind"], r["seed"])][1])
            f.write(f"\n## {r['name']}\n\n" + "".join(f"- {p}\n" for p in r["problems"]) +
                    f"\n```\n{world_cmd}\n{r['cmd_t1']}\n```\n")
    if failed:
        print("soak: failures:")
        for r in failed:
            print(f"  {r['name']}: " + "; ".join(r["problems"]))
            print(f"    {r['cmd_t1']}")


if __name__ == "__main__":
    sys.exit(main())
