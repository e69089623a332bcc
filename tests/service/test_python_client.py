"""The Python client (clients/python/kerf) against a real kerf-server on loopback: submit and
watch, the cache, a sweep with replicas and its Preston fit, one error per gRPC code, the run
record, the plots, `python3 -m kerf` and the paper's study moved onto the server.

Every run is short: fluid_only.json at 2e-6 s simulated (~0.05 s), fracture_only.json at
5e-6 s and 3-5 MPa (~0.2 s, a few removal events), the reference scene at 2e-7 s."""
import json
import math
import os
import pathlib
import subprocess
import sys
import time

import pytest

from conftest import SCENES

PYTHONPATH = str(SCENES.parents[1] / "clients" / "python")
if PYTHONPATH not in sys.path:  # ctest sets PYTHONPATH; a bare pytest run finds the package too
    sys.path.insert(0, PYTHONPATH)
import grpc  # noqa: E402
import kerf  # noqa: E402
import kerf.event_log  # noqa: E402

FLUID = SCENES / "fluid_only.json"
FRACTURE = SCENES / "fracture_only.json"
SHORT = {"run.sim_time_s": 2e-6}
# About 4 s of wall time, progress every 0.1 s: caught while running.
LONG = {"run.sim_time_s": 1.5e-4, "output.progress_interval_s": 0.1}
CONTRACT = ["removal_rate_m_per_s", "removal_rate_stderr_m_per_s", "rz_m", "preston_m2_per_n", "sim_time_s",
            "steps", "wall_s", "removal_events", "state_digest"]


@pytest.fixture
def client(server):
    with kerf.Client(server.address, timeout=30) as c:
        yield c


ORANGE, BLUE = (1.0, 0.498, 0.055), (0.122, 0.467, 0.706)  # matplotlib's tab:orange (grains), tab:blue


def image(path, colour=None):
    """(height, width) of a PNG as matplotlib reads it and, given an RGB colour, how many of
    its pixels are that colour on white (antialiased edges included): that the figure drew
    what it should, not just axes."""
    import matplotlib.image
    import numpy as np

    pixels = matplotlib.image.imread(path)
    if colour is None:
        return pixels.shape[:2], None
    away = pixels[..., :3] - 1.0  # from white
    towards = np.asarray(colour) - 1.0
    share = away @ towards / (towards @ towards)
    off_line = np.linalg.norm(away - share[..., None] * towards, axis=-1)
    return pixels.shape[:2], int(((share > 0.3) & (off_line < 0.05)).sum())


