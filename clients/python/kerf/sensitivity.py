"""How much the removal rate depends on each numerical parameter and modelling choice.

Each one is moved from its default (docs/model.md) one at a time, on the reference scene at a
base point; every variant runs the same seeds. Two groups:

  numerics  the contact stiffness fraction (x2, x4), the steps per collision (x2), the event
            hysteresis (/2): the removal rate must not change beyond its statistical error
            (docs/model.md section 10: a rate a numerical knob moves is not a prediction);
  timestep  35, 25, 18 and 12 steps per collision against the default 50: the time step's
            work-precision (how coarse a step keeps the rate within its error, for less run
            time; each run's wall time is in runs.csv);
  choices   the physical choices the paper leaves open (damping as restitution, the wire's
            y-inertia, the slice depth D, lc's meaning, the drag law, the surface law, the
            event rule and force): what they still move, with intervals.

The removal rate of a variant is measured from its event log after each run's warm-up, pooled
over the seeds:

    rate = (sum of removed areas after warm-up) / (L * total measured time)

the mean surface position's slope in expectation, with a smaller error at a given run time
than the slope's batch means, because it needs no fit. Its error is the larger of two: the
cascades (runs of events of one grain, each within 1 us of the last) as a compound Poisson
process, var = sum of squared cascade areas, since the events of a cascade are not
independent; and the scatter between the runs (seeds), time-weighted. Each variant's rate is
split into its event rate and its mean area per event: which of the two a choice moves says how
it acts. A run stopped by the stability guard is censored: counted in the tables, its
measured time and events kept up to its stop (from kerf-sim) or none (a server keeps no record
of a failed job), never left out silently.

    /usr/bin/python3 -m kerf.sensitivity (--kerf-sim build/release/bin/kerf-sim | --server HOST:PORT) \\
        --out DIR [--seeds 4] [--sim-time 2e-3] [--jobs 2] [--set wire.speed_m_per_s=20] \\
        [--group numerics|timestep|choices|all] [--only NAME...]

With --server the runs are jobs on kerf-server (its workers run them; a run made before, by
anyone, comes from its result cache; a stopped server goes on from its checkpoints), and each
record is downloaded for its event log. Writes DIR/runs.csv (one line per run), DIR/records/,
DIR/sensitivity.csv (one line per variant, with the ratio to the baseline and its 95 %
interval), DIR/sensitivity.json and DIR/sensitivity.png. A rerun keeps the runs in
DIR/runs.csv (a larger --seeds adds seeds). `--reanalyse` rebuilds the tables from DIR without
running; `--compare DIR... --out FILE.csv` puts the pooled rates of several such studies (for
example one per wire speed) side by side. Uses Debian's python3-h5py and python3-matplotlib.
"""
import argparse
import concurrent.futures
import csv
import json
import math
import pathlib
import sys

from kerf import event_log
from kerf.event_log import (between_runs_log_stderr, censored_row, event_totals,  # noqa: F401 (re-exported)
                            pooled, recorded_result)
from kerf.study import REFERENCE, run_one

DS50_UM = {"F400": 17.3, "F500": 12.8, "F600": 9.3, "F800": 6.5}  # docs/model.md Table 1
STIFFNESS_SIZE_FRACTION = 0.5  # contact.stiffness_size_fraction's default


def damping_ratio(e):
    """The damping ratio of a normal restitution e (the linear spring-dashpot's)."""
    return -math.log(e) / math.sqrt(math.pi ** 2 + math.log(e) ** 2)


def restitution(zeta):
    return math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta * zeta))


