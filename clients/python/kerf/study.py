"""The parametric study of Liedke & Kuna (2013), rerun on kerf: every point to a target error.

Removal rate and Rz against wire speed (1-50 m/s at 1.0e5 Pa) and against lapping pressure
(0.1e5-2.0e5 Pa at 10 m/s), and the removal rate for F400, F500, F600 and F800. Each point's
removal rate is pooled over its runs (seeds) from their event logs after the warm-up
(kerf.event_log), with a 95 % interval on the log scale (a rate is positive); seeds are added,
`--seeds` a round, to every point whose relative error is above `--target-rel-error`, up to
`--max-seeds`. From the table: the exponent of the rate against the wire speed with its
interval (the paper: 1), the pressure threshold of the two regimes, Rz where it is stationary
(docs/model.md section 7.3), the grit order, and the Preston coefficient kp = rr / (p0 v)
fitted through the origin with its 95 % band (the paper: ~50 um^2/N).

    /usr/bin/python3 -m kerf.study --server HOST:PORT --out study/ [--seeds 2] [--max-seeds 8] \\
        [--sim-time 2e-3] [--target-rel-error 0.2] [--quick]
    /usr/bin/python3 -m kerf.study --kerf-sim build/release/bin/kerf-sim --out study/ ...

With --server the runs are jobs on kerf-server: its workers run them, a run made before (by
anyone) comes from its result cache, and a stopped study goes on from the cache and the
server's checkpoints; each record is downloaded for its event log. With --kerf-sim they are
kerf-sim subprocesses, `--jobs` at a time. A run the stability guard stopped is censored: it
is counted in the table, never dropped silently. Writes runs.csv, study.csv, study.json and the
figures (PNG). Uses Debian's python3-h5py and python3-matplotlib.
"""
import argparse
import concurrent.futures
import csv
import json
import math
import pathlib
import subprocess
import sys

from kerf import event_log
from kerf.fit import t975, through_origin, weighted_line

REFERENCE = pathlib.Path(__file__).resolve().parents[3] / "engine" / "scenes" / "reference.json"
WINDOW_M = 500e-6  # the reference scene's window

# The paper's study (docs/model.md section 7).
SPEEDS = [1, 5, 10, 20, 50]                  # m/s at 1.0e5 Pa
PRESSURES = [0.1e5, 0.5e5, 1.0e5, 1.5e5, 2.0e5]  # Pa at 10 m/s
GRITS = ["F400", "F500", "F600", "F800"]
PAPER_PRESTON_UM2_PER_N = 50.0
PAPER_SPEED_EXPONENT = 1.0


def grid(quick):
    """(series, x, overrides) for every point of the study."""
    speeds = [10, 50] if quick else SPEEDS
    pressures = [0.5e5, 2.0e5] if quick else PRESSURES
    grits = ["F500"] if quick else GRITS
    points = [("speed", v, {"wire.speed_m_per_s": v, "wire.pressure_pa": 1.0e5}) for v in speeds]
    points += [("pressure", p, {"wire.speed_m_per_s": 10, "wire.pressure_pa": p}) for p in pressures]
    points += [("grit", g, {"grains.grit": g}) for g in grits]
    return points


def run_one(kerf_sim, overrides, seed, sim_time, record):
    args = [kerf_sim, "run", str(REFERENCE), "--json", "--set", f"seed={seed}", "--set", f"run.sim_time_s={sim_time}"]
    for key, value in overrides.items():
        args += ["--set", f"{key}={value}"]
    if record:
        args += ["--out", str(record)]
    result = subprocess.run(args, capture_output=True, text=True)
    if result.returncode not in (0, 1):
        raise RuntimeError(f"{' '.join(args)}: {result.stderr.strip()}")
    return json.loads(result.stdout)


def point_key(series, x):
    return f"{series}_{x}"


def record_path(out, series, x, seed):
    return out / "records" / f"{point_key(series, x)}_{seed}.h5"


def run_overrides(overrides, seed, sim_time):
    # Snapshots every 10 us: the event log is what is read; output keys are not physics.
    return {**overrides, "seed": seed, "run.sim_time_s": sim_time, "output.snapshot_interval_s": 1e-5}


