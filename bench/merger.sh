#!/usr/bin/env bash
# Latency of the live merger (target: <= 100 ms from receipt to publication of one new
# vertex on a 250-vertex graph): wmm_merger_bench trains the office grid map, merges 250
# vertices, then times 60 more vertices one at a time through the merge thread to the
# snapshot callback (where the node publishes). Needs devel/setup.bash sourced.
#   bench/merger.sh [OUT_DIR]
set -euo pipefail
root=$(cd "$(dirname "$(readlink -f "$0")")/.." && pwd)
out=${1:-$(mktemp -d)}
mkdir -p "$out"
find_tool() { catkin_find --first-only --libexec wifi_map_merge "$1" 2>/dev/null || true; }
wmm=${WMM:-$(find_tool wmm)}
bench=$(find_tool wmm_merger_bench)
[ -x "$bench" ] || { echo "bench/merger.sh: wmm_merger_bench is not built" >&2; exit 1; }
"$wmm" gen --world office --seed 1 --vertices 310 --out "$out/office310" >/dev/null
/usr/bin/time -f "merger_bench: %e s wall, peak %M KB" "$bench" "$out/office310" --preload 250 --count 60
