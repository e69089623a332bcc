"""The paper's study in miniature: the trends that are robust at test size, on kerf-model-3.
The fracture-only scene (8 grains, 200 um) for 0.1 ms, three seeds per point, summed, its
rates measured from the start (this scene's wire lands late within so short a run):
removal grows with the lapping pressure (0.5e5 -> 2e5 -> 4e5 Pa) and with the wire speed
(5 -> 20 m/s), and nothing is removed when no contact force can reach the threshold. Above
20 m/s the difference is inside the noise at this size, so it is not asserted."""
import concurrent.futures
import json
import os
import pathlib
import subprocess

SCENE = pathlib.Path(__file__).resolve().parents[2] / "engine" / "scenes" / "fracture_only.json"
SEEDS = (1, 2, 3)


def run(*sets):
    args = [os.environ["KERF_SIM"], "run", str(SCENE), "--json", "--set", "run.sim_time_s=1e-4",
            "--set", "run.warmup=fixed"]
    for s in sets:
        args += ["--set", s]
    out = subprocess.run(args, capture_output=True, text=True, timeout=900)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def totals(pool, *sets):
    runs = list(pool.map(lambda seed: run(*sets, f"seed={seed}"), SEEDS))
    for r in runs:
        assert r["stop_reason"] == "sim_time", r["error"]
    return sum(r["removal_events"] for r in runs), sum(r["removal_rate_m_per_s"] for r in runs)


def test_removal_grows_with_pressure_and_speed_and_stops_below_the_threshold():
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        low, mid, high = (totals(pool, f"wire.pressure_pa={p}", "wire.speed_m_per_s=20") for p in (5e4, 2e5, 4e5))
        slow = totals(pool, "wire.pressure_pa=2e5", "wire.speed_m_per_s=5")
        never = totals(pool, "wire.pressure_pa=2e5", "wire.speed_m_per_s=20", "fracture.critical_force_n=5")
    print("events, summed rate: 0.5e5 Pa", low, "2e5 Pa", mid, "4e5 Pa", high, "5 m/s", slow)
    assert low[0] < mid[0] < high[0] and low[1] < mid[1] < high[1]
    assert slow[0] < mid[0] and slow[1] < mid[1]
    assert never == (0, 0.0)
