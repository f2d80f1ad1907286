#!/usr/bin/python3
"""A scikit-learn version of the paper's pipeline (Erinc, Balaguer, Carpin, IROS 2013), timed
beside this package's engine, so that the README's "N x faster than a scikit-learn version of
the paper" is measured, not guessed.

It does the work of `wmm merge DATASET --mode paper` (docs/merger.md) with the paper's
parameters, on the same dataset folder (docs/formats.md), and writes a merged.csv
(id,map,x,y): per grid map, position clusters by the modified binary split (k-means k=2,
d_max 1 m, s_min 3), dBm features (-100 unheard), a 250-tree random forest classifying a scan
into a cluster, a one-class SVM (RBF, nu 0.05, gamma "scale", as the engine's defaults); per
vertex, the map whose SVM decision is largest and > 0 (else none); then Algorithms 1-3: a
mixture on the cluster centroids weighted by the forest's votes (sigma: median distance to the
nearest centroid), aggregated with the graph neighbours' (edge weight / median, capped at 1,
a vertex's neighbours summing to 1 at most), the k-NN regression (k 8, dBm) weighted by the
mixture's density, and the r_max = mean + 3 std pruning iterated to a mean move < 1 cm.
sklearn's predict_proba is the vote share where leaves are pure (max_depth 30, leaves of 1).

Usage (Debian's python, with python3-sklearn; the pyenv python3 has no packages):
  /usr/bin/python3 bench/sklearn_paper.py DATASET [--out FILE] [--repeat N]
  /usr/bin/python3 bench/sklearn_paper.py DATASET --with-wmm [--wmm CMD] [--repeat 3]
What is timed: each run is a child process (this file with --child, or `CMD merge DATASET
[--mode paper] --out X`) from fork to exit, python start-up and imports included, wall time
and peak RSS from wait4 (as /usr/bin/time measures). --with-wmm interleaves the three runs
(sklearn, wmm paper, wmm default) per round and prints the best of each and their ratios.
Accuracy (against DATASET/truth/, as `wmm eval` counts it) is computed after, untimed.
The wrapper scripts/wmm rebuilds when src/ is newer than its binary: it is refused then (a
build is not a merge); pass the built binary with --wmm.
"""
import argparse
import csv
import os
import re
import subprocess
import sys
import time

import numpy as np

NAME = re.compile(r"[a-z0-9_]+$")
UNHEARD, MAX_RSSI = -100.0, 0.0
PAPER = dict(trees=250, d_max=1.0, s_min=3, nu=0.05, k=8, epsilon=0.01, iterations=20)
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


