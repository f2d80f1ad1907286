"""The paper's Fig. 3 from `wmm fig3`'s table: accuracy against observations per location."""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(table_path, png_path):
    series = defaultdict(list)
    with open(table_path) as table:
        for row in csv.DictReader(table):
            series[row["classifier"]].append(
                (int(row["observations"]), float(row["mean_accuracy"]), float(row["std_accuracy"])))
    figure, axes = plt.subplots(figsize=(6, 4))
    for name, points in sorted(series.items()):
        points.sort()
        n = [p[0] for p in points]
        axes.errorbar(n, [p[1] for p in points], yerr=[p[2] for p in points], label=name, capsize=2)
    axes.set_xlabel("observations per location")
    axes.set_ylabel("overlap accuracy")
    axes.set_ylim(0.4, 1.0)
    axes.grid(alpha=0.3)
    axes.legend()
    figure.tight_layout()
    figure.savefig(png_path, dpi=120)
    print("observations " + " ".join(sorted(series)))
    for i in range(len(next(iter(series.values())))):
        n = sorted(series.values())[0][i][0]
        print(f"{n:12d} " + " ".join(f"{sorted(series[c])[i][1]:.3f}" for c in sorted(series)))
    print(f"plot: {png_path}")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
