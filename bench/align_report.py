#!/usr/bin/python3
"""Summarises bench/align.sh: per overlap bucket, method and part (tuning / reporting), how
often the pose of the second grid map in the first's frame was right, and its errors.

usage: align_report.py ALIGN_DIR   (reads ALIGN_DIR/cases.csv; writes report.txt, errors.csv and
                                   right_by_overlap.png)

Errors are computed here from each case's transforms_<method>.csv and truth/frames.csv (map-in-
parent against the truth's relative pose: the rotation error, and the translation error at the
centroid of the map's scans, as `wmm eval` measures it), and checked against `wmm eval
--transforms-csv` (eval_<method>.csv) where it was written: two computations that must agree.
"""
import csv
import math
import os
import sys

import numpy as np

CORRECT_T, CORRECT_R = 0.25, 1.5  # metres, degrees: a right simulated alignment
REAL_T = 3.0  # metres: a right alignment of real records (2-4 m apart on TUT5)
REAL_R = 5.0  # degrees: with REAL_T, what the confidence of a real pair is a probability of
CONFIDENCE_BINS = (0.7, 0.8, 0.9, 1.0001)  # published pairs only: 0.7 is the default threshold


def fail(path, line, why):
    sys.exit(f"align_report: {path}:{line}: {why}")


def read_rows(path, required):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
        header = rows[0].keys() if rows else []
    missing = [c for c in required if rows and c not in header]
    if missing:
        fail(path, 1, f"missing column(s) {', '.join(missing)}")
    return rows


def number(path, line, row, key):
    try:
        value = float(row[key])
    except (TypeError, ValueError):
        fail(path, line, f"column {key}: not a number: {row.get(key)!r}")
    if not math.isfinite(value):
        fail(path, line, f"column {key}: not finite")
    return value


def compose(a, b):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], wrap(a[2] + b[2]))


def inverse(a):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (-c * a[0] - s * a[1], s * a[0] - c * a[1], wrap(-a[2]))


def wrap(angle):
    return math.atan2(math.sin(angle), math.cos(angle))


def frames_of(dataset):
    """map -> the world-to-map pose (p_map = R p_world + t) of truth/frames.csv."""
    path = os.path.join(dataset, "truth", "frames.csv")
    frames = {}
    for line, row in enumerate(read_rows(path, ["map", "tx", "ty", "theta"]), start=2):
        frames[row["map"]] = tuple(number(path, line, row, k) for k in ("tx", "ty", "theta"))
    return frames


def scan_centroid(dataset, name):
    """The mean position of the map's scans (one per stamp) in its own frame."""
    path = os.path.join(dataset, f"grid_{name}", "wifi.csv")
    positions = {}
    for line, row in enumerate(read_rows(path, ["stamp", "x", "y"]), start=2):
        positions.setdefault(row["stamp"], (number(path, line, row, "x"),
                                            number(path, line, row, "y")))
    if not positions:
        fail(path, 2, "no scan")
    return tuple(np.mean(np.array(list(positions.values())), axis=0))


def apply(pose, p):
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return (pose[0] + c * p[0] - s * p[1], pose[1] + s * p[0] + c * p[1])


def case_errors(dataset, transforms):
    """One dict per row of transforms.csv: map, parent, estimated, t_err, r_err_deg."""
    frames = frames_of(dataset)
    rows = []
    for line, row in enumerate(read_rows(transforms, ["map", "parent", "x", "y", "yaw"]), start=2):
        if not row["parent"]:
            rows.append({"map": row["map"], "parent": "", "estimated": False})
            continue
        for name in (row["map"], row["parent"]):
            if name not in frames:
                fail(transforms, line, f"map {name} is not in {dataset}/truth/frames.csv")
        estimate = tuple(number(transforms, line, row, k) for k in ("x", "y", "yaw"))
        # map in parent = (world -> parent) o (map -> world)
        truth = compose(frames[row["parent"]], inverse(frames[row["map"]]))
        # Where the map's scans are, not its frame's origin: an origin far from them would
        # turn a small rotation error into a large translation error.
        centre = scan_centroid(dataset, row["map"])
        moved, true = apply(estimate, centre), apply(truth, centre)
        rows.append({"map": row["map"], "parent": row["parent"], "estimated": True,
                     "t_err": math.hypot(moved[0] - true[0], moved[1] - true[1]),
                     "r_err_deg": abs(math.degrees(wrap(estimate[2] - truth[2]))),
                     "confidence": number(transforms, line, row, "confidence")
                     if row.get("confidence") else None})
    return rows


