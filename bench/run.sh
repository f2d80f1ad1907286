#!/usr/bin/env bash
# `make bench`: speed, memory and accuracy of the engine and the components, written to
# out/bench/ (summary.txt and the figures). Timings belong here, never in tests.
# WMM_BENCH_QUICK=1 skips the slow parts (10x size, Fig. 3 with 50 repetitions, the full sweep);
# WMM_BENCH_SIZES="10 100" adds 100x the paper's size (about 5 minutes and 3 GB here).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${BENCH_OUT:-$root/out/bench}
wmm=${WMM:-$root/.ws/devel/lib/wifi_map_merge/wmm}
merger_bench=${WMM_MERGER_BENCH:-$root/.ws/devel/lib/wifi_map_merge/wmm_merger_bench}
engine=${WMM_ENGINE:-$root/scripts/wmm}  # the whole `scripts/wmm merge` process is what is timed
data=${WMM_DATA:-$root/../shared/data/torres-sospedra-collection}
quick=${WMM_BENCH_QUICK:-0}
mkdir -p "$out"
summary=$out/summary.txt
: > "$summary"
say() { echo "$*" | tee -a "$summary"; }

# Wall time and peak memory of one command: "<seconds> <KB>".
measure() { /usr/bin/time -f "%e %M" -o "$out/.time" "$@" > "$out/.stdout" 2> "$out/.stderr"; cat "$out/.time"; }

say "# wifi_map_merge benchmarks, $(date -u +%F' '%T) UTC, $(nproc) cores"
"$wmm" gen --world office --seed 1 --out "$out/office" > /dev/null
scans=$(tail -n +2 "$out/office/grid_a/wifi.csv" | cut -d, -f1 | sort -u | wc -l)
aps=$(tail -n +2 "$out/office/grid_a/wifi.csv" | cut -d, -f4 | sort -u | wc -l)
vertices=$(tail -n +2 "$out/office/appearance_cam/vertices.csv" | cut -d, -f1 | sort -u | wc -l)
say "## paper-sized problem: $scans scans, $aps access points, $vertices vertices"

best=""
for run in 1 2 3 4 5; do
  read -r seconds kb < <(measure "$engine" merge "$out/office" --out "$out/office/merged.csv" --times)
  say "merge run $run: ${seconds} s wall, peak ${kb} KB; $(grep times_s "$out/.stderr")"
  if [ -z "$best" ] || awk -v a="$seconds" -v b="$best" 'BEGIN{exit !(a<b)}'; then best=$seconds; fi
done
say "merge best of 5: ${best} s wall (target <= 0.5 s)"
# The same merge by a scikit-learn version of the paper's pipeline, interleaved with both modes.
if /usr/bin/python3 -c "import sklearn" 2> /dev/null; then
  /usr/bin/python3 "$root/bench/sklearn_paper.py" "$out/office" --with-wmm \
    --wmm "$root/.ws/devel/lib/wifi_map_merge/wmm_engine" --repeat 3 --out "$out/office/sklearn.csv" |
    sed 's/^/sklearn: /' | tee -a "$summary"
fi
"$wmm" incremental "$out/office" --add 50 | sed 's/^/incremental: /' | tee -a "$summary"

if [ "$quick" != 1 ]; then
  for times in ${WMM_BENCH_SIZES:-10}; do
    "$wmm" tile "$out/office" --times $times --out "$out/office_x$times"
    read -r seconds kb < <(measure "$engine" merge "$out/office_x$times" --out "$out/office_x$times/merged.csv" --times)
    say "## ${times}x: ${seconds} s wall, peak ${kb} KB; $(grep times_s "$out/.stderr")"
    "$wmm" incremental "$out/office_x$times" --add 20 | sed "s/^/${times}x incremental: /" | tee -a "$summary"
    # 100 scans more on the grid map: extended (GridModel::extend) against a full retrain.
    if [ -x "$merger_bench" ]; then
      "$merger_bench" "$out/office_x$times" --extend 100 --repeat 3 | sed "s/^/${times}x /" | tee -a "$summary"
    fi
    # The same 100 scans through ROS: a WifiMapUpdate against the whole grown map served again
    # (merger_node and wifi_map_server on a private master).
    if command -v roscore > /dev/null; then
      port=$((11400 + RANDOM % 500))
      ROS_MASTER_URI=http://localhost:$port roscore -p $port > "$out/roscore.log" 2>&1 &
      master=$!
      sleep 5
      ROS_MASTER_URI=http://localhost:$port /usr/bin/python3 "$root/bench/ros_updates.py" \
        "$out/office_x$times/grid_a" --grid-files "$out/office/grid_a" --add 100 \
        --out "$out/ros_updates_x$times" | sed "s/^/${times}x /" | tee -a "$summary" || true
      kill $master; wait $master 2> /dev/null || true
    fi
  done
fi

say "## accuracy (3 seeds per scenario): improved | paper mode | plain k-NN (k = 3) | the paper's mixture refinement | no refinement"
for variant in "" "--mode paper" "--place knn" "--refine-method mixture" "--no-refine"; do
  say "### ${variant:-improved}"
  WMM="$wmm" bash "$root/bench/accuracy.sh" 3 -- $variant | grep MEAN | tee -a "$summary"
done

# Generalisation: every database x grid fraction x seed and the worlds x coverage, by part.
say "## sweep (bench/sweep.sh; tuning and reporting parts: bench/sweep_parts.txt)"
sweep_args=(); [ "$quick" = 1 ] && sweep_args=(--quick)
WMM="$wmm" BENCH_OUT="$out" bash "$root/bench/sweep.sh" "${sweep_args[@]}" | tee -a "$summary"

# Grid-to-grid alignment, WiFi against the image-feature baseline (tuning seeds 1-4, reporting 5-12).
say "## grid alignment (bench/align.sh)"
align_args=(); [ "$quick" = 1 ] && align_args=(--quick)
WMM="$wmm" WMM_DATA="$data" BENCH_OUT="$out" bash "$root/bench/align.sh" "${align_args[@]}" | tee -a "$summary"

if [ -d "$data" ]; then
  repetitions=50; [ "$quick" = 1 ] && repetitions=5
  say "## Fig. 3: one-class accuracy against observations per location (LIB1, $repetitions repetitions)"
  "$wmm" fig3 --data "$data" --set LIB1 --max-n 20 --repetitions $repetitions --out "$out/fig3.csv"
  /usr/bin/python3 "$root/bench/plot_fig3.py" "$out/fig3.csv" "$out/fig3.png" | tee -a "$summary"
fi

# The components' own benches, each with its defaults (quick: fewer images and vertices).
component_bench() {  # name, arguments...
  local name=$1; shift
  [ -x "$root/bench/$name.sh" ] || return 0
  say "## $name"
  WMM="$wmm" bash "$root/bench/$name.sh" "$@" 2>&1 | tee -a "$summary" || say "$name bench: FAILED"
}
component_bench sim "$out/sim"
component_bench grid_mapper
if [ "$quick" = 1 ]; then component_bench appearance 100,250 50; else component_bench appearance; fi
if [ "$quick" = 1 ]; then component_bench lcm 500; else component_bench lcm; fi
component_bench merger "$out/merger"
# A fleet on one merger: 5 growing WiFi maps, 10 then 50 camera robots (quick: 10 only).
if [ "$quick" = 1 ]; then component_bench fleet "$out/fleet" 10; else component_bench fleet "$out/fleet"; fi
rm -f "$out/.time" "$out/.stdout" "$out/.stderr"
echo "bench: results in $out"