def run_row(series, x, seed, result, record):
    """One run's line of runs.csv: its event log after the warm-up and its result's fields."""
    scene = result["scene"]
    return {"series": series, "x": x, "seed": seed, "variant": point_key(series, x), "window_m": WINDOW_M,
            "sim_time_s": result["sim_time_s"], **event_log.event_totals(record),
            "speed_m_per_s": scene["wire"]["speed_m_per_s"], "pressure_pa": scene["wire"]["pressure_pa"],
            "grit": scene["grains"]["grit"], "removal_rate_m_per_s": result["removal_rate_m_per_s"],
            "removal_rate_stderr_m_per_s": result["removal_rate_stderr_m_per_s"], "rz_m": result["rz_m"],
            "rz_stationary": result.get("rz_stationary", False), "removal_events": result["removal_events"],
            "peak_surface_force_n": result["peak_surface_force_n"], "stop_reason": result["stop_reason"],
            "wall_s": result["wall_s"], "error": result["error"] or ""}


def censored(series, x, seed, error, overrides):
    row = event_log.censored_row(point_key(series, x), seed, error, WINDOW_M)
    return {"series": series, "x": x, **row, "speed_m_per_s": overrides.get("wire.speed_m_per_s", 10),
            "pressure_pa": overrides.get("wire.pressure_pa", 1e5), "grit": overrides.get("grains.grit", "F500"),
            "rz_m": math.nan, "rz_stationary": False, "removal_events": 0, "peak_surface_force_n": math.nan}


def local_runs(a, out, jobs):
    rows = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futures = {pool.submit(run_one, a.kerf_sim, run_overrides(o, seed, a.sim_time), seed, a.sim_time,
                               record_path(out, s, x, seed)): (s, x, seed) for s, x, o, seed in jobs}
        for future in concurrent.futures.as_completed(futures):
            s, x, seed = futures[future]
            rows.append({**run_row(s, x, seed, future.result(), record_path(out, s, x, seed)), "cached": False})
    return rows


def server_runs(a, out, jobs):
    """Every run submitted first (the server's workers stay busy, cache hits return at once),
    then awaited; each record downloaded. A run the guard stopped (FAILED) is censored."""
    from kerf import errors
    from kerf.client import Client
    rows = []
    with Client(a.server) as client:
        submitted = [(s, x, o, seed, client.submit(str(REFERENCE), run_overrides(o, seed, a.sim_time), priority=a.priority,
                                                   labels={"study": "liedke-kuna-2013", "point": point_key(s, x)}))
                     for s, x, o, seed in jobs]
        for s, x, o, seed, job in submitted:
            try:
                result = job.result()
            except errors.JobFailed:
                # Stopped by the guard: its record up to the stop, if the server kept it.
                try:
                    record = job.download(record_path(out, s, x, seed))
                except errors.KerfError:
                    rows.append({**censored(s, x, seed, job.error, o), "cached": job.cached})
                else:
                    rows.append({**run_row(s, x, seed, event_log.recorded_result(record, job.error), record),
                                 "cached": job.cached})
                continue
            rows.append({**run_row(s, x, seed, result, job.download(record_path(out, s, x, seed))), "cached": job.cached})
    return rows


def read_runs(out):
    """The runs of an earlier invocation (runs.csv), their event totals read again from the records."""
    path = out / "runs.csv"
    if not path.exists():
        return []
    rows = []
    with open(path, newline="") as f:
        for k in csv.DictReader(f):
            row = {key: value for key, value in k.items()}
            for key in ("seed", "events", "removal_events", "followers", "cascades"):
                row[key] = int(float(row[key])) if row.get(key) not in (None, "") else 0
            for key in ("window_m", "sim_time_s", "measured_time_s", "warmup_s", "removed_area_m2", "cascade_area_sq_m4",
                        "removal_rate_m_per_s", "removal_rate_stderr_m_per_s", "rz_m", "peak_surface_force_n",
                        "speed_m_per_s", "pressure_pa", "wall_s", "mean_event_force_n", "follower_spacing_in_2lc"):
                if key in row:
                    row[key] = float(row[key]) if row[key] not in ("", "nan") else math.nan
            row["rz_stationary"] = row.get("rz_stationary") == "True"
            row["cached"] = row.get("cached") == "True"
            rows.append(row)
    return rows


