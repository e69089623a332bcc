"""A real server attacked as a client, a browser and a worker would: malformed and oversized HTTP
requests, path traversal in every route (percent-encoded too), slow clients, a burst of submits,
forged leases and uploads, an upload past what its scene can produce, a crafted checkpoint. After
all of it the server still answers its health check, runs a new job to kerf-sim's digest, and
has lost no job it had accepted."""
import concurrent.futures
import json
import socket
import subprocess
import time

import grpc
import h5py
import numpy as np
import pytest

import kerf
from kerf import errors
from kerf.v1 import service_pb2, worker_pb2

from conftest import SCENES, token
from server_process import binary
from test_forged_worker import FakeWorker, kerf_sim_run

FLUID = str(SCENES / "fluid_only.json")


@pytest.fixture
def target(make_server, token_file):
    return make_server(workers=0, extra=["--token-file", str(token_file), "--worker-listen", "127.0.0.1:0",
                                         "--http", "127.0.0.1:0", "--max-queue", "20"]).start()


def raw_http(server, payload, timeout=20):
    """The whole answer to bytes sent as they are."""
    host, port = server.http.rsplit(":", 1)
    with socket.create_connection((host, int(port)), timeout=timeout) as s:
        s.sendall(payload)
        chunks = []
        while True:
            try:
                chunk = s.recv(65536)
            except (ConnectionResetError, socket.timeout):
                break
            if not chunk:
                break
            chunks.append(chunk)
    return b"".join(chunks)


def status_of(answer):
    return int(answer.split(b" ", 2)[1]) if answer.startswith(b"HTTP/1.1 ") else None


def bearer(name):
    return f"Authorization: Bearer {token(name)}\r\n".encode()


