#!/usr/bin/env bash
# The generalisation sweep: every real database x grid fraction x seed, and the simulated
# worlds at grid coverages from 10 % to 90 %, merged by each mode; bench/sweep_report.py
# summarises them per part (tuning / reporting: bench/sweep_parts.txt), with the calibration
# of the overlap confidence and the plots, in $out/sweep/.
# usage: bench/sweep.sh [--quick] [-- extra wmm merge options for the default mode]
#   --quick: a development subset (fractions 0.1 0.3 0.5, seed 1 and 2; coverage 0.2 0.5 0.8)
# Environment: SWEEP_DBS, SWEEP_FRACTIONS, SWEEP_SEEDS, SWEEP_WORLDS, SWEEP_COVERAGES,
# SWEEP_MODES (default: "default paper knn"; "previous" runs the default mode of the wmm binary
# SWEEP_PREVIOUS_WMM, e.g. the previous commit's), WMM (the wmm binary), WMM_DATA (the databases).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
wmm=${WMM:-$root/.ws/devel/lib/wifi_map_merge/wmm}
data=${WMM_DATA:-$root/../shared/data/torres-sospedra-collection}
out=${BENCH_OUT:-$root/out/bench}/sweep
quick=0
if [ "${1:-}" = "--quick" ]; then quick=1; shift; fi
[ "${1:-}" = "--" ] && shift
extra=("$@")

dbs=${SWEEP_DBS:-"DSI1 DSI2 LIB1 LIB2 TUT1 TUT2 TUT3 TUT4 TUT5 TUT6 TUT7"}
fractions=${SWEEP_FRACTIONS:-"0.1 0.2 0.3 0.5 0.7"}
seeds=${SWEEP_SEEDS:-"1 2 3 4 5"}
worlds=${SWEEP_WORLDS:-"office hall two_wing"}
coverages=${SWEEP_COVERAGES:-"0.1 0.3 0.5 0.7 0.9"}
modes=${SWEEP_MODES:-"default paper knn"}
if [ "$quick" = 1 ]; then
  fractions=${SWEEP_FRACTIONS:-"0.1 0.3 0.5"}
  seeds=${SWEEP_SEEDS:-"1 2"}
  coverages=${SWEEP_COVERAGES:-"0.2 0.5 0.8"}
fi
[ -d "$data" ] || { echo "sweep: no databases at $data (set WMM_DATA)" >&2; dbs=""; }
mkdir -p "$out"
: > "$out/splits.txt"

# One split: its dataset, then one merged_<mode>.csv per mode.
run_split() {  # name, dataset generator command...
  local name=$1; shift
  local dir=$out/$name
  mkdir -p "$dir"
  [ -f "$dir/truth/appearance_cam.csv" ] || "$@" --out "$dir" > /dev/null
  for mode in $modes; do
    local binary=$wmm
    case $mode in
      default) options=("${extra[@]}" --evidence "$dir/evidence.csv") ;;
      paper) options=(--mode paper) ;;
      knn) options=("${extra[@]}" --place knn) ;;
      previous) options=(); binary=${SWEEP_PREVIOUS_WMM:?previous mode needs SWEEP_PREVIOUS_WMM} ;;
      *) echo "sweep: unknown mode $mode" >&2; exit 2 ;;
    esac
    "$binary" merge "$dir" --out "$dir/merged_$mode.csv" --seed 1 "${options[@]}" \
      2> "$dir/summary_$mode.txt"
  done
  echo "$name" >> "$out/splits.txt"
}

for db in $dbs; do
  for fraction in $fractions; do
    for seed in $seeds; do
      run_split "real_${db}_f${fraction}_s${seed}" \
        "$wmm" realdata "$db" --data "$data" --seed "$seed" --grid-fraction "$fraction"
    done
  done
done
for world in $worlds; do
  for coverage in $coverages; do
    for seed in $seeds; do
      run_split "sim_${world}_c${coverage}_s${seed}" \
        "$wmm" gen --world "$world" --seed "$seed" --grid-coverage "$coverage"
    done
  done
done
/usr/bin/python3 "$root/bench/sweep_report.py" "$out" --parts "$root/bench/sweep_parts.txt" \
  --modes "$modes"
# How much of the error is the threshold and how much the evidence (AUC and oracle threshold).
/usr/bin/python3 "$root/bench/sweep_separability.py" "$out" --parts "$root/bench/sweep_parts.txt"
# The real splits' walks with their inside vertices removed: what the decision calls inside when
# nothing overlaps, and whether it says it is uncertain.
if [ -n "$dbs" ] && [[ " $modes " == *" default "* ]]; then
  outside=(--wmm "default=$wmm")
  [ -n "${SWEEP_PREVIOUS_WMM:-}" ] && outside+=(--wmm "previous=$SWEEP_PREVIOUS_WMM")
  /usr/bin/python3 "$root/bench/sweep_outside.py" "$out" --parts "$root/bench/sweep_parts.txt" \
    "${outside[@]}" | tee "$out/outside.txt"
fi
