#!/usr/bin/python3
"""Quality of a grid mapper result (`wmm slam ... --out OUT` or the node's save_map folder).

    evaluate_quality.py OUT                        the synthetic loop bag (test/data/grid_mapper)
    evaluate_quality.py OUT --truth T.csv --walls W.csv [--wifi-truth T2.csv] [--check]
                                                   e.g. a `wmm simulate` run: T = DIR/truth/grid_a.csv,
                                                   W = maps/<world>_walls.csv

Truth files are CSV with `stamp` and either `world_x,world_y` or `x,y` (world_* preferred: the
frame of the floor plan). Measures, after fitting one rigid 2D transform (Horn/Umeyama, no
scale) from the SLAM map frame to the truth frame on the trajectory:
- ATE RMSE: SLAM positions (OUT/trajectory.csv, interpolated at each truth stamp) against truth.
- WiFi: each wifi.csv scan position against the truth at its stamp (same transform).
- Walls: precision = share of occupied cells of map.pgm (black) within --tolerance (0.1 m) of a
  floor-plan segment; recall = share of floor-plan points (every 5 cm) seen from the true path
  (within --range and not hidden by another wall) with an occupied cell within the tolerance.
--check exits 1 unless ATE RMSE <= 0.15 m, every WiFi error <= 0.2 m, precision >= 0.9.
"""
import argparse
import csv
import math
import os
import sys

import numpy as np
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
LOOP = os.path.join(HERE, "..", "data", "grid_mapper")


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def truth_positions(path):
    """stamps (n,), positions (n, 2) in the truth's world frame."""
    rows = read_rows(path)
    xk, yk = ("world_x", "world_y") if rows and "world_x" in rows[0] else ("x", "y")
    stamps = np.array([float(r["stamp"]) for r in rows])
    return stamps, np.array([[float(r[xk]), float(r[yk])] for r in rows])


def read_walls(path):
    return np.array([[float(r["x0"]), float(r["y0"]), float(r["x1"]), float(r["y1"])]
                     for r in read_rows(path)])


def fit_rigid(source, target):
    """R, t minimising |R source + t - target| (Umeyama without scale)."""
    ms, mt = source.mean(axis=0), target.mean(axis=0)
    u, _, vt = np.linalg.svd((target - mt).T @ (source - ms))
    d = np.diag([1.0, np.sign(np.linalg.det(u @ vt))])
    rotation = u @ d @ vt
    return rotation, mt - rotation @ ms


def distance_to_walls(points, walls):
    a, b = walls[:, :2], walls[:, 2:]
    ab = b - a
    best = np.full(len(points), np.inf)
    for chunk in range(0, len(points), 2000):
        p = points[chunk:chunk + 2000, None, :]
        t = np.clip(((p - a) * ab).sum(-1) / (ab * ab).sum(-1), 0.0, 1.0)
        d = np.linalg.norm(p - (a + t[..., None] * ab), axis=-1).min(axis=1)
        best[chunk:chunk + 2000] = d
    return best


def distance_to_points(points, others):
    best = np.full(len(points), np.inf)
    for chunk in range(0, len(points), 500):
        d = np.linalg.norm(points[chunk:chunk + 500, None, :] - others[None, :, :], axis=-1)
        best[chunk:chunk + 500] = d.min(axis=1)
    return best


def blocked(origins, points, walls):
    """(len(origins), len(points)) True where the segment origin -> point crosses a wall
    (the last 3 cm before the point excluded: the point lies on its own wall)."""
    o = origins[:, None, None, :]
    direction = points[None, :, None, :] - o
    length = np.linalg.norm(direction, axis=-1)
    direction = direction * np.maximum(0.0, 1.0 - 0.03 / np.maximum(length, 1e-9))[..., None]
    a, e = walls[None, None, :, :2], walls[None, None, :, 2:] - walls[None, None, :, :2]
    cross = lambda u, v: u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]  # noqa: E731
    denom = cross(direction, e)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = cross(a - o, e) / denom
        u = cross(a - o, direction) / denom
    return ((np.abs(denom) > 1e-12) & (s > 0) & (s < 1) & (u >= 0) & (u <= 1)).any(axis=-1)


def read_pgm(path):
    with open(path, "rb") as f:
        data = f.read()
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos)
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    width, height = int(fields[1]), int(fields[2])
    return np.frombuffer(data[pos + 1:pos + 1 + width * height], dtype=np.uint8).reshape(height, width)


def occupied_cells(out):
    with open(os.path.join(out, "map.yaml")) as f:
        info = yaml.safe_load(f)
    image = read_pgm(os.path.join(out, info["image"]))
    rows, cols = np.nonzero(image == 0)
    res, (ox, oy, _) = info["resolution"], info["origin"]
    return np.stack([ox + (cols + 0.5) * res, oy + (image.shape[0] - 1 - rows + 0.5) * res], axis=1)


