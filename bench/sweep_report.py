#!/usr/bin/env python3
"""Summary of bench/sweep.sh: per part (tuning / reporting) and mode, the distribution of
overlap accuracy, precision, recall and placement error against plain k-NN over the splits,
and the calibration of the default mode's overlap confidence.

usage: sweep_report.py SWEEP_DIR --parts bench/sweep_parts.txt [--modes "default paper knn"]
Writes SWEEP_DIR/splits.csv (one row per split and mode), SWEEP_DIR/summary.txt,
SWEEP_DIR/accuracy_vs_inside.png and SWEEP_DIR/reliability.png; prints the summary.
"""
import argparse
import csv
import math
import os
import sys


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def read_parts(path):
    """{'tuning_sets': set, 'tuning_seeds': set}: a split is tuning when both match."""
    parts = {"tuning_sets": set(), "tuning_seeds": set()}
    with open(path) as f:
        for line in f:
            words = line.split("#", 1)[0].split()
            if words and words[0] in parts:
                parts[words[0]].update(words[1:])
    return parts


def split_key(name):
    """real_DSI1_f0.3_s2 -> ('real', 'DSI1', '0.3', '2'); sim_office_c0.5_s1 likewise."""
    kind, rest = name.split("_", 1)
    set_name, level, seed = rest.rsplit("_", 2)
    return kind, set_name, level[1:], seed[1:]


def part_of(name, parts):
    kind, set_name, _, seed = split_key(name)
    tuning = set_name in parts["tuning_sets"] and seed in parts["tuning_seeds"]
    if tuning:
        return "tuning"
    return "reporting_other_sets" if set_name not in parts["tuning_sets"] else "reporting_same_sets"


def evaluate(truth, merged):
    """Per-split figures and per-vertex (confidence, correct) of one merge."""
    by_id = {row["id"]: row for row in merged}
    right = placed = placed_right = inside = wrongly_inside = 0
    errors = {}
    vertices = []
    for t in truth:
        m = by_id.get(t["id"])
        if m is None:
            continue
        same = (m["map"] or "") == (t["map"] or "")
        right += same
        inside += bool(t["map"])
        if m["map"]:
            placed += 1
            wrongly_inside += not same
            if same:
                placed_right += 1
                errors[t["id"]] = math.hypot(float(m["x"]) - float(t["x"]), float(m["y"]) - float(t["y"]))
        confidence = float(m["confidence"]) if m.get("confidence") not in (None, "") else float("nan")
        vertices.append((confidence, same))
    n = len(truth)
    return {
        "vertices": n,
        "share_inside": inside / n if n else 0.0,
        "accuracy": right / n if n else 0.0,
        "precision": placed_right / placed if placed else float("nan"),
        "recall": placed_right / inside if inside else float("nan"),
        "wrongly_inside": wrongly_inside / n if n else 0.0,
        "errors": errors,
        "per_vertex": vertices,
    }


def called_uncertain(folder, mode):
    """Whether the merge's summary line (wmm merge's stderr) calls a decision uncertain."""
    path = os.path.join(folder, "summary_%s.txt" % mode)
    if not os.path.exists(path):
        return False
    with open(path) as f:
        text = f.read()
    return "uncertain" in text or "too few vertices" in text


def quantile(values, q):
    values = sorted(v for v in values if not math.isnan(v))
    if not values:
        return float("nan")
    position = q * (len(values) - 1)
    low = int(position)
    high = min(low + 1, len(values) - 1)
    return values[low] + (position - low) * (values[high] - values[low])


def calibration(per_vertex, bins=10):
    """Expected calibration error, the share of vertices wrong at confidence >= 0.9, the bins."""
    pairs = [(c, ok) for c, ok in per_vertex if not math.isnan(c)]
    if not pairs:
        return float("nan"), float("nan"), []
    table = []
    ece = 0.0
    for b in range(bins):
        low, high = b / bins, (b + 1) / bins
        members = [(c, ok) for c, ok in pairs if low <= c < high or (b == bins - 1 and c == 1.0)]
        if not members:
            continue
        mean_confidence = sum(c for c, _ in members) / len(members)
        accuracy = sum(ok for _, ok in members) / len(members)
        ece += len(members) / len(pairs) * abs(mean_confidence - accuracy)
        table.append((low, high, len(members), mean_confidence, accuracy))
    confident_wrong = sum(1 for c, ok in pairs if c >= 0.9 and not ok) / len(pairs)
    return ece, confident_wrong, table