def check_eval(path, rows):
    """The bench's errors against wmm eval's own; returns a warning or ''."""
    if not os.path.exists(path):
        return ""
    theirs = {r["map"]: r for r in read_rows(path, ["map", "parent", "estimated",
                                                    "translation_error", "rotation_error_deg"])}
    for row in rows:
        other = theirs.get(row["map"])
        if other is None:
            return f"{path}: no row for map {row['map']}"
        if (other["estimated"] == "1") != row["estimated"]:
            return f"{path}: map {row['map']}: estimated {other['estimated']} here {row['estimated']}"
        if row["estimated"] and (abs(float(other["translation_error"]) - row["t_err"]) > 1e-3 or
                                 abs(float(other["rotation_error_deg"]) - row["r_err_deg"]) > 1e-2):
            return f"{path}: map {row['map']}: wmm eval's errors differ from the bench's"
    return ""


def stats(values):
    if not values:
        return "-"
    v = np.array(values)
    return f"{np.median(v):.3g} / {np.percentile(v, 90):.3g} / {v.max():.3g}"


def summarise(rows, real):
    """One line of the report for the pairs in `rows` (all of one bucket, method, part)."""
    n = len(rows)
    estimated = [r for r in rows if r["estimated"]]
    limit_t = REAL_T if real else CORRECT_T
    right = [r for r in estimated
             if r["t_err"] <= limit_t and (real or r["r_err_deg"] <= CORRECT_R)]
    line = (f"n {n:3d}  estimated {len(estimated) / n:5.0%}  right {len(right) / n:5.0%}  "
            f"t err m (median/p90/worst) {stats([r['t_err'] for r in estimated]):>22}  "
            f"rot err deg {stats([r['r_err_deg'] for r in estimated]):>22}")
    return line, len(right), n


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    top = sys.argv[1]
    cases_path = os.path.join(top, "cases.csv")
    cases = read_rows(cases_path, ["case", "kind", "part", "bucket", "method", "status"])
    all_rows, warnings = [], []
    for line, case in enumerate(cases, start=2):
        dataset = os.path.join(top, case["case"])
        entry = {k: case[k] for k in ("case", "kind", "part", "bucket", "method")}
        if case["status"] != "ok":
            all_rows.append({**entry, "map": "", "parent": "", "estimated": False,
                             "status": case["status"]})
            continue
        rows = case_errors(dataset, os.path.join(dataset, f"transforms_{case['method']}.csv"))
        warning = check_eval(os.path.join(dataset, f"eval_{case['method']}.csv"), rows)
        if warning:
            warnings.append(warning)
        all_rows += [{**entry, **r, "status": "ok"} for r in rows]
    write_errors(os.path.join(top, "errors.csv"), all_rows)
    report = build_report(all_rows, warnings)
    with open(os.path.join(top, "report.txt"), "w") as f:
        f.write(report)
    plot(all_rows, os.path.join(top, "right_by_overlap.png"))
    print(report, end="")


