"""The camera-robot end of the link, mirroring the C++ VertexSender (include/wifi_map_merge/
lcm/vertex_sender.h): same messages, same signing, same checks."""

import hashlib
import hmac
import math
import os
import random
import re
import stat
import struct
import sys
import time

from .types import wmm

TAG_SIZE = 32
MIN_KEY_SIZE = 16
MAX_KEY_SIZE = 4096
MAX_MESSAGE_BYTES = 60000
MAX_THUMBNAIL_BYTES = 32000
MAX_RANGES = 1024
ROBOT_ID = re.compile(r"^[a-z0-9_]{1,64}$")
MAP_NAME = re.compile(r"^[a-z0-9_]{0,64}$")


class LinkError(ValueError):
    """A vertex or option that breaks the contract."""


class KeyFileError(LinkError):
    def __init__(self, path, reason):
        super().__init__("team key file %s: %s" % (path, reason))
        self.path = path


class Channels:
    def __init__(self, prefix=""):
        self.vertex = prefix + "WMM_VERTEX"
        self.heartbeat = prefix + "WMM_HEARTBEAT"
        self.resend = prefix + "WMM_RESEND"
        self.result = prefix + "WMM_RESULT"


def load_team_key(path):
    """Same rules as the C++ loadTeamKey: private regular file, one trailing newline dropped."""
    try:
        info = os.stat(path)
    except OSError:
        raise KeyFileError(path, "cannot be read (missing?)")
    if not stat.S_ISREG(info.st_mode):
        raise KeyFileError(path, "is not a regular file")
    if info.st_mode & 0o077:
        raise KeyFileError(path, "is accessible by group or others (mode %04o); run chmod 600 %s"
                           % (info.st_mode & 0o7777, path))
    with open(path, "rb") as f:
        key = f.read(MAX_KEY_SIZE + 3)
    if key.endswith(b"\n"):
        key = key[:-1]
    if key.endswith(b"\r"):
        key = key[:-1]
    if not key:
        raise KeyFileError(path, "is empty")
    if len(key) < MIN_KEY_SIZE:
        raise KeyFileError(path, "holds %d bytes, fewer than %d" % (len(key), MIN_KEY_SIZE))
    if len(key) > MAX_KEY_SIZE:
        raise KeyFileError(path, "is larger than %d bytes" % MAX_KEY_SIZE)
    return key


def new_session_id():
    """Microseconds since the epoch * 16 + random bits: later starts get larger ids."""
    return int(time.time() * 1e6) * 16 + random.SystemRandom().randrange(16)


def to_ranges(ids):
    ranges = []
    for i in sorted(ids):
        if ranges and ranges[-1][1] + 1 == i:
            ranges[-1][1] = i
        else:
            ranges.append([i, i])
    return [tuple(r) for r in ranges]


def ranges_digest(ranges):
    return hashlib.sha256(b"".join(struct.pack(">qq", a, b) for a, b in ranges)).digest()


def sign(message, key):
    """Fills message.header.tag (HMAC-SHA256 of the encoding with an empty tag) and encodes."""
    message.header.tag = b""
    message.header.tag_size = 0
    if key:
        message.header.tag = hmac.new(key, message.encode(), hashlib.sha256).digest()
        message.header.tag_size = TAG_SIZE
    return message.encode()


class ReplayGuard:
    """Sliding window of sequences per sender stream, as the C++ ReplayWindow."""

    def __init__(self, window=4096, max_streams=256):
        self.window = window
        self.max_streams = max_streams
        self.streams = {}

    def accept(self, robot_id, session_id, sequence):
        if sequence <= 0:
            return False
        key = (robot_id, session_id)
        highest, seen = self.streams.pop(key, (0, set()))
        if len(self.streams) >= self.max_streams:
            self.streams.pop(next(iter(self.streams)))
        self.streams[key] = (highest, seen)  # most recently used goes last
        if sequence <= highest - self.window or sequence in seen:
            return False
        seen.add(sequence)
        highest = max(highest, sequence)
        seen = {s for s in seen if s > highest - self.window}
        self.streams[key] = (highest, seen)
        return True


