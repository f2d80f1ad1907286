"""The Python client's result assembly when the merger restarts: results are
ordered by (merger session, result id), and parts of two merger sessions never mix."""

import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))
import wmm_lcm  # noqa: E402
from wmm_lcm.link import sign  # noqa: E402
from fake_lcm import FakeLcm  # noqa: E402

wmm = wmm_lcm.wmm


class Merger:
    """Result messages of one merger session, each with the next sequence."""

    def __init__(self, session):
        self.session, self.sequence = session, 0

    def result(self, result_id, tag, part=0, num_parts=1, count=2):
        self.sequence += 1
        message = wmm.result_t()
        message.header = wmm.header_t()
        message.header.robot_id, message.header.session_id = "merger", self.session
        message.header.sequence, message.header.tag, message.header.tag_size = self.sequence, b"", 0
        message.target_robot_id, message.target_session_id = "py_cam", 5
        message.result_id, message.part, message.num_parts = result_id, part, num_parts
        message.placements = []
        for i in range(count):
            placement = wmm.placement_t()
            placement.vertex_id, placement.map_name = part * count + i, "lab"
            placement.x, placement.y, placement.confidence, placement.sigma = tag, 0.0, 0.5, 1.0
            message.placements.append(placement)
        message.num_placements = count
        return sign(message, b"")


def make_sender():
    fake = FakeLcm()
    results = []
    sender = wmm_lcm.VertexSender(fake, "py_cam", session_id=5, log=lambda text: None,
                                  on_result=results.append)
    return fake, sender, results


def deliver(fake, data):
    fake.handlers["WMM_RESULT"]("WMM_RESULT", data)


def acknowledged(fake, sender):
    sender.publish_heartbeat()
    heartbeat = wmm.heartbeat_t.decode(fake.published[-1][1])
    return heartbeat.result_id_received


def test_restarted_merger_supersedes_despite_a_smaller_id():
    fake, sender, results = make_sender()
    old, new = Merger(7), Merger(8)
    for result_id in range(1, 7):
        deliver(fake, old.result(result_id, 100.0))
    assert sender.latest_result["result_id"] == 6
    deliver(fake, new.result(1, 200.0))
    assert sender.latest_result["merger_session_id"] == 8
    assert sender.latest_result["result_id"] == 1
    assert all(p[2] == 200.0 for p in sender.latest_result["placements"])
    assert acknowledged(fake, sender) == 1
    deliver(fake, old.result(7, 100.0))  # a late datagram of the dead merger
    assert sender.latest_result["merger_session_id"] == 8
    assert len(results) == 7


def test_parts_of_two_merger_sessions_are_never_mixed():
    fake, sender, results = make_sender()
    old, new = Merger(7), Merger(8)
    deliver(fake, old.result(6, 100.0))
    deliver(fake, old.result(7, 150.0, part=0, num_parts=3))  # the rest lost: merger killed
    deliver(fake, new.result(7, 200.0, part=1, num_parts=3))
    deliver(fake, new.result(7, 200.0, part=2, num_parts=3))
    assert sender.latest_result["result_id"] == 6
    assert sender.latest_result["merger_session_id"] == 7
    deliver(fake, new.result(7, 200.0, part=0, num_parts=3))
    assert sender.latest_result["merger_session_id"] == 8
    assert len(sender.latest_result["placements"]) == 6
    assert all(p[2] == 200.0 for p in sender.latest_result["placements"])
    assert len(results) == 2
