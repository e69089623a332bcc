"""Removal rates from run records' event logs, pooled over runs (seeds), with honest errors.

Shared by kerf.sensitivity and kerf.study. A run's rate is measured after its warm-up
(the record's result says when that ended):

    rate = (removed area after warm-up) / (L * measured time)

and the runs of one point are pooled by their measured time. The error of the pooled rate is
the larger of two: the cascades (runs of events of one grain, each within 1 us of the last)
as a compound Poisson process, var = sum of squared cascade areas, since the events of a
cascade are not independent; and the scatter between the runs, time-weighted, widened for a
95 % interval by Student's t on the runs' degrees of freedom. A run stopped by the stability
guard is censored: counted, its measured time and events kept up to its stop when its record
exists, none when it does not (a server keeps no record of a failed job); never left out.
Uses Debian's python3-h5py.
"""
import math
import re

from kerf.fit import t975


# An event of the grain that made another less than this long before is a follower: the grain
# is still pressed above F_crit and cuts the fresh surface beside its last fragment (a chain).
# The engine's live estimate uses the same gap (kCascadeGapS, engine/measure/event_log_rate.h).
CASCADE_GAP_S = 1e-6


def event_totals(record, until_s=None):
    """The event log of a record after its warm-up, summed: the measured time (s), events,
    removed area (m^2) and its sum of squares by cascade (m^4), the mean peak force (N), the
    followers (events within CASCADE_GAP_S of the same grain's previous one) and the mean
    spacing of followers in fragment lengths. With `until_s`, only up to that time of the run
    (runs of different lengths measured over the same span: the rate still drifts in time)."""
    import h5py  # python3-h5py
    with h5py.File(record, "r") as f:
        result = f["result"].attrs
        warmup = float(result["warmup_s"]) if "warmup_s" in result else 0.0
        sim_time = float(result["sim_time_s"])
        if until_s is not None:
            sim_time = min(sim_time, until_s)
        ev = f["events"]
        rows = sorted(zip((float(t) for t in ev["t"][()]), (int(g) for g in ev["grain"][()]),
                          (float(a) for a in ev["removed_area_m2"][()]), (float(x) for x in ev["normal_force_n"][()]),
                          (float(x) for x in ev["x_m"][()]), (float(x) for x in ev["lateral_length_m"][()])))
    rows = [r for r in rows if warmup <= r[0] <= sim_time]
    last = {}        # grain -> (time, x) of its last event
    cascade = {}     # grain -> area of its running cascade
    finished = []    # areas of the cascades that ended
    followers, spacing = 0, 0.0
    for t, g, a, _, x, lc in rows:
        if g in last and t - last[g][0] < CASCADE_GAP_S:
            followers += 1
            spacing += abs(x - last[g][1]) / (2.0 * lc)
            cascade[g] += a
        else:
            if g in cascade:
                finished.append(cascade[g])
            cascade[g] = a
        last[g] = (t, x)
    finished += cascade.values()
    n = len(rows)
    return {"measured_time_s": max(sim_time - warmup, 0.0), "warmup_s": warmup, "events": n,
            "removed_area_m2": sum(r[2] for r in rows), "cascade_area_sq_m4": sum(c * c for c in finished),
            "cascades": len(finished), "mean_event_force_n": sum(r[3] for r in rows) / n if n else math.nan,
            "followers": followers, "follower_spacing_in_2lc": spacing / followers if followers else math.nan}


def scene_value(record, key):
    """The value of a dotted scene key in a record's resolved scene (every default filled in)."""
    import json

    import h5py  # python3-h5py
    with h5py.File(record, "r") as f:
        value = json.loads(f["scene"].asstr()[()])
    for part in key.split("."):
        value = value[part]
    return value


def recorded_result(record, error=""):
    """A result read back from a record's /result attributes and /scene, for a run the server
    reports only as FAILED (the stability guard stopped it): the fields the studies read, NaN
    where the record does not keep them."""
    import json

    import h5py  # python3-h5py
    with h5py.File(record, "r") as f:
        attrs = dict(f["result"].attrs)
        scene = json.loads(f["scene"].asstr()[()])
    def number(key):
        return float(attrs[key]) if key in attrs else math.nan
    return {"sim_time_s": number("sim_time_s"), "removal_rate_m_per_s": number("removal_rate_m_per_s"),
            "removal_rate_stderr_m_per_s": number("removal_rate_stderr_m_per_s"), "rz_m": number("rz_m"),
            "rz_stationary": bool(attrs.get("rz_stationary", 0)), "removal_events": int(attrs.get("removal_events", 0)),
            "stop_reason": str(attrs.get("stop_reason", "unstable")), "wall_s": number("wall_s"),
            "max_overlap_fraction": math.nan, "peak_surface_force_n": math.nan, "error": error, "scene": scene}


