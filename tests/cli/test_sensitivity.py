"""kerf.sensitivity: its pooled event-log rate on synthetic rows, and one short run end to end.
The package is imported from clients/python (this file puts it on sys.path); the run uses
the kerf-sim of $KERF_SIM and Debian's python3-h5py, as kerf.sensitivity does."""
import math
import os
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "clients" / "python"))

from kerf import sensitivity  # noqa: E402


def row(variant, areas, sim_time=1e-3, window=500e-6, warmup=0.0):
    return {"variant": variant, "seed": 1, "sim_time_s": sim_time, "measured_time_s": sim_time - warmup,
            "window_m": window, "events": len(areas), "removed_area_m2": sum(areas),
            "cascade_area_sq_m4": sum(a * a for a in areas), "removal_rate_m_per_s": 0.0, "stop_reason": "sim_time"}


def test_pooled_rate_is_removed_area_over_window_and_time_with_a_compound_poisson_error():
    # Two runs with the same rate (4e-12 m^2 per ms): no scatter, so the cascades set the error.
    rows = [row("baseline", [1e-12, 3e-12]), row("baseline", [2e-12, 6e-12], sim_time=2e-3)]
    rows[0]["followers"] = 1  # the second event came right after the first, of one grain
    p = sensitivity.pooled(rows)
    assert math.isclose(p["follower_fraction"], 1 / 4)
    assert math.isclose(p["rate_m_per_s"], 12e-12 / (500e-6 * 3e-3), rel_tol=1e-12)
    assert math.isclose(p["log_rate_stderr"], math.sqrt(50e-24) / 12e-12, rel_tol=1e-12)
    assert sensitivity.between_runs_log_stderr(rows) < 1e-12
    assert math.isclose(p["event_rate_per_s"], 4 / 3e-3, rel_tol=1e-12)
    assert math.isclose(p["area_per_event_m2"], 3e-12, rel_tol=1e-12)


def test_scatter_between_runs_sets_the_error_when_it_is_larger():
    # 1 and 9 events of 1e-12 m^2 in equal times: rates 1 and 9, mean 5, and the standard
    # error of the mean of two is |9 - 1| / 2 = 4, a log error of 0.8 (Poisson: sqrt(10) / 10),
    # widened for a 95 % interval on one degree of freedom: t(1) / 1.96 = 12.706 / 1.96.
    rows = [row("baseline", [1e-12]), row("baseline", [1e-12] * 9)]
    assert math.isclose(sensitivity.between_runs_log_stderr(rows), 0.8, rel_tol=1e-12)
    assert math.isclose(sensitivity.pooled(rows)["log_rate_stderr"], 0.8 * 12.706 / 1.96, rel_tol=1e-4)


def test_the_warm_up_is_left_out_and_a_censored_run_is_counted():
    # The same removal in a run whose first half was warm-up: twice the rate.
    whole, half = sensitivity.pooled([row("b", [4e-12])]), sensitivity.pooled([row("b", [4e-12], warmup=0.5e-3)])
    assert math.isclose(half["rate_m_per_s"], 2 * whole["rate_m_per_s"], rel_tol=1e-12)
    censored = sensitivity.censored_row("b", 2, "unstable at t = 3.5e-05 s (step 10): bodies ...", 500e-6)
    assert censored["sim_time_s"] == 3.5e-05 and censored["measured_time_s"] == 0.0
    p = sensitivity.pooled([row("b", [4e-12]), censored])
    assert p["runs"] == 2 and p["censored"] == 1
    assert math.isclose(p["rate_m_per_s"], whole["rate_m_per_s"], rel_tol=1e-12)


def test_ratio_splits_into_event_rate_and_area_per_event():
    chosen = [("baseline", "", "", {}), ("twice the area", "choices", "x", {}), ("twice the events", "choices", "y", {})]
    rows = [row("baseline", [1e-12] * 16), row("twice the area", [2e-12] * 16), row("twice the events", [1e-12] * 32)]
    lines = {l["variant"]: l for l in sensitivity.table(rows, chosen)}
    area, events = lines["twice the area"], lines["twice the events"]
    # (one run each: no scatter between runs, the cascades set the error)
    assert math.isclose(area["ratio_to_baseline"], 2.0) and math.isclose(area["area_per_event_ratio"], 2.0)
    assert math.isclose(area["event_rate_ratio"], 1.0)
    assert math.isclose(events["ratio_to_baseline"], 2.0) and math.isclose(events["event_rate_ratio"], 2.0)
    # 16 equal events: the log rate's error is 1/4 for each; their ratio's interval is exp(+-1.96 sqrt(2)/4).
    assert math.isclose(area["ratio_ci95_high"] / area["ratio_to_baseline"], math.exp(1.96 * math.sqrt(2) / 4))
    assert lines["baseline"]["ratio_ci95_low"] == lines["baseline"]["ratio_ci95_high"] == 1.0


