#!/usr/bin/env bash
# Time and peak memory of the simulated team: `wmm simulate` (bags + dataset) and `wmm gen`.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/bench/sim}
wmm=${WMM:-$root/.ws/devel/lib/wifi_map_merge/wmm}
mkdir -p "$out"
for world in office two_wing hall; do
  /usr/bin/time -f "simulate $world: %e s wall, peak %M KB" "$wmm" simulate --world $world --seed 1 --out "$out/$world" > /dev/null
  /usr/bin/time -f "gen $world: %e s wall, peak %M KB" "$wmm" gen --world $world --seed 1 --out "$out/gen_$world" > /dev/null
done 2>&1
du -sh "$out/office/bags/"*.bag | sed "s/^/bag size: /"
