"""How much the removal rate depends on each modelling choice of physics.md (section 9).

Each choice is moved by a factor of 2 down and up (or to its alternative) from physics.md's
default, one at a time, on the reference scene; every variant runs the same seeds. The
removal rate of a variant is measured from its event log, pooled over the seeds:

    rate = (sum of removed areas) / (L * total simulated time)

the mean surface position's slope in expectation, with a smaller error at a given run time
than the slope's batch means, because it needs no fit. Its error is the larger of two:
the cascades (runs of events of one grain, each within 1 us of the last) as a compound
Poisson process, var = sum of squared cascade areas, since the events of a cascade are not
independent; and the scatter between the runs (seeds), time-weighted. Each variant's rate
is split into its event rate and its mean area per event: which of the two a choice moves
says how it acts.

    /usr/bin/python3 -m kerf.sensitivity --kerf-sim build/release/bin/kerf-sim --out DIR \\
        [--seeds 2] [--sim-time 1e-3] [--jobs 2] [--set wire.speed_m_per_s=20] [--only NAME...]

Writes DIR/runs.csv (one line per run), DIR/sensitivity.csv (one line per variant, with the
ratio to the baseline and its 95 % interval), DIR/sensitivity.json and DIR/sensitivity.png.
A rerun keeps the runs in DIR/runs.csv (a larger --seeds adds seeds). `--reanalyse` rebuilds
the tables from DIR without running; `--compare DIR... --out FILE.csv` puts the pooled rates
of several such studies (for example one per wire speed) side by side.
Uses Debian's python3-h5py and python3-matplotlib.
"""
import argparse
import concurrent.futures
import csv
import json
import math
import pathlib
import sys

from kerf.study import run_one

DS50_UM = {"F400": 17.3, "F500": 12.8, "F600": 9.3, "F800": 6.5}  # physics.md Table 1


def damping_ratio(e):
    """The damping ratio of a normal restitution e (the engine's pair rule)."""
    return -math.log(e) / math.sqrt(math.pi ** 2 + math.log(e) ** 2)


def restitution(zeta):
    return math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta * zeta))


def variants(grit="F500"):
    """Every variant: (name, the choice it moves, {key: value}), the baseline first. physics.md's
    defaults: wire strip 120 um thick, slice depth D = ds50 of the grit, k = Y d 0.1,
    restitution 0.5, hysteresis 0.01, lc a half-length, a higher peak of the same episode fires
    again, and the event rule follows the contact's whole normal force, damping included."""
    d = DS50_UM[grit]
    zeta = damping_ratio(0.5)
    return [
        ("baseline", "", {}),
        ("wire mass x0.5", "wire y-inertia", {"wire.thickness_um": 60}),
        ("wire mass x2", "wire y-inertia", {"wire.thickness_um": 240}),
        ("slice depth x0.5", "slice depth D (load and wire mass)", {"wire.slice_depth_um": d / 2}),
        ("slice depth x2", "slice depth D (load and wire mass)", {"wire.slice_depth_um": 2 * d}),
        ("stiffness x0.5", "contact stiffness", {"contact.stiffness_size_fraction": 0.05}),
        ("stiffness x2", "contact stiffness", {"contact.stiffness_size_fraction": 0.2}),
        ("damping x0.5", "contact damping", {"contact.normal_restitution": round(restitution(zeta / 2), 4)}),
        ("damping x2", "contact damping", {"contact.normal_restitution": round(restitution(2 * zeta), 4)}),
        ("lc full length", "lc half or full length", {"fracture.lateral_length_meaning": "full_length"}),
        ("first peak only", "event rule", {"fracture.event_rule": "first_peak"}),
        ("event force elastic", "event force", {"fracture.event_force": "elastic"}),
        ("hysteresis x0.5", "event rule", {"fracture.event_hysteresis": 0.005}),
        ("hysteresis x2", "event rule", {"fracture.event_hysteresis": 0.02}),
    ]


# An event of the grain that made another less than this long before is a follower: the grain
# is still pressed above F_crit and cuts the fresh edge the last fragment left (a ploughing run).
CASCADE_GAP_S = 1e-6