# --- reading the dataset folder -----------------------------------------------------------
def read_rows(path, columns):
    """Rows of a contract CSV as lists, after checking that the header begins with columns."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = [c.strip() for c in next(reader, [])]
        if header[: len(columns)] != columns:
            sys.exit(f"{path}:1: the header must begin with {','.join(columns)}")
        for line, row in enumerate(reader, start=2):
            if row:
                yield line, row


def rssi_of(path, line, text):
    value = float(text)
    if not -120.0 <= value <= 0.0:
        sys.exit(f"{path}:{line}: rssi {text} is outside [-120, 0] dBm")
    return value


def read_grid(path):
    """The scans of a wifi.csv: positions (n x 2) and one {bssid: rssi} per scan."""
    positions, scans, key = [], [], None
    for line, row in read_rows(path, ["stamp", "x", "y", "bssid", "rssi"]):
        if (row[0], row[1], row[2]) != key:
            key = (row[0], row[1], row[2])
            positions.append((float(row[1]), float(row[2])))
            scans.append({})
        scans[-1][row[3]] = rssi_of(path, line, row[4])
    if not scans:
        sys.exit(f"{path}: no scan")
    return np.array(positions), scans


def read_appearance(folder):
    """Vertex ids, their {bssid: rssi} readings and the edges (index a, index b, weight)."""
    ids, readings, index = [], [], {}
    path = os.path.join(folder, "vertices.csv")
    for line, row in read_rows(path, ["id", "stamp", "bssid", "rssi"]):
        if row[0] not in index:
            index[row[0]] = len(ids)
            ids.append(row[0])
            readings.append({})
        if row[2]:
            readings[index[row[0]]][row[2]] = rssi_of(path, line, row[3])
    edges = []
    path = os.path.join(folder, "edges.csv")
    for line, row in read_rows(path, ["source", "target", "weight"]):
        if row[0] not in index or row[1] not in index or row[0] == row[1]:
            sys.exit(f"{path}:{line}: an edge must join two different vertices of vertices.csv")
        edges.append((index[row[0]], index[row[1]], float(row[2])))
    return ids, readings, edges


def read_dataset(folder):
    grids, apps = {}, {}
    for entry in sorted(os.listdir(folder)):
        for prefix, maps in (("grid_", grids), ("appearance_", apps)):
            if entry.startswith(prefix) and os.path.isdir(os.path.join(folder, entry)):
                name = entry[len(prefix):]
                if not NAME.match(name):
                    sys.exit(f"{folder}/{entry}: a map name must be [a-z0-9_]+")
                maps[name] = os.path.join(folder, entry)
    if not grids or not apps:
        sys.exit(f"{folder}: needs a grid_<name>/ and an appearance_<name>/ folder")
    grids = {n: read_grid(os.path.join(p, "wifi.csv")) for n, p in grids.items()}
    apps = {n: read_appearance(p) for n, p in apps.items()}
    return grids, apps


# --- one grid map's models -------------------------------------------------------------------
def features(readings, columns):
    """dBm rows over the grid map's access points (-100 unheard), and each row's squared
    distance contribution of the access points the grid map never heard (added to k-NN)."""
    rows = np.full((len(readings), len(columns)), UNHEARD)
    outside = np.zeros(len(readings))
    for i, scan in enumerate(readings):
        for bssid, rssi in scan.items():
            value = min(max(rssi, UNHEARD), MAX_RSSI)
            column = columns.get(bssid)
            if column is None:
                outside[i] += (value - UNHEARD) ** 2
            else:
                rows[i, column] = value
    return rows, outside


def diameter(points):
    """Largest distance between two points, found on the convex hull's vertices."""
    from scipy.spatial import ConvexHull, QhullError
    from scipy.spatial.distance import pdist

    if len(points) > 3:
        try:
            points = points[ConvexHull(points).vertices]
        except QhullError:  # collinear: all of them
            pass
    return pdist(points).max() if len(points) > 1 else 0.0


def binary_split(points, d_max, s_min, seed):
    """The paper's modified binary split: a cluster is halved by k-means (k = 2) while its
    diameter exceeds d_max and both halves keep s_min points."""
    from sklearn.cluster import KMeans

    pending, done = [np.arange(len(points))], []
    while pending:
        members = pending.pop()
        if len(members) >= 2 * s_min and diameter(points[members]) > d_max:
            km = KMeans(2, init="k-means++", n_init=3, max_iter=50, tol=1e-4, random_state=seed)
            halves = km.fit_predict(points[members])
            a, b = members[halves == 0], members[halves == 1]
            if len(a) >= s_min and len(b) >= s_min:
                pending += [a, b]
                continue
        done.append(np.sort(members))
    done.sort(key=lambda m: m[0])
    return done


def train_grid(positions, scans, seed, jobs):
    """Clusters, forest, one-class SVM and k-NN index of one grid map (the paper's Sec. III
    and IV-A/B)."""
    from sklearn.ensemble import RandomForestClassifier
    from sklearn.neighbors import NearestNeighbors
    from sklearn.svm import OneClassSVM

    columns = {}
    for scan in scans:
        for bssid in scan:
            columns.setdefault(bssid, len(columns))
    rows, _ = features(scans, columns)
    clusters = binary_split(positions, PAPER["d_max"], PAPER["s_min"], seed)
    label = np.empty(len(positions), dtype=int)
    for c, members in enumerate(clusters):
        label[members] = c
    centroids = np.array([positions[m].mean(axis=0) for m in clusters])
    forest = RandomForestClassifier(n_estimators=PAPER["trees"], max_features="sqrt",
                                    max_depth=30, min_samples_leaf=1, n_jobs=jobs,
                                    random_state=seed).fit(rows, label)
    svm = OneClassSVM(kernel="rbf", nu=PAPER["nu"], gamma="scale", tol=1e-6).fit(rows)
    knn = NearestNeighbors(n_neighbors=min(PAPER["k"], len(rows))).fit(rows)
    return dict(columns=columns, positions=positions, centroids=centroids, forest=forest,
                svm=svm, knn=knn, sigma=mixture_sigma(centroids))


