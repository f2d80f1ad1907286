#!/usr/bin/python3
"""Fits the grid alignment's confidence (GridAlignmentOptions::confidence_*) on tuning cases.

usage: bench/fit_alignment_confidence.py WMM CASE_DIR... [--out rows.csv]

Each CASE_DIR is a dataset with truth/frames.csv (wmm gen --grid-robots 2 ..., wmm realdata
--grid-robots 2 ...). The script runs `wmm align --align-min-confidence 0` (every
estimate, refined on the grids where the dataset has them) and `wmm eval --transforms`, reads
the pair's evidence from align's summary line, and fits a logistic regression of "within 3 m and
5 degrees of the truth" on log(1 + inliers), inliers / matches, the signal agreement and
log(1 + scans put together). It prints the weights and the reliability table.

The committed weights were fit on: real DSI1, TUT1, TUT3 at seeds 9-20 and common areas 0, 0.15,
0.3, 0.5, and simulated office two-robot teams at seeds 13-20 and overlaps 0-60 %; none of them
is a case that bench/align.sh reports.
"""
import csv
import math
import re
import subprocess
import sys
import tempfile

import numpy as np

PAIR = re.compile(r"(\d+) signal matches, (\d+) consistent within ([0-9.e+-]+) m, "
                  r"signals alike on (\d+) % of (\d+) scans")


def case_row(wmm, case, work):
    transforms, errors = f"{work}/t.csv", f"{work}/e.csv"
    log = subprocess.run([wmm, "align", case, "--out", transforms, "--align-min-confidence", "0"],
                         capture_output=True, text=True).stderr
    match = PAIR.search(log)
    if not match:
        return None
    subprocess.run([wmm, "eval", case, "--transforms", transforms, "--transforms-csv", errors],
                   capture_output=True, check=True)
    with open(errors) as f:
        error = list(csv.DictReader(f))[-1]
    matches, inliers, _, agreement, together = match.groups()
    right = (error["estimated"] == "1" and float(error["translation_error"]) <= 3.0
             and float(error["rotation_error_deg"]) <= 5.0)
    return {"case": case, "matches": int(matches), "inliers": int(inliers),
            "agreement": float(agreement) / 100.0, "together": int(together),
            "estimated": error["estimated"] == "1", "right": right}


def features(r):
    return [1.0, math.log1p(r["inliers"]), r["inliers"] / max(1, r["matches"]), r["agreement"],
            math.log1p(r["together"])]


def fit(rows, ridge=0.1, iterations=100):
    x = np.array([features(r) for r in rows])
    y = np.array([1.0 if r["right"] else 0.0 for r in rows])
    w = np.zeros(x.shape[1])
    for _ in range(iterations):  # Newton's method on the ridge-penalised log-likelihood
        p = 1.0 / (1.0 + np.exp(-x @ w))
        hessian = x.T @ (x * (p * (1 - p) + 1e-9)[:, None]) + ridge * np.eye(len(w))
        w += np.linalg.solve(hessian, x.T @ (y - p) - ridge * w)
    return w, 1.0 / (1.0 + np.exp(-x @ w)), y


def main(argv):
    out = None
    if "--out" in argv:
        i = argv.index("--out")
        out = argv[i + 1]
        del argv[i:i + 2]
    wmm, cases = argv[0], argv[1:]
    with tempfile.TemporaryDirectory() as work:
        rows = [r for r in (case_row(wmm, c, work) for c in cases) if r and r["estimated"]]
    if out:
        with open(out, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
    w, p, y = fit(rows)
    names = ["bias", "log_inliers", "inlier_share", "agreement", "log_together"]
    print(f"{len(rows)} estimates, {int(y.sum())} right")
    print("weights: " + ", ".join(f"confidence_{n} = {v:.3f}" for n, v in zip(names, w)))
    for low in np.arange(0.0, 1.0, 0.2):
        chosen = (p >= low) & (p < low + 0.2 + (1e-9 if low >= 0.8 else 0))
        if chosen.any():
            print(f"  confidence {low:.1f}-{low + 0.2:.1f}: {chosen.sum():3d} estimates, mean "
                  f"{p[chosen].mean():.2f}, right {y[chosen].mean():.2f}")


if __name__ == "__main__":
    main(sys.argv[1:])
