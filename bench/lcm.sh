#!/usr/bin/env bash
# Throughput of the LCM link: a camera robot (wmm_lcm_tool send) publishes N vertices
# with edges and 5 kB thumbnails over udpm ttl=0 (this host only) to a merger
# (wmm_lcm_tool receive), which sends a result back; prints the wall time until the result was
# acknowledged, the vertices per second and the receiver's counters. With and without a key.
# The time includes ~1.3 s of fixed cost (0.3 s for the receiver to subscribe, the sender's 1 s
# of acknowledgement heartbeats), so large N measures the link; resend_requests_sent > 0 shows
# datagrams the kernel dropped in bursts and the link recovered.
# usage: bench/lcm.sh [N]   (default 2000)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
count=${1:-2000}
tool=${WMM_LCM_TOOL:-}
if [ -z "$tool" ]; then
  IFS=: read -r -a prefixes <<< "${CMAKE_PREFIX_PATH:-}"
  for prefix in "${prefixes[@]}" "$root"/.ws*/devel; do
    if [ -x "$prefix/lib/wifi_map_merge/wmm_lcm_tool" ]; then
      tool=$prefix/lib/wifi_map_merge/wmm_lcm_tool
      break
    fi
  done
fi
[ -n "$tool" ] || { echo "bench/lcm.sh: wmm_lcm_tool not built" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 - "$work/appearance_bench" "$count" <<'PY'
import os, sys
folder, count = sys.argv[1], int(sys.argv[2])
os.makedirs(folder + "/images")
with open(folder + "/vertices.csv", "w") as f:
    f.write("id,stamp,bssid,rssi\n")
    for i in range(count):
        for k in range(20):
            f.write("%d,%.2f,a4:2b:8c:00:%02x:%02x,%d\n" % (i, 10 + i, k, i % 256, -40 - (i + k) % 60))
with open(folder + "/edges.csv", "w") as f:
    f.write("source,target,weight\n")
    for i in range(1, count):
        for back in (1, 2, 7):
            if i - back >= 0:
                f.write("%d,%d,%d\n" % (i - back, i, 20 + back))
for i in range(count):
    with open("%s/images/%d.jpg" % (folder, i), "wb") as f:
        f.write(b"\xff\xd8\xff\xe0" + bytes(5000))
PY
printf 'benchkeybenchkeybenchkey\n' > "$work/team.key"
chmod 600 "$work/team.key"
port=$((46000 + $$ % 2000))
for auth in none hmac; do
  key=()
  [ "$auth" = hmac ] && key=(--key "$work/team.key")
  url="udpm://239.255.76.67:$port?ttl=0"
  start=$(date +%s.%N)
  "$tool" receive --url "$url" --count "$count" --publish-result --max-iterations 6000 \
    "${key[@]}" > "$work/receive.log" 2> /dev/null &
  receiver=$!
  sleep 0.3  # lets the receiver subscribe (start-up only, not measured as link speed)
  "$tool" send --url "$url" --dir "$work/appearance_bench" --robot bench --max-iterations 6000 \
    "${key[@]}" > /dev/null 2>&1
  wait "$receiver"
  end=$(date +%s.%N)
  awk -v n="$count" -v s="$start" -v e="$end" -v a="$auth" \
    'BEGIN {printf "lcm %s: %d vertices (20 readings, 3 edges, 5 kB thumbnail) in %.2f s: %.0f vertices/s\n", a, n, e - s, n / (e - s)}'
  grep COUNTERS "$work/receive.log"
  port=$((port + 1))
done