def mixture_sigma(centroids):
    """The mixture's spread: the median distance from a centroid to its nearest other one."""
    if len(centroids) < 2:
        return 1.0
    from scipy.spatial import cKDTree

    nearest, _ = cKDTree(centroids).query(centroids, k=2)
    return max(float(np.median(nearest[:, 1])), 1e-3)


# --- placement: Algorithms 1-3 --------------------------------------------------------------
def directed_weights(edges, members):
    """The edges among members as (i, j, w) arrays in member indices, both directions: weight
    / median, at most 1, each vertex's neighbours summing to 1 at most."""
    local = {v: i for i, v in enumerate(members)}
    pairs = [(local[a], local[b], w) for a, b, w in edges if a in local and b in local]
    if not pairs:
        return np.zeros(0, int), np.zeros(0, int), np.zeros(0)
    a, b, w = (np.array(x) for x in zip(*pairs))
    i, j, w = np.r_[a, b], np.r_[b, a], np.r_[w, w]
    w = np.minimum(1.0, w / max(np.median(w), 1e-9))
    total = np.bincount(i, weights=w, minlength=len(members))
    return i, j, w / np.maximum(total[i], 1.0)


def aggregate(votes, i, j, w, positions=None, r_max=np.inf):
    """Each vertex's mixture weights plus its neighbours' times the edge weight (leaving out
    the neighbours r_max or more away), normalised."""
    out = votes.copy()
    keep = np.ones(len(i), bool)
    if positions is not None:
        keep = np.linalg.norm(positions[i] - positions[j], axis=1) < r_max
    np.add.at(out, i[keep], w[keep, None] * votes[j[keep]])
    return out / np.maximum(out.sum(axis=1, keepdims=True), 1e-300)


def regress(weights, kernel, knn_positions, knn_distances):
    """Algorithm 2: the k nearest scans' mean, each weighted by the mixture's density there
    (inverse signal distance where every density vanishes)."""
    density = np.einsum("nkc,nc->nk", kernel, weights)
    fallback = density.sum(axis=1) <= 1e-300
    density[fallback] = 1.0 / (knn_distances[fallback] + 1e-6)
    density /= density.sum(axis=1, keepdims=True)
    return np.einsum("nk,nkd->nd", density, knn_positions)


def r_max_of(positions, i, j):
    """mean + 3 std of the distances between neighbours' initial estimates."""
    once = i < j
    if not once.any():
        return np.inf
    d = np.linalg.norm(positions[i[once]] - positions[j[once]], axis=1)
    return d.mean() + 3.0 * d.std()


def place(model, rows, outside, edges, members):
    """Positions of the members (vertex indices) in the grid map: the aggregated regression,
    then Algorithm 3's pruning until the mean move is below epsilon."""
    votes = model["forest"].predict_proba(rows)  # vote shares over the clusters
    distances, scans = model["knn"].kneighbors(rows)
    distances = np.sqrt(distances ** 2 + outside[:, None])
    knn_positions = model["positions"][scans]
    centroids, sigma = model["centroids"], model["sigma"]
    squared = ((knn_positions[:, :, None, :] - centroids[None, None]) ** 2).sum(axis=-1)
    kernel = np.exp(-squared / (2 * sigma ** 2)) / (2 * np.pi * sigma ** 2)
    i, j, w = directed_weights(edges, members)
    positions = regress(aggregate(votes, i, j, w), kernel, knn_positions, distances)
    r_max = r_max_of(positions, i, j)
    if len(i) == 0:
        return positions
    for _ in range(PAPER["iterations"]):
        mixture = aggregate(votes, i, j, w, positions, r_max)
        near = np.linalg.norm(positions[:, None] - centroids[None], axis=-1) < r_max
        pruned = np.where(near, mixture, 0.0)
        whole = (pruned > 0).sum(axis=1) == 0  # nothing left near: the mixture stays whole
        pruned[whole] = mixture[whole]
        moved_to = regress(pruned, kernel, knn_positions, distances)
        moved = np.linalg.norm(moved_to - positions, axis=1).mean()
        positions = moved_to
        if moved < PAPER["epsilon"]:
            break
    return positions