def confidence_line(mode, rs):
    """The confidence's calibration over a part's merges in one mode, and which merges it calls
    uncertain: those that are right (accuracy >= 0.9) and those with many outside vertices
    called inside (> 15 % of all), which it must."""
    per_vertex = [pv for r in rs for pv in r["per_vertex"]]
    ece, confident_wrong, _ = calibration(per_vertex)
    gaps = []
    for r in rs:
        confidences = [c for c, _ in r["per_vertex"] if not math.isnan(c)]
        if confidences:
            gaps.append(abs(sum(confidences) / len(confidences) - r["accuracy"]))
    good = [r for r in rs if r["accuracy"] >= 0.9]
    bad = [r for r in rs if r["wrongly_inside"] > 0.15]
    return ("%s confidence: ECE %.3f, wrong with confidence >= 0.9 on %.3f of %d vertices | "
            "|mean confidence - accuracy| per split median %.3f | called uncertain: %d of %d "
            "merges with accuracy >= 0.9, %d of %d with > 15 %% of vertices wrongly inside" %
            (mode, ece, confident_wrong, len(per_vertex), quantile(gaps, 0.5),
             sum(r["uncertain"] for r in good), len(good), sum(r["uncertain"] for r in bad), len(bad)))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("sweep_dir")
    parser.add_argument("--parts", required=True)
    parser.add_argument("--modes", default="default paper knn")
    args = parser.parse_args()
    parts = read_parts(args.parts)
    modes = args.modes.split()
    with open(os.path.join(args.sweep_dir, "splits.txt")) as f:
        names = [line.strip() for line in f if line.strip()]

    rows, results = [], {}
    for name in names:
        folder = os.path.join(args.sweep_dir, name)
        truth = read_rows(os.path.join(folder, "truth", "appearance_cam.csv"))
        for mode in modes:
            merged_path = os.path.join(folder, "merged_%s.csv" % mode)
            if not os.path.exists(merged_path):
                continue
            results[(name, mode)] = evaluate(truth, read_rows(merged_path))
            results[(name, mode)]["uncertain"] = called_uncertain(folder, mode)
    for (name, mode), r in sorted(results.items()):
        kind, set_name, level, seed = split_key(name)
        ratio = float("nan")
        knn = results.get((name, "knn"))
        if knn is not None and mode != "knn" and r["errors"]:
            # On the vertices both placed rightly (knn mode shares the default's decisions).
            common = [v for v in r["errors"] if v in knn["errors"]]
            mine = sum(r["errors"][v] for v in common)
            theirs = sum(knn["errors"][v] for v in common)
            if common and theirs > 0:
                ratio = mine / theirs
        r["ratio_to_knn"] = ratio
        mean_error = sum(r["errors"].values()) / len(r["errors"]) if r["errors"] else float("nan")
        rows.append([name, part_of(name, parts), kind, set_name, level, seed, mode, r["vertices"],
                     "%.4f" % r["share_inside"], "%.4f" % r["accuracy"], "%.4f" % r["precision"],
                     "%.4f" % r["recall"], "%.3f" % mean_error, "%.4f" % ratio])
    with open(os.path.join(args.sweep_dir, "splits.csv"), "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["split", "part", "kind", "set", "level", "seed", "mode", "vertices",
                         "share_inside", "accuracy", "precision", "recall", "mean_error_m",
                         "error_ratio_to_knn"])
        writer.writerows(rows)

    lines = []
    say = lines.append
    say("# sweep: %d splits, modes %s; part = tuning (sets %s, seeds %s) or reporting" %
        (len(names), " ".join(modes), " ".join(sorted(parts["tuning_sets"])),
         " ".join(sorted(parts["tuning_seeds"]))))
    groups = [("tuning", "real"), ("reporting", "real"), ("reporting_other_sets", "real"),
              ("tuning", "sim"), ("reporting", "sim")]
    for part, kind in groups:
        members = [n for n in names if split_key(n)[0] == kind and
                   (part_of(n, parts) == part or (part == "reporting" and part_of(n, parts) != "tuning"))]
        if not members:
            continue
        say("## %s, %s: %d splits" % (part, kind, len(members)))
        for mode in modes:
            rs = [results[(n, mode)] for n in members if (n, mode) in results]
            if not rs or mode == "knn":  # knn shares the default's decisions: only its errors count
                continue
            acc = [r["accuracy"] for r in rs]
            say("%-8s accuracy median %.3f p10 %.3f worst %.3f | precision median %.3f p10 %.3f | "
                "recall median %.3f | error/knn median %.3f worst %.3f" %
                (mode, quantile(acc, 0.5), quantile(acc, 0.1), min(acc),
                 quantile([r["precision"] for r in rs], 0.5), quantile([r["precision"] for r in rs], 0.1),
                 quantile([r["recall"] for r in rs], 0.5),
                 quantile([r["ratio_to_knn"] for r in rs], 0.5), quantile([r["ratio_to_knn"] for r in rs], 1.0)))
        if "default" in modes and "paper" in modes:
            below = [n for n in members if (n, "default") in results and (n, "paper") in results and
                     results[(n, "default")]["accuracy"] < results[(n, "paper")]["accuracy"] - 0.02]
            say("default more than 0.02 below paper on %d of %d splits%s" %
                (len(below), len(members), (": " + " ".join(below[:12])) if below else ""))
        for mode in ("default", "previous"):
            if mode in modes:
                say(confidence_line(mode, [results[(n, mode)] for n in members if (n, mode) in results]))
    summary = "\n".join(lines)
    with open(os.path.join(args.sweep_dir, "summary.txt"), "w") as f:
        f.write(summary + "\n")
    print(summary)
    plot(args.sweep_dir, names, results, parts, modes)


