#!/usr/bin/env python3
"""One simulated camera robot of bench/fleet.py: sends an appearance_<name>/ folder's vertices
over LCM at a fixed rate (edges with their larger end, as the appearance mapper does), answers
resend requests, and records when the merger's results first place each vertex.

usage: fleet_camera.py FOLDER --robot R --url U --prefix P --rate HZ --out FILE.json
       [--linger S]   (seconds to wait for the last results after the last vertex)
Writes {"robot", "sent", "resent", "placed", "latencies_s": [...]} where a latency is from a
vertex's publication to the first result that holds it (placed or outside every map)."""
import argparse
import json
import pathlib
import sys
import time

root = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(root / "python"))
import lcm  # noqa: E402
import wmm_lcm  # noqa: E402
import importlib.machinery  # noqa: E402
import importlib.util  # noqa: E402


def load_send_dataset():
    """scripts/wmm_lcm_send_dataset as a module: its reader of appearance folders is the one."""
    path = str(root / "scripts" / "wmm_lcm_send_dataset")
    loader = importlib.machinery.SourceFileLoader("wmm_lcm_send_dataset", path)
    module = importlib.util.module_from_spec(importlib.util.spec_from_loader(loader.name, loader))
    loader.exec_module(module)
    return module


send_dataset = load_send_dataset()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("folder", type=pathlib.Path)
    parser.add_argument("--robot", required=True)
    parser.add_argument("--url", required=True)
    parser.add_argument("--prefix", default="")
    parser.add_argument("--rate", type=float, default=2.0)
    parser.add_argument("--linger", type=float, default=20.0)
    parser.add_argument("--out", type=pathlib.Path, required=True)
    args = parser.parse_args()
    vertices, edges = send_dataset.read_appearance(args.folder)
    sent_at, answered_at = {}, {}

    def on_result(result):
        now = time.monotonic()
        for placement in result["placements"]:  # (vertex id, map, x, y, confidence, sigma)
            if placement[0] in sent_at and placement[0] not in answered_at:
                answered_at[placement[0]] = now

    lc = lcm.LCM(args.url)
    sender = wmm_lcm.VertexSender(lc, args.robot, channels=wmm_lcm.Channels(args.prefix),
                                  heartbeat_period=0.5, on_result=on_result)
    order = sorted(vertices)
    period = 1.0 / args.rate
    next_send = time.monotonic()
    deadline = None
    while True:
        now = time.monotonic()
        if order and now >= next_send:
            vertex_id = order.pop(0)
            stamp, readings = vertices[vertex_id]
            sender.publish_vertex(vertex_id, stamp, readings, edges.get(vertex_id, ()))
            sent_at[vertex_id] = time.monotonic()
            next_send += period
            if not order:
                deadline = time.monotonic() + args.linger
        lc.handle_timeout(20)
        sender.poll()
        if deadline is not None and (len(answered_at) == len(sent_at) or time.monotonic() > deadline):
            break
    latencies = sorted(answered_at[i] - sent_at[i] for i in answered_at)
    args.out.write_text(json.dumps({
        "robot": args.robot, "sent": len(sent_at), "resent": sender.counters["vertices_resent"],
        "not_for_us": sender.counters["not_for_us"],
        "placed": len(answered_at), "latencies_s": latencies}))


if __name__ == "__main__":
    main()
