#!/usr/bin/env bash
# Speed of the camera robot's appearance-graph builder: images per second at 250 and
# 2,500 images with vocabulary candidate selection, and brute force (every earlier image) on
# the first BRUTE images for comparison. Procedural 320x240 frames (no data files); only the
# builder is timed. About 20 minutes on one core of the 2-core CI machine.
# usage: bench/appearance.sh [CHECKPOINTS [BRUTE]]   (default 250,2500 and 100; quick: 100,250 50)
# The binary comes from the sourced workspace ($CMAKE_PREFIX_PATH) or $WMM_APPEARANCE_BENCH.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
checkpoints=${1:-250,2500}

bench=${WMM_APPEARANCE_BENCH:-}
if [ -z "$bench" ]; then
  IFS=: read -r -a prefixes <<< "${CMAKE_PREFIX_PATH:-}"
  for prefix in "${prefixes[@]}" "$root"/.ws*/devel; do
    if [ -x "$prefix/lib/wifi_map_merge/wmm_appearance_bench" ]; then
      bench=$prefix/lib/wifi_map_merge/wmm_appearance_bench
      break
    fi
  done
fi
if [ -z "$bench" ]; then
  echo "bench/appearance.sh: wmm_appearance_bench not built (make build TARGETS=wmm_appearance_bench)" >&2
  exit 1
fi

echo "== appearance: vocabulary candidates (the default), checkpoints $checkpoints"
"$bench" --images "$checkpoints" --selection vocabulary
brute=${2:-100}
echo "== appearance: brute force (every earlier image), $brute images"
"$bench" --images "$brute" --selection brute_force
