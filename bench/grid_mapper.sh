#!/usr/bin/env bash
# Quality and speed of the grid robot's front end, offline through `wmm slam`:
#   bench/grid_mapper.sh [SEEDS]      (default 1 seed per simulated world)
# 1. the synthetic loop bag of the tests (test/data/grid_mapper/loop.bag);
# 2. when `wmm simulate` is built, the simulated team's grid robot bags (docs/sim.md) of the
#    office, hall and two_wing worlds.
# For each: ATE RMSE, WiFi position errors and wall agreement (test/grid_mapper/evaluate_quality.py
# --check: ATE <= 0.15 m, every WiFi position within 0.2 m, >= 90 % of occupied cells on a wall)
# and the wall time of `wmm slam`. Exits 1 when a quality target is missed.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
wmm=${WMM:-$root/scripts/wmm}
evaluate="/usr/bin/python3 $root/test/grid_mapper/evaluate_quality.py"
seeds=${1:-1}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0

run() {  # name, evaluate options..., -- wmm slam arguments...
  local name=$1; shift
  local eval_args=()
  while [ "$1" != "--" ]; do eval_args+=("$1"); shift; done
  shift
  local start end
  start=$(date +%s.%N)
  "$wmm" slam "$@" --out "$work/$name" > "$work/$name.log" 2>&1 || { cat "$work/$name.log"; return 1; }
  end=$(date +%s.%N)
  echo "== $name: wmm slam $(awk -v a="$start" -v b="$end" 'BEGIN {printf "%.2f", b - a}') s; $(tail -1 "$work/$name.log")"
  $evaluate "$work/$name" "${eval_args[@]}" --check || status=1
}

run loop -- "$root/test/data/grid_mapper/loop.bag" --name loop

if "$wmm" --help 2>&1 | grep -q "simulate"; then
  for world in office hall two_wing; do
    for seed in $(seq 1 "$seeds"); do
      sim=$work/sim-$world-$seed
      "$wmm" simulate --world "$world" --seed "$seed" --out "$sim" > /dev/null
      for robot in grid_robot grid_robot_b; do
        [ -f "$sim/bags/$robot.bag" ] || continue
        map=a; [ "$robot" = grid_robot_b ] && map=b
        run "$world-$seed-$map" --truth "$sim/truth/poses_$robot.csv" --wifi-truth "$sim/truth/grid_$map.csv" \
          --walls "$root/maps/${world}_walls.csv" -- "$sim/bags/$robot.bag" --robot "$robot" --name "$map"
      done
    done
  done
else
  echo "(wmm simulate not built: only the synthetic loop bag)"
fi
exit $status
