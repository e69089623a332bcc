"""The removal rate against one numerical parameter, from kerf.sensitivity studies.

    /usr/bin/python3 -m kerf.plots.convergence --key contact.stiffness_size_fraction \\
        --out rate_vs_stiffness.png DIR[=LABEL[@KEY=VALUE]]...

Each DIR is a kerf.sensitivity study; each of its variants becomes a point at the value of KEY
in its runs' resolved scenes (their records): its pooled rate (event logs after the warm-up)
with its 95 % interval, on a log axis of the parameter (a value met twice keeps the last
study's point). Studies given a LABEL are drawn as separate series;
DIR=LABEL@KEY2=VALUE[,KEY3=VALUE...] keeps only the variants whose scenes have them (for
example the area surface law's variants, or those at the default steps per collision). Uses Debian's python3-matplotlib.
"""
import argparse
import math
import pathlib
import sys

from kerf import event_log, sensitivity

UM_PER_S = 1e6


def points(directory, key, where=None):
    """(value of key, rate, low, high, runs, censored) for every variant of the study, the value
    read from its runs' resolved scenes, pooled over its seeds. With `where` (KEY=VALUE[,...]),
    only the variants whose scenes have all of it."""
    d = pathlib.Path(directory)
    rows = sensitivity.reanalysed(d)
    found = []
    for name in dict.fromkeys(r["variant"] for r in rows):
        mine = [r for r in rows if r["variant"] == name]
        records = [sensitivity.record_path(d, name, r["seed"]) for r in mine]
        records = [p for p in records if p.exists()]
        if not records:
            continue
        if where and any(str(event_log.scene_value(records[0], w_key)) != w_value
                         for w_key, w_value in (c.split("=", 1) for c in where.split(","))):
            continue
        p = event_log.pooled(mine)
        rate, se = p["rate_m_per_s"], p["log_rate_stderr"]
        found.append((float(event_log.scene_value(records[0], key)), rate, rate * math.exp(-1.96 * se),
                      rate * math.exp(1.96 * se), p["runs"], p["censored"]))
    return sorted(found)


def draw(series, key, png, title=""):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.0, 3.5))
    for k, (label, pts) in enumerate(series):
        xs = [p[0] for p in pts]
        ys = [p[1] * UM_PER_S for p in pts]
        err = [[(p[1] - p[2]) * UM_PER_S for p in pts], [(p[3] - p[1]) * UM_PER_S for p in pts]]
        ax.errorbar(xs, ys, yerr=err, fmt="o-", capsize=3, color=f"C{k}", label=label)
    ax.set_xscale("log")
    ax.set_xlabel(key)
    ax.set_ylabel("removal rate [um/s]")
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3, which="both")
    if len(series) > 1 or series[0][0]:
        ax.legend(fontsize=7)
    ax.set_title(title, fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dirs", nargs="+", metavar="DIR[=LABEL[@KEY=VALUE]]",
                        help="a study; LABEL names its series, @KEY=VALUE[,...] keeps only the variants with it")
    parser.add_argument("--key", required=True, help="the scene key on the x axis")
    parser.add_argument("--out", required=True)
    parser.add_argument("--title", default="")
    a = parser.parse_args(argv)
    grouped = {}
    for item in a.dirs:
        directory, _, label = item.partition("=")
        label, _, where = label.partition("@")
        grouped.setdefault(label, []).extend(points(directory, a.key, where or None))
    series = [(label, sorted(dict((p[0], p) for p in pts).values())) for label, pts in grouped.items()]
    draw(series, a.key, a.out, a.title)
    for label, pts in series:
        for p in pts:
            print(f"{label or '-':10s} {a.key}={p[0]:g}: {p[1]:.3g} m/s [{p[2]:.3g}, {p[3]:.3g}], {p[4]} runs, {p[5]} censored",
                  file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