def run_module(*args, timeout=120):
    env = dict(os.environ, PYTHONPATH=PYTHONPATH + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.run([sys.executable, "-m", *args], capture_output=True, text=True, env=env, timeout=timeout)


def test_submit_and_watch_stream_state_progress_snapshots_then_result(client, tmp_path):
    job = client.submit(FLUID, overrides=SHORT, seed=61, snapshot_interval_s=5e-7)
    assert job.state in ("CACHE_CHECK", "QUEUED", "RUNNING") and not job.cached and len(job.hash) == 64
    events = list(job.watch())
    kinds = [type(e).__name__ for e in events]
    assert kinds[0] == "StateEvent", kinds
    assert kinds[-1] == "ResultEvent" and kinds.count("ResultEvent") == 1, kinds
    assert kinds[-2] == "StateEvent" and events[-2].state == "SUCCEEDED", kinds
    progress = [e for e in events if isinstance(e, kerf.ProgressEvent)]
    assert progress and kinds.index("ProgressEvent") < len(kinds) - 2
    result = events[-1].result
    for key in CONTRACT:
        assert key in result, key
    assert progress[-1].steps == result["steps"] and progress[-1].target_sim_time_s == 2e-6
    assert job.state == "SUCCEEDED"
    assert job.result()["state_digest"] == result["state_digest"]

    # Snapshots every 5e-7 s of simulated time (the stream may skip some, never reorder them).
    snaps = [e for e in events if isinstance(e, kerf.SnapshotEvent)]
    assert snaps, kinds
    times = [s.t for s in snaps]
    assert times == sorted(times) and times[-1] <= result["sim_time_s"] * (1 + 1e-9)
    for snap in snaps:
        length = snap.window_length_m
        assert length == pytest.approx(200e-6)
        assert len(snap.grains) == 8  # fluid_only.json's grains.count
        for grain in snap.grains:
            assert grain.ndim == 2 and grain.shape[1] == 2 and 3 <= grain.shape[0] <= 16
            width = grain[:, 0].max() - grain[:, 0].min()
            assert 0 < width < length / 2
            # A grain lives in the periodic window: its middle is inside, give or take its
            # own half width for one that straddles the seam.
            assert -width / 2 <= grain[:, 0].mean() <= length + width / 2
        assert snap.wire.shape == (4, 2) and len(snap.surface) >= 1
        assert all(p.shape[1] == 2 for p in snap.surface)

    # A live snapshot drawn as the kerf: exactly the pixels asked for, and not blank.
    from kerf.plots import service as plots

    png = plots.snapshot(snaps[-1], tmp_path / "live.png", size=(6.0, 3.0), dpi=100)
    shape, grain_pixels = image(png, ORANGE)
    assert shape == (300, 600) and grain_pixels > 100


def test_the_same_physics_resubmitted_is_a_cache_hit(client, kerf_sim):
    scene = json.loads(FLUID.read_text())
    first = client.submit(scene, run__sim_time_s=2e-6, seed=62)
    done = first.result()
    straight = json.loads(subprocess.run(
        [kerf_sim, "run", str(FLUID), "--json", "--set", "run.sim_time_s=2e-6", "--set", "seed=62"],
        capture_output=True, text=True, check=True).stdout)
    assert done["state_digest"] == straight["state_digest"]  # the server runs what kerf-sim runs

    # The file form, other spellings (1e1 for 10, a string), a label and a priority: same physics.
    again = client.submit(FLUID, overrides={"run.sim_time_s": "0.000002", "wire.speed_m_per_s": 1e1},
                          seed=62, labels={"study": "cache"}, priority=3)
    assert again.cached is True and again.state == "SUCCEEDED"  # at once, nothing to wait for
    assert again.hash == first.hash and again.id != first.id
    assert again.result(wait=False)["state_digest"] == done["state_digest"]
    assert again.labels == {"study": "cache"}

    # The message form; skip_cache runs again, to the same bits.
    from kerf.client import scene_message

    rerun = client.submit(scene_message(FLUID), overrides=SHORT, seed=62, skip_cache=True)
    assert rerun.cached is False and rerun.hash == first.hash
    assert rerun.result()["state_digest"] == done["state_digest"]
    assert client.submit(FLUID, overrides=SHORT, seed=63).hash != first.hash


def test_a_submit_of_work_in_flight_attaches_to_it_and_says_so(client):
    first = client.submit(FLUID, overrides=LONG, seed=64, labels={"by": "first"})
    assert first.attached is False and first.state in ("QUEUED", "RUNNING")
    second = client.submit(FLUID, overrides=LONG, seed=64, labels={"by": "second"}, priority=5)
    assert second.attached is True and second.cached is False
    assert second.id == first.id and second.labels == {"by": "first"}  # the job's, not the submit's
    assert second.refresh().attached is True  # what the submit was told stays with the handle
    assert client.job(first.id).attached is False  # a Get is not a submit
    assert first.cancel().state == "CANCELLED"


def test_a_sweep_with_replicas_its_preston_fit_and_a_rerun_from_the_cache(client, tmp_path):
    import io

    grid = {"wire.pressure_pa": [3e6, 4e6, 5e6]}
    shown = io.StringIO()
    table = kerf.sweep(client, FRACTURE, grid, replicas=2, progress=shown, run__sim_time_s=5e-6,
                        run__warmup="fixed")  # rates from the start: 5 us is within the wire's landing
    assert len(table) == 3 and len(table.runs) == 6
    assert "sweep: 6/6 done" in shown.getvalue()
    for row, pressure in zip(table, grid["wire.pressure_pa"]):
        runs = [r for r in table.runs if r.point["wire.pressure_pa"] == pressure]
        assert sorted(r.seed for r in runs) == [7, 8]  # fracture_only.json's seed, then + 1
        assert row["wire.pressure_pa"] == pressure and row["wire.speed_m_per_s"] == 20  # resolved from the scene
        assert row["n"] == 2 and row["failed"] == 0 and row["cached"] == 0
        a, b = (r.result["removal_rate_m_per_s"] for r in runs)
        assert row["removal_rate_m_per_s"] == pytest.approx((a + b) / 2)
        # Two replicas: the half-width is t(1) = tan(0.475 pi) = 12.7062 times the standard error |a - b| / 2.
        assert row["removal_rate_ci95_m_per_s"] == pytest.approx(math.tan(0.475 * math.pi) * abs(a - b) / 2, rel=1e-6)
        assert row["removal_events_mean"] > 0  # this scene removes material at these pressures

    fit = kerf.fit.preston(table)
    x = [r["wire.pressure_pa"] * r["wire.speed_m_per_s"] for r in table]
    y = [r["removal_rate_m_per_s"] for r in table]
    assert fit.kp_m2_per_n == pytest.approx(sum(a * b for a, b in zip(x, y)) / sum(a * a for a in x))
    assert fit.points == 3 and fit.kp_m2_per_n > 0
    assert math.isfinite(fit.kp_m2_per_n) and math.isfinite(fit.ci95_m2_per_n) and fit.ci95_m2_per_n > 0
    low, high = fit.interval
    assert low < fit.kp_m2_per_n < high

    csv_path = table.to_csv(tmp_path / "sweep.csv")
    back = kerf.SweepTable.from_csv(csv_path)
    assert back.columns == table.columns
    assert [r["removal_rate_m_per_s"] for r in back] == y  # repr round-trips every double

    # The same sweep again: every run is answered from the store, with the same numbers.
    shown = io.StringIO()
    again = kerf.sweep(client, FRACTURE, grid, replicas=2, progress=shown, run__sim_time_s=5e-6, run__warmup="fixed")
    assert again.cached == len(again.runs) == 6
    assert sum(r["cached"] for r in again) == 6
    assert [r["removal_rate_m_per_s"] for r in again] == y
    assert "sweep: 6/6 done (6 cached)" in shown.getvalue()

    # Figures of the table: removal rate and Rz against pressure, the size asked for.
    from kerf.plots import service as plots

    shape, line_pixels = image(plots.against_pressure(table, tmp_path / "p.png", size=(8.0, 3.5), dpi=100), BLUE)
    assert shape == (350, 800) and line_pixels > 100
    shape, _ = image(plots.rate_and_roughness(csv_path, "wire.pressure_pa", tmp_path / "csv.png", dpi=50))
    assert shape == (175, 400)


def test_a_grid_as_a_product_and_as_points(client):
    """Cartesian product in key order; explicit points as given; replicas of one seed."""
    from kerf.sweep import grid_points

    assert grid_points({"a": [1, 2], "b": ["x", "y"]}) == [{"a": 1, "b": "x"}, {"a": 1, "b": "y"},
                                                          {"a": 2, "b": "x"}, {"a": 2, "b": "y"}]
    points = [{"wire.speed_m_per_s": 5}, {"wire.speed_m_per_s": 10, "seed": 70}]
    table = kerf.sweep(client, FLUID, points, replicas=1, progress=None, overrides=SHORT)
    assert [r["wire.speed_m_per_s"] for r in table] == [5, 10]
    assert [r.seed for r in table.runs] == [5, 70]  # fluid_only.json's seed 5; the point's own
    assert math.isnan(table[0]["removal_rate_ci95_m_per_s"])  # one replica: no interval


def test_a_sweep_waits_out_a_full_queue(make_server, monkeypatch):
    """With room for one waiting job and the worker busy, the sweep's second submit is refused
    (RESOURCE_EXHAUSTED); the sweep waits for its own job and submits again, rather than fail."""
    server = make_server(extra=["--max-queue", "1"]).start()
    with kerf.Client(server.address) as client:
        blocker = client.submit(FLUID, overrides={"run.sim_time_s": 2e-5}, seed=68)
        for event in blocker.watch():
            if isinstance(event, kerf.StateEvent) and event.state == "RUNNING":
                break
        sweep_module = sys.modules["kerf.sweep"]  # the module; kerf.sweep is its function
        waits = []
        wait = sweep_module._wait_for_any
        monkeypatch.setattr(sweep_module, "_wait_for_any", lambda jobs: waits.append(len(jobs)) or wait(jobs))
        table = kerf.sweep(client, FLUID, {"wire.speed_m_per_s": [5, 10]}, progress=None, overrides=SHORT)
        assert waits == [1]  # refused once, while the first point waited behind the blocker
        assert [(r["n"], r["failed"]) for r in table] == [(1, 0), (1, 0)]
        with pytest.raises(kerf.ResourceExhausted):  # a limit no waiting lifts is raised at once
            kerf.sweep(client, FLUID, {"grains.count": [3000]}, progress=None, window__length_um=5000)


def test_a_sweep_waits_out_a_queue_other_clients_fill(make_server, monkeypatch):
    """The queue full of another client's jobs and none of the sweep's own waiting: the server's
    kerf-refusal trailer says queue-full, and the sweep pauses and submits again rather than
    fail. A limit on the scene says over-limit, and is raised."""
    server = make_server(extra=["--max-queue", "1"]).start()
    with kerf.Client(server.address) as other, kerf.Client(server.address) as client:
        blocker = other.submit(FLUID, overrides={"run.sim_time_s": 2e-5}, seed=71)
        for event in blocker.watch():
            if isinstance(event, kerf.StateEvent) and event.state == "RUNNING":
                break
        other.submit(FLUID, overrides=SHORT, seed=72)  # the one place in the queue
        with pytest.raises(kerf.ResourceExhausted) as full:
            client.submit(FLUID, overrides=SHORT, seed=73)
        assert full.value.refusal == "queue-full" and full.value.queue_full
        assert "limit is 1" in full.value.message
        with pytest.raises(kerf.ResourceExhausted) as over:
            client.submit(FLUID, grains__count=3000, window__length_um=5000)
        assert over.value.refusal == "over-limit" and not over.value.queue_full

        sweep_module = sys.modules["kerf.sweep"]
        pauses = []
        monkeypatch.setattr(sweep_module, "_wait_for_room", lambda: pauses.append(1) or time.sleep(0.05))
        table = kerf.sweep(client, FLUID, {"wire.speed_m_per_s": [5]}, progress=None, overrides=SHORT)
        assert pauses  # refused at least once, with nothing of its own to wait for
        assert [(r["n"], r["failed"]) for r in table] == [(1, 0)]


def test_every_grpc_code_is_its_own_exception(client, server, tmp_path):
    with pytest.raises(kerf.InvalidArgument) as bad:
        client.submit(FLUID, wire__speed_m_per_s=-3)
    assert bad.value.code == grpc.StatusCode.INVALID_ARGUMENT
    assert "wire.speed_m_per_s = -3" in bad.value.message and "(0, 100]" in bad.value.message
    with pytest.raises(kerf.InvalidArgument) as unknown:
        client.submit(FLUID, overrides={"wire.sped": 3})
    assert "wire.sped" in unknown.value.message
    # A scene key protobuf does not know is refused before anything is sent, naming it.
    with pytest.raises(kerf.SceneError) as typo:
        client.submit({"wire": {"speeed_m_per_s": 3}})
    assert "speeed_m_per_s" in str(typo.value) and typo.value.code == grpc.StatusCode.INVALID_ARGUMENT
    # A choice by its names alone (not the enum's number), a bad one refused with the names.
    for value, shown in (("euler", "'euler'"), (1, "1")):
        with pytest.raises(kerf.SceneError) as choice:
            client.submit({"numerics": {"integrator": value}})
        assert choice.value.message == f"scene: numerics.integrator = {shown} is not known; allowed: velocity_verlet, gear5"

    with pytest.raises(kerf.NotFound) as missing:
        client.job("job-doesnotexist")
    assert missing.value.code == grpc.StatusCode.NOT_FOUND and "job-doesnotexist" in missing.value.message

    with pytest.raises(kerf.ResourceExhausted) as over:
        client.submit(FLUID, grains__count=3000, window__length_um=5000)
    assert over.value.code == grpc.StatusCode.RESOURCE_EXHAUSTED and "grains.count = 3000" in over.value.message

    # A running job: its record is not served yet, nor its result; cancelled, it has none.
    long = client.submit(FLUID, overrides=LONG, seed=64)
    for event in long.watch():  # event-driven: the first progress of a running job
        if isinstance(event, kerf.ProgressEvent) and event.steps > 0:
            break
    with pytest.raises(kerf.FailedPrecondition) as early:
        long.download()
    assert early.value.code == grpc.StatusCode.FAILED_PRECONDITION and "RUNNING" in early.value.message
    with pytest.raises(kerf.JobNotFinished):
        long.result(wait=False)
    assert long.cancel().state == "CANCELLED"
    with pytest.raises(kerf.JobCancelled):
        long.result()

    # A run the stability guard stops (a fifth of a collision a step) ends FAILED, and its record
    # up to the stop is served: a study counts it as censored, with what it ran.
    unstable = client.submit(FLUID, overrides=SHORT, numerics__time_step_s=3e-8)
    with pytest.raises(kerf.JobFailed) as failed:
        unstable.result()
    assert failed.value.job.state == "FAILED" and "unstable" in failed.value.message
    stopped = kerf.event_log.recorded_result(unstable.download(tmp_path / "stopped.h5"), unstable.error)
    assert stopped["stop_reason"] == "unstable" and 0 < stopped["sim_time_s"] < 2e-6

    with kerf.Client("127.0.0.1:1", timeout=10) as nowhere, pytest.raises(kerf.Unavailable) as down:
        nowhere.jobs()
    assert down.value.code == grpc.StatusCode.UNAVAILABLE
    for error in (bad, typo, missing, over, early, failed, down):
        assert isinstance(error.value, kerf.KerfError)
    assert server.alive()


def test_download_writes_a_record_h5py_reads(client, tmp_path, monkeypatch):
    h5py = pytest.importorskip("h5py")
    job = client.submit(FLUID, overrides=SHORT, seed=65)
    result = job.result()
    here = tmp_path / "here"  # tmp_path also holds the server's files
    here.mkdir()
    monkeypatch.chdir(here)
    path = job.download()
    # JOB.h5 by default, and nothing else left behind (the temporary file was renamed).
    assert path == pathlib.Path(f"{job.id}.h5") and [p.name for p in here.iterdir()] == [path.name]
    with h5py.File(path, "r") as f:
        assert f.attrs["format"] in ("kerf-run", b"kerf-run")
        digest = f["result"].attrs["state_digest"]
        assert (digest.decode() if isinstance(digest, bytes) else digest) == result["state_digest"]
        t = f["time_series/t"][()]
        assert len(t) > 1 and t[-1] == pytest.approx(result["sim_time_s"], rel=1e-6)
        assert json.loads(f["scene"].asstr()[()])["seed"] == 65

    from kerf.plots import service as plots

    shape, line_pixels = image(plots.surface_position(path, tmp_path / "y.png", size=(5.0, 4.0), dpi=80), BLUE)
    assert shape == (320, 400) and line_pixels > 50
    shape, grain_pixels = image(plots.snapshot(path, tmp_path / "snap.png", index=0), ORANGE)
    assert shape == (400, 800) and grain_pixels > 100


def test_query_returns_flat_rows(client):
    for speed in (5, 10, 20):
        client.submit(FLUID, overrides=SHORT, seed=66, wire__speed_m_per_s=speed).result()
    rows = client.query(ranges={"wire.speed_m_per_s": (6, 20), "seed": (66, 66)})
    assert sorted(r["wire.speed_m_per_s"] for r in rows) == [10, 20]
    assert all(r["grains.count"] == 8 and isinstance(r["seed"], int) and len(r["hash"]) == 64 for r in rows)
    assert all(r["job_id"].startswith("job-") and r["steps"] > 0 for r in rows)
    assert [r["wire.speed_m_per_s"] for r in client.query(ranges={"wire.speed_m_per_s": (None, 5)})] == [5]
    assert client.query(ranges={"seed": (66, 66)}, grits=["F800"]) == []
    with pytest.raises(kerf.InvalidArgument, match="wire.sped"):
        client.query(ranges={"wire.sped": (1, 2)})


def test_query_pages_through_the_whole_answer(client):
    for seed in (91, 92, 93):
        client.submit(FLUID, overrides=SHORT, seed=seed).result()
    mine = {"seed": (91, 93)}
    whole = client.query(mine)
    assert sorted(r["seed"] for r in whole) == [91, 92, 93]
    assert client.query(mine, page_size=1) == whole  # three requests, the same rows in order
    assert client.query(mine, limit=2, page_size=1) == whole[:2]
    with pytest.raises(kerf.InvalidArgument, match="page_token"):
        client._call("QueryResults", kerf.client.service_pb2.QueryResultsRequest(page_token="nonsense"))
    # The jobs page by page too.
    jobs = [j.id for j in client.jobs()]
    assert len(jobs) == 3 and [j.id for j in client.jobs(page_size=1)] == jobs
    assert [j.id for j in client.jobs(limit=2, page_size=1)] == jobs[:2]
    with pytest.raises(kerf.InvalidArgument, match="page_token 'r1"):  # a results token is not a jobs one
        client._call("List", kerf.client.service_pb2.ListRequest(page_token="r1.0.x"))


def test_python_m_kerf_speaks_like_the_cpp_cli(server, request, tmp_path):
    cpp = request.getfixturevalue("kerf")  # conftest's C++ CLI runner (the name kerf is the package here)
    py = lambda *args: run_module("kerf", "--server", server.address, *args)  # noqa: E731
    done = py("submit", str(FLUID), "--set", "run.sim_time_s=2e-6", "--set", "seed=67", "--watch", "--json")
    assert done.returncode == 0, done.stderr
    outcome = json.loads(done.stdout)
    assert outcome["state"] == "SUCCEEDED" and outcome["cached"] is False and outcome["error"] is None
    assert all(key in outcome["result"] for key in CONTRACT)
    again = json.loads(py("submit", str(FLUID), "--set", "run.sim_time_s=2e-6", "--set", "seed=67", "--json").stdout)
    assert set(again) == {"job_id", "hash", "cached", "attached"} and again["cached"] is True
    assert again["attached"] is False
    assert again["hash"] == outcome["hash"]
    # The same object as the C++ client prints for the job.
    ours = py("result", outcome["job_id"], "--json")
    theirs = cpp(server, "result", outcome["job_id"], "--json")
    assert ours.returncode == theirs.returncode == 0
    assert json.loads(ours.stdout) == json.loads(theirs.stdout)
    listed = json.loads(py("list", "--json").stdout)
    assert listed == json.loads(cpp(server, "list", "--json").stdout)
    assert [j["worker"] != "" for j in listed if j["job_id"] == outcome["job_id"]] == [True]  # the server ran it

    rows = json.loads(py("query", "--range", "seed=67:67", "--json").stdout)
    assert len(rows) == 1 and rows[0]["job_id"] == outcome["job_id"] and rows[0]["scene"]["seed"] == "67"

    crashed = py("submit", str(FLUID), "--set", "run.sim_time_s=2e-6", "--set", "numerics.time_step_s=3e-8",
                 "--watch", "--json")
    assert crashed.returncode == 1, crashed.stderr  # a job that did not succeed
    assert json.loads(crashed.stdout)["state"] == "FAILED" and json.loads(crashed.stdout)["result"] is None

    cases = [(py("submit", str(FLUID), "--set", "wire.speed_m_per_s=-3"), 2, "INVALID_ARGUMENT"),
             (py("result", "job-doesnotexist"), 3, "NOT_FOUND"),
             (run_module("kerf", "--server", "127.0.0.1:1", "list"), 4, "UNAVAILABLE"),
             (py("submit", str(FLUID), "--set", "grains.count=3000", "--set", "window.length_um=5000"), 8,
              "RESOURCE_EXHAUSTED"),
             (py("query", "--range", "seed=a:b"), 2, "--range")]
    for result, code, phrase in cases:
        assert result.returncode == code, (result.args, result.stderr)
        line = result.stderr.strip()
        assert "\n" not in line and line.startswith("kerf: ") and phrase in line, line

    table = tmp_path / "speeds.csv"
    swept = py("sweep", str(FLUID), "--grid", "wire.speed_m_per_s=5,10", "--set", "run.sim_time_s=2e-6",
               "--set", "seed=67", "--csv", str(table), "--json")
    assert swept.returncode == 0, swept.stderr
    summary = json.loads(swept.stdout)
    assert summary["runs"] == 2 and summary["cached"] == 1  # 10 m/s at seed 67 ran above
    plotted = run_module("kerf", "plot", str(table), "--out", str(tmp_path / "speeds.png"), "--width", "640",
                         "--height", "320")
    assert plotted.returncode == 0, plotted.stderr
    assert image(tmp_path / "speeds.png")[0] == (320, 640)


def test_the_study_on_the_server_is_answered_from_the_cache_when_rerun(server, tmp_path):
    args = ["kerf.study", "--server", server.address, "--quick", "--seeds", "1", "--max-seeds", "1", "--sim-time", "2e-7"]
    first = run_module(*args, "--out", str(tmp_path / "a"))
    assert first.returncode == 0, first.stderr
    second = run_module(*args, "--out", str(tmp_path / "b"))
    assert second.returncode == 0, second.stderr
    one, two = json.loads(first.stdout.splitlines()[-1]), json.loads(second.stdout.splitlines()[-1])
    assert one["runs"] == two["runs"] == 5  # --quick: 2 speeds, 2 pressures, 1 grit
    assert two["cached_runs"] == 5
    # The same analysis, number for number (NaN where 0.2 us measures nothing after the warm-up).
    assert {k: repr(v) for k, v in one.items() if k != "cached_runs"} == {k: repr(v) for k, v in two.items() if k != "cached_runs"}
    assert (tmp_path / "a" / "study.csv").read_text() == (tmp_path / "b" / "study.csv").read_text()
    for png in ("fig8_surface_position", "fig9_removal_rate_vs_speed", "fig10_removal_rate_vs_pressure"):
        assert image(tmp_path / "b" / f"{png}.png")[0] == (350, 450), png
