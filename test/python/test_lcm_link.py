"""Python client of the LCM link: unit checks and interoperability with the C++ side
(wmm_lcm_tool) over udpm with ttl=0, on a port of this test process's own."""

import glob
import os
import pathlib
import subprocess
import sys
import time

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))
import lcm  # noqa: E402
import wmm_lcm  # noqa: E402
from fake_lcm import FakeLcm  # noqa: E402
from wmm_lcm.link import sign  # noqa: E402

KEY = b"k" * 32


def tool():
    """wmm_lcm_tool of the sourced workspace (CMAKE_PREFIX_PATH) or $WMM_LCM_TOOL."""
    candidates = [os.environ.get("WMM_LCM_TOOL", "")]
    for prefix in os.environ.get("CMAKE_PREFIX_PATH", "").split(":"):
        candidates.append(os.path.join(prefix, "lib", "wifi_map_merge", "wmm_lcm_tool"))
    candidates += sorted(glob.glob(str(ROOT / ".ws*" / "devel" / "lib" / "wifi_map_merge" /
                                       "wmm_lcm_tool")))
    for candidate in candidates:
        if candidate and os.access(candidate, os.X_OK):
            return candidate
    pytest.fail("wmm_lcm_tool not built: make build TARGETS=wmm_lcm_tool, then source "
                "devel/setup.bash (or set WMM_LCM_TOOL)")


def url(offset):
    return "udpm://239.255.76.67:%d?ttl=0" % (45000 + (os.getpid() % 5000) * 2 + offset)


def key_file(tmp_path):
    path = tmp_path / "team.key"
    path.write_bytes(KEY + b"\n")
    path.chmod(0o600)
    return str(path)


def make_dataset(folder, count):
    folder.mkdir(parents=True)
    rows = ["id,stamp,bssid,rssi"]
    for i in range(count):
        rows.append("%d,%.2f,a4:2b:8c:00:00:%02x,%d" % (i, 10 + i, i % 256, -40 - i % 60))
        rows.append("%d,%.2f,a4:2b:8c:00:01:01,-77" % (i, 10 + i))
    (folder / "vertices.csv").write_text("\n".join(rows) + "\n")
    edges = ["source,target,weight"] + ["%d,%d,%d" % (i, i + 1, 30 + i) for i in range(count - 1)]
    (folder / "edges.csv").write_text("\n".join(edges) + "\n")
    (folder / "images").mkdir()
    (folder / "images" / "0.jpg").write_bytes(b"\xff\xd8\xff\xe0" + b"x" * 5000)


def test_key_file_rules(tmp_path):
    assert wmm_lcm.load_team_key(key_file(tmp_path)) == KEY
    loose = tmp_path / "loose.key"
    loose.write_bytes(KEY)
    loose.chmod(0o644)
    with pytest.raises(wmm_lcm.KeyFileError, match="chmod 600"):
        wmm_lcm.load_team_key(str(loose))
    empty = tmp_path / "empty.key"
    empty.write_bytes(b"")
    empty.chmod(0o600)
    with pytest.raises(wmm_lcm.KeyFileError, match="empty.key: is empty"):
        wmm_lcm.load_team_key(str(empty))


def test_sender_journals_answers_resends_and_refuses_forgeries():
    fake = FakeLcm()
    sender = wmm_lcm.VertexSender(fake, "py_cam", session_id=5, key=KEY, log=lambda text: None)
    sender.publish_vertex(0, 1.0, [("a4:2b:8c:00:00:01", -50.0)])
    sender.publish_vertex(1, 2.0, [], edges=[(0, 9.0)])
    with pytest.raises(wmm_lcm.LinkError):
        sender.publish_vertex(2, 3.0, [], edges=[(7, 1.0)])
    with pytest.raises(wmm_lcm.LinkError):
        sender.publish_vertex(3, 3.0, [("x", 5.0)])
    request = wmm_lcm.wmm.resend_request_t()
    request.header = wmm_lcm.wmm.header_t()
    request.header.robot_id, request.header.session_id, request.header.sequence = "merger", 1, 1
    request.header.tag, request.header.tag_size = b"", 0
    request.target_robot_id, request.target_session_id = "py_cam", 5
    request.num_ranges, request.range_first, request.range_last = 1, [0], [1]
    good = sign(request, KEY)
    fake.handlers["WMM_RESEND"]("WMM_RESEND", sign(request, b"w" * 32))
    tampered = bytearray(good)
    tampered[-3] ^= 1
    fake.handlers["WMM_RESEND"]("WMM_RESEND", bytes(tampered))
    assert sender.counters["rejected_auth"] == 2
    assert sender.counters["vertices_resent"] == 0
    fake.handlers["WMM_RESEND"]("WMM_RESEND", good)
    fake.handlers["WMM_RESEND"]("WMM_RESEND", good)  # a replay
    assert sender.counters["vertices_resent"] == 2
    assert sender.counters["replayed"] == 1
    fake.handlers["WMM_RESULT"]("WMM_RESULT", b"\x00" * 10)
    assert sender.counters["rejected_malformed"] == 1