def peek_target(data):
    """(target_robot_id, target_session_id) of an encoded result_t or resend_request_t, read in
    place, or None when they cannot be read there (the full decode then says what is wrong).

    Every camera robot receives every robot's results and resend requests on one channel; a
    full decode, its canonical check and the HMAC of another robot's result cost each of N
    robots N times the work that is theirs (at 50 robots, more than two cores). LCM lays the
    fields out in order after the 8-byte fingerprint: the header's robot_id (int32 length with
    the NUL, bytes, NUL), session_id and sequence (int64), tag_size (int16) and tag, then the
    target's robot_id and session_id."""
    try:
        offset = 8
        (length,) = struct.unpack_from(">i", data, offset)
        if length < 1:
            return None
        offset += 4 + length + 16  # robot_id, session_id, sequence
        (tag_size,) = struct.unpack_from(">h", data, offset)
        if tag_size < 0:
            return None
        offset += 2 + tag_size
        (length,) = struct.unpack_from(">i", data, offset)
        if length < 1 or offset + 4 + length > len(data):
            return None
        target = bytes(data[offset + 4:offset + 3 + length]).decode("ascii")
        (session,) = struct.unpack_from(">q", data, offset + 4 + length)
        return target, session
    except (struct.error, UnicodeDecodeError):
        return None


def decode_verified(cls, data, key, counters, log):
    """The message, or None after counting and logging why it was refused."""
    if len(data) > MAX_MESSAGE_BYTES:
        return _refuse(counters, log, "rejected_malformed", "%d bytes, above the limit" % len(data))
    try:
        message = cls.decode(data)
        canonical = message.encode()
    except Exception as error:  # the generated decoders raise ValueError, struct.error, ...
        return _refuse(counters, log, "rejected_malformed",
                       "not a valid %s encoding (%s)" % (cls.__name__, error))
    if canonical != bytes(data):
        return _refuse(counters, log, "rejected_malformed", "non-canonical %s" % cls.__name__)
    header = message.header
    if not ROBOT_ID.match(header.robot_id) or header.session_id <= 0 or header.sequence <= 0:
        return _refuse(counters, log, "rejected_malformed", "bad header")
    if header.tag_size not in (0, TAG_SIZE):
        return _refuse(counters, log, "rejected_malformed", "tag of %d bytes" % header.tag_size)
    if key:
        tag = bytes(header.tag)
        if not tag:
            return _refuse(counters, log, "rejected_auth", "no authentication tag")
        header.tag, header.tag_size = b"", 0
        expected = hmac.new(key, message.encode(), hashlib.sha256).digest()
        header.tag, header.tag_size = tag, len(tag)
        if not hmac.compare_digest(expected, tag):
            return _refuse(counters, log, "rejected_auth",
                           "authentication tag does not match (altered, forged or another key)")
    return message


def _refuse(counters, log, counter, why):
    counters[counter] += 1
    log("refused message: " + why)
    return None


def _stderr_log(text):
    print("[wmm_lcm] " + text, file=sys.stderr)


class ResultAssembler:
    """Collects the parts of merge results; add() gives each newest result once.

    Results are ordered by (merger session, result id): a restarted merger (a larger session)
    supersedes the earlier session's results whatever their ids, and parts of two sessions
    are never assembled into one result."""

    def __init__(self):
        # (robot, session) -> ((merger robot, merger session, result_id), num_parts, {part: placements})
        self.pending = {}
        self.latest = {}   # (robot, session) -> (merger session, result_id)

    def add(self, message):
        stream = (message.target_robot_id, message.target_session_id)
        merger = (message.header.robot_id, message.header.session_id)
        order = (merger[1], message.result_id)
        if stream in self.latest and order <= self.latest[stream]:
            return None
        key, num_parts, parts = self.pending.get(stream, (None, 0, {}))
        if key != merger + (message.result_id,):
            if key is not None and order < (key[1], key[2]):
                return None
            key, num_parts, parts = merger + (message.result_id,), message.num_parts, {}
        if message.num_parts != num_parts:
            return None
        parts[message.part] = message.placements
        self.pending[stream] = (key, num_parts, parts)
        if len(parts) < num_parts:
            return None
        del self.pending[stream]
        self.latest[stream] = order
        placements = [(p.vertex_id, p.map_name, p.x, p.y, p.confidence, p.sigma)
                      for part in sorted(parts) for p in parts[part]]
        return {"robot_id": stream[0], "session_id": stream[1], "result_id": message.result_id,
                "merger_robot_id": merger[0], "merger_session_id": merger[1],
                "placements": placements}