def event_totals(record):
    """The event log of a record, summed: events, removed area (m^2) and its sum of squares
    (m^4), the mean peak force (N), and the followers (events within CASCADE_GAP_S of the same
    grain's previous one)."""
    import h5py  # python3-h5py
    with h5py.File(record, "r") as f:
        areas = [float(a) for a in f["events/removed_area_m2"][()]]
        forces = [float(x) for x in f["events/normal_force_n"][()]]
        times = [float(t) for t in f["events/t"][()]]
        grains = [int(g) for g in f["events/grain"][()]]
    n = len(areas)
    last = {}        # grain -> time of its last event
    cascade = {}     # grain -> area of its running cascade
    finished = []    # areas of the cascades that ended
    followers = 0
    for t, g, a in sorted(zip(times, grains, areas)):
        if g in last and t - last[g] < CASCADE_GAP_S:
            followers += 1
            cascade[g] += a
        else:
            if g in cascade:
                finished.append(cascade[g])
            cascade[g] = a
        last[g] = t
    finished += cascade.values()
    return {"events": n, "removed_area_m2": sum(areas), "cascade_area_sq_m4": sum(c * c for c in finished),
            "cascades": len(finished), "mean_event_force_n": sum(forces) / n if n else math.nan,
            "followers": followers}


# The fields a run row takes from kerf-sim's result as they are, with their types for reading
# them back from runs.csv (the event totals are read again from the record instead).
RESULT_FIELDS = {"removal_rate_m_per_s": float, "removal_rate_stderr_m_per_s": float,
                 "max_overlap_fraction": float, "stop_reason": str, "wall_s": float}


def run_row(name, seed, result, record):
    return {"variant": name, "seed": seed, "sim_time_s": result["sim_time_s"],
            "window_m": result["scene"]["window"]["length_um"] * 1e-6,
            **event_totals(record), **{key: result[key] for key in RESULT_FIELDS},
            "error": result["error"] or ""}


def between_runs_log_stderr(rows):
    """The standard error of log(pooled rate) from the scatter of the runs' own rates, each
    weighted by its simulated time (the pooled rate is their time-weighted mean); 0 for one run."""
    if len(rows) < 2:
        return 0.0
    total = sum(r["sim_time_s"] for r in rows)
    rates = [r["removed_area_m2"] / (r["window_m"] * r["sim_time_s"]) for r in rows]
    mean = sum(r["sim_time_s"] * x for r, x in zip(rows, rates)) / total
    if mean <= 0:
        return math.inf
    var = len(rows) / (len(rows) - 1) * sum((r["sim_time_s"] / total) ** 2 * (x - mean) ** 2 for r, x in zip(rows, rates))
    return math.sqrt(var) / mean


def pooled(rows):
    """The event-log rate of the runs of one variant, pooled: rate, the standard error of its
    logarithm, events per second, mean area per event, and the mean of the batch-means rates."""
    time_length = sum(r["sim_time_s"] * r["window_m"] for r in rows)
    sim_time = sum(r["sim_time_s"] for r in rows)
    area = sum(r["removed_area_m2"] for r in rows)
    cascade_sq = sum(r["cascade_area_sq_m4"] for r in rows)
    events = sum(r["events"] for r in rows)
    return {"runs": len(rows), "stopped_by_guard": sum(1 for r in rows if r["stop_reason"] == "unstable"),
            "events": events, "event_rate_per_s": events / sim_time if sim_time else math.nan,
            "follower_fraction": sum(r.get("followers", 0) for r in rows) / events if events else math.nan,
            "area_per_event_m2": area / events if events else math.nan,
            "rate_m_per_s": area / time_length if time_length else math.nan,
            "log_rate_stderr": max(math.sqrt(cascade_sq) / area if area > 0 else math.inf, between_runs_log_stderr(rows)),
            "batch_means_rate_m_per_s": sum(r["removal_rate_m_per_s"] for r in rows) / len(rows) if rows else math.nan}


def _ratio(a, b):
    return a / b if b > 0 else math.nan


