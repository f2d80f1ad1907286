#!/usr/bin/env bash
# `make demo` (docs/merger.md): the live merger end to end, headless, on the built-in office
# team, then its overlap accuracy and placement error against ground truth (`wmm eval`), and
# the alignment of its two laser robots' maps (`wmm eval --transforms`).
#   [WMM_DEMO=bags|dataset] [WMM_DEMO_RATE=4] [WMM_DEMO_SCREENSHOT=1] scripts/demo.sh OUT_DIR
#   (devel/setup.bash sourced). WMM_DEMO_SCREENSHOT=1: rviz/merger.rviz on the merger once it
#   saved, as OUT_DIR/rviz.png (under xvfb-run, or on $DISPLAY with ImageMagick's import).
# Dataset chain: `wmm gen --grid-robots 2` writes a team of two laser robots (each in its own
# frame, 30 % of their ground shared) and a camera robot; each laser robot publishes its latched
# `map` and `wifi_map` from that dataset; the merger aligns the second map to the first through
# WiFi and composes both into `~map`; the camera robot sends its vertices over LCM with the
# camera helper's sender (scripts/wmm_lcm_send_dataset); save_map writes
# OUT_DIR/{merged.csv,merged.graphml,merged.png,merged_map.yaml,merged_map.pgm,transforms.csv,grid_a/,grid_b/}.
# With the sensor front ends built (grid_mapper, appearance_mapper), the bag chain of
# launch_xml/demo.launch runs instead: `wmm simulate` records the same team as rosbags and each
# laser robot's map is built by SLAM from its bag, in its own frame, before the merger aligns
# them; save_map writes the same files.
set -euo pipefail
out=${1:?usage: scripts/demo.sh OUT_DIR}
root=$(cd "$(dirname "$(readlink -f "$0")")/.." && pwd)
mkdir -p "$out"
out=$(cd "$out" && pwd)
work=$out/work
rm -rf "$work"
mkdir -p "$work"
export PATH=/usr/bin:/bin:$PATH  # ROS tools need Debian's python

find_tool() { catkin_find --first-only --libexec wifi_map_merge "$1" 2>/dev/null || true; }
wmm=$(find_tool wmm)
merger=$(find_tool merger_node)
for tool in wmm merger_node; do
  [ -n "$(find_tool $tool)" ] || { echo "demo: $tool is not built (make build)" >&2; exit 1; }
done

pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
}
trap cleanup EXIT

# The team of both chains: two laser robots sharing 30 % of their ground, each in its own frame,
# and a camera robot.
team=(--world office --seed 1 --grid-robots 2 --grid-overlap 0.3)

# The second laser robot's map: aligned through WiFi on the merger's own thread, or refused
# (its ~status entry), waited for up to 60 s.
report_alignment() {
  local alignment=
  for _ in $(seq 60); do
    alignment=$(rostopic echo -n1 /merger/status 2>/dev/null | grep -o '"\(aligned\|not aligned\): [^"]*' | grep -v 'not estimated yet\|root of' | head -1 || true)
    [ -n "$alignment" ] && break
    sleep 1
  done
  echo "merger: grid map b ${alignment:-not estimated within 60 s}" | tr -d '"'
}

# The saved transforms.csv against the truth of dataset $1 (truth/frames.csv, grid_<map>/wifi.csv).
eval_transforms() {
  if [ -f "$out/transforms.csv" ]; then
    "$wmm" eval "$1" --transforms "$out/transforms.csv" | tee -a "$out/eval.txt"
  else
    echo "demo: no $out/transforms.csv (no grid map aligned)"
  fi
}

