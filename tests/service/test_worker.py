"""Remote workers (kerf-worker) against a real kerf-server that runs nothing itself
(--workers 0): a job run by a worker gives kerf-sim's bits and a record the server serves; a
worker killed outright loses its lease and another finishes the job; a cancel ends a remote job
at once and the worker drops it; a stopped worker hands its job back, and the next goes on from
its checkpoint to the same bits; and bad options, or no server, are clear."""
import json
import os
import signal
import subprocess
import time

import pytest

from conftest import SCENES
from server_process import binary

FLUID = str(SCENES / "fluid_only.json")
FRACTURE = str(SCENES / "fracture_only.json")


class Worker:
    def __init__(self, server, name, tmp_path, extra=()):
        self.name = name
        self.log = tmp_path / f"{name}.log"
        self.proc = subprocess.Popen(
            [binary("KERF_WORKER_BIN"), "--server", server.address, "--name", name,
             "--scratch", str(tmp_path / f"{name}-scratch"), *extra],
            stdout=subprocess.PIPE, stderr=open(self.log, "a"), text=True)
        line = self.proc.stdout.readline()
        assert line.startswith(f"kerf-worker: {name} pulling jobs from {server.address}"), (line, self.log.read_text())

    def stop(self, timeout=60):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        return self.proc.wait(timeout=timeout)

    def kill(self):
        self.proc.kill()
        self.proc.wait()


@pytest.fixture
def remote_server(make_server):
    # A short timeout, so that a killed worker is noticed soon; not so short that a busy machine
    # (the sanitizer build) delays a report past it.
    return make_server(workers=0, extra=["--worker-timeout", "3"]).start()


@pytest.fixture
def workers(remote_server, tmp_path):
    started = []

    def start(name, *extra):
        w = Worker(remote_server, name, tmp_path, extra)
        started.append(w)
        return w

    yield start
    for w in started:
        if w.proc.poll() is None:
            w.kill()


def submit(kerf, server, scene, *args):
    done = kerf(server, "submit", scene, *args, "--json")
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def job(kerf, server, job_id):
    [found] = [j for j in json.loads(kerf(server, "list", "--json").stdout) if j["job_id"] == job_id]
    return found


def wait_for(predicate, timeout_s=120, what="the condition"):
    give_up = time.monotonic() + timeout_s
    while time.monotonic() < give_up:
        value = predicate()
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what}")


def digest_of(kerf_sim, scene, *sets):
    run = subprocess.run([kerf_sim, "run", scene, *sets, "--json"], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout)["state_digest"]


def test_a_remote_worker_gives_kerf_sims_bits_and_the_server_keeps_its_record(remote_server, workers, kerf,
                                                                               kerf_sim, tmp_path):
    import h5py

    worker = workers("lab-pc-1", "--slots", "2")
    sets = ["--set", "run.sim_time_s=1e-5", "--set", "seed=51"]
    outcome = submit(kerf, remote_server, FRACTURE, *sets, "--snapshots", "2e-6", "--watch")
    assert outcome["state"] == "SUCCEEDED"
    assert outcome["result"]["state_digest"] == digest_of(kerf_sim, FRACTURE, *sets)
    listed = job(kerf, remote_server, outcome["job_id"])
    assert listed["worker"] == "lab-pc-1" and listed["attempts"] == 1
    [row] = json.loads(kerf(remote_server, "query", "--json").stdout)
    assert row["host"] == "lab-pc-1"
    record = tmp_path / "remote.h5"
    assert kerf(remote_server, "download", outcome["job_id"], "--out", str(record)).returncode == 0
    with h5py.File(record, "r") as f:
        assert f.attrs["format"] == "kerf-run"
        assert f["result"].attrs["state_digest"] == outcome["result"]["state_digest"]
        assert int(f["snapshots"].attrs["count"]) >= 5

    # Two slots run two jobs at once, each to its own bits.
    ids = [submit(kerf, remote_server, FLUID, "--set", "run.sim_time_s=2e-5", "--set", f"seed={s}")["job_id"]
           for s in (52, 53)]
    for job_id, seed in zip(ids, (52, 53)):
        done = json.loads(kerf(remote_server, "watch", job_id, "--json").stdout)
        assert done["state"] == "SUCCEEDED", done
        assert done["result"]["state_digest"] == digest_of(kerf_sim, FLUID, "--set", "run.sim_time_s=2e-5",
                                                           "--set", f"seed={seed}")
    # Idle, both slots wait in a long poll (20 s each) on the server; a stop cancels them, so
    # the worker is gone well before a poll would have ended.
    assert worker.stop(timeout=10) == 0


def test_a_killed_workers_job_is_finished_by_another(remote_server, workers, kerf, kerf_sim):
    lost = workers("doomed")
    sets = ["--set", "run.sim_time_s=2e-4", "--set", "seed=54", "--set", "output.progress_interval_s=0.1"]
    job_id = submit(kerf, remote_server, FLUID, *sets)["job_id"]
    wait_for(lambda: job(kerf, remote_server, job_id)["progress"]["steps"] > 0, what="the first worker's progress")
    lost.kill()  # no goodbye: only the lease timeout (3 s) tells the server
    wait_for(lambda: job(kerf, remote_server, job_id)["state"] == "QUEUED", what="the lease to expire")
    workers("rescuer")
    done = json.loads(kerf(remote_server, "watch", job_id, "--json").stdout)
    assert done["state"] == "SUCCEEDED"
    assert done["result"]["state_digest"] == digest_of(kerf_sim, FLUID, *sets)
    finished = job(kerf, remote_server, job_id)
    assert finished["attempts"] == 2 and finished["worker"] == "rescuer"
    assert "the lease of worker doomed expired" in (remote_server.work / "server.log").read_text()


