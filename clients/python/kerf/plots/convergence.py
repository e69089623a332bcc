"""The removal rate against one numerical parameter, from kerf.sensitivity studies.

    /usr/bin/python3 -m kerf.plots.convergence --key contact.stiffness_size_fraction \\
        --out rate_vs_stiffness.png DIR[=LABEL[@KEY=VALUE]]...

Each DIR is a kerf.sensitivity study; each of its variants becomes a point at the value of KEY
in its runs' resolved scenes (their records): its pooled rate (event logs after the warm-up)
with its 95 % interval, on a log axis of the parameter (a value met twice keeps the last
study's point). Studies given a LABEL are drawn as separate series;
DIR=LABEL@KEY2=VALUE[,KEY3=VALUE...] keeps only the variants whose scenes have them (for
example the area surface law's variants, or those at the default steps per collision).

Convergence in one number: the exponent b of rate ~ KEY^b, fitted to every run's own rate
(weighted least squares of log rate on log KEY, each run weighted by its measured time, since
a run's variance falls as 1/time), with its 95 % interval from the residual scatter (Student t
on n - 2). A converged rate has an interval around 0; 2^b is the rate's ratio per doubling.
A run met twice (same KEY value and seed, e.g. a 1 ms run and the 2 ms run it is the start of)
counts once, the longer. --until T measures every run only up to T, so that runs of different
lengths are compared over the same span. Writes OUT (the figure) and OUT with .json (points
and fit). Uses Debian's python3-matplotlib.
"""
import argparse
import json
import math
import pathlib
import sys

from kerf import event_log, sensitivity
from kerf.fit import t975, weighted_line

UM_PER_S = 1e6


def variant_runs(directory, key, where=None, until_s=None):
    """{value of key: the rows of its runs} for every variant of the study, the value read from
    its runs' resolved scenes. With `where` (KEY=VALUE[,...]), only the variants whose scenes
    have all of it; with `until_s`, each run measured up to that time."""
    d = pathlib.Path(directory)
    rows = sensitivity.reanalysed(d, until_s)
    found = {}
    for name in dict.fromkeys(r["variant"] for r in rows):
        mine = [r for r in rows if r["variant"] == name]
        records = sensitivity.records_of(d, name, mine)
        if not records:
            continue
        if where and any(str(event_log.scene_value(records[0], w_key)) != w_value
                         for w_key, w_value in (c.split("=", 1) for c in where.split(","))):
            continue
        found.setdefault(float(event_log.scene_value(records[0], key)), []).extend(mine)
    return found


def point(x, rows):
    """(x, pooled rate, 95 % low, high, runs, censored) of the runs at one value."""
    p = event_log.pooled(rows)
    rate, se = p["rate_m_per_s"], p["log_rate_stderr"]
    return (x, rate, rate * math.exp(-1.96 * se), rate * math.exp(1.96 * se), p["runs"], p["censored"])


def distinct(rows):
    """The runs with one row per seed, the one measured longest (a shorter run of the same scene
    and seed is the start of the longer one, not a new sample)."""
    best = {}
    for r in rows:
        if r["seed"] not in best or r["measured_time_s"] > best[r["seed"]]["measured_time_s"]:
            best[r["seed"]] = r
    return [best[s] for s in sorted(best)]


def exponent(samples):
    """The weighted least-squares slope b of log rate on log x over (x, rate, weight) samples,
    with its 95 % interval: {"exponent", "low", "high", "runs", "dof"} (NaN interval below 3
    samples or a single x)."""
    samples = [(math.log(x), math.log(rate), w) for x, rate, w in samples if rate > 0 and w > 0]
    n = len(samples)
    nan = {"exponent": math.nan, "low": math.nan, "high": math.nan, "runs": n, "dof": max(n - 2, 0)}
    if n < 2:
        return nan
    b, sxx, chi2 = weighted_line(samples)
    if n < 3 or not math.isfinite(b):
        return {**nan, "exponent": b}
    # Weights known up to a scale: the residuals set it (var(b) = s^2 / sxx).
    half = t975(n - 2) * math.sqrt(chi2 / (n - 2) / sxx)
    return {"exponent": b, "low": b - half, "high": b + half, "runs": n, "dof": n - 2}


def run_samples(rows):
    """(rate, weight) of every run that measured something: its own rate, its measured time."""
    return [(event_log.run_rate(r), r["measured_time_s"]) for r in rows if r["measured_time_s"] > 0]


def draw(series, key, png, title="", fits=None):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.0, 3.5))
    for k, (label, pts) in enumerate(series):
        xs = [p[0] for p in pts]
        ys = [p[1] * UM_PER_S for p in pts]
        err = [[(p[1] - p[2]) * UM_PER_S for p in pts], [(p[3] - p[1]) * UM_PER_S for p in pts]]
        fit = (fits or {}).get(label)
        if fit and math.isfinite(fit["low"]):
            label = f"{label + ': ' if label else ''}rate ~ x^b, b = {fit['exponent']:.2f} [{fit['low']:.2f}, {fit['high']:.2f}]"
        ax.errorbar(xs, ys, yerr=err, fmt="o-", capsize=3, color=f"C{k}", label=label)
    ax.set_xscale("log")
    ax.set_xlabel(key)
    ax.set_ylabel("removal rate [um/s]")
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3, which="both")
    if len(series) > 1 or series[0][0] or fits:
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
    parser.add_argument("--until", type=float, help="measure every run only up to this time, s")
    a = parser.parse_args(argv)
    grouped = {}   # label -> {x: rows}
    for item in a.dirs:
        directory, _, label = item.partition("=")
        label, _, where = label.partition("@")
        for x, rows in variant_runs(directory, a.key, where or None, a.until).items():
            grouped.setdefault(label, {}).setdefault(x, []).extend(rows)
    series, fits, report = [], {}, {"key": a.key, "until_s": a.until, "series": []}
    for label, by_x in grouped.items():
        by_x = {x: distinct(rows) for x, rows in sorted(by_x.items())}
        pts = [point(x, rows) for x, rows in by_x.items()]
        fits[label] = exponent([(x, rate, w) for x, rows in by_x.items() for rate, w in run_samples(rows)])
        series.append((label, pts))
        report["series"].append({"label": label, "fit": fits[label], "points": [
            dict(zip(("x", "rate_m_per_s", "ci95_low", "ci95_high", "runs", "censored"), p)) for p in pts]})
    draw(series, a.key, a.out, a.title, fits)
    pathlib.Path(a.out).with_suffix(".json").write_text(json.dumps(report, indent=1) + "\n")
    for label, pts in series:
        for p in pts:
            print(f"{label or '-':10s} {a.key}={p[0]:g}: {p[1]:.3g} m/s [{p[2]:.3g}, {p[3]:.3g}], {p[4]} runs, {p[5]} censored",
                  file=sys.stderr)
        f = fits[label]
        print(f"{label or '-':10s} rate ~ {a.key}^b: b = {f['exponent']:.3f} [{f['low']:.3f}, {f['high']:.3f}] "
              f"over {f['runs']} runs; per doubling x{2 ** f['exponent']:.3f} [{2 ** f['low']:.3f}, {2 ** f['high']:.3f}]",
              file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
