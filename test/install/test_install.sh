#!/usr/bin/env bash
# The install space: `catkin_make install` of the built workspace WS into a
# temporary prefix, then, in an environment that knows only that prefix (no source tree, no
# devel space): the nodes, nodelets, launch files, rviz config, maps, Python modules and LCM
# types are there; no installed text file points into the source or build tree; and the three
# robots' launch files start from the prefix (merger as a nodelet, a grid robot, a camera
# robot as a nodelet), each seen by its topics or services.
#   test/install/test_install.sh WS     (WS built by `make build WS=...`)
# Prints one line per check and "N passed, N failed"; exits 1 when a check failed.
set -uo pipefail
ws=$(cd "${1:?usage: test/install/test_install.sh WS}" && pwd)
root=$(cd "$(dirname "$(readlink -f "$0")")/../.." && pwd)
export PATH=/usr/bin:/bin:/usr/sbin:/sbin
tmp=$(mktemp -d /tmp/wmm_install_test.XXXXXX)
prefix=$tmp/prefix
passed=0
failed=0
pids=()
# catkin runs unsourced: it chains an install space to every workspace on CMAKE_PREFIX_PATH
# when it is configured, and a sourced devel space is no underlay to ship.
clean_env=(env -i HOME="$HOME" PATH="$PATH" LANG=C.UTF-8)

cleanup() {
  # Each background launch is a process group of its own (start_installed): roslaunch stops its
  # nodes on SIGINT; what is still there after that is killed.
  for pid in "${pids[@]}"; do kill -INT -- "-$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
    kill -KILL -- "-$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  done
  # The workspace's own install prefix again (catkin_make's default).
  "${clean_env[@]}" cmake -DCMAKE_INSTALL_PREFIX="$ws/install" "$ws/build" >/dev/null 2>&1 || true
  rm -rf "$tmp"
}
trap cleanup EXIT

check() {  # check NAME COMMAND...: one line per check
  local name=$1
  shift
  if "$@" >"$tmp/check.log" 2>&1; then
    echo "ok: $name"
    passed=$((passed + 1))
  else
    echo "FAIL: $name"
    sed 's/^/    /' "$tmp/check.log" | tail -20
    failed=$((failed + 1))
  fi
}

finish() {
  echo "install: $passed passed, $failed failed"
  [ "$failed" -eq 0 ]
  exit $?
}

echo "== catkin_make install into $prefix"
if ! "${clean_env[@]}" catkin_make -C "$ws" -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
    -DCMAKE_INSTALL_PREFIX="$prefix" install >"$tmp/install.log" 2>&1; then
  tail -30 "$tmp/install.log"
  failed=1
  finish
fi

# Runs a command with only the prefix sourced: a fresh environment, its own ROS_HOME.
installed() {
  env -i HOME="$tmp/home" PATH="$PATH" ROS_HOME="$tmp/ros_home" XDG_CACHE_HOME="$tmp/cache" \
    ROS_MASTER_URI="${ROS_MASTER_URI:-http://localhost:11311}" LANG=C.UTF-8 \
    bash -c "source '$prefix/setup.bash' && cd '$tmp' && $1"
}
mkdir -p "$tmp/home" "$tmp/ros_home"
# installed "COMMAND" in the background, logging to LOG, in a process group of its own whose
# leader is COMMAND itself (setsid, env and bash exec into it), so that cleanup ends it all.
start_installed() {
  setsid env -i HOME="$tmp/home" PATH="$PATH" ROS_HOME="$tmp/ros_home" XDG_CACHE_HOME="$tmp/cache" \
    ROS_MASTER_URI="$ROS_MASTER_URI" LANG=C.UTF-8 \
    bash -c "source '$prefix/setup.bash' && cd '$tmp' && exec $2" >"$1" 2>&1 &
  pids+=($!)
}

share=$prefix/share/wifi_map_merge
bin=$prefix/lib/wifi_map_merge
python=$prefix/lib/python3/dist-packages
files_present() {
  local missing=0
  for f in "$@"; do [ -e "$f" ] || { echo "missing $f"; missing=1; }; done
  return $missing
}
check "nodes and tools installed" files_present "$bin"/{merger_node,grid_mapper,wifi_logger,wifi_map_server,appearance_mapper,wifi_scanner,wmm,wmm_engine,wmm_lcm_tool,wmm_lcm_send_dataset,wmm_lcm_listen}
check "nodelet libraries and plugin description installed" files_present \
  "$prefix"/lib/libwmm_{merger,grid_mapper,wifi_logger,appearance}_nodelet.so "$share/nodelet_plugins.xml"
