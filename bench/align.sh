#!/usr/bin/env bash
# Grid-to-grid alignment: simulated two-robot teams at chosen overlaps and real databases
# dealt between two grid robots, aligned through WiFi (`wmm align --method wifi`) and, where
# the maps have occupancy grids, by their images (m-explore's way, `--method features`);
# `wmm eval --transforms` and bench/align_report.py score them per overlap, method and part.
# Tuning part: seeds 1-4 (and 13 and up); reporting part: seeds 5-12 (never tune on them).
# usage: bench/align.sh [--quick]   (quick: seeds 1 2 | 5 6, real DSI1 TUT5 at seeds 1 | 5)
# Environment: ALIGN_OVERLAPS, ALIGN_SEEDS, ALIGN_WORLDS (or ALIGN_WORLD; quick: office only),
# ALIGN_DBS, ALIGN_COMMON, ALIGN_REAL_SEEDS, ALIGN_METHODS, WMM (the wmm binary), WMM_DATA (the
# databases), BENCH_OUT.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
wmm=${WMM:-$root/.ws/devel/lib/wifi_map_merge/wmm}
data=${WMM_DATA:-$root/../shared/data/torres-sospedra-collection}
out=${BENCH_OUT:-$root/out/bench}/align
quick=0
[ "${1:-}" = "--quick" ] && quick=1

overlaps=${ALIGN_OVERLAPS:-"0 0.05 0.15 0.30 0.60"}
# Every simulated world: the office alone hid a false transform on two-wing teams at 0 %.
worlds=${ALIGN_WORLDS:-${ALIGN_WORLD:-"office hall two_wing"}}
seeds=${ALIGN_SEEDS:-"1 2 3 4 5 6 7 8 9 10 11 12"}
# LIB1/LIB2 are left out: 48 record positions on 4 m steps cannot be dealt to 30 % or 50 %.
dbs=${ALIGN_DBS:-"DSI1 DSI2 TUT1 TUT2 TUT3 TUT4 TUT5 TUT6 TUT7"}
commons=${ALIGN_COMMON:-"0.3 0.5"}
real_seeds=${ALIGN_REAL_SEEDS:-"1 2 3 4 5 6 7 8"}
methods=${ALIGN_METHODS:-"wifi features"}
if [ "$quick" = 1 ]; then
  seeds=${ALIGN_SEEDS:-"1 2 5 6"}
  worlds=${ALIGN_WORLDS:-${ALIGN_WORLD:-office}}
  dbs=${ALIGN_DBS:-"DSI1 TUT5"}
  real_seeds=${ALIGN_REAL_SEEDS:-"1 5"}
fi
[ -d "$data" ] || { echo "align: no databases at $data (set WMM_DATA)" >&2; dbs=""; }
mkdir -p "$out"
echo "case,kind,part,bucket,method,status" > "$out/cases.csv"

# Seeds 13 and up are tuning seeds too (heading_candidates was chosen on 1-4 and 13-24).
part_of() { { [ "$1" -le 4 ] || [ "$1" -ge 13 ]; } && echo tuning || echo reporting; }

# One dataset: align and evaluate with each method that applies; a failing command is
# recorded (its stderr kept) and counts as a wrong alignment, the bench goes on.
run_case() {  # name kind part bucket
  local name=$1 kind=$2 part=$3 bucket=$4 dir=$out/$1
  for method in $methods; do
    if [ "$method" = features ] && [ ! -f "$dir/grid_a/map.yaml" ]; then continue; fi
    local status=ok
    if ! "$wmm" align "$dir" --out "$dir/transforms_$method.csv" --method "$method" \
         > "$dir/align_$method.log" 2>&1; then
      status=align_failed
    elif ! "$wmm" eval "$dir" --transforms "$dir/transforms_$method.csv" \
           --transforms-csv "$dir/eval_$method.csv" > "$dir/eval_$method.log" 2>&1; then
      rm -f "$dir/eval_$method.csv"  # the report computes the errors itself
    fi
    echo "$name,$kind,$part,$bucket,$method,$status" >> "$out/cases.csv"
  done
}

for world in $worlds; do
  for overlap in $overlaps; do
    for seed in $seeds; do
      name=sim_${world}_o${overlap}_s${seed}
      [ -f "$out/$name/truth/frames.csv" ] ||
        "$wmm" gen --world "$world" --seed "$seed" --grid-robots 2 --grid-overlap "$overlap" \
          --out "$out/$name" > /dev/null
      run_case "$name" sim "$(part_of "$seed")" "$overlap"
    done
  done
done

for db in $dbs; do
  for common in $commons; do
    for seed in $real_seeds; do
      name=real_${db}_c${common}_s${seed}
      [ -f "$out/$name/truth/frames.csv" ] ||
        "$wmm" realdata "$db" --data "$data" --seed "$seed" --frames random --grid-robots 2 \
          --common-area "$common" --out "$out/$name" > /dev/null
      run_case "$name" real "$(part_of "$seed")" "$common"
    done
  done
done

failed=$(grep -c ',align_failed$' "$out/cases.csv" || true)
[ "$failed" = 0 ] || echo "align: $failed runs failed (see $out/*/align_*.log)"
/usr/bin/python3 "$root/bench/align_report.py" "$out"