def evaluate(args):
    traj = read_rows(os.path.join(args.out, "trajectory.csv"))
    slam_t = np.array([float(r["stamp"]) for r in traj])
    slam_xy = np.array([[float(r["x"]), float(r["y"])] for r in traj])
    truth_t, truth_xy = truth_positions(args.truth)
    inside = (truth_t >= slam_t[0]) & (truth_t <= slam_t[-1])
    truth_t, truth_xy = truth_t[inside], truth_xy[inside]
    estimate = np.stack([np.interp(truth_t, slam_t, slam_xy[:, 0]),
                         np.interp(truth_t, slam_t, slam_xy[:, 1])], axis=1)
    rotation, translation = fit_rigid(estimate, truth_xy)
    to_truth = lambda xy: xy @ rotation.T + translation  # noqa: E731
    ate = np.linalg.norm(to_truth(estimate) - truth_xy, axis=1)
    results = {"ate_rmse": math.sqrt(np.mean(ate ** 2))}
    print("alignment map -> truth: rotation %.2f deg, translation (%.3f, %.3f) m"
          % (math.degrees(math.atan2(rotation[1, 0], rotation[0, 0])), *translation))
    print("ATE RMSE %.3f m (max %.3f m) over %d truth poses"
          % (results["ate_rmse"], ate.max(), len(ate)))

    wifi_t, wifi_truth = truth_positions(args.wifi_truth or args.truth)
    truth_by_stamp = {round(t, 3): p for t, p in zip(wifi_t, wifi_truth)}
    placed = {}
    for row in read_rows(os.path.join(args.out, "wifi.csv")):
        placed[round(float(row["stamp"]), 3)] = (float(row["x"]), float(row["y"]))
    matched = [k for k in placed if k in truth_by_stamp]
    errors = np.linalg.norm(to_truth(np.array([placed[k] for k in matched]))
                            - np.array([truth_by_stamp[k] for k in matched]), axis=1)
    results["wifi_max"] = errors.max() if len(errors) else math.inf
    print("WiFi positions: %d of %d true scans logged, %d not in the truth; error RMSE %.3f m, "
          "max %.3f m" % (len(matched), len(truth_by_stamp), len(placed) - len(matched),
                          math.sqrt(np.mean(errors ** 2)) if len(errors) else math.nan,
                          results["wifi_max"]))

    walls = read_walls(args.walls)
    cells = to_truth(occupied_cells(args.out))
    near = distance_to_walls(cells, walls) <= args.tolerance
    results["precision"] = near.mean() if len(near) else 0.0
    samples = []
    for x0, y0, x1, y1 in walls:
        n = max(1, int(math.hypot(x1 - x0, y1 - y0) / 0.05))
        samples += [(x0 + (x1 - x0) * (i + 0.5) / n, y0 + (y1 - y0) * (i + 0.5) / n) for i in range(n)]
    samples = np.array(samples)
    path = truth_xy[:: max(1, len(truth_xy) // 60)]
    in_range = np.linalg.norm(path[:, None, :] - samples[None, :, :], axis=-1) <= args.range
    seen = (in_range & ~blocked(path, samples, walls)).any(axis=0)
    covered = distance_to_points(samples[seen], cells) <= args.tolerance if len(cells) else []
    recall = np.mean(covered) if len(covered) else 0.0
    print("walls: %d occupied cells, %.1f %% within %.2f m of the floor plan (precision); "
          "%.1f %% of %d seen floor-plan points have an occupied cell that close (recall)"
          % (len(cells), 100 * results["precision"], args.tolerance, 100 * recall, seen.sum()))
    return results


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("out")
    parser.add_argument("--truth", default=os.path.join(LOOP, "loop_trajectory_truth.csv"))
    parser.add_argument("--wifi-truth", default=None,
                        help="default: loop_wifi_truth.csv for the loop bag, else --truth")
    parser.add_argument("--walls", default=os.path.join(LOOP, "loop_walls.csv"))
    parser.add_argument("--tolerance", type=float, default=0.1)
    parser.add_argument("--range", type=float, default=7.5, help="laser range (m) for recall")
    parser.add_argument("--check", action="store_true")
    args = parser.parse_args()
    if args.wifi_truth is None and args.truth.endswith("loop_trajectory_truth.csv"):
        args.wifi_truth = os.path.join(LOOP, "loop_wifi_truth.csv")
    results = evaluate(args)
    if args.check:
        failed = [name for name, ok in [("ATE RMSE > 0.15 m", results["ate_rmse"] <= 0.15),
                                        ("a WiFi error > 0.2 m", results["wifi_max"] <= 0.2),
                                        ("wall precision < 90 %", results["precision"] >= 0.9)]
                  if not ok]
        if failed:
            print("FAILED: " + ", ".join(failed))
            return 1
        print("quality targets met")
    return 0


if __name__ == "__main__":
    sys.exit(main())