def test_a_full_length_lc_halves_the_first_fragment_of_the_same_run(tmp_path):
    # Same seed, same trajectory up to the first event: the same time and force, half the area.
    args = [sys.executable, "-m", "kerf.sensitivity", "--kerf-sim", os.environ["KERF_SIM"], "--out", str(tmp_path),
            "--seeds", "1", "--sim-time", "5.5e-5", "--set", "wire.speed_m_per_s=20", "--set", "run.warmup=fixed",
            "--only", "lc full length"]
    out = subprocess.run(args, capture_output=True, text=True, timeout=600,
                         env={**os.environ, "PYTHONPATH": str(ROOT / "clients" / "python")})
    assert out.returncode == 0, out.stderr
    for name in ("runs.csv", "sensitivity.csv", "sensitivity.json", "sensitivity.png"):
        assert (tmp_path / name).stat().st_size > 0, name

    import h5py
    first = {}
    for variant in ("baseline", "lc_full_length"):
        with h5py.File(tmp_path / "records" / f"{variant}_1.h5", "r") as f:
            assert len(f["events/t"]) > 0, f"{variant}: no event in 55 us at 20 m/s"
            first[variant] = {k: float(f[f"events/{k}"][0]) for k in ("t", "normal_force_n", "removed_area_m2")}
    base, full = first["baseline"], first["lc_full_length"]
    assert base["t"] == full["t"] and base["normal_force_n"] == full["normal_force_n"]
    assert math.isclose(full["removed_area_m2"], 0.5 * base["removed_area_m2"], rel_tol=1e-6)

    # Run again: the runs in runs.csv are not run twice; the table is rebuilt from them.
    records = sorted((tmp_path / "records").glob("*.h5"))
    stamps = [r.stat().st_mtime_ns for r in records]
    table = (tmp_path / "sensitivity.csv").read_text()
    again = subprocess.run(args, capture_output=True, text=True, timeout=60,
                           env={**os.environ, "PYTHONPATH": str(ROOT / "clients" / "python")})
    assert again.returncode == 0, again.stderr
    assert [r.stat().st_mtime_ns for r in records] == stamps
    assert (tmp_path / "sensitivity.csv").read_text() == table

    # --compare: the pooled rate of each variant, with the base point it ran at.
    lines = sensitivity.compare([tmp_path], tmp_path / "compare.csv")
    assert [l["variant"] for l in lines] == ["baseline", "lc full length"]
    assert all(l["wire.speed_m_per_s"] == "20" for l in lines)
    for l in lines:
        assert l["rate_ci95_low"] < l["rate_m_per_s"] < l["rate_ci95_high"]
    assert (tmp_path / "compare.csv").read_text().count("\n") == 3

    # Without its records (runs.csv carried to another machine) a study reads the same totals
    # from runs.csv, and adding seeds keeps them; only a cut at --until needs the records.
    def same(a, b):
        return a == b or (isinstance(a, float) and math.isnan(a) and math.isnan(b))
    with_records = sensitivity.reanalysed(tmp_path)
    for r in records:
        r.rename(r.with_suffix(".moved"))
    without = sensitivity.reanalysed(tmp_path)
    assert len(without) == len(with_records) == 2
    for a, b in zip(with_records, without):
        assert a.keys() == b.keys()
        assert all(same(a[k], b[k]) for k in a), (a, b)
    try:
        sensitivity.reanalysed(tmp_path, until_s=3e-5)
    except FileNotFoundError as e:
        assert "needs its record" in str(e)
    else:
        raise AssertionError("a cut at until_s without the record must fail")

def test_a_variant_shows_the_values_its_runs_ran_with(tmp_path):
    # A study made when the default stiffness fraction was 0.1 ran "stiffness x2" at 0.2; read
    # again after the default became 0.5, it must still say 0.2 (from its record), not 1.0.
    import json

    import h5py  # python3-h5py
    (tmp_path / "records").mkdir()
    with h5py.File(sensitivity.record_path(tmp_path, "stiffness x2", 1), "w") as f:
        f["scene"] = json.dumps({"contact": {"stiffness_size_fraction": 0.2}})
    chosen = [("baseline", "", "", {}), ("stiffness x2", "numerics", "contact stiffness",
                                         {"contact.stiffness_size_fraction": 1.0}),
              ("stiffness x4", "numerics", "contact stiffness", {"contact.stiffness_size_fraction": 2.0})]
    rows = [row("baseline", [1e-12]), row("stiffness x2", [1e-12]), row("stiffness x4", [1e-12])]
    ran = {name: overrides for name, _, _, overrides in sensitivity.as_run(tmp_path, chosen, rows)}
    assert ran["stiffness x2"] == {"contact.stiffness_size_fraction": 0.2}
    assert ran["stiffness x4"] == {"contact.stiffness_size_fraction": 2.0}  # no record: as asked


def test_wall_time_per_simulated_ms_is_pooled_over_the_runs_that_have_one():
    rows = [{**row("steps per collision 25", [1e-12]), "wall_s": 100.0},
            {**row("steps per collision 25", [1e-12], sim_time=2e-3), "wall_s": 500.0},
            {**row("steps per collision 25", [1e-12]), "wall_s": math.nan}]  # censored: no record
    assert math.isclose(sensitivity.wall_per_sim_ms(rows), 600.0 / 3.0)
    assert math.isnan(sensitivity.wall_per_sim_ms([row("baseline", [1e-12])]))
    names = [v[0] for v in sensitivity.variants() if v[1] == "timestep"]
    assert names == [f"steps per collision {n}" for n in (35, 25, 18, 12)]