def censored_row(name, seed, error, window_m):
    """A run the server could not finish (the stability guard stopped it): no record, no events;
    the time it stopped at, read from the guard's message."""
    found = re.search(r"unstable at t = ([0-9.eE+-]+) s", error or "")
    return {"variant": name, "seed": seed, "sim_time_s": float(found.group(1)) if found else 0.0, "window_m": window_m,
            "measured_time_s": 0.0, "warmup_s": 0.0, "events": 0, "removed_area_m2": 0.0, "cascade_area_sq_m4": 0.0,
            "cascades": 0, "mean_event_force_n": math.nan, "followers": 0, "follower_spacing_in_2lc": math.nan,
            "removal_rate_m_per_s": math.nan, "removal_rate_stderr_m_per_s": math.nan,
            "max_overlap_fraction": math.nan, "stop_reason": "unstable", "wall_s": math.nan, "error": error or ""}


def run_rate(row):
    """One run's own rate: its removed area after the warm-up over L and its measured time."""
    return row["removed_area_m2"] / (row["window_m"] * row["measured_time_s"])


def between_runs_log_stderr(rows):
    """The standard error of log(pooled rate) from the scatter of the runs' own rates, each
    weighted by its measured time (the pooled rate is their time-weighted mean); 0 for one run."""
    rows = [r for r in rows if r["measured_time_s"] > 0]
    if len(rows) < 2:
        return 0.0
    total = sum(r["measured_time_s"] for r in rows)
    rates = [run_rate(r) for r in rows]
    mean = sum(r["measured_time_s"] * x for r, x in zip(rows, rates)) / total
    if mean <= 0:
        return math.inf
    var = len(rows) / (len(rows) - 1) * sum((r["measured_time_s"] / total) ** 2 * (x - mean) ** 2
                                            for r, x in zip(rows, rates))
    return math.sqrt(var) / mean


def pooled(rows):
    """The event-log rate of the runs of one variant, pooled: rate, the standard error of its
    logarithm, events per second, mean area per event, and the mean of the rates the runs
    themselves reported (their run.rate_estimator's: batch means before that key existed).
    The between-run error is widened to a 95 % interval with Student's t on the runs' degrees
    of freedom, expressed as a normal-equivalent standard error."""
    measured = [r for r in rows if r["measured_time_s"] > 0]
    time_length = sum(r["measured_time_s"] * r["window_m"] for r in measured)
    sim_time = sum(r["measured_time_s"] for r in measured)
    area = sum(r["removed_area_m2"] for r in measured)
    cascade_sq = sum(r["cascade_area_sq_m4"] for r in measured)
    events = sum(r["events"] for r in measured)
    between = between_runs_log_stderr(measured)
    cascades = math.sqrt(cascade_sq) / area if area > 0 else math.inf
    # The relative error, and its 95 % interval's normal-equivalent (Student t on the runs).
    relative = max(cascades, between)
    if len(measured) >= 2:
        between *= t975(len(measured) - 1) / 1.96
    reported = [r["removal_rate_m_per_s"] for r in measured if not math.isnan(r["removal_rate_m_per_s"])]
    return {"runs": len(rows), "censored": sum(1 for r in rows if r["stop_reason"] == "unstable"),
            "measured_time_s": sim_time,
            "events": events, "event_rate_per_s": events / sim_time if sim_time else math.nan,
            "follower_fraction": sum(r.get("followers", 0) for r in measured) / events if events else math.nan,
            "area_per_event_m2": area / events if events else math.nan,
            "rate_m_per_s": area / time_length if time_length else math.nan,
            "relative_error": relative, "log_rate_stderr": max(cascades, between),
            "reported_rate_mean_m_per_s": sum(reported) / len(reported) if reported else math.nan}