def table(rows, chosen):
    """One line per variant of `chosen` ((name, choice, overrides), the baseline first): its
    pooled rate and its ratio to the baseline with a 95 % interval."""
    by_name = {n: pooled([r for r in rows if r["variant"] == n]) for n, _, _ in chosen}
    base = by_name["baseline"]
    lines = []
    for name, choice, overrides in chosen:
        v = by_name[name]
        ratio = _ratio(v["rate_m_per_s"], base["rate_m_per_s"])
        se = math.hypot(v["log_rate_stderr"], base["log_rate_stderr"]) if name != "baseline" else 0.0
        lines.append({"variant": name, "choice": choice, "set": " ".join(f"{k}={x}" for k, x in overrides.items()),
                      **v, "ratio_to_baseline": ratio,
                      "ratio_ci95_low": ratio * math.exp(-1.96 * se), "ratio_ci95_high": ratio * math.exp(1.96 * se),
                      "event_rate_ratio": _ratio(v["event_rate_per_s"], base["event_rate_per_s"]),
                      "area_per_event_ratio": _ratio(v["area_per_event_m2"], base["area_per_event_m2"])})
    return lines


def draw(lines, path, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    lines = [l for l in lines if l["variant"] != "baseline"]
    fig, ax = plt.subplots(figsize=(7, 0.45 * len(lines) + 1.2))
    y = list(range(len(lines)))[::-1]
    for yi, l in zip(y, lines):
        ax.errorbar(l["ratio_to_baseline"], yi, fmt="o", color="C0",
                    xerr=[[l["ratio_to_baseline"] - l["ratio_ci95_low"]], [l["ratio_ci95_high"] - l["ratio_to_baseline"]]])
    ax.axvline(1.0, color="0.5", lw=1)
    ax.set_xscale("log")
    ax.set_yticks(y, [l["variant"] for l in lines])
    ax.set_xlabel("removal rate / baseline (event log, 95 % interval)")
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def record_path(out, name, seed):
    return out / "records" / f"{name.replace(' ', '_')}_{seed}.h5"


def write_runs(out, rows):
    with open(out / "runs.csv.tmp", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    (out / "runs.csv.tmp").replace(out / "runs.csv")


def run_all(a, out, base, names, overrides_of):
    """Every variant's runs through kerf-sim subprocesses, a.jobs at a time. The runs already
    in DIR/runs.csv are kept and not run again, and runs.csv is rewritten after every run: a
    stopped study goes on where it stopped, and a larger --seeds adds seeds."""
    rows = reanalysed(out) if (out / "runs.csv").exists() else []
    done_before = {(r["variant"], r["seed"]) for r in rows}
    jobs = [(n, seed) for n in names for seed in range(1, a.seeds + 1) if (n, seed) not in done_before]
    (out / "records").mkdir(exist_ok=True)
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futures = {}
        for name, seed in jobs:
            record = record_path(out, name, seed)
            # Snapshots every 10 us: the event log is what is read; output keys are not physics.
            overrides = {**base, **overrides_of[name], "output.snapshot_interval_s": 1e-5}
            futures[pool.submit(run_one, a.kerf_sim, overrides, seed, a.sim_time, record)] = (name, seed, record)
        for done, future in enumerate(concurrent.futures.as_completed(futures), 1):
            name, seed, record = futures[future]
            rows.append(run_row(name, seed, future.result(), record))
            write_runs(out, rows)
            print(f"\rsensitivity: {done}/{len(jobs)} runs", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    return rows


def reanalysed(out):
    """The rows of DIR/runs.csv with their event totals read again from DIR/records."""
    with open(out / "runs.csv", newline="") as f:
        kept = list(csv.DictReader(f))
    rows = []
    for k in kept:
        r = {"variant": k["variant"], "seed": int(k["seed"]), "sim_time_s": float(k["sim_time_s"]),
             "window_m": float(k["window_m"])}
        r.update(event_totals(record_path(out, r["variant"], r["seed"])))
        r.update({key: kind(k[key]) for key, kind in RESULT_FIELDS.items()})
        r["error"] = k.get("error", "")
        rows.append(r)
    return rows


def compare(dirs, path):
    """Pooled rates of the same variants at several base points (each DIR a finished study,
    e.g. one per wire speed): one line per (DIR, variant) with the rate and its 95 % interval,
    the base point read from DIR/sensitivity.json. Written to `path` as CSV; returns the lines."""
    lines = []
    for d in map(pathlib.Path, dirs):
        base = json.loads((d / "sensitivity.json").read_text())["base"]
        rows = reanalysed(d)
        for name in dict.fromkeys(r["variant"] for r in rows):
            p = pooled([r for r in rows if r["variant"] == name])
            lines.append({"dir": d.name, **base, "variant": name, "runs": p["runs"],
                          "stopped_by_guard": p["stopped_by_guard"], "events": p["events"],
                          "rate_m_per_s": p["rate_m_per_s"],
                          "rate_ci95_low": p["rate_m_per_s"] * math.exp(-1.96 * p["log_rate_stderr"]),
                          "rate_ci95_high": p["rate_m_per_s"] * math.exp(1.96 * p["log_rate_stderr"]),
                          "log_rate_stderr": p["log_rate_stderr"]})
    keys = list(dict.fromkeys(k for l in lines for k in l))
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(lines)
    return lines


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--kerf-sim", help="required unless --reanalyse")
    parser.add_argument("--out", required=True)
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--sim-time", type=float, default=1e-3)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="applied to every variant (the base point), e.g. wire.speed_m_per_s=20")
    parser.add_argument("--only", nargs="*", help="run these variants (and the baseline) only")
    parser.add_argument("--reanalyse", action="store_true",
                        help="run nothing: rebuild the tables from DIR/runs.csv and the records in DIR/records")
    parser.add_argument("--compare", nargs="+", metavar="DIR",
                        help="run nothing: the pooled rates of the studies in these DIRs, side by side, to --out (a CSV file)")
    a = parser.parse_args(argv)
    if a.compare:
        for l in compare(a.compare, a.out):
            print(f"{l['dir']:8s} {l['variant']:20s} {l['rate_m_per_s']:.3g} m/s [{l['rate_ci95_low']:.3g}, "
                  f"{l['rate_ci95_high']:.3g}]  {l['events']} events, {l['stopped_by_guard']} of {l['runs']} runs stopped",
                  file=sys.stderr)
        return 0
    if not a.reanalyse and not a.kerf_sim:
        parser.error("--kerf-sim is required (or --reanalyse)")
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    base = dict(s.split("=", 1) for s in a.set)
    chosen = variants(base.get("grains.grit", "F500"))
    names = [n for n, _, _ in chosen]
    if a.only:
        unknown = [n for n in a.only if n not in names]
        if unknown:
            parser.error(f"--only: unknown variants {unknown}; known: {names}")
        chosen = [v for v in chosen if v[0] == "baseline" or v[0] in a.only]
    if a.reanalyse:
        rows = reanalysed(out)
        present = {r["variant"] for r in rows}
        chosen = [v for v in chosen if v[0] in present]
        a.seeds = max(r["seed"] for r in rows)
        a.sim_time = max(r["sim_time_s"] for r in rows)
    names = [n for n, _, _ in chosen]
    if not a.reanalyse:
        rows = run_all(a, out, base, names, {n: o for n, _, o in chosen})
    # runs.csv keeps every run, also of variants left out by --only; the tables show the chosen.
    every = [n for n, _, _ in variants(base.get("grains.grit", "F500"))]
    rows.sort(key=lambda r: (every.index(r["variant"]), r["seed"]))
    write_runs(out, rows)
    rows = [r for r in rows if r["variant"] in names]
    lines = table(rows, chosen)
    with open(out / "sensitivity.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(lines[0]))
        w.writeheader()
        w.writerows(lines)
    point = ", ".join(f"{k}={v}" for k, v in base.items()) or "reference scene"
    summary = {"base": base, "seeds": a.seeds, "sim_time_s": a.sim_time, "variants": lines}
    (out / "sensitivity.json").write_text(json.dumps(summary, indent=1) + "\n")
    draw(lines, out / "sensitivity.png", f"{point}; {a.seeds} seeds x {a.sim_time * 1e3:g} ms per variant")
    for l in lines:
        print(f"{l['variant']:18s} ratio {l['ratio_to_baseline']:.2f} [{l['ratio_ci95_low']:.2f}, {l['ratio_ci95_high']:.2f}]"
              f"  events/s x{l['event_rate_ratio']:.2f}  area/event x{l['area_per_event_ratio']:.2f}"
              f"  followers {l['follower_fraction']:.2f}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