def test_the_server_survives_its_attackers_and_loses_nothing(target, tmp_path):
    path = tmp_path / "alice.token"
    path.write_text(token("alice"))
    alice = kerf.Client(target.address, token_file=str(path))
    accepted = [alice.submit(FLUID, {"run.sim_time_s": 2e-6, "seed": 800 + i}).id for i in range(3)]

    # Malformed and oversized HTTP.
    for payload, expected in (
            (b"\x16\x03\x01\x02\x00garbage\r\n\r\n", 400),
            (b"GET / HTTP/9.9\r\n\r\n", 400),
            (b"GET /" + b"a" * 20000 + b" HTTP/1.1\r\n\r\n", 431),
            (b"GET / HTTP/1.1\r\n" + b"X: y\r\n" * 3000 + b"\r\n", 431),
            (b"POST /api/jobs HTTP/1.1\r\n" + bearer("alice") + b"Content-Length: 99999999\r\n\r\n", 413),
            (b"POST /api/jobs HTTP/1.1\r\n" + bearer("alice") + b"Transfer-Encoding: chunked\r\n\r\n", 501),
            (b"POST /api/jobs HTTP/1.1\r\n" + bearer("alice") + b"\r\n", 411),
            (b"POST /api/jobs HTTP/1.1\r\n" + bearer("alice") + b"Content-Length: 5\r\n\r\n{{{{{", 400),
            (b"GET /api/jobs HTTP/1.1\r\nAuthorization: Bearer " + b"x" * 10000 + b"\r\n\r\n", 401)):
        answer = raw_http(target, payload)
        assert status_of(answer) == expected, (payload[:60], answer[:200])

    # Path traversal, in every route, plain and percent-encoded: nothing outside is served.
    routes = ["/", "/scenes/", "/api/jobs/", "/api/jobs/X/snapshot?index=", "/api/jobs/X/time_series?max_points=",
              "/api/jobs/X/result", "/api/jobs/X/events"]
    for route in routes:
        for evil in ("../../../../etc/passwd", "%2e%2e%2f%2e%2e%2fetc%2fpasswd", "..%2f..%2f..%2fetc/passwd",
                     "%252e%252e/etc/passwd", "job-1/../../kerf.db"):
            where = route.replace("X", evil) if "X" in route else route + evil
            answer = raw_http(target, f"GET {where} HTTP/1.1\r\n".encode() + bearer("viewer") + b"\r\n")
            assert status_of(answer) in (400, 404), (where, answer[:200])
            assert b"root:" not in answer and b"SQLite format" not in answer

    # Slow clients: a head that trickles in is cut off; meanwhile a page load is answered.
    host, port = target.http.rsplit(":", 1)
    slow = [socket.create_connection((host, int(port)), timeout=30) for _ in range(10)]
    for s in slow:
        s.sendall(b"GET /api/jobs HTTP/1.1\r\n")
    assert status_of(raw_http(target, b"GET /healthz HTTP/1.1\r\n\r\n")) == 200
    for s in slow:
        s.close()

    # A burst of submits: each is answered, a full queue politely.
    def burst(i):
        try:
            return alice.submit(FLUID, {"run.sim_time_s": 2e-6, "seed": 900 + i}).id
        except errors.ResourceExhausted:
            return None

    with concurrent.futures.ThreadPoolExecutor(16) as pool:
        burst_ids = [i for i in pool.map(burst, range(30)) if i]
    assert len(burst_ids) == 17  # the queue holds 20, three were there before; the rest are told it is full
    accepted += burst_ids

    # Forged leases: no token, a client's token, a made-up lease id.
    fake = FakeWorker(target)
    stub = fake.stub
    for metadata, code in (([], grpc.StatusCode.UNAUTHENTICATED),
                           ([("authorization", f"Bearer {token('alice')}")], grpc.StatusCode.PERMISSION_DENIED)):
        with pytest.raises(grpc.RpcError) as refused:
            stub.Lease(worker_pb2.LeaseRequest(worker="x", wait_s=0), metadata=metadata, timeout=10)
        assert refused.value.code() == code
    for call, request in ((stub.Report, worker_pb2.ReportRequest(lease_id="lease-" + "0" * 32)),
                          (stub.UploadRecord, worker_pb2.RecordChunk(lease_id="lease-" + "0" * 32, data=b"x")),
                          (stub.Complete, worker_pb2.CompleteRequest(lease_id="lease-" + "0" * 32))):
        with pytest.raises(grpc.RpcError) as refused:
            call(request, metadata=fake.metadata, timeout=10)
        assert refused.value.code() == grpc.StatusCode.FAILED_PRECONDITION

    # An upload past what its scene can produce is refused; the job goes back to the queue when
    # the lease is dropped, and is not lost.
    lease = fake.lease()
    given_up = lease.job.job_id
    chunk = b"\0" * (512 * 1024 - 64)
    with pytest.raises(grpc.RpcError) as refused:
        offset = 0
        while True:
            stub.UploadRecord(worker_pb2.RecordChunk(lease_id=lease.lease_id, offset=offset, data=chunk),
                              metadata=fake.metadata, timeout=30)
            offset += len(chunk)
    assert refused.value.code() == grpc.StatusCode.RESOURCE_EXHAUSTED and "more than this job's scene" in \
        refused.value.details()
    stub.Complete(worker_pb2.CompleteRequest(lease_id=lease.lease_id, failure="given up"), metadata=fake.metadata,
                  timeout=30)

    # A crafted checkpoint: a genuine record of the leased job's scene whose checkpoint claims
    # 2^60 coordinates.
    lease = fake.lease()
    crafted_job = lease.job.job_id
    record, result = kerf_sim_run(tmp_path, lease.job.scene.seed)
    crafted = tmp_path / "crafted.h5"
    crafted.write_bytes(record)
    with h5py.File(crafted, "r+") as f:
        checkpoint = np.array(f["checkpoint"][()], dtype=np.uint8)
        checkpoint[36:44] = np.frombuffer((2 ** 60).to_bytes(8, "little"), dtype=np.uint8)
        f["checkpoint"][...] = checkpoint
    assert fake.complete(lease, crafted.read_bytes(), result).state == service_pb2.JobState.FAILED
    assert "cannot restore" in alice.job(crafted_job).error, alice.job(crafted_job).error

    # After all of it: healthy, every accepted job still known, and a new job runs to kerf-sim's bits.
    assert status_of(raw_http(target, b"GET /healthz HTTP/1.1\r\n\r\n")) == 200
    states = {job_id: alice.job(job_id).state for job_id in accepted}
    assert set(states.values()) <= {"QUEUED", "FAILED", "SUCCEEDED"}, states
    worker = subprocess.Popen([binary("KERF_WORKER_BIN"), "--server", target.worker_address, "--slots", "2",
                               "--scratch", str(tmp_path / "w")], env={"KERF_TOKEN": token("rack-1")},
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        fresh = alice.submit(FLUID, {"run.sim_time_s": 2e-6, "seed": 999}, priority=10)
        assert fresh.wait().state == "SUCCEEDED"
        expected = subprocess.run([binary("KERF_SIM"), "run", FLUID, "--set", "run.sim_time_s=2e-6", "--set",
                                   "seed=999", "--json"], capture_output=True, text=True, check=True)
        assert fresh.result()["state_digest"] == json.loads(expected.stdout)["state_digest"]
        deadline = time.time() + 300
        while not all(alice.job(j).done for j in accepted):
            assert time.time() < deadline, "the accepted jobs did not all end"
            time.sleep(0.2)
    finally:
        worker.terminate()
        worker.wait(timeout=60)
    ends = {job_id: alice.job(job_id).state for job_id in accepted}
    assert all(state == ("FAILED" if job_id in (given_up, crafted_job) else "SUCCEEDED")
               for job_id, state in ends.items()), ends
    alice.close()
