"""A worker's word is checked: a fake worker with a real worker token leases jobs and completes
them with a genuine kerf-sim record and its own result (accepted, and a later submit of the same
scene is a cache hit), with a result made up over a genuine record, with the record of another
scene, and with bytes that are no record (each refused: the job fails saying why, and nothing is
cached). The server goes on running jobs to kerf-sim's digest."""
import json
import subprocess

import grpc
import pytest
from google.protobuf import json_format

import kerf
from kerf.v1 import run_pb2, service_pb2, worker_pb2, worker_pb2_grpc

from conftest import SCENES, token
from server_process import binary

FLUID = str(SCENES / "fluid_only.json")
CHUNK = 256 * 1024


@pytest.fixture
def remote_only(make_server, token_file):
    return make_server(workers=0, extra=["--token-file", str(token_file), "--worker-listen", "127.0.0.1:0"]).start()


def kerf_sim_run(tmp_path, seed):
    """A genuine record and result of the short fluid scene with `seed`."""
    record = tmp_path / f"genuine-{seed}.h5"
    run = subprocess.run([binary("KERF_SIM"), "run", FLUID, "--set", "run.sim_time_s=2e-6", "--set", f"seed={seed}",
                          "--out", str(record), "--json"], capture_output=True, text=True, check=True)
    result = json_format.Parse(run.stdout, run_pb2.RunResult(), ignore_unknown_fields=True)
    return record.read_bytes(), result


class FakeWorker:
    def __init__(self, server):
        self.stub = worker_pb2_grpc.WorkerServiceStub(grpc.insecure_channel(server.worker_address))
        self.metadata = [("authorization", f"Bearer {token('rack-1')}")]

    def lease(self):
        answer = self.stub.Lease(worker_pb2.LeaseRequest(worker="fake/1", wait_s=10), metadata=self.metadata, timeout=30)
        assert answer.lease_id, "no job was leased"
        return answer

    def complete(self, lease, record, result):
        for offset in range(0, len(record), CHUNK):
            self.stub.UploadRecord(worker_pb2.RecordChunk(lease_id=lease.lease_id, offset=offset,
                                                          data=record[offset:offset + CHUNK]),
                                   metadata=self.metadata, timeout=30)
        return self.stub.Complete(worker_pb2.CompleteRequest(lease_id=lease.lease_id, result=result,
                                                             record_bytes=len(record)),
                                  metadata=self.metadata, timeout=60).job


def test_a_result_the_record_does_not_hold_is_refused_and_never_cached(remote_only, tmp_path):
    path = tmp_path / "alice.token"
    path.write_text(token("alice"))
    fake = FakeWorker(remote_only)
    genuine_record, genuine_result = kerf_sim_run(tmp_path, 501)
    other_record, other_result = kerf_sim_run(tmp_path, 502)
    with kerf.Client(remote_only.address, token_file=str(path)) as alice:
        # Made-up numbers over a genuine record: refused, naming a field that differs.
        job = alice.submit(FLUID, {"run.sim_time_s": 2e-6, "seed": 501})
        forged = run_pb2.RunResult()
        forged.CopyFrom(genuine_result)
        forged.removal_rate_m_per_s = 1.0
        assert fake.complete(fake.lease(), genuine_record, forged).state == service_pb2.JobState.FAILED
        failed = alice.job(job.id)
        assert failed.state == "FAILED" and "refused" in failed.error and "removal_rate_m_per_s" in failed.error, \
            failed.error
        # Nothing was cached: the same scene is queued again, not answered.
        again = alice.submit(FLUID, {"run.sim_time_s": 2e-6, "seed": 501})
        assert not again.cached and again.state == "QUEUED"

        # The record of another scene, with that scene's own honest result.
        fake.complete(fake.lease(), other_record, other_result)
        assert alice.job(again.id).state == "FAILED" and "another scene" in alice.job(again.id).error

        # Bytes that are no record.
        third = alice.submit(FLUID, {"run.sim_time_s": 2e-6, "seed": 501})
        fake.complete(fake.lease(), b"\x89HDF\r\n\x1a\n" + b"\0" * 4096, genuine_result)
        assert alice.job(third.id).state == "FAILED" and "does not read back" in alice.job(third.id).error

        # The genuine record with its genuine result is accepted and cached.
        fourth = alice.submit(FLUID, {"run.sim_time_s": 2e-6, "seed": 501})
        assert fake.complete(fake.lease(), genuine_record, genuine_result).state == service_pb2.JobState.SUCCEEDED
        assert alice.job(fourth.id).state == "SUCCEEDED"
        assert fourth.result()["state_digest"] == genuine_result.state_digest
        hit = alice.submit(FLUID, {"run.sim_time_s": 2e-6, "seed": 501})
        assert hit.cached and hit.state == "SUCCEEDED"
    log = (tmp_path / "server.log").read_text()
    assert log.count("the result of worker rack-1 (fake/1) is refused") == 3