def test_python_sender_to_cpp_receiver_and_result_back(tmp_path):
    key = key_file(tmp_path)
    count = 25
    receiver = subprocess.Popen(
        [tool(), "receive", "--url", url(0), "--key", key, "--count", str(count),
         "--publish-result", "--max-iterations", "1200"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        lc = lcm.LCM(url(0))
        sender = wmm_lcm.VertexSender(lc, "py_cam", key=wmm_lcm.load_team_key(key),
                                      heartbeat_period=0.1, log=lambda text: None)
        for i in range(count):
            thumbnail = b"\xff\xd8\xff\xe0" + bytes(3000) if i == 3 else b""
            sender.publish_vertex(i, 5.0 + i, [("a4:2b:8c:00:00:%02x" % i, -40.0 - i)],
                                  edges=[(i - 1, 10.0 + i)] if i else [], thumbnail=thumbnail)
        for _ in range(1200):  # bounded: the receiver gives up after 1200 iterations too
            lc.handle_timeout(50)
            sender.poll()
            if sender.latest_result is not None or receiver.poll() is not None:
                break
        for _ in range(40):  # keep answering until the receiver saw the acknowledgement
            if receiver.poll() is not None:
                break
            lc.handle_timeout(50)
            sender.poll()
        out, err = receiver.communicate(timeout=120)
    finally:
        if receiver.poll() is None:
            receiver.kill()
    assert receiver.returncode == 0, err
    lines = [line.split() for line in out.splitlines() if line.startswith("VERTEX")]
    assert sorted(int(line[3]) for line in lines) == list(range(count))
    by_id = {int(line[3]): line for line in lines}
    assert by_id[4][5] == "a4:2b:8c:00:00:04=-44"
    assert by_id[4][6] == "edge:3=14"
    assert by_id[3][-1] == "thumbnail:3004"
    result = sender.latest_result
    assert result is not None and result["robot_id"] == "py_cam"
    assert sorted(p[0] for p in result["placements"]) == list(range(count))
    assert all(p[1] == "lcm_tool" and p[2] == p[0] and p[3] == -p[0] for p in result["placements"])
    assert "rejected_auth=0" in out


def test_cpp_sender_cpp_merger_and_python_listener(tmp_path):
    folder = tmp_path / "data" / "appearance_hall"
    make_dataset(folder, 12)
    common = ["--url", url(1), "--prefix", "PYT_", "--max-iterations", "1200"]
    listener = subprocess.Popen(
        [sys.executable, str(ROOT / "scripts" / "wmm_lcm_listen"), "--url", url(1), "--prefix",
         "PYT_", "--count", "1", "--max-seconds", "120"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(0.5)  # not a threshold: lets the listener subscribe before results fly
    merger = subprocess.Popen([tool(), "receive", "--count", "12", "--publish-result"] + common,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    camera = subprocess.run([tool(), "send", "--dir", str(folder), "--robot", "hall"] + common,
                            capture_output=True, text=True, timeout=180)
    try:
        merger_out, merger_err = merger.communicate(timeout=120)
        listen_out, listen_err = listener.communicate(timeout=150)
    finally:
        for process in (merger, listener):
            if process.poll() is None:
                process.kill()
    assert camera.returncode == 0, camera.stderr
    assert merger.returncode == 0, merger_err
    assert listener.returncode == 0, listen_err
    rows = [line.split(",") for line in listen_out.splitlines()]
    assert sorted(int(row[3]) for row in rows) == list(range(12))
    assert all(row[0] == "hall" and row[4] == "lcm_tool" for row in rows)
    assert sum(1 for line in merger_out.splitlines() if line.startswith("VERTEX")) == 12
    assert "thumbnail:5004" in merger_out


def test_send_dataset_script_to_cpp_receiver(tmp_path):
    folder = tmp_path / "data" / "appearance_lab"
    make_dataset(folder, 8)
    key = key_file(tmp_path)
    merger = subprocess.Popen([tool(), "receive", "--count", "8", "--publish-result", "--url",
                               url(2), "--key", key, "--max-iterations", "1200"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    sender = subprocess.run([sys.executable, str(ROOT / "scripts" / "wmm_lcm_send_dataset"),
                             str(folder), "--url", url(2), "--key", key, "--wait-result",
                             "--max-seconds", "90"], capture_output=True, text=True, timeout=150)
    try:
        merger_out, merger_err = merger.communicate(timeout=120)
    finally:
        if merger.poll() is None:
            merger.kill()
    assert sender.returncode == 0, sender.stderr
    assert merger.returncode == 0, merger_err
    result = [line.split(",") for line in sender.stdout.splitlines()]
    assert sorted(int(row[0]) for row in result) == list(range(8))
    assert all(row[1] == "lcm_tool" for row in result)
    vertices = [line.split() for line in merger_out.splitlines() if line.startswith("VERTEX")]
    assert {line[1] for line in vertices} == {"lab"}
