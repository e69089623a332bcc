"""The parametric study of Liedke & Kuna (2013), rerun with kerf-sim on this machine.

Removal rate and Rz against wire speed (1-50 m/s at 1.0e5 Pa) and against lapping pressure
(0.1e5-2.0e5 Pa at 10 m/s), and the removal rate for F400, F500, F600 and F800, each as the
mean over replicas (seeds) with a 95 % interval; the Preston coefficient kp = rr / (p0 v)
fitted through the origin with its interval; the figures 9-12 of the paper and the mean
surface position against time (figure 8) as PNG files.

    /usr/bin/python3 -m kerf.study --kerf-sim build/release/bin/kerf-sim --out study/ \\
        [--replicas 3] [--sim-time 1e-4] [--jobs 2] [--quick]

Runs go to kerf-sim as subprocesses, `--jobs` at a time. Uses Debian's python3-matplotlib
and, for figure 8, python3-h5py (the runs' HDF5 records).
"""
import argparse
import concurrent.futures
import csv
import json
import math
import pathlib
import statistics
import subprocess
import sys

REFERENCE = pathlib.Path(__file__).resolve().parents[3] / "engine" / "scenes" / "reference.json"

# The paper's study (physics.md section 7).
SPEEDS = [1, 5, 10, 20, 50]                  # m/s at 1.0e5 Pa
PRESSURES = [0.1e5, 0.5e5, 1.0e5, 1.5e5, 2.0e5]  # Pa at 10 m/s
GRITS = ["F400", "F500", "F600", "F800"]


def t975(dof):
    """Student t 97.5 % quantile (for small replica counts), normal beyond 30."""
    table = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306,
             9: 2.262, 10: 2.228, 15: 2.131, 20: 2.086, 30: 2.042}
    if dof <= 0:
        return math.nan
    keys = sorted(k for k in table if k <= dof)
    return table[keys[-1]] if dof < 30 else 1.96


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


def summarise(values):
    n = len(values)
    mean = statistics.fmean(values)
    half = t975(n - 1) * statistics.stdev(values) / math.sqrt(n) if n > 1 else math.nan
    return mean, half


def preston_fit(rows):
    """kp from rr = kp p v through the origin, weighted equally, with a 95 % interval."""
    x = [r["pressure_pa"] * r["speed_m_per_s"] for r in rows]
    y = [r["removal_rate_m_per_s"] for r in rows]
    sxx = sum(xi * xi for xi in x)
    kp = sum(xi * yi for xi, yi in zip(x, y)) / sxx
    dof = len(x) - 1
    if dof < 1:
        return kp, math.nan
    residual = sum((yi - kp * xi) ** 2 for xi, yi in zip(x, y)) / dof
    return kp, t975(dof) * math.sqrt(residual / sxx)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--kerf-sim", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--replicas", type=int, default=3)
    parser.add_argument("--sim-time", type=float, default=1e-4)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--quick", action="store_true", help="two points per series, F500 only")
    a = parser.parse_args(argv)
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)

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
            result = future.result()
            scene = result["scene"]
            rows.append({"series": series, "x": x, "seed": seed,
                         "speed_m_per_s": scene["wire"]["speed_m_per_s"],
                         "pressure_pa": scene["wire"]["pressure_pa"], "grit": scene["grains"]["grit"],
                         "removal_rate_m_per_s": result["removal_rate_m_per_s"],
                         "removal_rate_stderr_m_per_s": result["removal_rate_stderr_m_per_s"],
                         "rz_m": result["rz_m"], "removal_events": result["removal_events"],
                         "peak_surface_force_n": result["peak_surface_force_n"],
                         "stop_reason": result["stop_reason"], "wall_s": result["wall_s"]})
            print(f"\rstudy: {done}/{len(jobs)} runs", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    rows.sort(key=lambda r: (r["series"], str(r["x"]), r["seed"]))
    with open(out / "runs.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)

    table = []
    for series, x, _ in grid(a.quick):
        here = [r for r in rows if r["series"] == series and r["x"] == x]
        rr, rr_half = summarise([r["removal_rate_m_per_s"] for r in here])
        rz, rz_half = summarise([r["rz_m"] for r in here])
        table.append({"series": series, "x": x, "replicas": len(here), "removal_rate_m_per_s": rr,
                      "removal_rate_ci95_m_per_s": rr_half, "rz_m": rz, "rz_ci95_m": rz_half,
                      "events_mean": statistics.fmean(r["removal_events"] for r in here)})
    with open(out / "study.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(table[0]))
        w.writeheader()
        w.writerows(table)
    kp, kp_half = preston_fit([r for r in rows if r["series"] in ("speed", "pressure")])
    summary = {"preston_m2_per_n": kp, "preston_ci95_m2_per_n": kp_half,
               "preston_um2_per_n": kp * 1e12, "paper_preston_um2_per_n": 50.0}
    (out / "preston.json").write_text(json.dumps(summary, indent=1) + "\n")

    from kerf.plots import study as study_plots  # matplotlib only from here on
    study_plots.draw(table, out)
    records = sorted(out.glob("speed_10_1.h5"))
    if records:
        study_plots.surface_position(records[0], out / "fig8_surface_position.png")
    print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