def write_runs(out, rows):
    keys = list(dict.fromkeys(k for r in rows for k in r))
    with open(out / "runs.csv.tmp", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    (out / "runs.csv.tmp").replace(out / "runs.csv")


def point_rows(rows, series, x):
    return [r for r in rows if r["series"] == series and str(r["x"]) == str(x)]


def summarise(rows, series, x):
    """A point of the table: its pooled rate, interval, relative error and Rz."""
    here = point_rows(rows, series, x)
    p = event_log.pooled(here)
    rate, se = p["rate_m_per_s"], p["log_rate_stderr"]
    stationary = [r for r in here if r["rz_stationary"]]
    rz = [r["rz_m"] for r in stationary]
    rz_mean = sum(rz) / len(rz) if rz else math.nan
    rz_half = (t975(len(rz) - 1) * math.sqrt(sum((v - rz_mean) ** 2 for v in rz) / (len(rz) - 1)) / math.sqrt(len(rz))
               if len(rz) > 1 else math.nan)
    upper = math.nan
    if p["events"] == 0 and p["measured_time_s"] > 0:
        # No event: Poisson's 95 % upper bound of 3 events, each as large as the study's mean one.
        areas = [r["removed_area_m2"] / r["events"] for r in rows if r["events"] > 0]
        if areas:
            upper = 3.0 * (sum(areas) / len(areas)) / (WINDOW_M * p["measured_time_s"])
    return {"series": series, "x": x, "runs": p["runs"], "censored": p["censored"],
            "measured_time_s": p["measured_time_s"], "events": p["events"], "follower_fraction": p["follower_fraction"],
            "removal_rate_m_per_s": rate,
            "removal_rate_ci95_low_m_per_s": rate * math.exp(-1.96 * se) if rate > 0 else 0.0,
            "removal_rate_ci95_high_m_per_s": rate * math.exp(1.96 * se) if rate > 0 else upper,
            "relative_error": p["relative_error"], "log_rate_stderr": se,
            "rz_m": rz_mean, "rz_ci95_m": rz_half, "rz_stationary_runs": len(stationary),
            "preston_m2_per_n": rate / (float(here[0]["pressure_pa"]) * float(here[0]["speed_m_per_s"])) if here else math.nan}


def plan(points, rows, a):
    """The runs still to make: every point's first a.seeds seeds, then a.seeds more for each
    point whose relative error is above the target, up to a.max_seeds."""
    jobs = []
    for s, x, o in points:
        seeds = sorted(r["seed"] for r in point_rows(rows, s, x))
        have = len(seeds)
        if have >= a.seeds:
            summary = summarise(rows, s, x)
            if not (summary["relative_error"] > a.target_rel_error) or have >= a.max_seeds:
                continue
        want = min(a.max_seeds, max(a.seeds, have + a.seeds))
        jobs += [(s, x, o, seed) for seed in range(1, want + 1) if seed not in seeds]
    return jobs


def speed_exponent(table):
    """The exponent n of rr ~ v^n over the speed series: weighted least squares of log rr on
    log v (weights 1 / log_rate_stderr^2), with a 95 % interval (Student t on n - 2)."""
    pts = [(math.log(float(t["x"])), math.log(t["removal_rate_m_per_s"]), t["log_rate_stderr"])
           for t in table if t["series"] == "speed" and t["removal_rate_m_per_s"] > 0 and
           math.isfinite(t["log_rate_stderr"]) and t["log_rate_stderr"] > 0]
    if len(pts) < 2:
        return math.nan, math.nan
    n, sxx, chi2 = weighted_line([(x, y, 1.0 / s ** 2) for x, y, s in pts])
    # The slope's error from the points' own errors, scaled up by the scatter when it is larger.
    dof = len(pts) - 2
    scale = max(1.0, chi2 / dof) if dof > 0 else 1.0
    se = math.sqrt(scale / sxx)
    return n, (t975(dof) if dof > 0 else 1.96) * se


def pressure_threshold(table):
    """The pressure where the straight line through the pressure series' rates above 0.5e5 Pa
    meets zero: the onset of the Preston-like regime."""
    pts = [(float(t["x"]), t["removal_rate_m_per_s"]) for t in table
           if t["series"] == "pressure" and float(t["x"]) >= 0.5e5 and t["removal_rate_m_per_s"] > 0]
    if len(pts) < 2:
        return math.nan
    mx = sum(p for p, _ in pts) / len(pts)
    my = sum(r for _, r in pts) / len(pts)
    slope = sum((p - mx) * (r - my) for p, r in pts) / sum((p - mx) ** 2 for p, _ in pts)
    return mx - my / slope if slope > 0 else math.nan


def analyse(table):
    preston_rows = [t for t in table if t["series"] in ("speed", "pressure") and math.isfinite(t["removal_rate_m_per_s"])]
    pv = [float(t["x"]) * 1e5 if t["series"] == "speed" else 10.0 * float(t["x"]) for t in preston_rows]
    kp, kp_half = (through_origin(pv, [t["removal_rate_m_per_s"] for t in preston_rows])
                   if preston_rows else (math.nan, math.nan))
    n, n_half = speed_exponent(table)
    grits = {t["x"]: t["removal_rate_m_per_s"] for t in table if t["series"] == "grit"}
    order = [g for g in GRITS if g in grits]
    return {"preston_m2_per_n": kp, "preston_ci95_m2_per_n": kp_half, "preston_um2_per_n": kp * 1e12,
            "paper_preston_um2_per_n": PAPER_PRESTON_UM2_PER_N, "speed_exponent": n, "speed_exponent_ci95": n_half,
            "paper_speed_exponent": PAPER_SPEED_EXPONENT, "pressure_threshold_pa": pressure_threshold(table),
            "grit_rates_m_per_s": grits,
            "grit_order_coarse_to_fine_decreasing": all(grits[a] > grits[b] for a, b in zip(order, order[1:])),
            "points_above_target": [f"{t['series']} {t['x']}" for t in table if not t["relative_error"] <= 0.2]}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    where = parser.add_mutually_exclusive_group(required=True)
    where.add_argument("--kerf-sim", help="run locally with this kerf-sim")
    where.add_argument("--server", help="run on this kerf-server (HOST:PORT), answered from its cache if run before")
    parser.add_argument("--out", required=True)
    parser.add_argument("--seeds", "--replicas", type=int, default=2, help="seeds a point first, and added a round")
    parser.add_argument("--max-seeds", type=int, default=8)
    parser.add_argument("--target-rel-error", type=float, default=0.2)
    parser.add_argument("--sim-time", type=float, default=2e-3)
    parser.add_argument("--jobs", type=int, default=2, help="kerf-sim runs at a time (the server has its own workers)")
    parser.add_argument("--priority", type=int, default=0, help="of the jobs on the server (higher runs first)")
    parser.add_argument("--quick", action="store_true", help="two points per series, F500 only")
    a = parser.parse_args(argv)
    out = pathlib.Path(a.out)
    (out / "records").mkdir(parents=True, exist_ok=True)
    points = grid(a.quick)
    rows = read_runs(out)
    while True:
        jobs = plan(points, rows, a)
        if not jobs:
            break
        print(f"study: {len(jobs)} runs", file=sys.stderr, flush=True)
        rows += server_runs(a, out, jobs) if a.server else local_runs(a, out, jobs)
        write_runs(out, rows)
    summary = write_outputs(rows, points, out)
    print(json.dumps(summary))
    return 0


def write_outputs(rows, points, out):
    """runs.csv, study.csv (one line per point), study.json (the analysis) and the figures."""
    rows.sort(key=lambda r: (r["series"], str(r["x"]), r["seed"]))
    write_runs(out, rows)
    table = [summarise(rows, s, x) for s, x, _ in points]
    with open(out / "study.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(table[0]))
        w.writeheader()
        w.writerows(table)
    summary = analyse(table)
    summary.update(runs=len(rows), cached_runs=sum(1 for r in rows if r.get("cached")),
                   censored_runs=sum(1 for r in rows if r["stop_reason"] == "unstable"),
                   simulated_s=sum(r["sim_time_s"] for r in rows))
    (out / "study.json").write_text(json.dumps(summary, indent=1) + "\n")
    from kerf.plots import study as study_plots  # matplotlib only from here on
    study_plots.draw(table, summary, out)
    records = sorted((out / "records").glob("speed_10_1.h5"))
    if records:
        study_plots.surface_position(records[0], out / "fig8_surface_position.png")
    return summary


if __name__ == "__main__":
    sys.exit(main())