def plot(rows, path):
    """Share of simulated pairs right per overlap, one line per method and part."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    sim = [r for r in rows if r["kind"] == "sim"]
    if not sim:
        return
    buckets = sorted({float(r["bucket"]) for r in sim})
    fig, ax = plt.subplots(figsize=(6, 4))
    for method in sorted({r["method"] for r in sim}):
        for part, style in (("tuning", "--"), ("reporting", "-")):
            shares = []
            for b in buckets:
                group = [r for r in sim if r["method"] == method and r["part"] == part
                         and float(r["bucket"]) == b]
                shares.append(sum(right(r, b) for r in group) / len(group) if group else np.nan)
            ax.plot([100 * b for b in buckets], shares, style, marker="o", label=f"{method}, {part}")
    ax.set_xlabel("overlap of the two robots' scans (%)")
    ax.set_ylabel("share right (0 %: no common ground)")
    ax.set_ylim(-0.05, 1.05)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def right(r, bucket):
    if bucket == 0.0:
        return r["status"] == "ok" and not r["estimated"]
    return r["estimated"] and r["t_err"] <= CORRECT_T and r["r_err_deg"] <= CORRECT_R


def write_errors(path, rows):
    keys = ["case", "kind", "part", "bucket", "method", "status", "map", "parent", "estimated",
            "t_err", "r_err_deg"]
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        writer.writeheader()
        for r in rows:
            writer.writerow({**r, "estimated": int(r["estimated"]),
                             "t_err": f"{r['t_err']:.4f}" if "t_err" in r else "",
                             "r_err_deg": f"{r['r_err_deg']:.4f}" if "r_err_deg" in r else ""})


def build_report(rows, warnings):
    out = [f"right: simulated t <= {CORRECT_T} m and rot <= {CORRECT_R} deg (at 0 %: no "
           f"alignment, 'no common ground'); real: t <= {REAL_T} m. Failed runs count as wrong."]
    for kind in ("sim", "real"):
        for part in ("tuning", "reporting"):
            chosen = [r for r in rows if r["kind"] == kind and r["part"] == part]
            if not chosen:
                continue
            out.append(f"## {kind}, {part} part")
            for bucket in sorted({r["bucket"] for r in chosen}, key=float):
                for method in sorted({r["method"] for r in chosen}, key=lambda m: m != "wifi"):
                    group = [r for r in chosen if r["bucket"] == bucket and r["method"] == method]
                    failed = sum(r["status"] != "ok" for r in group)
                    if float(bucket) == 0.0 and kind == "sim":
                        none = sum(not r["estimated"] and r["status"] == "ok" for r in group)
                        text = (f"n {len(group):3d}  no common ground {none / len(group):5.0%}  "
                                f"(wrongly aligned {sum(r['estimated'] for r in group)})")
                    else:
                        text, _, _ = summarise(group, kind == "real")
                    label = f"{float(bucket):.0%}" + (" common area" if kind == "real" else "")
                    out.append(f"{label:>16} {method:8s} {text}" +
                               (f"  ({failed} runs failed)" if failed else ""))
            if kind == "real":
                for method in sorted({r["method"] for r in chosen}):
                    group = [r for r in chosen if r["method"] == method and float(r["bucket"]) >= 0.3]
                    if group:
                        _, right, n = summarise(group, True)
                        out.append(f"  >= 30 % common area, {method}: {right}/{n} within {REAL_T} m")
    out += calibration(rows)
    out += [f"WARNING {w}" for w in warnings]
    return "\n".join(out) + "\n"


def calibration(rows):
    """Per kind and part: the published WiFi pairs binned by their confidence, against how
    often they were right (real: within REAL_T and REAL_R; simulated: CORRECT_T, CORRECT_R)."""
    out = ["## confidence of the published wifi pairs: bin, n, mean confidence, share right"]
    for kind in ("sim", "real"):
        for part in ("tuning", "reporting"):
            published = [r for r in rows if r["kind"] == kind and r["part"] == part and
                         r["method"] == "wifi" and r["estimated"] and r.get("confidence") is not None]
            if not published:
                continue
            limit_t, limit_r = (REAL_T, REAL_R) if kind == "real" else (CORRECT_T, CORRECT_R)
            cells = []
            for low, high in zip(CONFIDENCE_BINS, CONFIDENCE_BINS[1:]):
                group = [r for r in published if low <= r["confidence"] < high]
                if group:
                    mean = np.mean([r["confidence"] for r in group])
                    ok = np.mean([r["t_err"] <= limit_t and r["r_err_deg"] <= limit_r for r in group])
                    close = "]" if high > 1.0 else ")"
                    cells.append(f"[{low:.1f}, {min(high, 1.0):.1f}{close} n {len(group)} "
                                 f"conf {mean:.3f} right {ok:.0%}")
            out.append(f"{kind:>5} {part:9s} " + "; ".join(cells))
    return out


if __name__ == "__main__":
    main()
