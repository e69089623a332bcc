"""The parametric study of Liedke & Kuna (2013), rerun with kerf-sim on this machine.

Removal rate and Rz against wire speed (1-50 m/s at 1.0e5 Pa) and against lapping pressure
(0.1e5-2.0e5 Pa at 10 m/s), and the removal rate for F400, F500, F600 and F800, each as the
mean over replicas (seeds) with a 95 % interval; the Preston coefficient kp = rr / (p0 v)
fitted through the origin with its interval; the figures 9-12 of the paper and the mean
surface position against time (figure 8) as PNG files.

    /usr/bin/python3 -m kerf.study --kerf-sim build/release/bin/kerf-sim --out study/ \\
        [--replicas 3] [--sim-time 1e-4] [--jobs 2] [--quick]
    /usr/bin/python3 -m kerf.study --server HOST:PORT --out study/ [--replicas 3] ...

With --kerf-sim the runs go to kerf-sim as subprocesses, `--jobs` at a time. With --server
they go to kerf-server through kerf.sweep: the server's workers run them, and a rerun (or a
colleague's run of the same points) is answered from its result cache; runs.csv then says
which runs were cached, and the printed summary counts them. Uses Debian's
python3-matplotlib and, for figure 8, python3-h5py (the runs' HDF5 records).
"""
import argparse
import concurrent.futures
import csv
import json
import pathlib
import subprocess
import sys

from kerf.fit import mean_ci95, through_origin  # the Student t table lives in kerf.fit

REFERENCE = pathlib.Path(__file__).resolve().parents[3] / "engine" / "scenes" / "reference.json"

# The paper's study (docs/model.md section 7).
SPEEDS = [1, 5, 10, 20, 50]                  # m/s at 1.0e5 Pa
PRESSURES = [0.1e5, 0.5e5, 1.0e5, 1.5e5, 2.0e5]  # Pa at 10 m/s
GRITS = ["F400", "F500", "F600", "F800"]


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


def preston_fit(rows):
    """kp from rr = kp p v through the origin over every run, weighted equally, with its 95 % interval."""
    return through_origin([r["pressure_pa"] * r["speed_m_per_s"] for r in rows],
                          [r["removal_rate_m_per_s"] for r in rows])


def run_row(series, x, seed, result):
    """One run's line of runs.csv, from its kerf-sim JSON object."""
    scene = result["scene"]
    return {"series": series, "x": x, "seed": seed, "speed_m_per_s": scene["wire"]["speed_m_per_s"],
            "pressure_pa": scene["wire"]["pressure_pa"], "grit": scene["grains"]["grit"],
            "removal_rate_m_per_s": result["removal_rate_m_per_s"],
            "removal_rate_stderr_m_per_s": result["removal_rate_stderr_m_per_s"],
            "rz_m": result["rz_m"], "removal_events": result["removal_events"],
            "peak_surface_force_n": result["peak_surface_force_n"],
            "stop_reason": result["stop_reason"], "wall_s": result["wall_s"]}


def local_runs(a, out):
    """Every run of the study through kerf-sim subprocesses, a.jobs at a time."""
    jobs = []
    for series, x, overrides in grid(a.quick):
        for seed in range(1, a.replicas + 1):
            record = out / f"{series}_{x}_{seed}.h5" if series == "speed" and x == 10 and seed == 1 else None
            jobs.append((series, x, overrides, seed, record))
    rows = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futures = {pool.submit(run_one, a.kerf_sim, o, seed, a.sim_time, rec): (s, x, o, seed)
                   for s, x, o, seed, rec in jobs}
        for done, future in enumerate(concurrent.futures.as_completed(futures), 1):
            series, x, overrides, seed = futures[future]
            rows.append(run_row(series, x, seed, future.result()))
            print(f"\rstudy: {done}/{len(jobs)} runs", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    return rows


def server_runs(a, out):
    """Every run of the study on kerf-server, through kerf.sweep (seeds 1..replicas, as
    locally); the record of figure 8 is downloaded. A run the server could not finish (the
    stability guard stops it: FAILED) has no result and is left out, as sweep reports."""
    from kerf.client import Client
    from kerf.sweep import sweep

    points = grid(a.quick)
    with Client(a.server) as client:
        table = sweep(client, REFERENCE, [o for _, _, o in points], replicas=a.replicas,
                      overrides={"seed": 1, "run.sim_time_s": a.sim_time}, labels={"study": "liedke-kuna-2013"})
        rows = []
        for run in table.runs:
            series, x, _ = points[run.point_index]
            if run.result is None:
                continue
            rows.append({**run_row(series, x, run.seed, run.result), "job_id": run.job.id, "cached": run.cached})
            if series == "speed" and x == 10 and run.seed == 1:
                run.job.download(out / f"speed_{x}_1.h5")
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    where = parser.add_mutually_exclusive_group(required=True)
    where.add_argument("--kerf-sim", help="run locally with this kerf-sim")
    where.add_argument("--server", help="run on this kerf-server (HOST:PORT), answered from its cache if run before")
    parser.add_argument("--out", required=True)
    parser.add_argument("--replicas", type=int, default=3)
    parser.add_argument("--sim-time", type=float, default=1e-4)
    parser.add_argument("--jobs", type=int, default=2, help="kerf-sim runs at a time (the server has its own workers)")
    parser.add_argument("--quick", action="store_true", help="two points per series, F500 only")
    a = parser.parse_args(argv)
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)

    rows = server_runs(a, out) if a.server else local_runs(a, out)
    summary = write_outputs(rows, a.quick, out, server=bool(a.server))
    print(json.dumps(summary))
    return 0


def write_outputs(rows, quick, out, server=False):
    """runs.csv, study.csv (means and 95 % intervals per point), preston.json and the figures,
    from the rows of every run (run_row's fields); returns the Preston summary."""
    rows.sort(key=lambda r: (r["series"], str(r["x"]), r["seed"]))
    with open(out / "runs.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)

    table = []
    for series, x, _ in grid(quick):
        here = [r for r in rows if r["series"] == series and str(r["x"]) == str(x)]
        rr, rr_half = mean_ci95([r["removal_rate_m_per_s"] for r in here])
        rz, rz_half = mean_ci95([r["rz_m"] for r in here])
        table.append({"series": series, "x": x, "replicas": len(here), "removal_rate_m_per_s": rr,
                      "removal_rate_ci95_m_per_s": rr_half, "rz_m": rz, "rz_ci95_m": rz_half,
                      # A point whose every run failed (the guard stopped them) has no mean.
                      "events_mean": mean_ci95([r["removal_events"] for r in here])[0]})
    with open(out / "study.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(table[0]))
        w.writeheader()
        w.writerows(table)
    kp, kp_half = preston_fit([r for r in rows if r["series"] in ("speed", "pressure")])
    summary = {"preston_m2_per_n": kp, "preston_ci95_m2_per_n": kp_half,
               "preston_um2_per_n": kp * 1e12, "paper_preston_um2_per_n": 50.0}
    if server:
        summary.update(runs=len(rows), cached_runs=sum(1 for r in rows if r["cached"]))
    (out / "preston.json").write_text(json.dumps(summary, indent=1) + "\n")

    from kerf.plots import study as study_plots  # matplotlib only from here on
    study_plots.draw(table, out)
    records = sorted(out.glob("speed_10_1.h5"))
    if records:
        study_plots.surface_position(records[0], out / "fig8_surface_position.png")
    return summary


if __name__ == "__main__":
    sys.exit(main())