def check_result(message):
    if not ROBOT_ID.match(message.target_robot_id) or message.target_session_id <= 0:
        return "invalid target stream"
    if message.result_id <= 0 or not 0 <= message.part < message.num_parts <= 1000:
        return "bad result id or part"
    for p in message.placements:
        values = (p.x, p.y, p.confidence, p.sigma)
        if (p.vertex_id < 0 or not MAP_NAME.match(p.map_name)
                or not all(math.isfinite(v) for v in values)
                or not 0.0 <= p.confidence <= 1.0 or p.sigma < 0.0):
            return "bad placement of vertex %d" % p.vertex_id
    return ""


class VertexSender:
    """Publishes vertices, answers resend requests, sends heartbeats from poll(), assembles
    results. Single-threaded: call poll() and lc.handle_timeout() from one loop."""

    def __init__(self, lc, robot_id, session_id=None, key=None, channels=None,
                 heartbeat_period=1.0, max_resend_per_request=256, clock=time.monotonic,
                 log=_stderr_log, on_result=None):
        if not ROBOT_ID.match(robot_id or ""):
            raise LinkError("robot id %r is not [a-z0-9_]+" % robot_id)
        self.lc = lc
        self.robot_id = robot_id
        self.session_id = session_id or new_session_id()
        self.key = key or b""
        self.channels = channels or Channels()
        self.heartbeat_period = heartbeat_period
        self.max_resend_per_request = max_resend_per_request
        self.clock = clock
        self.log = log
        self.on_result = on_result
        self.sequence = 0
        self.journal = {}
        self.page = 0
        self.next_heartbeat = clock()
        self.replay = ReplayGuard()
        self.results = ResultAssembler()
        self.latest_result = None
        self.counters = dict.fromkeys(
            ["vertices_published", "vertices_resent", "heartbeats_sent",
             "resend_requests_received", "thumbnails_dropped", "results_completed",
             "not_for_us", "rejected_auth", "rejected_malformed", "replayed"], 0)
        self.subscriptions = [lc.subscribe(self.channels.resend, self.handle_resend),
                              lc.subscribe(self.channels.result, self.handle_result)]

    def _header(self):
        self.sequence += 1
        header = wmm.header_t()
        header.robot_id, header.session_id, header.sequence = (
            self.robot_id, self.session_id, self.sequence)
        header.tag, header.tag_size = b"", 0
        return header

    def publish_vertex(self, vertex_id, stamp, readings, edges=(), thumbnail=b""):
        """readings: [(bssid, rssi)]; edges: [(earlier vertex id, weight)]; thumbnail: JPEG."""
        name = "vertex %d" % vertex_id
        if vertex_id < 0 or vertex_id in self.journal:
            raise LinkError(name + ": negative or already published")
        if not math.isfinite(stamp):
            raise LinkError(name + ": stamp is not finite")
        if len(readings) > 1024 or len(edges) > 1024:
            raise LinkError(name + ": more than 1024 readings or edges")
        bssids = set()
        for bssid, rssi in readings:
            if not bssid or bssid in bssids or not re.match(r"^[!-+\--~]{1,64}$", bssid):
                raise LinkError(name + ": empty, repeated or unprintable BSSID %r" % bssid)
            if not (math.isfinite(rssi) and -120.0 <= rssi <= 0.0):
                raise LinkError(name + ": RSSI %r of %s outside [-120, 0]" % (rssi, bssid))
            bssids.add(bssid)
        for target, weight in edges:
            if target >= vertex_id or target not in self.journal:
                raise LinkError(name + ": edge to %d, not an earlier published vertex" % target)
            if not (math.isfinite(weight) and weight > 0):
                raise LinkError(name + ": edge to %d has weight %r, not > 0" % (target, weight))
        if len({t for t, _ in edges}) != len(edges):
            raise LinkError(name + ": two edges to the same vertex")
        if thumbnail and thumbnail[:3] != b"\xff\xd8\xff":
            raise LinkError(name + ": thumbnail is not a JPEG")
        message = wmm.vertex_t()
        message.vertex_id, message.stamp = vertex_id, float(stamp)
        message.bssid = [b for b, _ in readings]
        message.rssi = [float(r) for _, r in readings]
        message.num_readings = len(readings)
        message.edge_target = [int(t) for t, _ in edges]
        message.edge_weight = [float(w) for _, w in edges]
        message.num_edges = len(edges)
        message.header = self._header()
        self.sequence -= 1  # that header only measures the message
        message.thumbnail = bytes(thumbnail) if len(thumbnail) <= MAX_THUMBNAIL_BYTES else b""
        message.thumbnail_size = len(message.thumbnail)
        if len(message.encode()) + TAG_SIZE > MAX_MESSAGE_BYTES:
            message.thumbnail, message.thumbnail_size = b"", 0
        if len(message.thumbnail) != len(thumbnail):
            self.counters["thumbnails_dropped"] += 1
            self.log("%s: thumbnail of %d bytes dropped, it would not fit" % (name, len(thumbnail)))
        if len(message.encode()) + TAG_SIZE > MAX_MESSAGE_BYTES:
            raise LinkError(name + ": encodes to more than %d bytes" % MAX_MESSAGE_BYTES)
        self._publish_journaled(message)
        self.journal[vertex_id] = message
        self.counters["vertices_published"] += 1

    def _publish_journaled(self, message):
        message.header = self._header()
        self.lc.publish(self.channels.vertex, sign(message, self.key))

    def publish_heartbeat(self):
        ranges = to_ranges(self.journal)
        if self.page * MAX_RANGES >= len(ranges):
            self.page = 0
        page = ranges[self.page * MAX_RANGES:(self.page + 1) * MAX_RANGES]
        message = wmm.heartbeat_t()
        message.header = self._header()
        message.vertex_count = len(self.journal)
        message.highest_vertex_id = max(self.journal) if self.journal else -1
        message.total_ranges = len(ranges)
        message.first_range_index = self.page * MAX_RANGES if page else 0
        message.num_ranges = len(page)
        message.range_first = [a for a, _ in page]
        message.range_last = [b for _, b in page]
        message.ranges_digest = ranges_digest(ranges)
        message.result_id_received = self.latest_result["result_id"] if self.latest_result else -1
        self.page += 1
        self.counters["heartbeats_sent"] += 1
        self.lc.publish(self.channels.heartbeat, sign(message, self.key))

    def poll(self):
        now = self.clock()
        if now >= self.next_heartbeat:
            self.next_heartbeat = now + self.heartbeat_period
            self.publish_heartbeat()

    def _admit(self, message):
        header = message.header
        if not self.replay.accept(header.robot_id, header.session_id, header.sequence):
            self.counters["replayed"] += 1
            return False
        return True

    def _for_us(self, message):
        if (message.target_robot_id, message.target_session_id) != (self.robot_id,
                                                                      self.session_id):
            self.counters["not_for_us"] += 1
            return False
        return True

    def _addressed_elsewhere(self, data):
        """Another stream's message, known before decoding it (peek_target): counted, dropped."""
        target = peek_target(data)
        if target is None or target == (self.robot_id, self.session_id):
            return False
        self.counters["not_for_us"] += 1
        return True

    def handle_resend(self, channel, data):
        if self._addressed_elsewhere(data):
            return
        message = decode_verified(wmm.resend_request_t, data, self.key, self.counters, self.log)
        if message is None:
            return
        pairs = list(zip(message.range_first, message.range_last))
        if (message.num_ranges > MAX_RANGES or any(a < 0 or b < a for a, b in pairs)
                or any(pairs[i][0] <= pairs[i - 1][1] for i in range(1, len(pairs)))):
            _refuse(self.counters, self.log, "rejected_malformed", "bad resend ranges")
            return
        if not self._admit(message) or not self._for_us(message):
            return
        self.counters["resend_requests_received"] += 1
        answered = 0
        for vertex_id in sorted(self.journal):
            if any(a <= vertex_id <= b for a, b in pairs):
                if answered == self.max_resend_per_request:
                    return
                self._publish_journaled(self.journal[vertex_id])
                answered += 1
                self.counters["vertices_resent"] += 1

    def handle_result(self, channel, data):
        if self._addressed_elsewhere(data):
            return
        message = decode_verified(wmm.result_t, data, self.key, self.counters, self.log)
        if message is None:
            return
        why = check_result(message)
        if why:
            _refuse(self.counters, self.log, "rejected_malformed", "result: " + why)
            return
        if not self._admit(message) or not self._for_us(message):
            return
        result = self.results.add(message)
        if result is not None:
            self.latest_result = result
            self.counters["results_completed"] += 1
            if self.on_result:
                self.on_result(result)
