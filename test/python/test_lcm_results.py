"""The Python client's result assembly when the merger restarts: results are
ordered by (merger session, result id), and parts of two merger sessions never mix. Results
and resend requests for other robots are dropped before they are decoded."""

import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))
import wmm_lcm  # noqa: E402
from wmm_lcm.link import peek_target, sign  # noqa: E402
from fake_lcm import FakeLcm  # noqa: E402

wmm = wmm_lcm.wmm


class Merger:
    """Result messages of one merger session, each with the next sequence."""

    def __init__(self, session):
        self.session, self.sequence = session, 0

    def result(self, result_id, tag, part=0, num_parts=1, count=2, target=("py_cam", 5), key=b""):
        self.sequence += 1
        message = wmm.result_t()
        message.header = wmm.header_t()
        message.header.robot_id, message.header.session_id = "merger", self.session
        message.header.sequence, message.header.tag, message.header.tag_size = self.sequence, b"", 0
        message.target_robot_id, message.target_session_id = target
        message.result_id, message.part, message.num_parts = result_id, part, num_parts
        message.placements = []
        for i in range(count):
            placement = wmm.placement_t()
            placement.vertex_id, placement.map_name = part * count + i, "lab"
            placement.x, placement.y, placement.confidence, placement.sigma = tag, 0.0, 0.5, 1.0
            message.placements.append(placement)
        message.num_placements = count
        return sign(message, key)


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


def test_the_target_is_read_in_place_as_the_decoder_reads_it():
    merger = Merger(7)
    for key in (b"", b"k" * 32):
        data = merger.result(3, 1.0, count=40, target=("cam_12", 99), key=key)
        decoded = wmm.result_t.decode(data)
        assert peek_target(data) == (decoded.target_robot_id, decoded.target_session_id)
    request = wmm.resend_request_t()
    request.header = wmm.header_t()
    request.header.robot_id, request.header.session_id, request.header.sequence = "merger", 7, 9
    request.header.tag, request.header.tag_size = b"", 0
    request.target_robot_id, request.target_session_id = "cam_3", 12
    request.range_first, request.range_last, request.num_ranges = [1], [4], 1
    assert peek_target(sign(request, b"k" * 32)) == ("cam_3", 12)
    assert peek_target(data[:30]) is None  # cut inside the target: the full decode refuses it
    assert peek_target(b"") is None


def test_another_robots_result_is_dropped_before_its_tag_is_checked():
    fake = FakeLcm()
    key = b"team key of 32 bytes, not shown!"
    sender = wmm_lcm.VertexSender(fake, "py_cam", session_id=5, key=key, log=lambda text: None)
    merger = Merger(7)
    # Signed with the wrong key: checked, it would count as rejected_auth.
    deliver(fake, merger.result(1, 1.0, target=("other_cam", 5), key=b"w" * 32))
    deliver(fake, merger.result(2, 1.0, target=("py_cam", 6), key=b"w" * 32))
    assert sender.counters["not_for_us"] == 2
    assert sender.counters["rejected_auth"] == 0
    deliver(fake, merger.result(3, 1.0, key=b"w" * 32))  # ours: checked and refused
    assert sender.counters["rejected_auth"] == 1
    deliver(fake, merger.result(4, 1.0, key=key))
    assert sender.latest_result["result_id"] == 4
    deliver(fake, merger.result(5, 1.0)[:40])  # cut short: the full decode says so
    assert sender.counters["rejected_malformed"] == 1