def test_a_cancel_ends_a_remote_job_at_once_and_the_worker_drops_it(remote_server, workers, kerf):
    worker = workers("steady")
    long = ["--set", "run.sim_time_s=0.05", "--set", "output.progress_interval_s=0.1",
            "--set", "output.snapshot_interval_s=1e-4"]
    first = submit(kerf, remote_server, FLUID, *long, "--set", "seed=55")["job_id"]
    wait_for(lambda: job(kerf, remote_server, first)["state"] == "RUNNING", what="the job to start")
    cancelled = kerf(remote_server, "cancel", first)  # answered at once, not after the worker's next report
    assert "CANCELLED" in cancelled.stdout, (cancelled.stdout, cancelled.stderr)
    assert job(kerf, remote_server, first)["state"] == "CANCELLED"
    # The worker's next report is refused: it drops the run and takes the next job.
    wait_for(lambda: f"{first}: dropped (the lease is no longer held" in worker.log.read_text(),
             timeout_s=30, what="the worker to drop the cancelled run")
    second = submit(kerf, remote_server, FLUID, "--set", "run.sim_time_s=2e-6", "--set", "seed=58", "--watch")
    assert second["state"] == "SUCCEEDED" and job(kerf, remote_server, second["job_id"])["worker"] == "steady"


def test_a_stopped_workers_job_goes_on_from_its_checkpoint_on_the_next(remote_server, workers, kerf, kerf_sim,
                                                                        tmp_path):
    import h5py
    import numpy as np

    worker = workers("leaving")
    sets = ["--set", "run.sim_time_s=2e-4", "--set", "seed=56", "--set", "output.progress_interval_s=0.1"]
    job_id = submit(kerf, remote_server, FLUID, *sets)["job_id"]
    wait_for(lambda: job(kerf, remote_server, job_id)["progress"]["steps"] > 0, what="the job to run")
    assert worker.stop() == 0  # SIGTERM: the run stops, and its record, with a checkpoint, goes back
    back = job(kerf, remote_server, job_id)
    assert back["state"] == "QUEUED" and back["attempts"] == 1, back
    assert "stopping; running jobs go back" in worker.log.read_text()

    successor = workers("arriving")
    done = json.loads(kerf(remote_server, "watch", job_id, "--json").stdout)
    assert done["state"] == "SUCCEEDED", done
    assert job(kerf, remote_server, job_id)["attempts"] == 2
    assert "goes on from the checkpoint at t = " in successor.log.read_text()
    # Resumed, to the bits of the run never stopped; its record holds the whole run from t = 0.
    assert done["result"]["state_digest"] == digest_of(kerf_sim, FLUID, *sets)
    record = tmp_path / "resumed.h5"
    assert kerf(remote_server, "download", job_id, "--out", str(record)).returncode == 0
    with h5py.File(record, "r") as f:
        t = np.asarray(f["time_series/t"][()])
    assert t[0] < 1e-6 and np.all(np.diff(t) > 0) and t[-1] == pytest.approx(2e-4, rel=1e-3)


def test_a_worker_with_max_jobs_exits_after_them(remote_server, workers, kerf):
    worker = workers("batch", "--max-jobs", "1")
    outcome = submit(kerf, remote_server, FLUID, "--set", "run.sim_time_s=2e-6", "--set", "seed=57", "--watch")
    assert outcome["state"] == "SUCCEEDED"
    assert worker.proc.wait(timeout=60) == 0


def test_a_worker_without_a_server_waits_and_bad_options_are_named(tmp_path):
    class Nowhere:
        address = "127.0.0.1:1"  # nothing listens there

    w = Worker(Nowhere(), "patient", tmp_path)
    wait_for(lambda: "asking again every 2 s" in w.log.read_text(), timeout_s=30, what="the unreachable line")
    assert w.proc.poll() is None  # it waits for the server to come
    assert w.stop() == 0
    for flag, value, allowed in (("--slots", "0", "a whole number in [1, 256]"), ("--server", "nowhere", "HOST:PORT"),
                                 ("--max-jobs", "-1", "a whole number >= 0 (0: no limit)")):
        run = subprocess.run([binary("KERF_WORKER_BIN"), flag, value], capture_output=True, text=True, timeout=30)
        assert run.returncode == 2
        assert run.stderr.splitlines()[0] == f"kerf-worker: {flag} {value}: not a valid value; it takes {allowed}"
        joined = subprocess.run([binary("KERF_WORKER_BIN"), f"{flag}={value}"], capture_output=True, text=True, timeout=30)
        assert joined.returncode == 2 and joined.stderr.splitlines()[0] == run.stderr.splitlines()[0]
    # KERF_SERVER names the server, as for the clients; a bad one is refused by its name.
    env = {**os.environ, "KERF_SERVER": "nowhere"}
    run = subprocess.run([binary("KERF_WORKER_BIN")], capture_output=True, text=True, timeout=30, env=env)
    assert run.returncode == 2
    assert run.stderr.splitlines()[0] == "kerf-worker: KERF_SERVER=nowhere: not a valid value; it takes HOST:PORT"