def merge(grids, apps, seed, jobs):
    """The merged rows (id, map, x, y) of every appearance vertex."""
    models = {name: train_grid(p, s, seed, jobs) for name, (p, s) in grids.items()}
    names = list(models)
    merged = []
    for app, (ids, readings, edges) in apps.items():
        per_map = [features(readings, models[m]["columns"]) for m in names]
        decision = np.stack([models[m]["svm"].decision_function(r) for m, (r, _) in
                             zip(names, per_map)])  # maps x vertices
        best = decision.argmax(axis=0)
        label = np.where(decision.max(axis=0) > 0.0, best, -1)
        where = np.zeros((len(ids), 2))
        for m, name in enumerate(names):
            members = np.flatnonzero(label == m)
            if len(members):
                rows, outside = per_map[m]
                where[members] = place(models[name], rows[members], outside[members], edges,
                                       [int(v) for v in members])
        for v, vid in enumerate(ids):
            key = f"{app}/{vid}" if len(apps) > 1 else vid
            merged.append((key, names[label[v]], *where[v]) if label[v] >= 0 else (key, "", "", ""))
    return merged


def write_merged(path, merged):
    """merged.csv, written to a temporary file and renamed (whole or absent)."""
    temporary = f"{path}.tmp{os.getpid()}"
    with open(temporary, "w") as f:
        f.write("id,map,x,y\n")
        for key, name, x, y in merged:
            f.write(f"{key},{name},{x:.3f},{y:.3f}\n" if name else f"{key},,,\n")
    os.replace(temporary, path)


# --- the driver: timing and accuracy --------------------------------------------------------
def timed(command, log):
    """Wall time (s) and peak RSS (MB) of a child process from fork to exit."""
    with open(log, "w") as out:
        start = time.perf_counter()
        child = subprocess.Popen(command, stdout=out, stderr=subprocess.STDOUT)
        _, status, usage = os.wait4(child.pid, 0)
        wall = time.perf_counter() - start
    child.returncode = os.waitstatus_to_exitcode(status)
    if child.returncode != 0:
        sys.exit(f"{' '.join(command)} failed ({child.returncode}); see {log}")
    return wall, usage.ru_maxrss / 1024.0


def wrapper_would_build(wmm):
    """Why scripts/wmm would build before merging (its binary missing or older than a
    source), or None."""
    if os.path.realpath(wmm) != os.path.realpath(os.path.join(REPO, "scripts", "wmm")):
        return None
    tool = os.path.join(os.environ.get("WS", os.path.join(REPO, ".ws")), "devel", "lib",
                        "wifi_map_merge", "wmm_engine")
    if not os.access(tool, os.X_OK):
        return f"{tool} is not built"
    built = os.path.getmtime(tool)
    sources = [os.path.join(REPO, "CMakeLists.txt")]
    for top in ("src", "include"):
        for folder, _, files in os.walk(os.path.join(REPO, top)):
            sources += [os.path.join(folder, f) for f in files]
    newer = [s for s in sources if os.path.getmtime(s) > built]
    return f"{newer[0]} is newer than {tool}" if newer else None


