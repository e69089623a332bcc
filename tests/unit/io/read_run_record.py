"""Reads the run record written by run_record_test.cpp (RunRecord.KnownRecordReadsBackExactly)
with h5py and checks every value: the file is readable outside kerf. The known values are the
C++ test's sample(i) and event(j), computed here with the same IEEE operations in the same order.

Usage: /usr/bin/python3 read_run_record.py RECORD.h5
"""
import sys

import h5py

SAMPLES = 3000
EVENTS = 5


def sample(i):
    return {
        "t": (i + 1) * 1e-9,
        "steps": 7 * i,
        "surface_position_m": -1e-6 * i / 3.0,
        "removal_rate_m_per_s": 1e-3 / (i + 1),
        "removal_rate_stderr_m_per_s": 1e-5 + i * 1e-9,
        "kinetic_j": 0.5 * i * i * 1e-12,
        "energy_residual": (i % 7) * 1e-10 - 3e-10,
        "wire_y_m": 2e-5 - i * 1e-10,
        "events": i // 100,
    }


def event(j):
    return {
        "t": j * 1e-7 + 1e-8,
        "x_m": j * 1e-5,
        "normal_force_n": 0.03 + j * 1e-3,
        "lateral_length_m": 1e-6 * (j + 1),
        "lateral_depth_m": 5e-7 * (j + 1),
        "median_depth_m": 2e-6 * (j + 1),
        "removed_area_m2": 1e-12 * (j + 1) * (j + 1),
        "grain": 3 * j + 1,
    }


def check(condition, what):
    if not condition:
        sys.exit("read_run_record: " + what)


def main(path):
    with h5py.File(path, "r") as f:
        check(f.attrs["format"] == "kerf-run", "format attribute")
        check(int(f.attrs["format_version"]) == 1, "format_version attribute")
        check(f["scene"].asstr()[()].startswith('{"grains"'), "scene text")

        ts = f["time_series"]
        for name in sample(0):
            column = ts[name][()]
            check(column.shape == (SAMPLES,), "time_series/%s shape %s" % (name, column.shape))
            check(column.dtype.kind == ("i" if name in ("steps", "events") else "f"), name + " dtype")
            for i in range(SAMPLES):
                check(column[i] == sample(i)[name], "time_series/%s[%d]" % (name, i))
        check(ts["t"].attrs["unit"] == "s", "unit of t")

        ev = f["events"]
        for name in event(0):
            column = ev[name][()]
            check(column.shape == (EVENTS,), "events/%s shape" % name)
            for j in range(EVENTS):
                check(column[j] == event(j)[name], "events/%s[%d]" % (name, j))

        snapshots = f["snapshots"]
        check(list(snapshots) == ["0", "1"], "snapshot names %s" % list(snapshots))
        check(int(snapshots.attrs["count"]) == 2, "snapshot count")
        s0 = snapshots["0"]
        check(s0.attrs["t"] == sample(1000)["t"], "snapshot 0 t")
        check(s0["surface_vertices"].shape == (8, 2), "surface_vertices shape")
        check(list(s0["surface_offsets"][()]) == [0, 4, 8], "surface_offsets")
        check(list(s0["grain_offsets"][()]) == [0, 3, 8, 11], "grain_offsets")
        check(s0["grain_vertices"].shape == (11, 2), "grain_vertices shape")
        check(list(s0["grain_vertices"][1]) == [3e-6, 1e-6], "grain vertex 1")
        check(s0["wire_vertices"].shape == (4, 2), "wire_vertices shape")
        s1 = snapshots["1"]
        check(s1["grain_vertices"].shape == (0, 2), "empty grain_vertices shape")
        check(list(s1["grain_offsets"][()]) == [0], "empty grain_offsets")

        result = f["result"].attrs
        check(result["removal_rate_m_per_s"] == 1.25e-9, "result removal_rate_m_per_s")
        check(int(result["steps"]) == 123456789012, "result steps")
        check(result["stop_reason"] == "sim_time", "result stop_reason")
    print("read_run_record: %s is readable by h5py %s" % (path, h5py.__version__))


if __name__ == "__main__":
    main(sys.argv[1])
