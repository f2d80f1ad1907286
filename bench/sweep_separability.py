#!/usr/bin/env python3
"""How much of the sweep's overlap error is the threshold and how much the evidence.

For every split of bench/sweep.sh, from the default mode's evidence.csv (the unary margin of
each vertex against the grid map) and the truth:
- the margin's AUC: the chance that an inside vertex has a higher margin than an outside one
  (1.0: some threshold separates them all; 0.5: the margin says nothing);
- the oracle accuracy: the best overlap accuracy any single threshold on that margin reaches on
  that split, chosen with the truth (calling every vertex outside, or inside, included);
- the default mode's actual accuracy (merged_default.csv, after the graph's smoothing).
A split whose oracle is far above the actual accuracy loses to the threshold; one whose oracle is
near the trivial "all outside" answer has no WiFi evidence a threshold could use.

usage: sweep_separability.py SWEEP_DIR --parts bench/sweep_parts.txt
Prints, per part, the median / p10 / worst of each figure; writes SWEEP_DIR/separability.csv.
"""
import argparse
import csv
import os

from sweep_report import part_of, quantile, read_parts, read_rows, split_key


def auc(scores, labels):
    """Mann-Whitney AUC with ties counted half."""
    pairs = sorted(zip(scores, labels))
    positives = sum(labels)
    negatives = len(labels) - positives
    if positives == 0 or negatives == 0:
        return float("nan")
    rank_sum, i = 0.0, 0
    while i < len(pairs):
        j = i
        while j < len(pairs) and pairs[j][0] == pairs[i][0]:
            j += 1
        mean_rank = (i + j + 1) / 2.0  # ranks i+1..j
        rank_sum += mean_rank * sum(label for _, label in pairs[i:j])
        i = j
    return (rank_sum - positives * (positives + 1) / 2.0) / (positives * negatives)


def oracle_accuracy(scores, labels):
    """Best accuracy of "inside when margin > t" over every t, the two trivial answers included."""
    pairs = sorted(zip(scores, labels))
    n = len(pairs)
    inside_above = sum(labels)  # threshold below every score: all called inside
    best = inside_above / n
    outside_below = 0
    for i, (_, label) in enumerate(pairs):
        # threshold just above pairs[i]: pairs[0..i] outside, the rest inside
        if label:
            inside_above -= 1
        else:
            outside_below += 1
        if i + 1 < n and pairs[i + 1][0] == pairs[i][0]:
            continue
        best = max(best, (inside_above + outside_below) / n)
    return best


def split_figures(folder):
    truth = {row["id"]: bool(row["map"]) for row in read_rows(os.path.join(folder, "truth", "appearance_cam.csv"))}
    margins = {row["id"]: float(row["margin"]) for row in read_rows(os.path.join(folder, "evidence.csv"))}
    merged = {row["id"]: bool(row["map"]) for row in read_rows(os.path.join(folder, "merged_default.csv"))}
    ids = [i for i in truth if i in margins and i in merged]
    if not ids:
        return None
    scores = [margins[i] for i in ids]
    labels = [truth[i] for i in ids]
    return {
        "share_inside": sum(labels) / len(ids),
        "auc": auc(scores, labels),
        "oracle": oracle_accuracy(scores, labels),
        "trivial": max(sum(labels), len(ids) - sum(labels)) / len(ids),
        "actual": sum(merged[i] == truth[i] for i in ids) / len(ids),
    }


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("sweep_dir")
    parser.add_argument("--parts", required=True)
    args = parser.parse_args()
    parts = read_parts(args.parts)
    with open(os.path.join(args.sweep_dir, "splits.txt")) as f:
        names = [line.strip() for line in f if line.strip()]
    figures = {}
    for name in names:
        folder = os.path.join(args.sweep_dir, name)
        if os.path.exists(os.path.join(folder, "evidence.csv")):
            result = split_figures(folder)
            if result:
                figures[name] = result
    keys = ["share_inside", "auc", "oracle", "trivial", "actual"]
    with open(os.path.join(args.sweep_dir, "separability.csv"), "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["split", "part"] + keys)
        for name in names:
            if name in figures:
                writer.writerow([name, part_of(name, parts)] + ["%.4f" % figures[name][k] for k in keys])
    print("# separability of the default mode's unary margin (sweep_separability.py)")
    for kind in ("real", "sim"):
        for part in ("tuning", "reporting"):
            members = [n for n in figures if split_key(n)[0] == kind and
                       (part_of(n, parts) == "tuning") == (part == "tuning")]
            if not members:
                continue
            row = []
            for key in ("auc", "oracle", "trivial", "actual"):
                values = [figures[n][key] for n in members]
                row.append("%s median %.3f p10 %.3f worst %.3f" %
                           (key, quantile(values, 0.5), quantile(values, 0.1), min(values)))
            print("%s %s (%d splits): %s" % (part, kind, len(members), " | ".join(row)))


if __name__ == "__main__":
    main()
