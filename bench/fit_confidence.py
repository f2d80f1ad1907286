#!/usr/bin/env python3
"""Fits the overlap confidence (ConfidenceCalibration in core/grid_model.h) on the sweep's
tuning part: P(label right) = logistic(intercept + gap_slope * gap + inside_share_slope *
inside_share), gap the decision's cost gap and inside_share the share of the appearance map's
vertices put inside, from each split's evidence.csv (written by bench/sweep.sh) and its truth.
Prints the constants and the expected calibration error, in-sample and leaving each tuning
database out in turn. usage: fit_confidence.py SWEEP_DIR --parts bench/sweep_parts.txt
"""
import argparse
import csv
import os

import numpy as np
from scipy.optimize import minimize

from sweep_report import part_of, read_parts, split_key


def split_rows(folder):
    """(gap, inside_share, right) per vertex of one split."""
    with open(os.path.join(folder, "truth", "appearance_cam.csv"), newline="") as f:
        truth = {r["id"]: r["map"] for r in csv.DictReader(f)}
    vertices = {}
    with open(os.path.join(folder, "evidence.csv"), newline="") as f:
        for r in csv.DictReader(f):
            vertices[r["id"]] = (float(r["gap"]), r["label"])
    if not vertices:
        return []
    share = sum(1 for _, label in vertices.values() if label) / len(vertices)
    return [(gap, share, float(label == truth.get(i, ""))) for i, (gap, label) in vertices.items()]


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
    args = parser.parse_args()
    parts = read_parts(args.parts)
    with open(os.path.join(args.sweep_dir, "splits.txt")) as f:
        names = [n.strip() for n in f if n.strip() and part_of(n.strip(), parts) == "tuning"]
    per_split = {n: split_rows(os.path.join(args.sweep_dir, n)) for n in names}
    x, y = features([r for n in names for r in per_split[n]])
    w = fit(x, y)
    p = 1.0 / (1.0 + np.exp(-(x @ w)))
    print("intercept %.3f gap_slope %.3f inside_share_slope %.3f" % tuple(w))
    print("in-sample ECE %.3f, wrong at >= 0.9: %.3f of %d" % (ece(p, y), np.mean((p >= 0.9) & (y == 0)), len(y)))
    for held in sorted({split_key(n)[1] for n in names}):
        train = [r for n in names if split_key(n)[1] != held for r in per_split[n]]
        test = [r for n in names if split_key(n)[1] == held for r in per_split[n]]
        xt, yt = features(test)
        wt = fit(*features(train))
        pt = 1.0 / (1.0 + np.exp(-(xt @ wt)))
        print("  %s left out: ECE %.3f, wrong at >= 0.9: %.3f" % (held, ece(pt, yt), np.mean((pt >= 0.9) & (yt == 0))))


if __name__ == "__main__":
    main()