check "launch files, rviz config, maps, parameters installed" files_present \
  "$share"/launch_xml/{grid_robot,wifi_logger,wifi_map_server,camera_robot,merger,demo,demo_grid_robot}.launch "$share/rviz/merger.rviz" \
  "$share"/maps/office.{pgm,yaml} "$share"/config/{merger.yaml,grid_mapper.yaml,grid_mapper.ini,wifi_logger.yaml}
check "LCM types installed" files_present "$share"/lcm/{header_t,vertex_t,heartbeat_t,resend_request_t,placement_t,result_t}.lcm
check "Python modules installed" files_present "$python"/{wifi_scanner,wmm_lcm,wmm_maps}/__init__.py \
  "$python/wifi_map_merge/msg/_WifiMap.py"

# Installed text files name no path of the source tree or the workspace (build, devel).
no_tree_paths() {
  ! grep -rIlF -e "$root" -e "$ws" "$share" "$python"/{wifi_scanner,wmm_lcm,wmm_maps} "$prefix"/*.sh
}
check "no installed text file points into the source or build tree" no_tree_paths

check "rospack finds the package in the prefix" installed \
  "[ \"\$(rospack find wifi_map_merge)\" = '$share' ]"
check "nodelet finds the plugins of the prefix" installed \
  "rospack plugins --attrib=plugin nodelet | grep -qx 'wifi_map_merge $share/nodelet_plugins.xml'"
check "Python modules and LCM types load from the prefix" installed \
  "python3 -c 'import wifi_scanner.parsing, wmm_lcm, wmm_maps, wifi_map_merge.msg as msg
from wmm_lcm.types import types_dir
for module in (wifi_scanner, wmm_lcm, wmm_maps, msg):
    assert module.__file__.startswith(\"$prefix/\"), module.__file__
assert str(types_dir()) == \"$share/lcm\", types_dir()
assert wmm_lcm.wmm.vertex_t'"
check "wmm runs from the prefix" installed "'$bin/wmm' gen --world office --seed 1 --out '$tmp/office' >/dev/null \
  && '$bin/wmm_engine' merge '$tmp/office' --out '$tmp/merged.csv' && [ -s '$tmp/merged.csv' ]"
check "wmm slam defaults to the installed SLAM configuration" installed \
  "'$bin/wmm' slam --help 2>&1 | grep -qF '(--config defaults to $share/config/grid_mapper.ini)'"

echo "== launch files from the prefix"
port=$((20000 + RANDOM % 20000))
export ROS_MASTER_URI=http://localhost:$port
start_installed "$tmp/roscore.log" "roscore -p $port"
installed "for i in \$(seq 150); do rostopic list >/dev/null 2>&1 && exit 0; sleep 0.2; done; exit 1" ||
  { echo "FAIL: no ROS master"; failed=$((failed + 1)); finish; }
url="udpm://239.255.76.67:7667?ttl=0"
start_installed "$tmp/merger.log" "roslaunch wifi_map_merge merger.launch nodelet:=true \
  lcm_url:='$url' lcm_channel_prefix:=INSTALL_TEST_ journal:='$tmp/merger.journal'"
start_installed "$tmp/grid.log" "env ROS_NAMESPACE=robot1 roslaunch wifi_map_merge grid_robot.launch"
start_installed "$tmp/camera.log" "env ROS_NAMESPACE=robot2 roslaunch wifi_map_merge camera_robot.launch \
  nodelet:=true lcm_url:='' output_directory:='$tmp/cam'"
# Bounded waits (a count, not a speed), so that a node that never comes up fails its check
# instead of hanging the test.
wait_for() { installed "for i in \$(seq 300); do $1 && exit 0; sleep 0.4; done; exit 1"; }
check "merger.launch nodelet:=true publishes /merger/status" installed \
  "timeout 120 rostopic echo -n1 /merger/status >/dev/null"
check "camera_robot.launch nodelet:=true publishes its status" installed \
  "timeout 120 rostopic echo -n1 /robot2/appearance_mapper/status >/dev/null"
check "grid_robot.launch serves /robot1/save_map" wait_for "rosservice list 2>/dev/null | grep -qx /robot1/save_map"
check "the grid mapper runs the prefix's executable" wait_for "ps -eo args | grep -qF '$bin/grid_mapper'"
if [ "$failed" -gt 0 ]; then
  for log in merger grid camera; do echo "--- $log.log"; tail -15 "$tmp/$log.log"; done
fi
finish