# WMM_DEMO_SCREENSHOT=1: rviz with rviz/merger.rviz on the running /merger, its screen saved as
# $out/rviz.png once rviz subscribed ~markers and drew a few seconds: under Xvfb (xvfb-run; -fbdir
# keeps the screen in a file, scripts/wmm_xwd_png turns it into a PNG), else on $DISPLAY with
# ImageMagick's import; without either, skipped with a message.
screenshot() {
  [ "${WMM_DEMO_SCREENSHOT:-0}" = 1 ] || return 0
  command -v rviz >/dev/null || { echo "demo: no screenshot: rviz is not installed"; return 0; }
  local config=$root/rviz/merger.rviz grab viewer
  if command -v xvfb-run >/dev/null; then
    mkdir -p "$work/xvfb"
    setsid xvfb-run -a -s "-screen 0 1280x1024x24 -fbdir $work/xvfb" \
      rviz -d "$config" __name:=demo_rviz >"$work/rviz.log" 2>&1 &
    grab=(/usr/bin/python3 "$root/scripts/wmm_xwd_png" "$work/xvfb/Xvfb_screen0" "$out/rviz.png")
  elif [ -n "${DISPLAY:-}" ] && command -v import >/dev/null; then
    rviz -d "$config" __name:=demo_rviz >"$work/rviz.log" 2>&1 &
    grab=(import -window root "$out/rviz.png")
  else
    echo "demo: no screenshot (WMM_DEMO_SCREENSHOT=1): neither xvfb-run (Debian package xvfb) nor"
    echo "  \$DISPLAY with ImageMagick's import"
    return 0
  fi
  viewer=$!
  pids+=("$viewer")
  for _ in $(seq 120); do
    rostopic info /merger/markers 2>/dev/null | grep -q '/demo_rviz' && break
    sleep 0.5
  done
  sleep 8  # rviz draws the latched map and markers
  if "${grab[@]}"; then echo "rviz: $out/rviz.png"; else echo "demo: no screenshot (see $work/rviz.log)"; fi
  # rviz first (under xvfb-run, its child), so that xvfb-run then stops its Xvfb.
  kill -INT "$(pgrep -P "$viewer" -x rviz || echo "$viewer")" 2>/dev/null || true
  wait "$viewer" 2>/dev/null || true
}

# The whole sensor chain (wmm simulate bags -> grid mapper SLAM and appearance mapper ->
# vertices over LCM -> merger, launch_xml/demo.launch) when those front ends are built;
# otherwise the dataset chain below. WMM_DEMO=bags|dataset chooses.
chain=${WMM_DEMO:-}
if [ -z "$chain" ]; then
  chain=bags
  for tool in grid_mapper appearance_mapper; do [ -n "$(find_tool $tool)" ] || chain=dataset; done
