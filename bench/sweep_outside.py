#!/usr/bin/env python3
"""Walks that lie wholly outside the map: the sweep's real splits with the camera robot's
inside vertices (and their edges) removed, merged again. Every vertex is then outside, so the
share called inside is the false alarm of the overlap decision when nothing overlaps: the
confidently wrong merge this product must not make. Per part (bench/sweep_parts.txt): median,
90th percentile and worst of that share, the merges with more than 10 % called inside, and how
many of those the merge calls uncertain.
usage: sweep_outside.py SWEEP_DIR --parts bench/sweep_parts.txt --wmm NAME=BINARY [--wmm ...]
       [--splits real_DSI1_f0.1_s1 ...]
"""
import argparse
import csv
import os
import shutil
import subprocess

from sweep_report import part_of, quantile, read_parts, split_key


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def write_rows(path, fields, rows):
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)


def outside_copy(split_dir, out_dir):
    """The split without its inside vertices; None when fewer than 10 vertices are left."""
    truth = read_rows(os.path.join(split_dir, "truth", "appearance_cam.csv"))
    outside = {row["id"] for row in truth if not row["map"]}
    if len(outside) < 10:
        return None
    if os.path.exists(out_dir):
        shutil.rmtree(out_dir)
    os.makedirs(os.path.join(out_dir, "truth"))
    for entry in os.listdir(split_dir):
        if entry.startswith("grid_"):
            os.symlink(os.path.join(split_dir, entry), os.path.join(out_dir, entry))
    camera = os.path.join(out_dir, "appearance_cam")
    os.makedirs(camera)
    source = os.path.join(split_dir, "appearance_cam")
    vertices = read_rows(os.path.join(source, "vertices.csv"))
    write_rows(os.path.join(camera, "vertices.csv"), ["id", "stamp", "bssid", "rssi"],
               [row for row in vertices if row["id"] in outside])
    edges = read_rows(os.path.join(source, "edges.csv"))
    write_rows(os.path.join(camera, "edges.csv"), ["source", "target", "weight"],
               [row for row in edges if row["source"] in outside and row["target"] in outside])
    write_rows(os.path.join(out_dir, "truth", "appearance_cam.csv"), list(truth[0].keys()),
               [row for row in truth if row["id"] in outside])
    return len(outside)


def merge(binary, dataset, name):
    """Share of the vertices called inside, and whether the summary says uncertain."""
    merged = os.path.join(dataset, "merged_%s.csv" % name)
    result = subprocess.run([binary, "merge", dataset, "--out", merged, "--seed", "1", "--quiet"],
                            stderr=subprocess.PIPE, text=True, check=True)
    rows = read_rows(merged)
    inside = sum(1 for row in rows if row["map"]) / len(rows)
    return inside, "uncertain" in result.stderr or "too few vertices" in result.stderr


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweep_dir")
    parser.add_argument("--parts", required=True)
    parser.add_argument("--wmm", action="append", required=True, help="NAME=BINARY")
    parser.add_argument("--splits", nargs="*", help="default: every real split of the sweep")
    args = parser.parse_args()
    parts = read_parts(args.parts)
    binaries = [entry.split("=", 1) for entry in args.wmm]
    with open(os.path.join(args.sweep_dir, "splits.txt")) as f:
        names = args.splits or [n.strip() for n in f if n.strip().startswith("real_")]
    results = {}  # (part, name) -> [(inside share, uncertain)]
    for split in names:
        dataset = os.path.join(args.sweep_dir, "outside", split)
        if outside_copy(os.path.join(args.sweep_dir, split), dataset) is None:
            continue
        part = part_of(split, parts)
        part = "tuning" if part == "tuning" else "reporting"
        for name, binary in binaries:
            results.setdefault((part, name), []).append(merge(binary, dataset, name))
    for (part, name), values in sorted(results.items()):
        shares = [share for share, _ in values]
        alarms = [uncertain for share, uncertain in values if share > 0.1]
        print("%-9s %-10s %3d walks: called inside median %.3f p90 %.3f worst %.3f | > 10 %%: %d,"
              " %d of them called uncertain" %
              (part, name, len(values), quantile(shares, 0.5), quantile(shares, 0.9), max(shares),
               len(alarms), sum(alarms)))


if __name__ == "__main__":
    main()