def variants(grit="F500"):
    """Every variant: (name, group, the parameter or choice it moves, {key: value}), the
    baseline first. The defaults (docs/model.md): k = Y d 0.5, 50 steps per collision,
    hysteresis 0.01, restitution 0.5, a steel strip 120 um thick, D = ds50 of the grit, lc a
    half-length, flat-plate drag, the plastic surface law, the grain's event rule on its
    elastic load."""
    d = DS50_UM[grit]
    zeta = damping_ratio(0.5)
    f = STIFFNESS_SIZE_FRACTION
    return [
        ("baseline", "", "", {}),
        ("stiffness x2", "numerics", "contact stiffness", {"contact.stiffness_size_fraction": 2 * f}),
        ("stiffness x4", "numerics", "contact stiffness", {"contact.stiffness_size_fraction": 4 * f}),
        ("steps per collision x2", "numerics", "time step", {"numerics.steps_per_collision": 100}),
        ("hysteresis x0.5", "numerics", "event hysteresis", {"fracture.event_hysteresis": 0.005}),
        # The removal rate's work-precision in the time step: the default is the smallest
        # count whose rate stays within its statistical error of the finest.
        *[(f"steps per collision {n}", "timestep", "time step", {"numerics.steps_per_collision": n})
          for n in (35, 25, 18, 12)],
        ("damping x0.5", "choices", "damping (restitution 0.71)",
         {"contact.normal_restitution": round(restitution(zeta / 2), 4)}),
        ("damping x2", "choices", "damping (restitution 0.22)",
         {"contact.normal_restitution": round(restitution(2 * zeta), 4)}),
        ("wire mass x0.5", "choices", "wire y-inertia", {"wire.thickness_um": 60}),
        ("wire mass x2", "choices", "wire y-inertia", {"wire.thickness_um": 240}),
        ("slice depth x0.5", "choices", "slice depth D (load and wire mass)", {"wire.slice_depth_um": d / 2}),
        ("slice depth x2", "choices", "slice depth D (load and wire mass)", {"wire.slice_depth_um": 2 * d}),
        ("lc full length", "choices", "lc half or full length", {"fracture.lateral_length_meaning": "full_length"}),
        ("drag Schiller-Naumann", "choices", "drag law", {"slurry.drag_law": "schiller_naumann"}),
        ("surface law area", "choices", "surface law", {"contact.surface_law": "area"}),
        ("area law stiffness x2", "choices", "surface law",
         {"contact.surface_law": "area", "contact.stiffness_size_fraction": 2 * f}),
        ("area law stiffness x4", "choices", "surface law",
         {"contact.surface_law": "area", "contact.stiffness_size_fraction": 4 * f}),
        ("event rule per contact", "choices", "event rule (model 2's)", {"fracture.event_rule": "rising_peaks"}),
        ("event force total", "choices", "event force", {"fracture.event_force": "total"}),
    ]


# The fields a run row takes from the result as they are, with their types for reading them
# back from runs.csv (the event totals are read again from the record instead).
RESULT_FIELDS = {"removal_rate_m_per_s": float, "removal_rate_stderr_m_per_s": float,
                 "max_overlap_fraction": float, "stop_reason": str, "wall_s": float}


def run_row(name, seed, result, record, window_m):
    return {"variant": name, "seed": seed, "sim_time_s": result["sim_time_s"], "window_m": window_m,
            **event_totals(record), **{key: result[key] for key in RESULT_FIELDS},
            "error": result["error"] or ""}


def _ratio(a, b):
    return a / b if b > 0 else math.nan


def table(rows, chosen):
    """One line per variant of `chosen` ((name, group, choice, overrides), the baseline first):
    its pooled rate and its ratio to the baseline with a 95 % interval."""
    by_name = {n: pooled([r for r in rows if r["variant"] == n]) for n, _, _, _ in chosen}
    base = by_name["baseline"]
    lines = []
    for name, group, choice, overrides in chosen:
        v = by_name[name]
        ratio = _ratio(v["rate_m_per_s"], base["rate_m_per_s"])
        se = math.hypot(v["log_rate_stderr"], base["log_rate_stderr"]) if name != "baseline" else 0.0
        lines.append({"variant": name, "group": group, "choice": choice,
                      "set": " ".join(f"{k}={x}" for k, x in overrides.items()), **v, "ratio_to_baseline": ratio,
                      "ratio_ci95_low": ratio * math.exp(-1.96 * se), "ratio_ci95_high": ratio * math.exp(1.96 * se),
                      "event_rate_ratio": _ratio(v["event_rate_per_s"], base["event_rate_per_s"]),
                      "area_per_event_ratio": _ratio(v["area_per_event_m2"], base["area_per_event_m2"]),
                      "wall_s_per_sim_ms": wall_per_sim_ms([r for r in rows if r["variant"] == name])})
    return lines


