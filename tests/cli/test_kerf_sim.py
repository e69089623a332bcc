"""kerf-sim as a user runs it: its verbs, their outputs and exit codes."""
import csv
import json
import math
import pathlib
import struct


def png_size(path):
    """Width and height from a PNG's IHDR chunk (no imaging library needed)."""
    with open(path, "rb") as f:
        header = f.read(24)
    assert header[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG file"
    return struct.unpack(">II", header[16:24])


def test_unknown_command_is_a_usage_error(kerf_sim):
    result = kerf_sim("frobnicate", check=False)
    assert result.returncode == 2
    assert "unknown command 'frobnicate'" in result.stderr


def test_contact_demo_reports_the_flat_face_area(kerf_sim):
    out = kerf_sim("contact").stdout
    row = next(line for line in out.splitlines() if line.startswith("flat face"))
    area_um2 = float(row.split("deep")[1].split()[0])
    # A regular hexagon of circumradius 6.4 um sunk 0.1 um flat: the strip under its bottom
    # edge widens by tan(30 deg) on each side per unit depth.
    side, depth = 6.4, 0.1
    assert math.isclose(area_um2, side * depth + depth**2 * math.tan(math.radians(30)), rel_tol=1e-5)


def test_accuracy_converges_and_writes_csv_and_plot(kerf_sim, tmp_path):
    rows = json.loads(kerf_sim("accuracy", "--quick", "--json", "--out", str(tmp_path)).stdout)
    assert rows, "no runs reported"
    for row in rows:
        assert row["stable"], row
        assert row["wall_s"] > 0 and row["steps_per_s"] > 0
    # Each scheme on each case is more accurate at t_c/160 than at t_c/10.
    for case in {r["case"] for r in rows}:
        for scheme in ("gear5", "velocity_verlet"):
            err = {r["steps_per_tc"]: r["error"] for r in rows if r["case"] == case and r["scheme"] == scheme}
            assert err[160] < err[10], (case, scheme, err)
    with open(tmp_path / "accuracy.csv", newline="") as f:
        table = list(csv.DictReader(f))
    assert len(table) == len(rows)
    assert {"case", "scheme", "error_name", "dt_s", "error", "wall_s", "steps_per_s"} <= set(table[0])
    # Two cases in the quick report: two panels of 4.2 x 3.8 inches at 110 dpi.
    assert png_size(tmp_path / "accuracy.png") == (round(2 * 4.2 * 110), round(3.8 * 110))


def test_the_full_accuracy_report_holds_what_the_manual_says(kerf_sim, tmp_path):
    # docs/engine.md "Error against run time" states each of these numbers.
    rows = json.loads(kerf_sim("accuracy", "--json", "--out", str(tmp_path)).stdout)
    err = {(r["case"], r["scheme"], r["steps_per_tc"]): r["error"] for r in rows}
    assert err["flat_impact", "velocity_verlet", 640] < 1e-5  # second order through a linear contact
    assert err["flat_impact", "gear5", 640] > 1e-4            # first order there
    assert err["flat_impact", "velocity_verlet", 40] < 2.5e-3 and err["flat_impact", "gear5", 40] < 5e-3
    assert all(err["corner_impact", s, n] < 1e-4 for s in ("gear5", "velocity_verlet")
               for n in (10, 20, 40, 80, 160, 320, 640))
    for scheme in ("gear5", "velocity_verlet"):
        for n in (20, 40, 80, 160, 320):  # first order through the onsets: halving dt halves the error
            ratio = err["shear_cell_40", scheme, n] / err["shear_cell_40", scheme, 2 * n]
            assert 1.6 < ratio < 2.5, (scheme, n, ratio)
    for n in (40, 80, 160, 320, 640):
        gear, verlet = err["shear_cell_40", "gear5", n], err["shear_cell_40", "velocity_verlet", n]
        assert abs(verlet / gear - 1) < 0.1, (n, gear, verlet)


def test_stress_table_all_cases_as_expected(kerf_sim):
    rows = json.loads(kerf_sim("stress", "--json").stdout)
    names = {r["case"] for r in rows}
    assert {"stiffness x1000", "deep initial overlap", "dt above the limit", "dt below the limit"} <= names
    for row in rows:
        assert row["as_expected"], row
        if row["outcome"] == "stopped":
            assert "bod" in row["message"], row


SCENES = pathlib.Path(__file__).resolve().parents[2] / "engine" / "scenes"
CONTRACT_KEYS = {"removal_rate_m_per_s", "removal_rate_stderr_m_per_s", "rz_m", "preston_m2_per_n",
                 "sim_time_s", "steps", "wall_s", "removal_events", "state_digest"}


def run_json(kerf_sim, scene, *sets):
    args = ["run", str(SCENES / scene), "--json"]
    for s in sets:
        args += ["--set", s]
    return json.loads(kerf_sim(*args).stdout)


def test_run_reports_the_contract_and_is_deterministic(kerf_sim):
    first = run_json(kerf_sim, "fluid_only.json", "run.sim_time_s=2e-7")
    assert CONTRACT_KEYS <= set(first)
    assert math.isclose(first["sim_time_s"], 2e-7, rel_tol=1e-3)
    assert first["steps"] > 0 and first["stop_reason"] == "sim_time"
    # The same scene and seed give the same final state, bit for bit.
    assert run_json(kerf_sim, "fluid_only.json", "run.sim_time_s=2e-7")["state_digest"] == first["state_digest"]
    # Another seed gives another state; the resolved scene records the override.
    other = run_json(kerf_sim, "fluid_only.json", "run.sim_time_s=2e-7", "seed=6")
    assert other["state_digest"] != first["state_digest"]
    assert other["scene"]["seed"] == 6


def test_run_refuses_bad_input_with_one_clear_line(kerf_sim, tmp_path):
    bad = kerf_sim("run", str(SCENES / "reference.json"), "--set", "wire.speed_m_per_s=-3", check=False)
    assert bad.returncode == 2
    assert "wire.speed_m_per_s = -3 is out of range" in bad.stderr
    typo = tmp_path / "typo.json"
    typo.write_text('{"wire": {"speeed_m_per_s": 3}}')
    result = kerf_sim("run", str(typo), check=False)
    assert result.returncode == 2 and "speeed_m_per_s" in result.stderr


def test_run_reads_one_dialect_of_options_and_helps(kerf_sim):
    # `--set k=v` and `--set=k=v` alike, a scene before or after its options.
    spaced = run_json(kerf_sim, "fluid_only.json", "run.sim_time_s=2e-7", "seed=6")
    joined = json.loads(kerf_sim("run", "--set=run.sim_time_s=2e-7", "--set=seed=6", str(SCENES / "fluid_only.json"),
                                 "--json").stdout)
    assert joined["state_digest"] == spaced["state_digest"] and joined["scene"]["seed"] == 6
    bad = kerf_sim("run", str(SCENES / "fluid_only.json"), "--checkpoint-interval=-1", check=False)
    assert bad.returncode == 2
    assert bad.stderr.splitlines()[0] == "kerf-sim run: --checkpoint-interval -1: not a valid value; it takes seconds >= 0"
    unknown = kerf_sim("run", str(SCENES / "fluid_only.json"), "--bogus", check=False)
    assert unknown.returncode == 2 and "--bogus" in unknown.stderr
    helped = kerf_sim("run", "--help")
    for option in ("--set", "--json", "--out", "--checkpoint-interval", "--resume"):
        assert option in helped.stdout, option


def test_run_writes_an_hdf5_record_h5py_can_read(kerf_sim, tmp_path):
    h5py = __import__("pytest").importorskip("h5py")
    out = tmp_path / "run.h5"
    result = run_json(kerf_sim, "fluid_only.json", "run.sim_time_s=3e-7", "output.snapshot_interval_s=1e-7")
    kerf_sim("run", str(SCENES / "fluid_only.json"), "--set", "run.sim_time_s=3e-7",
             "--set", "output.snapshot_interval_s=1e-7", "--out", str(out))
    with h5py.File(out, "r") as f:
        # The record holds the resolved scene, a sample and a snapshot per 1e-7 s (and the
        # final state), and the same result as --json.
        assert json.loads(f["scene"].asstr()[()])["grains"]["count"] == 8
        times = f["time_series/t"][()]
        assert len(times) >= 4 and all(b > a for a, b in zip(times, times[1:]))
        assert len(f["snapshots"]) == len(times)
        snap = f["snapshots/0"]
        assert snap["grain_offsets"][-1] == len(snap["grain_vertices"])
        assert len(snap["grain_offsets"]) == 8 + 1
        assert f["result"].attrs["state_digest"] == result["state_digest"]
        assert f["result"].attrs["steps"] == result["steps"]


def test_run_refuses_an_unwritable_record(kerf_sim):
    result = kerf_sim("run", str(SCENES / "fluid_only.json"), "--out", "/nonexistent-dir/run.h5", check=False)
    assert result.returncode == 2 and "/nonexistent-dir/run.h5" in result.stderr


def test_study_quick_writes_its_tables_and_figures(kerf_sim, tmp_path):
    """The paper's study in miniature (kerf.study --quick): every table and figure is written,
    and no run removes material without a contact force above F_crit."""
    import os
    import subprocess
    import sys

    pytest = __import__("pytest")
    pytest.importorskip("matplotlib")
    pytest.importorskip("h5py")
    env = dict(os.environ, PYTHONPATH=str(SCENES.parents[1] / "clients" / "python"))
    subprocess.run([sys.executable, "-m", "kerf.study", "--kerf-sim", os.environ["KERF_SIM"], "--out", str(tmp_path),
                    "--quick", "--seeds", "2", "--max-seeds", "2", "--sim-time", "2e-7"], check=True, env=env,
                   capture_output=True)
    with open(tmp_path / "study.csv", newline="") as f:
        table = list(csv.DictReader(f))
    assert [(r["series"], r["x"]) for r in table] == [("speed", "10"), ("speed", "50"), ("pressure", "50000.0"),
                                                      ("pressure", "200000.0"), ("grit", "F500")]
    with open(tmp_path / "runs.csv", newline="") as f:
        runs = list(csv.DictReader(f))
    assert len(runs) == 2 * len(table)
    for run in runs:
        assert int(run["removal_events"]) == 0 or float(run["peak_surface_force_n"]) > 0.03, run
    summary = json.loads((tmp_path / "study.json").read_text())
    assert "preston_m2_per_n" in summary and "speed_exponent" in summary and summary["runs"] == len(runs)
    for png in ("fig8_surface_position", "fig9_removal_rate_vs_speed", "fig10_removal_rate_vs_pressure",
                "fig11_rz_vs_speed", "fig12_removal_rate_vs_grit", "fig_preston"):
        assert png_size(tmp_path / f"{png}.png") == (450, 350), png


def test_resume_from_a_record_is_bit_identical(kerf_sim, tmp_path):
    """A run stopped at 4 us and resumed from its record to 10 us ends in the same state, with
    the same removals and the same removal rate, as the run that went straight to 10 us."""
    sets = ["wire.speed_m_per_s=20", "wire.pressure_pa=2e6"]
    straight = run_json(kerf_sim, "fracture_only.json", *sets, "run.sim_time_s=1e-5")
    part = tmp_path / "part.h5"
    args = ["run", str(SCENES / "fracture_only.json"), "--out", str(part), "--set", "run.sim_time_s=4e-6"]
    for s in sets:
        args += ["--set", s]
    kerf_sim(*args)
    resumed = json.loads(kerf_sim("run", "--resume", str(part), "--set", "run.sim_time_s=1e-5", "--json").stdout)
    assert straight["removal_events"] > 0, "the test needs removals across the checkpoint"
    for key in ("state_digest", "steps", "removal_events", "removal_rate_m_per_s", "rz_m"):
        assert resumed[key] == straight[key], key
    # The physics of a resumed run is the record's: changing it is refused.
    refused = kerf_sim("run", "--resume", str(part), "--set", "wire.speed_m_per_s=30", check=False)
    assert refused.returncode == 2 and "only run.* and output.*" in refused.stderr
    # It starts at the checkpoint, not at t = 0: asked to end before it, it takes no step and
    # reports the checkpoint's time and steps (a run from the start would stop at 1 us).
    part_result = run_json_of_record(part)
    early = json.loads(kerf_sim("run", "--resume", str(part), "--set", "run.sim_time_s=1e-6", "--json").stdout)
    assert early["steps"] == part_result["steps"] > 0
    assert early["sim_time_s"] == part_result["sim_time_s"] >= 4e-6


def run_json_of_record(record):
    """The result a run record holds (h5py, python3-h5py)."""
    import h5py
    with h5py.File(record, "r") as f:
        return {k: (v.item() if hasattr(v, "item") else v) for k, v in f["result"].attrs.items()}


def checkpoint_time(record):
    import h5py
    with h5py.File(record, "r") as f:
        return float(f["checkpoint"].attrs["t"])


def test_a_killed_run_goes_on_from_its_last_periodic_checkpoint(tmp_path):
    """kerf-sim killed outright (SIGKILL, the record left open) resumes from the checkpoint it
    wrote while running, to the state of the run that was never interrupted."""
    import os
    import signal
    import subprocess
    import time
    binary = os.environ["KERF_SIM"]
    sets = ["--set", "run.sim_time_s=1.5e-4", "--set", "seed=12"]
    part = tmp_path / "killed.h5"
    run = subprocess.Popen([binary, "run", str(SCENES / "fluid_only.json"), *sets, "--out", str(part),
                            "--checkpoint-interval", "0.2"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(1.0)
    assert run.poll() is None, "the run finished before it could be killed: make it longer"
    run.send_signal(signal.SIGKILL)
    run.wait()
    resumed = subprocess.run([binary, "run", "--resume", str(part), "--json"], capture_output=True, text=True)
    assert resumed.returncode == 0, resumed.stderr
    straight = subprocess.run([binary, "run", str(SCENES / "fluid_only.json"), *sets, "--json"],
                              capture_output=True, text=True, check=True)
    assert json.loads(resumed.stdout)["state_digest"] == json.loads(straight.stdout)["state_digest"]
    # The periodic checkpoint was mid-run, and the resume went on from it: asked to end at once,
    # it ends at the checkpoint's time with its steps, not at t = 0.
    # (A run from t = 0 asked for 1e-12 s would end after one step, near 1e-11 s.)
    early = json.loads(subprocess.run([binary, "run", "--resume", str(part), "--set", "run.sim_time_s=1e-12",
                                       "--json"], capture_output=True, text=True, check=True).stdout)
    assert 1e-6 < early["sim_time_s"] < 1.5e-4 and early["steps"] > 1000, early


# The stop criteria besides run.sim_time_s (docs/engine.md, kerf-sim run): each ends the run
# by its own measure, long before the simulated time it was given.
def test_a_run_stops_at_its_wall_time_limit(kerf_sim):
    r = run_json(kerf_sim, "fluid_only.json", "run.sim_time_s=1", "run.wall_time_limit_s=1.5")
    assert r["stop_reason"] == "wall_time_limit"
    assert 1.5 <= r["wall_s"] < 3.0, r["wall_s"]  # checked every 256 steps
    assert 0 < r["sim_time_s"] < 1


def test_a_run_stops_at_its_target_relative_error(kerf_sim):
    r = run_json(kerf_sim, "fracture_only.json", "wire.speed_m_per_s=20", "run.sim_time_s=1e-2",
                 "run.target_rel_error=0.7", "output.progress_interval_s=0.1", "run.wall_time_limit_s=300")
    assert r["stop_reason"] == "target_rel_error", r["stop_reason"]
    assert 0 < r["removal_rate_relative_error"] <= 0.7
    assert r["removal_rate_stderr_m_per_s"] <= 0.7 * r["removal_rate_m_per_s"]
    assert r["sim_time_s"] < 1e-3
    # The default estimate is the event log's, and the result carries the batch means beside it.
    assert r["scene"]["run"]["rate_estimator"] == "event_log"
    assert r["removal_rate_m_per_s"] == r["removal_rate_event_log_m_per_s"]
    assert r["removal_rate_stderr_m_per_s"] == r["removal_rate_event_log_stderr_m_per_s"]
    assert r["removal_cascades"] >= 5 and r["removal_events"] >= r["removal_cascades"]


def test_the_rate_estimator_chooses_what_is_reported_and_stopped_on(kerf_sim):
    sets = ("wire.speed_m_per_s=20", "run.sim_time_s=1e-2", "run.target_rel_error=0.7", "output.progress_interval_s=0.1",
            "run.wall_time_limit_s=300")
    by_batches = run_json(kerf_sim, "fracture_only.json", *sets, "run.rate_estimator=batch_means")
    assert by_batches["stop_reason"] == "target_rel_error"
    assert by_batches["removal_rate_m_per_s"] == by_batches["removal_rate_batch_means_m_per_s"]
    assert by_batches["removal_rate_stderr_m_per_s"] == by_batches["removal_rate_batch_means_stderr_m_per_s"]
    assert 0 < by_batches["removal_rate_relative_error"] <= 0.7
    # The same physics to the same state at each step: the two runs differ only in when they stop.
    by_events = run_json(kerf_sim, "fracture_only.json", *sets)
    assert by_events["removal_rate_batch_means_m_per_s"] > 0 and by_events["removal_rate_event_log_m_per_s"] > 0
    # Measured over the same events, the two estimates of one run agree within their errors.
    for r in (by_batches, by_events):
        gap = abs(r["removal_rate_batch_means_m_per_s"] - r["removal_rate_event_log_m_per_s"])
        assert gap <= 2 * (r["removal_rate_batch_means_stderr_m_per_s"] + r["removal_rate_event_log_stderr_m_per_s"])
    bad = kerf_sim("run", str(SCENES / "fracture_only.json"), "--set", "run.rate_estimator=median", check=False)
    assert bad.returncode == 2 and "run.rate_estimator" in bad.stderr and "event_log" in bad.stderr


def test_ctrl_c_ends_a_run_cleanly_with_a_record_that_resumes(tmp_path):
    """A real SIGINT: kerf-sim stops at once, exits 0 with stop_reason "interrupted", and the
    record it writes goes on from where it stopped."""
    import os
    import signal
    import subprocess
    import time
    binary = os.environ["KERF_SIM"]
    record = tmp_path / "stopped.h5"
    run = subprocess.Popen([binary, "run", str(SCENES / "fluid_only.json"), "--set", "run.sim_time_s=1",
                            "--out", str(record), "--json"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(1.5)
    assert run.poll() is None, "the run ended before Ctrl-C"
    run.send_signal(signal.SIGINT)
    out, err = run.communicate(timeout=60)
    assert run.returncode == 0, err
    stopped = json.loads(out)
    assert stopped["stop_reason"] == "interrupted" and 0 < stopped["sim_time_s"] < 1
    assert checkpoint_time(record) == stopped["sim_time_s"]
    more = stopped["sim_time_s"] + 2e-7
    resumed = subprocess.run([binary, "run", "--resume", str(record), "--set", f"run.sim_time_s={more}", "--json"],
                             capture_output=True, text=True, timeout=600)
    assert resumed.returncode == 0, resumed.stderr
    r = json.loads(resumed.stdout)
    assert r["stop_reason"] == "sim_time" and r["sim_time_s"] >= more
    assert r["steps"] > stopped["steps"]
    assert r["wall_s"] < stopped["wall_s"]  # only the last 0.2 us, not the run again
