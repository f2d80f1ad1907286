"""The launch files of launch_xml/ as roslaunch loads them (no master, no node started):
/use_sim_time stays global when a file is included in a namespace, and the camera robot and the
merger agree on one LCM URL default that reaches other hosts."""
import os
import sys
import re
import tempfile

import pytest

ROOT = os.path.realpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
LAUNCH = os.path.join(ROOT, "launch_xml")
roslaunch_config = pytest.importorskip("roslaunch.config")

INCLUDABLE = ["grid_robot.launch", "wifi_logger.launch", "camera_robot.launch", "merger.launch"]


@pytest.fixture(autouse=True)
def environment(monkeypatch):
    """$(find wifi_map_merge) is this clone even without a sourced workspace; the LCM defaults
    as written in the files."""
    paths = [p for p in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
    monkeypatch.setenv("ROS_PACKAGE_PATH", os.pathsep.join([ROOT] + paths))
    monkeypatch.delenv("WMM_LCM_URL", raising=False)


def load(xml, args=()):
    """The roslaunch configuration of a launch file given as XML text, with name:=value args."""
    with tempfile.NamedTemporaryFile("w", suffix=".launch", delete=False) as f:
        f.write(xml)
    saved = list(sys.argv)
    sys.argv = ["roslaunch"] + list(args)
    try:
        return roslaunch_config.load_config_default([f.name], None, verbose=False)
    finally:
        sys.argv = saved
        os.unlink(f.name)


def included(launch_file, namespace, args=()):
    """launch_file included inside <group ns=namespace>, as a fleet launch file does."""
    arg_xml = "".join('<arg name="%s" value="%s"/>' % a for a in args)
    return load('<launch><group ns="%s"><include file="%s">%s</include></group></launch>'
                % (namespace, os.path.join(LAUNCH, launch_file), arg_xml))


@pytest.mark.parametrize("launch_file", INCLUDABLE)
@pytest.mark.parametrize("sim_time", ["true", "false"])
def test_use_sim_time_is_global_when_included_in_a_namespace(launch_file, sim_time):
    config = included(launch_file, "robot1", [("use_sim_time", sim_time)])
    assert config.params["/use_sim_time"].value == (sim_time == "true")
    assert [p for p in config.params if p.endswith("/use_sim_time") and p != "/use_sim_time"] == []


@pytest.mark.parametrize("sim_time", ["true", "false"])
def test_wifi_map_server_keeps_the_clock_global_in_a_namespace(sim_time):
    config = included("wifi_map_server.launch", "robot3",
                      [("use_sim_time", sim_time), ("directory", "/tmp/grid_a")])
    assert config.params["/use_sim_time"].value == (sim_time == "true")
    assert config.params["/robot3/wifi_map_server/directory"].value == "/tmp/grid_a"
    assert [p for p in config.params if p.endswith("/use_sim_time") and p != "/use_sim_time"] == []


def test_demo_sets_the_global_clock():
    config = load(open(os.path.join(LAUNCH, "demo.launch")).read(), ["sim_dir:=/tmp/sim"])
    assert config.params["/use_sim_time"].value is True
    assert [p for p in config.params if p.endswith("/use_sim_time") and p != "/use_sim_time"] == []


@pytest.mark.parametrize("robots", [1, 2, 3])
def test_demo_runs_one_grid_mapper_per_laser_robot_and_the_merger_lists_them(robots):
    args = ["sim_dir:=/tmp/sim", "headless:=true"] + (["grid_robots:=%d" % robots] if robots > 1 else [])
    config = load(open(os.path.join(LAUNCH, "demo.launch")).read(), args)
    names = ["grid_robot", "grid_robot_b", "grid_robot_c"][:robots]
    mappers = sorted(n.namespace + n.name for n in config.nodes if n.type == "grid_mapper")
    assert mappers == sorted("/%s/grid_mapper" % ns for ns in names)
    for ns, map_name in zip(names, "abc"):
        assert config.params["/%s/grid_mapper/map_name" % ns].value == map_name
        for frame in ("map", "odom", "base"):
            value = config.params["/%s/grid_mapper/%s_frame" % (ns, frame)].value
            assert value == "%s/%s" % (ns, "base_link" if frame == "base" else frame)
    bags = next(n for n in config.nodes if n.name == "bags").args.split()
    assert bags[bags.index("-r") + 2:] == ["/tmp/sim/bags/%s.bag" % ns for ns in names + ["camera_robot"]]
    assert config.params["/merger/grid_robots"].value == ["%s=%s" % p for p in zip(names, "abc")]
    assert config.params["/merger/root_map"].value == "a"


@pytest.mark.parametrize("nodelet", ["false", "true"])
def test_merger_nodelet_loads_into_its_manager(nodelet):
    config = included("merger.launch", "fleet", [("nodelet", nodelet)])
    names = {n.namespace + n.name: n for n in config.nodes}
    if nodelet == "true":
        assert names["/fleet/merger"].args.split() == ["load", "wifi_map_merge/MergerNodelet",
                                                       "merger_manager"]
        assert names["/fleet/merger_manager"].args == "manager"
    else:
        assert names["/fleet/merger"].type == "merger_node"


def lcm_urls(args=()):
    """The lcm_url parameters the camera robot's and the merger's nodes get."""
    urls = {}
    for launch_file, node in [("camera_robot.launch", "appearance_mapper"), ("merger.launch", "merger")]:
        config = load(open(os.path.join(LAUNCH, launch_file)).read(), args)
        urls[launch_file] = config.params["/%s/lcm_url" % node].value
    return urls


def documented_lcm_url():
    """The multi-host default that docs/lcm.md documents."""
    with open(os.path.join(ROOT, "docs", "lcm.md"), encoding="utf-8") as f:
        found = re.search(r"default `(udpm://[^`]+)`", f.read())
    assert found, "docs/lcm.md does not document the launch files' LCM URL default"
    return found.group(1)


def test_camera_robot_and_merger_share_a_multi_host_lcm_url_default():
    urls = lcm_urls()
    assert urls["camera_robot.launch"] == urls["merger.launch"] == documented_lcm_url()
    ttl = re.search(r"[?&]ttl=(\d+)", urls["merger.launch"])
    assert ttl and int(ttl.group(1)) >= 1, "ttl=0 never leaves this host"


def test_one_environment_variable_sets_both_sides(monkeypatch):
    monkeypatch.setenv("WMM_LCM_URL", "udpm://239.255.76.68:7668?ttl=2")
    assert set(lcm_urls().values()) == {"udpm://239.255.76.68:7668?ttl=2"}


def test_lcm_url_argument_overrides_the_default():
    assert set(lcm_urls(["lcm_url:=udpm://239.255.76.67:7667?ttl=0"]).values()) == {
        "udpm://239.255.76.67:7667?ttl=0"}