def wall_per_sim_ms(rows):
    """The run time a variant costs: wall seconds per simulated millisecond over its runs
    (what a coarser time step saves; as noisy as the machine the runs shared)."""
    timed = [r for r in rows if r.get("wall_s", 0) > 0 and r["sim_time_s"] > 0]
    return sum(r["wall_s"] for r in timed) / (1e3 * sum(r["sim_time_s"] for r in timed)) if timed else math.nan


def as_run(out, chosen, rows):
    """`chosen` with each variant's overrides at the values its runs' records have (a study
    made before a default changed keeps, and shows, the values it ran with)."""
    ran = []
    for name, group, choice, overrides in chosen:
        records = records_of(out, name, rows)
        if records:
            overrides = {k: event_log.scene_value(records[0], k) for k in overrides}
        ran.append((name, group, choice, overrides))
    return ran


def draw(lines, path, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    lines = [l for l in lines if l["variant"] != "baseline" and not math.isnan(l["ratio_to_baseline"])]
    if not lines:
        return
    fig, ax = plt.subplots(figsize=(7, 0.45 * len(lines) + 1.2))
    y = list(range(len(lines)))[::-1]
    for yi, l in zip(y, lines):
        color = "C0" if l["group"] in ("numerics", "timestep") else "C1"
        ax.errorbar(l["ratio_to_baseline"], yi, fmt="o", color=color,
                    xerr=[[l["ratio_to_baseline"] - l["ratio_ci95_low"]], [l["ratio_ci95_high"] - l["ratio_to_baseline"]]])
    ax.axvline(1.0, color="0.5", lw=1)
    ax.axvspan(0.75, 1.25, color="0.9", zorder=0)
    ax.set_xscale("log")
    ax.set_yticks(y, [l["variant"] for l in lines])
    ax.set_xlabel("removal rate / baseline (event log after warm-up, 95 % interval)")
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def record_path(out, name, seed):
    return out / "records" / f"{name.replace(' ', '_')}_{seed}.h5"


def records_of(out, name, rows):
    """The records a variant's runs (of `rows`) left in DIR/records, by seed."""
    paths = [record_path(out, name, seed) for seed in sorted(r["seed"] for r in rows if r["variant"] == name)]
    return [p for p in paths if p.exists()]


def write_runs(out, rows):
    with open(out / "runs.csv.tmp", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    (out / "runs.csv.tmp").replace(out / "runs.csv")


def run_overrides(base, overrides, seed, sim_time):
    # Snapshots every 10 us: the event log is what is read; output keys are not physics.
    return {**base, **overrides, "seed": seed, "run.sim_time_s": sim_time, "output.snapshot_interval_s": 1e-5}


def local_runs(a, out, jobs, base, overrides_of, window_m, rows):
    """The runs through kerf-sim subprocesses, a.jobs at a time; runs.csv is rewritten after
    every run, so that a stopped study goes on where it stopped."""
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futures = {}
        for name, seed in jobs:
            record = record_path(out, name, seed)
            o = run_overrides(base, overrides_of[name], seed, a.sim_time)
            futures[pool.submit(run_one, a.kerf_sim, o, seed, a.sim_time, record)] = (name, seed, record)
        for done, future in enumerate(concurrent.futures.as_completed(futures), 1):
            name, seed, record = futures[future]
            rows.append(run_row(name, seed, future.result(), record, window_m))
            write_runs(out, rows)
            print(f"\rsensitivity: {done}/{len(jobs)} runs", end="", file=sys.stderr, flush=True)


def server_runs(a, out, jobs, base, overrides_of, window_m, rows):
    """The runs as jobs on kerf-server, all submitted first (the server's workers stay busy and
    cache hits return at once), then awaited in order; each record is downloaded."""
    from kerf import errors
    from kerf.client import Client
    with Client(a.server) as client:
        submitted = []
        for name, seed in jobs:
            o = run_overrides(base, overrides_of[name], seed, a.sim_time)
            job = client.submit(str(REFERENCE), o, priority=a.priority, labels={"study": "sensitivity", "variant": name})
            submitted.append((name, seed, job))
        for done, (name, seed, job) in enumerate(submitted, 1):
            try:
                result = job.result()
            except errors.JobFailed:
                # Stopped by the guard: its record up to the stop, if the server kept it.
                try:
                    record = job.download(record_path(out, name, seed))
                except errors.KerfError:
                    rows.append(censored_row(name, seed, job.error, window_m))
                else:
                    rows.append(run_row(name, seed, recorded_result(record, job.error), record, window_m))
            else:
                record = job.download(record_path(out, name, seed))
                rows.append(run_row(name, seed, result, record, window_m))
            write_runs(out, rows)
            print(f"\rsensitivity: {done}/{len(jobs)} runs", end="", file=sys.stderr, flush=True)


def run_all(a, out, base, names, overrides_of):
    """Every variant's runs; those already in DIR/runs.csv are kept and not run again, and a
    larger --seeds adds seeds."""
    rows = reanalysed(out) if (out / "runs.csv").exists() else []
    done_before = {(r["variant"], r["seed"]) for r in rows}
    jobs = [(n, seed) for n in names for seed in range(1, a.seeds + 1) if (n, seed) not in done_before]
    (out / "records").mkdir(exist_ok=True)
    window_m = float(base.get("window.length_um", 500)) * 1e-6
    (server_runs if a.server else local_runs)(a, out, jobs, base, overrides_of, window_m, rows)
    print(file=sys.stderr)
    return rows


# The event totals of a run as DIR/runs.csv keeps them, with their types.
EVENT_TOTAL_FIELDS = {"measured_time_s": float, "warmup_s": float, "events": int, "removed_area_m2": float,
                      "cascade_area_sq_m4": float, "cascades": int, "mean_event_force_n": float,
                      "followers": int, "follower_spacing_in_2lc": float}


def reanalysed(out, until_s=None):
    """The rows of DIR/runs.csv with their event totals read again from DIR/records (with
    `until_s`, each run measured only up to that time). A run whose record is not in
    DIR/records (a study carried to another machine keeps runs.csv, not the 7-9 MB records)
    keeps the totals runs.csv has; cutting such a run at `until_s` needs its record."""
    with open(out / "runs.csv", newline="") as f:
        kept = list(csv.DictReader(f))
    rows = []
    for k in kept:
        name, seed, window_m = k["variant"], int(k["seed"]), float(k["window_m"])
        record = record_path(out, name, seed)
        if k["stop_reason"] == "unstable" and not record.exists():
            rows.append(censored_row(name, seed, k.get("error", ""), window_m))
            continue
        r = {"variant": name, "seed": seed, "sim_time_s": float(k["sim_time_s"]), "window_m": window_m}
        if record.exists():
            r.update(event_totals(record, until_s))
        elif until_s is None:
            r.update({key: kind(k[key]) for key, kind in EVENT_TOTAL_FIELDS.items()})
        else:
            raise FileNotFoundError(f"{record}: measuring {name} seed {seed} up to {until_s} s needs its record")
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
            lines.append({"dir": d.name, **base, "variant": name, "runs": p["runs"], "censored": p["censored"],
                          "events": p["events"], "rate_m_per_s": p["rate_m_per_s"],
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
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--kerf-sim", help="run locally with this kerf-sim")
    where.add_argument("--server", help="run on this kerf-server (HOST:PORT)")
    parser.add_argument("--out", required=True)
    parser.add_argument("--seeds", type=int, default=4)
    parser.add_argument("--sim-time", type=float, default=2e-3)
    parser.add_argument("--jobs", type=int, default=2, help="kerf-sim runs at a time (the server has its own workers)")
    parser.add_argument("--priority", type=int, default=0, help="of the jobs on the server (higher runs first)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="applied to every variant (the base point), e.g. wire.speed_m_per_s=20")
    parser.add_argument("--group", choices=["numerics", "timestep", "choices", "all"], default="all",
                        help="timestep: 35, 25, 18 and 12 steps per collision (the time step's work-precision)")
    parser.add_argument("--only", nargs="*", help="run these variants (and the baseline) only")
    parser.add_argument("--reanalyse", action="store_true",
                        help="run nothing: rebuild the tables from DIR/runs.csv and the records in DIR/records")
    parser.add_argument("--compare", nargs="+", metavar="DIR",
                        help="run nothing: the pooled rates of the studies in these DIRs, side by side, to --out (a CSV file)")
    a = parser.parse_args(argv)
    if a.compare:
        for l in compare(a.compare, a.out):
            print(f"{l['dir']:8s} {l['variant']:24s} {l['rate_m_per_s']:.3g} m/s [{l['rate_ci95_low']:.3g}, "
                  f"{l['rate_ci95_high']:.3g}]  {l['events']} events, {l['censored']} of {l['runs']} runs censored",
                  file=sys.stderr)
        return 0
    if not a.reanalyse and not (a.kerf_sim or a.server):
        parser.error("--kerf-sim or --server is required (or --reanalyse)")
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    base = dict(s.split("=", 1) for s in a.set)
    every = variants(base.get("grains.grit", "F500"))
    chosen = [v for v in every if v[0] == "baseline" or a.group in ("all", v[1])]
    names = [v[0] for v in every]
    if a.only:
        unknown = [n for n in a.only if n not in names]
        if unknown:
            parser.error(f"--only: unknown variants {unknown}; known: {names}")
        chosen = [v for v in every if v[0] == "baseline" or v[0] in a.only]
    if a.reanalyse:
        rows = reanalysed(out)
        present = {r["variant"] for r in rows}
        chosen = [v for v in chosen if v[0] in present]
        a.seeds = max(r["seed"] for r in rows)
        a.sim_time = max(r["sim_time_s"] for r in rows)
    else:
        rows = run_all(a, out, base, [v[0] for v in chosen], {v[0]: v[3] for v in chosen})
    # runs.csv keeps every run, also of variants left out this time; the tables show the chosen.
    rows.sort(key=lambda r: (names.index(r["variant"]), r["seed"]))
    write_runs(out, rows)
    rows = [r for r in rows if r["variant"] in {v[0] for v in chosen}]
    lines = table(rows, as_run(out, chosen, rows))
    with open(out / "sensitivity.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(lines[0]))
        w.writeheader()
        w.writerows(lines)
    point = ", ".join(f"{k}={v}" for k, v in base.items()) or "reference scene"
    summary = {"base": base, "seeds": a.seeds, "sim_time_s": a.sim_time, "variants": lines}
    (out / "sensitivity.json").write_text(json.dumps(summary, indent=1) + "\n")
    draw(lines, out / "sensitivity.png", f"{point}; {a.seeds} seeds x {a.sim_time * 1e3:g} ms per variant")
    for l in lines:
        print(f"{l['variant']:24s} ratio {l['ratio_to_baseline']:.2f} [{l['ratio_ci95_low']:.2f}, {l['ratio_ci95_high']:.2f}]"
              f"  events/s x{l['event_rate_ratio']:.2f}  area/event x{l['area_per_event_ratio']:.2f}"
              f"  followers {l['follower_fraction']:.2f}  censored {l['censored']}/{l['runs']}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