def evaluate(dataset, merged_path):
    """Overlap accuracy, precision, recall and placement errors against truth/, as `wmm eval`
    counts them; None without truth."""
    folder = os.path.join(dataset, "truth")
    truth_files = [f for f in sorted(os.listdir(folder)) if f.startswith("appearance_")
                   and f.endswith(".csv")] if os.path.isdir(folder) else []
    if not truth_files:
        return None
    result = {}
    for _, row in read_rows(merged_path, ["id", "map", "x", "y"]):
        result[row[0]] = (row[1], float(row[2] or 0.0), float(row[3] or 0.0))
    right = placed = placed_right = inside = total = 0
    errors = []
    for name in truth_files:
        app = name[len("appearance_"):-len(".csv")]
        for _, row in read_rows(os.path.join(folder, name), ["id", "map", "x", "y"]):
            total += 1
            got = result.get(f"{app}/{row[0]}", result.get(row[0]))
            if got is None:
                continue
            right += got[0] == row[1]
            inside += bool(row[1])
            placed += bool(got[0])
            if got[0] and got[0] == row[1]:
                placed_right += 1
                errors.append(np.hypot(got[1] - float(row[2]), got[2] - float(row[3])))
    e = np.array(errors) if errors else np.zeros(1)
    return (f"overlap_accuracy {right / total:.4f}, precision {placed_right / max(placed, 1):.4f},"
            f" recall {placed_right / max(inside, 1):.4f}, placed_right {len(errors)},"
            f" mean_error_m {e.mean():.3f}, median_error_m {np.median(e):.3f},"
            f" p90_error_m {np.percentile(e, 90):.3f}")


def drive(args):
    """Runs (interleaved with wmm's two modes under --with-wmm), the best of each, the ratios
    and the accuracy of each output."""
    out = os.path.abspath(args.out)
    base = os.path.splitext(out)[0]
    runs = {"sklearn": [sys.executable, os.path.abspath(__file__), args.dataset, "--child",
                        "--out", out, "--seed", str(args.seed), "--jobs", str(args.jobs)]}
    outputs = {"sklearn": out}
    if args.with_wmm:
        for mode, extra in (("wmm paper", ["--mode", "paper"]), ("wmm default", [])):
            outputs[mode] = f"{base}.{mode.replace(' ', '_')}.csv"
            runs[mode] = [args.wmm, "merge", args.dataset, *extra, "--out", outputs[mode]]
    times = {name: [] for name in runs}
    for r in range(args.repeat):
        for name, command in runs.items():
            reason = name != "sklearn" and wrapper_would_build(args.wmm)
            if reason:  # checked before each run: the sources may change between runs
                sys.exit(f"{args.wmm} would build first ({reason}): pass the built binary "
                         "with --wmm")
            wall, rss = timed(command, f"{base}.{name.replace(' ', '_')}.log")
            times[name].append((wall, rss))
            print(f"{name:12s} run {r + 1}: wall {wall:.3f} s, peak RSS {rss:.0f} MB", flush=True)
    best = {name: min(t) for name, t in times.items()}
    for name, (wall, rss) in best.items():
        print(f"{name:12s} best of {args.repeat}: wall {wall:.3f} s (peak RSS {rss:.0f} MB)")
    for name in runs:
        if name != "sklearn":
            print(f"ratio: sklearn / {name} = {best['sklearn'][0] / best[name][0]:.1f}x")
    for name, path in outputs.items():
        print(f"accuracy {name}: {evaluate(args.dataset, path) or 'no truth/ in the dataset'}")
        if args.with_wmm and not wrapper_would_build(args.wmm):
            report = subprocess.run([args.wmm, "eval", args.dataset, path], capture_output=True,
                                    text=True)
            print(f"  wmm eval: {' '.join(report.stdout.split()) or report.stderr.strip()}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("dataset")
    parser.add_argument("--out", default="sklearn_merged.csv", help="the merged.csv to write")
    parser.add_argument("--repeat", type=int, default=3, help="timed runs (rounds)")
    parser.add_argument("--seed", type=int, default=0, help="the forest's and k-means' seed")
    parser.add_argument("--jobs", type=int, default=2,
                        help="the forest's threads (2: the machine's cores, as the engine uses)")
    parser.add_argument("--with-wmm", action="store_true",
                        help="also time `WMM merge DATASET [--mode paper]`, interleaved")
    parser.add_argument("--wmm", default=os.path.join(REPO, "scripts", "wmm"),
                        help="the wmm command (default: scripts/wmm)")
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        grids, apps = read_dataset(args.dataset)
        write_merged(args.out, merge(grids, apps, args.seed, args.jobs))
    else:
        drive(args)


if __name__ == "__main__":
    main()