fi
if [ "$chain" = bags ]; then
  for tool in grid_mapper appearance_mapper; do
    [ -n "$(find_tool $tool)" ] || { echo "demo: $tool is not built" >&2; exit 1; }
  done
  echo "== 1. the simulated team's bags (wmm simulate ${team[*]})"
  "$wmm" simulate "${team[@]}" --grid-scans 600 --vertices 150 --out "$work/sim" | { grep '^overlap' || true; }
  robots=$(ls "$work/sim"/bags/grid_robot*.bag | wc -l)
  port=$((20000 + RANDOM % 20000))
  export ROS_MASTER_URI=http://localhost:$port
  echo "== 2. bags -> grid mapper + appearance mapper -> LCM -> merger (rate ${WMM_DEMO_RATE:-4}x)"
  roslaunch -p "$port" "$root/launch_xml/demo.launch" sim_dir:="$work/sim" grid_robots:="$robots" headless:=true \
    rate:="${WMM_DEMO_RATE:-4}" lcm_channel_prefix:="DEMO$$_" journal:="$work/merger.journal" \
    save_directory:="$out" camera_output:="$work/eval/appearance_cam" >"$work/launch.log" 2>&1 &
  pids+=($!)
  for _ in $(seq 100); do rostopic list >/dev/null 2>&1 && break; sleep 0.2; done
  # Until the bags played to the end (their length at the playback rate), then a little more.
  length=$(for bag in "$work/sim"/bags/*.bag; do rosbag info --yaml --key=duration "$bag"; done |
    awk -v r="${WMM_DEMO_RATE:-4}" '$1 > m { m = $1 } END { print int(m / r) + 10 }')
  echo "   (about $length s)"
  sleep "$length"
  status=$(rostopic echo -n1 /merger/status 2>/dev/null | grep -A1 -E 'key: "latency (mean|max) ms"' | grep value | tr -d ' "' | cut -d: -f2 | paste -sd/ || true)
  echo "merger: receipt -> publication latency mean/max ms: ${status:-n/a}"
  report_alignment
  echo "== 3. save_map to $out, the camera robot's graph, ground truth"
  rosservice call /merger/save_map "directory: '$out'" | sed 's/^/merger: /'
  screenshot
  rosservice call /camera_robot/appearance_mapper/save "directory: '$work/eval/appearance_cam'" | sed 's/^/camera: /'
  cp -r "$work/sim/truth" "$work/eval/"
  for grid in "$work/sim"/grid_*; do
    mkdir -p "$work/eval/${grid##*/}" && cp "$grid/wifi.csv" "$work/eval/${grid##*/}/"
  done
  "$wmm" simulate --relabel "$work/eval" >/dev/null
  echo "== 4. against ground truth (wmm eval)"
  "$wmm" eval "$work/eval" "$out/merged.csv" | tee "$out/eval.txt"
  eval_transforms "$work/eval"
  echo "merged map: $out/merged.csv, $out/merged.graphml, $out/merged.png, $out/merged_map.yaml,"
  echo "  $out/transforms.csv, $out/grid_a/map.yaml (SLAM), $out/grid_b/map.yaml (SLAM)"
  exit 0
fi

echo "== 1. the simulated team's data (wmm gen ${team[*]})"
"$wmm" gen "${team[@]}" --out "$work/office"

echo "== 2. a ROS master of our own, the two laser robots, the merger"
port=$((20000 + RANDOM % 20000))
export ROS_MASTER_URI=http://localhost:$port
roscore -p "$port" >"$work/roscore.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do rostopic list >/dev/null 2>&1 && break; sleep 0.2; done

# The laser robots' front ends, replayed from their dataset folders: latched map + wifi_map in
# each robot's own frame, as the grid mapper publishes them (docs/grid_mapper.md).
/usr/bin/python3 - "$root/python" "$work/office"/grid_* >"$work/grid_robots.log" 2>&1 <<'EOF' &
import csv, math, pathlib, sys
import rospy
from geometry_msgs.msg import Quaternion
from nav_msgs.msg import OccupancyGrid
from wifi_map_merge.msg import LocatedWifiScan, WifiAccessPoint, WifiMap

sys.path.insert(0, sys.argv[1])
from wmm_maps import load_map  # map_server's YAML + PGM (comment lines and all)

rospy.init_node("grid_robots_replay")
publishers = []
for folder in map(pathlib.Path, sys.argv[2:]):
    name = folder.name[len("grid_"):]
    frame = "grid_robot_%s/map" % name
    grid_map = load_map(folder / "map.yaml")
    grid = OccupancyGrid()
    grid.header.frame_id = frame
    grid.info.resolution = grid_map.resolution
    grid.info.width, grid.info.height = grid_map.width, grid_map.height
    x, y, yaw = grid_map.origin
    grid.info.origin.position.x, grid.info.origin.position.y = x, y
    grid.info.origin.orientation = Quaternion(0, 0, math.sin(yaw / 2), math.cos(yaw / 2))
    grid.data = grid_map.data
    scans = {}
    with open(folder / "wifi.csv", newline="") as f:
        for r in csv.DictReader(f):
            scans.setdefault((r["stamp"], r["x"], r["y"]), []).append(
                WifiAccessPoint(bssid=r["bssid"], rssi=float(r["rssi"])))
    wifi = WifiMap(map_name=name)
    wifi.header.frame_id = frame
    wifi.scans = [LocatedWifiScan(stamp=rospy.Time.from_sec(float(s)), x=float(x), y=float(y),
                                  access_points=a) for (s, x, y), a in scans.items()]
    for topic, message, kind in (("map", grid, OccupancyGrid), ("wifi_map", wifi, WifiMap)):
        publisher = rospy.Publisher("/grid_robot_%s/%s" % (name, topic), kind, queue_size=1,
                                    latch=True)
        publisher.publish(message)
        publishers.append(publisher)
    print("laser robot %s: map %dx%d, %d WiFi scans" % (name, grid.info.width, grid.info.height,
                                                        len(wifi.scans)), flush=True)
rospy.spin()
EOF
pids+=($!)

prefix="DEMO$$_"
rosparam set /merger/grid_robots "['grid_robot_a=a', 'grid_robot_b=b']"
rosparam set /merger/root_map a
rosparam set /merger/lcm_channel_prefix "$prefix"
rosparam set /merger/journal "$work/merger.journal"
rosparam set /merger/save_directory "$out"
"$merger" __name:=merger >"$work/merger.log" 2>&1 &
pids+=($!)

echo "== 3. the camera robot's vertices over LCM (${prefix}WMM_VERTEX), merged live"
/usr/bin/python3 "$root/scripts/wmm_lcm_send_dataset" "$work/office/appearance_cam" --robot cam \
  --prefix "$prefix" --max-seconds 120 >"$work/camera_robot.log" 2>&1 &
sender=$!
pids+=($sender)
vertices=$(($(cut -d, -f1 "$work/office/appearance_cam/vertices.csv" | sort -u | wc -l) - 1))
/usr/bin/python3 - "$vertices" <<'EOF'
import sys, time
import rospy
from diagnostic_msgs.msg import DiagnosticArray

want = sys.argv[1]
rospy.init_node("demo_wait", anonymous=True)
deadline = time.monotonic() + 120
while time.monotonic() < deadline and not rospy.is_shutdown():
    try:
        array = rospy.wait_for_message("/merger/overlap", DiagnosticArray, timeout=5)
    except rospy.ROSException:
        continue
    for status in array.status:
        values = {kv.key: kv.value for kv in status.values}
        if status.hardware_id == "cam" and values.get("vertices") == want and values.get("decision") != "undecided":
            print("merger: cam:", status.message)
            sys.exit(0)
sys.exit("demo: the merger did not get all %s vertices within 120 s (see work/merger.log)" % want)
EOF
status=$(rostopic echo -n1 /merger/status 2>/dev/null | grep -A1 -E 'key: "latency (mean|max) ms"' | grep value | tr -d ' "' | cut -d: -f2 | paste -sd/ || true)
echo "merger: receipt -> publication latency mean/max ms: ${status:-n/a}"

report_alignment

echo "== 4. save_map to $out"
rosservice call /merger/save_map "directory: '$out'" | sed 's/^/merger: /'
screenshot
kill "$sender" 2>/dev/null || true

echo "== 5. against ground truth (wmm eval)"
"$wmm" eval "$work/office" "$out/merged.csv" | tee "$out/eval.txt"
eval_transforms "$work/office"
"$wmm" merge "$work/office" --out "$work/offline.csv" 2>/dev/null
if cmp -s "$work/offline.csv" "$out/merged.csv"; then
  echo "live merged.csv is identical to the offline \`wmm merge\` of the same data"
else
  echo "note: live merged.csv differs from the offline \`wmm merge\` ($work/offline.csv)"
fi
echo
echo "merged map: $out/merged.csv, $out/merged.graphml, $out/merged.png, $out/merged_map.yaml,"
echo "  $out/transforms.csv"
echo "not run here: SLAM on the laser robots' bags and the appearance graph from the camera"
echo "images; the grid map and the appearance graph come from the simulated team's dataset"
echo "(wmm gen). WMM_DEMO=bags scripts/demo.sh OUT runs that chain (launch_xml/demo.launch)."
