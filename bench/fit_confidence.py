#!/usr/bin/env python3
"""Fits the overlap confidence (ConfidenceCalibration in core/grid_model.h) on the sweep's
tuning part: P(label right) = logistic(intercept + gap_slope * gap + margin_slope * strength),
gap the decision's cost gap after graph smoothing and strength the vertex's own evidence,
log(1 + |margin|) of its unclipped margin in its label's grid map (for a vertex put outside: in
the grid map it came closest to), from each split's evidence.csv (written by bench/sweep.sh)
and its truth. The log replaced the margin clipped at the decision's 3 (kMarginClip): clipped,
the confidence could not exceed 0.87, where nearly half of all vertices sat at 0.93 (real) and
0.97 (simulated) accuracy; mean leave-one-set-out ECE on the tuning sets 0.093 against 0.105.

The tuning part of bench/sweep_parts.txt holds three hard real databases and the office world;
a calibration fit on them alone is pessimistic wherever the evidence separates better. So the
fit also takes a fit sweep: simulated worlds at seeds the sweep never reports,
  SWEEP_DBS=" " SWEEP_SEEDS="101 102 103 104 105" SWEEP_MODES=default \
    BENCH_OUT=out/fit bash bench/sweep.sh
every split of which counts as tuning. Prints the constants and the expected calibration error,
in-sample and leaving each tuning database or world out in turn (the criterion the form was
chosen by).
usage: fit_confidence.py SWEEP_DIR --parts bench/sweep_parts.txt [--fit-sweep out/fit/sweep]
"""
import argparse
import csv
import os

import numpy as np
from scipy.optimize import minimize

from sweep_report import part_of, read_parts, split_key


STRENGTH_CAP = 1000.0  # kStrengthCap in src/core/merger_labels.cpp


def strength_of(margin):
    return float(np.log1p(min(abs(margin), STRENGTH_CAP)))


def split_rows(folder):
    """(gap, strength, right) per vertex of one split."""
    with open(os.path.join(folder, "truth", "appearance_cam.csv"), newline="") as f:
        truth = {r["id"]: r["map"] for r in csv.DictReader(f)}
    vertices = {}  # id -> (gap, label, {grid map: margin})
    with open(os.path.join(folder, "evidence.csv"), newline="") as f:
        for r in csv.DictReader(f):
            margin = float(r["margin"])
            vertex = vertices.setdefault(r["id"], (float(r["gap"]), r["label"], {}))
            vertex[2][r["map"]] = margin
    rows = []
    for i, (gap, label, margins) in vertices.items():
        strength = strength_of(margins[label] if label else max(margins.values()))
        rows.append((gap, strength, float(label == truth.get(i, ""))))
    return rows


def features(rows):
    rows = np.asarray(rows)
    return np.column_stack([np.ones(len(rows)), rows[:, 0], rows[:, 1]]), rows[:, 2]


def fit(x, y):
    def loss(w):
        p = 1.0 / (1.0 + np.exp(-(x @ w)))
        value = -np.mean(y * np.log(p + 1e-12) + (1 - y) * np.log(1 - p + 1e-12))
        return value, x.T @ (p - y) / len(y)
    return minimize(loss, np.array([0.0, 1.5, 0.0]), jac=True, method="L-BFGS-B").x


def ece(p, y, bins=10):
    total = 0.0
    for b in range(bins):
        members = (p >= b / bins) & ((p < (b + 1) / bins) | (b == bins - 1))
        if members.any():
            total += members.mean() * abs(p[members].mean() - y[members].mean())
    return total


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("sweep_dir")
    parser.add_argument("--parts", required=True)
    parser.add_argument("--fit-sweep", help="a sweep folder whose every split is tuning")
    args = parser.parse_args()
    parts = read_parts(args.parts)
    folders = {}  # split name -> folder, tuning splits only
    with open(os.path.join(args.sweep_dir, "splits.txt")) as f:
        for n in (n.strip() for n in f):
            if n and part_of(n, parts) == "tuning":
                folders[n] = os.path.join(args.sweep_dir, n)
    if args.fit_sweep:
        with open(os.path.join(args.fit_sweep, "splits.txt")) as f:
            for n in (n.strip() for n in f):
                if n:
                    folders[n + " (fit)"] = os.path.join(args.fit_sweep, n)
    per_split = {n: split_rows(d) for n, d in folders.items()}
    x, y = features([r for rows in per_split.values() for r in rows])
    w = fit(x, y)
    p = 1.0 / (1.0 + np.exp(-(x @ w)))
    print("intercept %.4f gap_slope %.4f margin_slope %.4f (%d splits)" % (*w, len(folders)))
    print("in-sample ECE %.3f, wrong at >= 0.9: %.3f of %d" % (ece(p, y), np.mean((p >= 0.9) & (y == 0)), len(y)))
    set_of = {n: split_key(n.split(" ")[0])[1] for n in folders}
    for held in sorted(set(set_of.values())):
        train = [r for n, rows in per_split.items() if set_of[n] != held for r in rows]
        test = [r for n, rows in per_split.items() if set_of[n] == held for r in rows]
        xt, yt = features(test)
        wt = fit(*features(train))
        pt = 1.0 / (1.0 + np.exp(-(xt @ wt)))
        print("  %s left out: ECE %.3f, wrong at >= 0.9: %.3f" % (held, ece(pt, yt), np.mean((pt >= 0.9) & (yt == 0))))


if __name__ == "__main__":
    main()
