#!/usr/bin/env bash
# Regenerates the small OctoMap seeds of fuzz/corpus (the shipped geb079.bt and
# spherical_scan.graph are too big to mutate quickly) with OctoMap's own tools (Debian:
# octomap-tools): a two-scan log of a ring of points -> log2graph -> a ScanGraph ->
# graph2tree -> .bt -> convert_octree -> .ot. Usage: fuzz/make_octomap_seeds.sh
set -euo pipefail
cd "$(dirname "$0")"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

/usr/bin/python3 - "$tmp/room.log" "$tmp/one.log" <<'PY'
import math, sys
# Two scans, 24 directions x 3 heights, at ranges 1.2-1.3 m; and one scan of three points.
with open(sys.argv[1], "w") as f:
    for n, (x, y) in enumerate([(0.0, 0.0), (0.5, 0.2)]):
        f.write(f"NODE {x} {y} 0.5 0 0 {0.3 * n}\n")
        for i in range(24):
            a = 2 * math.pi * i / 24
            for k, z in enumerate((-0.4, 0.0, 0.4)):
                r = 1.2 + 0.1 * ((7 * i + 3 * k) % 10) / 10
                f.write(f"{r * math.cos(a):.3f} {r * math.sin(a):.3f} {z}\n")
with open(sys.argv[2], "w") as f:
    f.write("NODE 0 0 0 0 0 0\n1 0 0\n0 1 0\n0 0 1\n")
PY
log2graph "$tmp/room.log" "$tmp/room.graph" >/dev/null
log2graph "$tmp/one.log" "$tmp/one.graph" >/dev/null
graph2tree -i "$tmp/room.graph" -o "$tmp/room.bt" -res 0.2 >/dev/null
graph2tree -i "$tmp/one.graph" -o "$tmp/one.bt" -res 0.5 >/dev/null
convert_octree "$tmp/room.bt" "$tmp/room.ot" >/dev/null

mkdir -p corpus/fuzz_scan_graph corpus/fuzz_octomap
cp "$tmp/room.graph" "$tmp/one.graph" corpus/fuzz_scan_graph/
cp "$tmp/room.bt" "$tmp/one.bt" "$tmp/room.ot" corpus/fuzz_octomap/
echo "make_octomap_seeds: wrote corpus/fuzz_scan_graph/{room,one}.graph and corpus/fuzz_octomap/{room.bt,one.bt,room.ot}"
