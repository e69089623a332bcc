"""Error against wall time of each integrator, one panel per case of `kerf-sim accuracy`.

Usage: python3 -m kerf.plots.accuracy accuracy.csv accuracy.png
(with an interpreter that has Debian's python3-matplotlib, e.g. /usr/bin/python3)
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {"gear5": ("o-", "tab:blue"), "velocity_verlet": ("s--", "tab:orange")}


def read_rows(path):
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f) if r["stable"] == "true" and float(r["error"]) > 0]


def plot(rows, out_png):
    cases = list(dict.fromkeys(r["case"] for r in rows))
    fig, axes = plt.subplots(1, len(cases), figsize=(4.2 * len(cases), 3.8), squeeze=False)
    for ax, case in zip(axes[0], cases):
        here = [r for r in rows if r["case"] == case]
        for scheme in dict.fromkeys(r["scheme"] for r in here):
            pts = sorted((float(r["wall_s"]), float(r["error"]), r["steps_per_tc"])
                         for r in here if r["scheme"] == scheme)
            marker, color = STYLE.get(scheme, ("x-", None))
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], marker, color=color, label=scheme)
            for wall, err, n in pts[:: max(1, len(pts) // 4)]:
                ax.annotate(f"t_c/{n}", (wall, err), fontsize=7, alpha=0.7,
                            xytext=(3, 3), textcoords="offset points")
        ax.set_title(case)
        ax.set_xlabel("wall time per run [s]")
        ax.set_ylabel(here[0]["error_name"].replace("_", " "))
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    plot(read_rows(argv[1]), argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