def plot(sweep_dir, names, results, parts, modes):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("sweep: no matplotlib, no plots", file=sys.stderr)
        return
    figure, axis = plt.subplots(figsize=(7, 4.5))
    for mode, marker in zip(modes, "os^Dv"):
        if mode == "knn":
            continue
        xs = [results[(n, mode)]["share_inside"] for n in names if (n, mode) in results]
        ys = [results[(n, mode)]["accuracy"] for n in names if (n, mode) in results]
        axis.scatter(xs, ys, marker=marker, s=14, alpha=0.6, label=mode)
    axis.set_ylim(0, 1.02)
    finish(plt, figure, axis, "share of the camera robot's vertices inside the grid map",
           "overlap accuracy", os.path.join(sweep_dir, "accuracy_vs_inside.png"))

    figure, axis = plt.subplots(figsize=(5, 5))
    axis.plot([0, 1], [0, 1], "k--", lw=1)
    for part in ("tuning", "reporting"):
        members = [n for n in names if (part_of(n, parts) == "tuning") == (part == "tuning")]
        per_vertex = [pv for n in members if (n, "default") in results for pv in results[(n, "default")]["per_vertex"]]
        ece, _, table = calibration(per_vertex)
        if table:
            axis.plot([t[3] for t in table], [t[4] for t in table], "o-", label="%s (ECE %.3f)" % (part, ece))
    axis.set_xlim(0, 1)
    axis.set_ylim(0, 1)
    finish(plt, figure, axis, "overlap confidence (default mode)", "share of decisions right",
           os.path.join(sweep_dir, "reliability.png"))


def finish(plt, figure, axis, xlabel, ylabel, path):
    axis.set_xlabel(xlabel)
    axis.set_ylabel(ylabel)
    axis.legend()
    axis.grid(alpha=0.3)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


if __name__ == "__main__":
    main()
