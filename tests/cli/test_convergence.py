"""kerf.plots.convergence: the fitted exponent of rate against a numerical parameter, and the
event log measured up to a common time. Synthetic samples and a synthetic record (Debian's
python3-h5py and python3-numpy); the package is imported from clients/python."""
import json
import math
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "clients" / "python"))

from kerf import event_log  # noqa: E402
from kerf.plots import convergence  # noqa: E402


def test_an_exact_power_law_gives_its_exponent_with_no_width():
    samples = [(x, 3e-3 * x ** 0.5, 1e-3) for x in (0.1, 0.2, 0.4, 0.8)]
    fit = convergence.exponent(samples)
    assert math.isclose(fit["exponent"], 0.5, rel_tol=1e-12)
    assert math.isclose(fit["low"], 0.5, rel_tol=1e-9) and math.isclose(fit["high"], 0.5, rel_tol=1e-9)
    assert fit["runs"] == 4 and fit["dof"] == 2


def test_scatter_without_a_trend_gives_an_interval_around_zero_of_the_right_width():
    # Two runs at each of x = 1 and x = 4, rates 1.1 and 0.9 at both: slope 0. The residuals
    # are +-log(1.1/0.9)/2 = +-0.10034; s^2 = 4 * 0.10034^2 / 2, sxx = 4 (log 2)^2, and the
    # half-width is t(2) s / sqrt(sxx) = 4.3027 * 0.14190 / 1.38629 = 0.4405.
    samples = [(1.0, 1.1, 1.0), (1.0, 0.9, 1.0), (4.0, 1.1, 1.0), (4.0, 0.9, 1.0)]
    fit = convergence.exponent(samples)
    assert abs(fit["exponent"]) < 1e-12
    assert math.isclose(fit["high"], 4.302653 * math.sqrt(2 * (math.log(1.1 / 0.9) / 2) ** 2) / (2 * math.log(2)),
                        rel_tol=1e-3)
    assert fit["low"] < 0 < fit["high"]


def test_a_run_weighs_by_its_measured_time():
    # A long run at x = 2 on the line rate = x, a short one far off it: the slope follows the
    # long run the more, the longer it is.
    short_off = (2.0, 8.0, 1e-4)
    near = convergence.exponent([(1.0, 1.0, 1e-3), (2.0, 2.0, 1e-3), short_off])["exponent"]
    nearer = convergence.exponent([(1.0, 1.0, 1e-3), (2.0, 2.0, 1e-2), short_off])["exponent"]
    assert 1.0 < nearer < near < 3.0


def test_a_run_met_twice_counts_once_the_longer():
    rows = [{"seed": 1, "measured_time_s": 0.9e-3}, {"seed": 1, "measured_time_s": 1.9e-3},
            {"seed": 2, "measured_time_s": 0.9e-3}]
    kept = convergence.distinct(rows)
    assert [(r["seed"], r["measured_time_s"]) for r in kept] == [(1, 1.9e-3), (2, 0.9e-3)]


def write_record(path, warmup, sim_time, times, areas):
    import h5py  # python3-h5py
    import numpy as np  # python3-numpy
    kind = np.dtype([("t", "f8"), ("grain", "i8"), ("removed_area_m2", "f8"), ("normal_force_n", "f8"),
                     ("x_m", "f8"), ("lateral_length_m", "f8")])
    events = np.zeros(len(times), dtype=kind)
    events["t"], events["removed_area_m2"] = times, areas
    events["grain"] = np.arange(len(times))          # every event its own grain: no followers
    events["lateral_length_m"] = 1e-6
    with h5py.File(path, "w") as f:
        f.create_group("result").attrs.update({"warmup_s": warmup, "sim_time_s": sim_time})
        f["events"] = events
        f["scene"] = json.dumps({})


def test_until_measures_the_run_from_its_warm_up_to_that_time(tmp_path):
    record = tmp_path / "run.h5"
    # Warm-up 0.1 ms; events at 0.05 (in the warm-up), 0.5, 1.0 (at the bound) and 1.5 ms.
    write_record(record, 1e-4, 2e-3, [0.5e-4, 5e-4, 1e-3, 1.5e-3], [1e-12, 2e-12, 3e-12, 4e-12])
    whole = event_log.event_totals(record)
    assert whole["events"] == 3 and math.isclose(whole["removed_area_m2"], 9e-12)
    assert math.isclose(whole["measured_time_s"], 1.9e-3)
    first = event_log.event_totals(record, until_s=1e-3)
    assert first["events"] == 2 and math.isclose(first["removed_area_m2"], 5e-12)
    assert math.isclose(first["measured_time_s"], 0.9e-3)
    # A bound inside the warm-up measures nothing, not a negative time.
    assert event_log.event_totals(record, until_s=0.5e-4)["measured_time_s"] == 0.0
