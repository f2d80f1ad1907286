#!/usr/bin/env bash
# Fleet load (bench/fleet.py): one merger_node, 5 grid robots whose WiFi maps grow while 10,
# then 50, simulated camera robots (one process each) send 250 vertices at 2 Hz over LCM on
# loopback. Needs devel/setup.bash sourced; about 2.5 minutes per camera count.
#   bench/fleet.sh [OUT_DIR] [CAMERA_COUNTS]   (default counts: "10 50")
#   FLEET_RATE=10 bench/fleet.sh OUT 30         (30 robots at 10 vertices/s)
#   FLEET_ARGS="--param min_merge_interval=0.1" ...   (more fleet.py arguments)
set -euo pipefail
root=$(cd "$(dirname "$(readlink -f "$0")")/.." && pwd)
out=${1:-$(mktemp -d)}
counts=${2:-${FLEET_CAMERAS:-10 50}}
mkdir -p "$out"
wmm=${WMM:-$(catkin_find --first-only --libexec wifi_map_merge wmm 2>/dev/null || true)}
[ -x "$wmm" ] || { echo "bench/fleet.sh: wmm is not built" >&2; exit 1; }
datasets=()
for seed in 1 2 3 4 5; do
  [ -f "$out/office_$seed/grid_a/wifi.csv" ] ||
    "$wmm" gen --world office --seed "$seed" --out "$out/office_$seed" > /dev/null
  datasets+=("$out/office_$seed")
done
list=$(IFS=,; echo "${datasets[*]}")
for cameras in $counts; do
  /usr/bin/python3 "$root/bench/fleet.py" --datasets "$list" --cameras "$cameras" \
    --rate "${FLEET_RATE:-2}" ${FLEET_ARGS:-} \
    --out "$out/run_$cameras"
done
