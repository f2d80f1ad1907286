#!/usr/bin/env bash
# Accuracy of the engine over generated worlds and real-radio scenarios.
# usage: bench/accuracy.sh [SEEDS] [-- extra wmm merge options]
# Prints one line per (scenario, seed) and the mean per scenario. WMM_SCENARIOS narrows the
# list (office hall two_wing real_DSI1 real_TUT5 real_LIB1; also hall_sparse and office_lossy,
# where vertex readings are poor: 20 access points, 30 % missed); WMM_DATA: the databases.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
wmm=${WMM:-$root/scripts/wmm}
seeds=${1:-5}
shift || true
[ "${1:-}" = "--" ] && shift
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
data=${WMM_DATA:-$root/../shared/data/torres-sospedra-collection}

scenarios="office hall two_wing hall_sparse office_lossy"
[ -d "$data" ] && scenarios="$scenarios real_DSI1 real_TUT5 real_LIB1"
scenarios=${WMM_SCENARIOS:-$scenarios}
for scenario in $scenarios; do
  for seed in $(seq 1 "$seeds"); do
    dir=$work/$scenario-$seed
    case $scenario in
      real_*) "$wmm" realdata "${scenario#real_}" --data "$data" --out "$dir" --seed "$seed" >/dev/null ;;
      hall_sparse) "$wmm" gen --world hall --aps 20 --seed "$seed" --out "$dir" >/dev/null ;;
      office_lossy) "$wmm" gen --world office --missed 0.3 --seed "$seed" --out "$dir" >/dev/null ;;
      *) "$wmm" gen --world "$scenario" --seed "$seed" --out "$dir" >/dev/null ;;
    esac
    "$wmm" merge "$dir" --out "$dir/merged.csv" --seed "$seed" "$@" 2>/dev/null
    "$wmm" eval "$dir" "$dir/merged.csv" | awk -v s="$scenario" -v seed="$seed" '
      {v[$1]=$2} END {printf "%-10s seed %-3s overlap %.4f precision %.4f recall %.4f mean %.3f median %.3f p90 %.3f\n",
        s, seed, v["overlap_accuracy:"], v["precision:"], v["recall:"], v["mean_error_m:"], v["median_error_m:"], v["p90_error_m:"]}'
  done
done | tee "$work/lines" 
awk '{n[$1]++; o[$1]+=$5; m[$1]+=$11; p[$1]+=$15} END {for (s in n) printf "MEAN %-10s overlap %.4f mean_error %.3f p90 %.3f (%d runs)\n", s, o[s]/n[s], m[s]/n[s], p[s]/n[s], n[s]}' "$work/lines" | sort
