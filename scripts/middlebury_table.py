#!/usr/bin/python3
"""The Middlebury error table of harmex's stereo matchers.

Runs `harmex stereo` on the four Middlebury pairs (Tsukuba, Venus, Teddy, Cones; each at
its own disparity range from info.txt) with every matcher (sad5, sad1, bm, sgbm) and prints
markdown tables of the percentage of bad pixels (|d - d_gt| > 1) over the nonocc, all and
disc masks: dense (a pixel without a disparity counts as bad) and sparse (among pixels with
one, with the density). Then the same with every matcher's rejection filters off
(--no-filters): plain winner-take-all, which compares the matching costs alone.

Usage: scripts/middlebury_table.py [HARMEX_BINARY] [MIDDLEBURY_DIR]
  HARMEX_BINARY   default build/bin/harmex
  MIDDLEBURY_DIR  default data/middlebury (in the repository)

Settings (see include/harmex/sense/*.hpp): SAD5 9x7 windows, corner offsets (5, 4),
x-Sobel pre-filter (cap 31), left-right tolerance 1, uniqueness 10%, min_texture 0.1.
SAD1: one 15x13 window, the area of SAD5's three summed windows, same filters. StereoBM:
block 11 (best mean dense nonocc error in a sweep of 7..21 with these filters), the same
left-right tolerance and uniqueness as SAD5, no texture threshold, no speckle filter (both
only remove pixels). StereoSGBM: OpenCV's sample settings (block 3, P1 8*9, P2 32*9,
uniqueness 10, speckle 100/32, left-right 1). OpenCV's matchers run on one thread
(--threads 1); StereoBM and StereoSGBM search a multiple of 16 disparities.
"""

import json
import os
import subprocess
import sys

PAIRS = ["tsukuba", "venus", "teddy", "cones"]
MATCHERS = ["sad5", "sad1", "bm", "sgbm"]
MASKS = ["nonocc", "all", "disc"]
# OpenCV's published StereoBM results (percent bad, nonocc), for reference.
OPENCV_BM = {"tsukuba": 12.6, "venus": 14.8, "teddy": 20.2, "cones": 17.3}


def run(harmex, pair_dir, matcher, extra):
    with open(os.path.join(pair_dir, "info.txt")) as f:
        scale, max_disp = f.read().split()[:2]
    cmd = [harmex, "stereo", "--left", os.path.join(pair_dir, "imL.png"),
           "--right", os.path.join(pair_dir, "imR.png"), "--matcher", matcher,
           "--max-disp", max_disp, "--gt", os.path.join(pair_dir, "groundtruth.png"),
           "--gt-scale", scale, "--threads", "1", "--json", "--mask"]
    cmd += [os.path.join(pair_dir, m + ".png") for m in MASKS]
    cmd += extra
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    result = json.loads(out)
    return {m: e for m, e in zip(MASKS, result["masks"])}, result["time_ms"]


def table(results, key, title, with_density):
    head = "| matcher | " + " | ".join(f"{p.capitalize()} {m}" for p in PAIRS for m in MASKS)
    print(f"\n{title}\n")
    print(head + " | mean nonocc | time ms (mean) |")
    print("|---" * (2 + len(PAIRS) * len(MASKS)) + "|---|")
    for matcher in MATCHERS:
        cells, nonocc, times = [], [], []
        for p in PAIRS:
            errors, time_ms = results[(matcher, p)]
            times.append(time_ms)
            for m in MASKS:
                e = errors[m]
                cell = f"{e[key]:.2f}"
                if with_density:
                    cell += f" ({e['density_pct']:.0f}%)"
                cells.append(cell)
            nonocc.append(errors["nonocc"][key])
        print(f"| {matcher} | " + " | ".join(cells) +
              f" | {sum(nonocc) / len(nonocc):.2f} | {sum(times) / len(times):.1f} |")
    if key == "bad_dense_pct" and not with_density:
        cells = []
        for p in PAIRS:
            cells += [f"{OPENCV_BM[p]:.1f}", "", ""]
        print("| StereoBM, OpenCV's published | " + " | ".join(cells) +
              f" | {sum(OPENCV_BM.values()) / 4:.2f} | |")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    harmex = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "build", "bin",
                                                                 "harmex")
    data = sys.argv[2] if len(sys.argv) > 2 else os.path.join(here, "..", "data", "middlebury")
    if not os.path.isfile(harmex):
        sys.exit(f"middlebury_table: no harmex binary at {harmex} (build it, or pass its path)")
    if not os.path.isdir(data):
        sys.exit(f"middlebury_table: no Middlebury data at {data}")
    for extra, label in (([], "as configured"), (["--no-filters"], "all rejection filters off")):
        results = {(m, p): run(harmex, os.path.join(data, p), m, extra)
                   for m in MATCHERS for p in PAIRS}
        table(results, "bad_dense_pct",
              f"**Bad pixels (%), dense, {label}** (invalid = bad)", False)
        if not extra:
            table(results, "bad_sparse_pct",
                  f"**Bad pixels (%), sparse, {label}** (among valid; density in brackets)",
                  True)


if __name__ == "__main__":
    main()
