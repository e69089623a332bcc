"""--verify-fraction: a remote result that passed the record check is run again on the server's
own executor before it is believed. A worker's genuine result is confirmed (the job succeeds
with the server's digest); a worker that fabricates a consistent final state (its record's
checkpoint altered by one bit, its result made to match) passes the record check, is caught by
the server's own run, fails its job and is leased nothing more."""
import shutil
import subprocess
import time

import grpc
import h5py
import numpy as np
import pytest
from google.protobuf import json_format

import kerf
from kerf.v1 import run_pb2, service_pb2

from conftest import SCENES, token
from server_process import binary
from test_forged_worker import FakeWorker, kerf_sim_run

FLUID = str(SCENES / "fluid_only.json")
LONG = {"run.sim_time_s": 0.05, "output.snapshot_interval_s": 1e-4}
# Where the first coordinate of the first body lies in a run checkpoint: the world's size
# (8 bytes), then the world's magic (8), version (4), time (8), steps (8) and q's length (8).
FIRST_COORDINATE = 44


@pytest.fixture
def verifying(make_server, token_file):
    return make_server(workers=1, extra=["--token-file", str(token_file), "--worker-listen", "127.0.0.1:0",
                                         "--verify-fraction", "1"]).start()


def wait_for(job, state, timeout=120):
    deadline = time.time() + timeout
    while job.refresh().state != state:
        assert time.time() < deadline, f"{job} never reached {state}"
        time.sleep(0.05)
    return job


def fabricated(tmp_path, seed):
    """A record of the scene whose final state is one bit off the true one, and the result that
    state gives: consistent, and false."""
    genuine = tmp_path / f"genuine-{seed}.h5"
    subprocess.run([binary("KERF_SIM"), "run", FLUID, "--set", "run.sim_time_s=2e-6", "--set", f"seed={seed}",
                    "--out", str(genuine)], capture_output=True, check=True)
    forged = tmp_path / f"forged-{seed}.h5"
    shutil.copy(genuine, forged)
    with h5py.File(forged, "r+") as f:
        checkpoint = np.array(f["checkpoint"][()], dtype=np.uint8)
        checkpoint[FIRST_COORDINATE] ^= 1
        f["checkpoint"][...] = checkpoint
    resumed = subprocess.run([binary("KERF_SIM"), "run", "--resume", str(forged), "--out", str(tmp_path / "x.h5"),
                              "--json"], capture_output=True, text=True, check=True)
    return forged.read_bytes(), json_format.Parse(resumed.stdout, run_pb2.RunResult(), ignore_unknown_fields=True)


def test_the_server_runs_a_worker_result_again_and_bars_a_worker_that_lied(verifying, tmp_path):
    path = tmp_path / "alice.token"
    path.write_text(token("alice"))
    fake = FakeWorker(verifying)
    with kerf.Client(verifying.address, token_file=str(path)) as alice:
        # The server's own executor is busy, so the fake worker gets the job.
        busy = wait_for(alice.submit(FLUID, {**LONG, "seed": 600}), "RUNNING")
        job = alice.submit(FLUID, {"run.sim_time_s": 2e-6, "seed": 601})
        record, result = kerf_sim_run(tmp_path, 601)
        assert fake.complete(fake.lease(), record, result).state == service_pb2.JobState.QUEUED  # to be checked
        assert job.refresh().message.verify_digest == result.state_digest
        busy.cancel()
        done = wait_for(job, "SUCCEEDED")
        assert done.message.verify_worker == "rack-1 (fake/1)"
        assert done.result()["state_digest"] == result.state_digest

        busy = wait_for(alice.submit(FLUID, {**LONG, "seed": 602}), "RUNNING")
        lie = alice.submit(FLUID, {"run.sim_time_s": 2e-6, "seed": 603})
        forged_record, forged_result = fabricated(tmp_path, 603)
        assert forged_result.state_digest != kerf_sim_run(tmp_path, 603)[1].state_digest
        # Consistent: the record check lets it through to the server's own run.
        assert fake.complete(fake.lease(), forged_record, forged_result).state == service_pb2.JobState.QUEUED
        busy.cancel()
        failed = wait_for(lie, "FAILED")
        assert "reported the state digest " + forged_result.state_digest in failed.error, failed.error
        assert not alice.submit(FLUID, {"run.sim_time_s": 2e-6, "seed": 603}).cached  # nothing was kept
        with pytest.raises(grpc.RpcError) as barred:
            fake.lease()
        assert barred.value.code() == grpc.StatusCode.PERMISSION_DENIED and "no more jobs" in barred.value.details()


def test_verification_needs_the_server_to_run_jobs(tmp_path, token_file):
    run = subprocess.run([binary("KERF_SERVER_BIN"), "--token-file", str(token_file), "--db", str(tmp_path / "v.db"),
                          "--workers", "0", "--verify-fraction", "0.1"], capture_output=True, text=True, timeout=60)
    assert run.returncode == 2 and "--workers 1 or more" in run.stderr, run
