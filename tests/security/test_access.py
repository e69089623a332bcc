"""Who may do what on a kerf-server with a token file: over gRPC (the Python client, the C++
CLI, a kerf-worker) and over HTTP (the dashboard's sign-in, submit and cancel). Each refusal is
the right code, names no token, and is logged; the server goes on serving."""
import http.client
import json
import os
import subprocess

import grpc
import pytest

import kerf
from kerf import errors
from kerf.v1 import service_pb2, worker_pb2, worker_pb2_grpc

from conftest import SCENES, TOKENS, token
from server_process import binary

FLUID = str(SCENES / "fluid_only.json")
SHORT = {"run.sim_time_s": 2e-6}


@pytest.fixture
def secured(make_server, token_file):
    return make_server(workers=1, extra=["--token-file", str(token_file), "--http", "127.0.0.1:0"]).start()


def client_of(server, tmp_path, name=None, secret=None):
    """A Python client with `name`'s token (or the text `secret`, or none)."""
    if name is None and secret is None:
        return kerf.Client(server.address)
    path = tmp_path / f"{name or 'guess'}.token"
    path.write_text((secret or token(name)) + "\n")
    return kerf.Client(server.address, token_file=str(path))


def code_of(call):
    with pytest.raises(errors.KerfError) as refused:
        call()
    return refused.value.code.name


def test_an_open_server_binds_loopback_only(make_server, tmp_path):
    for option in (["--listen", "0.0.0.0:0"], ["--http", "0.0.0.0:0"], ["--worker-listen", "[::]:0"]):
        run = subprocess.run([binary("KERF_SERVER_BIN"), "--db", str(tmp_path / "open.db"), "--data-dir",
                              str(tmp_path / "open-data"), "--workers", "0", *option],
                             capture_output=True, text=True, timeout=60)
        assert run.returncode == 2, run
        assert f"{option[0]} {option[1]}: not a loopback address" in run.stderr and "--token-file" in run.stderr


def test_a_token_file_every_user_can_read_is_refused(tmp_path, token_file):
    os.chmod(token_file, 0o644)
    run = subprocess.run([binary("KERF_SERVER_BIN"), "--token-file", str(token_file), "--db", str(tmp_path / "t.db")],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 2 and "chmod 600" in run.stderr, run


def test_grpc_calls_need_a_token_of_a_role_that_allows_them(secured, tmp_path):
    with client_of(secured, tmp_path) as nobody:
        assert code_of(lambda: nobody.jobs()) == "UNAUTHENTICATED"
    guess = "alice-7f3a9c1e5b2d4f60a8e2"  # one character from alice's
    with client_of(secured, tmp_path, secret=guess) as guesser:
        assert code_of(lambda: guesser.jobs()) == "UNAUTHENTICATED"
    with client_of(secured, tmp_path, "viewer") as viewer:
        assert viewer.jobs() == []
        assert code_of(lambda: viewer.submit(FLUID, SHORT)) == "PERMISSION_DENIED"
    with client_of(secured, tmp_path, "rack-1") as worker_token:
        assert code_of(lambda: worker_token.jobs()) == "PERMISSION_DENIED"  # a worker reads nothing

    with client_of(secured, tmp_path, "alice") as alice:
        job = alice.submit(FLUID, {**SHORT, "seed": 301})
        assert job.wait().state == "SUCCEEDED"
        assert alice.job(job.id).owner == "alice"
    log = (tmp_path / "server.log").read_text()
    assert "refused List from" in log and "refused Submit from" in log
    assert guess not in log and token("viewer") not in log


def test_a_submit_token_cancels_its_own_jobs_only(secured, tmp_path):
    long_run = {"run.sim_time_s": 0.05, "output.snapshot_interval_s": 1e-4, "seed": 302}
    with client_of(secured, tmp_path, "alice") as alice, client_of(secured, tmp_path, "bob") as bob:
        job = alice.submit(FLUID, long_run)
        with pytest.raises(errors.NotAllowed) as refused:
            bob.job(job.id).cancel()
        error = refused.value
        assert error.code.name == "PERMISSION_DENIED" and "'alice'" in error.message
        assert alice.job(job.id).state in ("QUEUED", "RUNNING")
        assert alice.job(job.id).cancel().state == "CANCELLED"


def test_a_client_token_cannot_lease_and_a_worker_token_can(make_server, token_file, tmp_path):
    server = make_server(workers=0, extra=["--token-file", str(token_file), "--worker-listen", "127.0.0.1:0"]).start()
    assert server.worker_address

    def lease(address, name):
        stub = worker_pb2_grpc.WorkerServiceStub(grpc.insecure_channel(address))
        metadata = [("authorization", f"Bearer {token(name)}")] if name else []
        return stub.Lease(worker_pb2.LeaseRequest(worker="forged/1", wait_s=0), metadata=metadata, timeout=30)

    for name, expected in (("alice", grpc.StatusCode.PERMISSION_DENIED), (None, grpc.StatusCode.UNAUTHENTICATED)):
        with pytest.raises(grpc.RpcError) as refused:
            lease(server.worker_address, name)
        assert refused.value.code() == expected
    # The WorkerService is on its own port only.
    with pytest.raises(grpc.RpcError) as absent:
        lease(server.address, "rack-1")
    assert absent.value.code() == grpc.StatusCode.UNIMPLEMENTED
    assert lease(server.worker_address, "rack-1").lease_id == ""  # nothing queued: no lease, no error

    # A real worker with the worker token runs alice's job to kerf-sim's bits.
    with client_of(server, tmp_path, "alice") as alice:
        job = alice.submit(FLUID, {**SHORT, "seed": 303})
        worker = subprocess.Popen(
            [binary("KERF_WORKER_BIN"), "--server", server.worker_address, "--name", "node-a", "--max-jobs", "1",
             "--scratch", str(tmp_path / "scratch")],
            env={**os.environ, "KERF_TOKEN": token("rack-1")}, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
            text=True)
        done = job.wait()
        assert done.state == "SUCCEEDED", done.error
        assert done.worker == "rack-1 (node-a)"  # the token's name is the server's word
        assert worker.wait(timeout=60) == 0
        expected = subprocess.run([binary("KERF_SIM"), "run", FLUID, "--set", "run.sim_time_s=2e-6", "--set",
                                   "seed=303", "--json"], capture_output=True, text=True, check=True)
        assert done.result()["state_digest"] == json.loads(expected.stdout)["state_digest"]

    # A worker with a client's token is told so once and exits 2, rather than ask for ever.
    refused = subprocess.run(
        [binary("KERF_WORKER_BIN"), "--server", server.worker_address, "--scratch", str(tmp_path / "scratch2")],
        env={**os.environ, "KERF_TOKEN": token("bob")}, capture_output=True, text=True, timeout=60)
    assert refused.returncode == 2 and "refuses this worker" in refused.stderr, refused


def test_the_cli_sends_its_token_and_says_when_it_has_none(secured, kerf_cli, tmp_path):
    bare = kerf_cli(secured.address, "list")
    assert bare.returncode == 9 and "UNAUTHENTICATED" in bare.stderr, bare
    assert kerf_cli(secured.address, "list", env={"KERF_TOKEN": token("viewer")}).returncode == 0
    path = tmp_path / "alice.token"
    path.write_text(token("alice") + "\n")
    submitted = kerf_cli(secured.address, "--token-file", str(path), "submit", FLUID, "--set", "run.sim_time_s=2e-6",
                         "--set", "seed=304", "--watch", "--json")
    assert submitted.returncode == 0, submitted.stderr
    denied = kerf_cli(secured.address, "submit", FLUID, env={"KERF_TOKEN_FILE": str(path.with_name("viewer.token"))})
    assert denied.returncode == 2 and "KERF_TOKEN_FILE" in denied.stderr  # a file that is not there is named
    (tmp_path / "viewer.token").write_text(token("viewer"))
    denied = kerf_cli(secured.address, "submit", FLUID, env={"KERF_TOKEN_FILE": str(tmp_path / "viewer.token")})
    assert denied.returncode == 9 and "PERMISSION_DENIED" in denied.stderr, denied


# --- HTTP -----------------------------------------------------------------------------------

def request(server, method, path, body=None, headers=None):
    """(status, headers, parsed JSON body or text) of one HTTP request."""
    connection = http.client.HTTPConnection(server.http, timeout=60)
    data = json.dumps(body).encode() if isinstance(body, (dict, list)) else body
    connection.request(method, path, body=data, headers={**({"Content-Type": "application/json"} if data else {}),
                                                          **(headers or {})})
    answer = connection.getresponse()
    raw = answer.read()
    connection.close()
    try:
        parsed = json.loads(raw)
    except ValueError:
        parsed = raw.decode(errors="replace")
    return answer.status, answer.headers, parsed


def sign_in(server, name):
    status, headers, body = request(server, "POST", "/api/session", {"token": token(name)})
    assert status == 200 and body["name"] == name and body["role"] == TOKENS[name][0], body
    cookie = headers["Set-Cookie"]
    assert "HttpOnly" in cookie and "SameSite=Strict" in cookie and token(name) not in cookie
    return cookie.split(";")[0]  # kerf_session=...


def test_the_dashboard_api_needs_a_token_or_a_session(secured):
    assert request(secured, "GET", "/healthz")[0] == 200
    assert request(secured, "GET", "/")[0] == 200  # the page itself holds no data
    status, headers, body = request(secured, "GET", "/api/jobs")
    assert status == 401 and headers["WWW-Authenticate"] == "Bearer" and "token" in body["error"]
    assert request(secured, "GET", "/api/jobs", headers={"Authorization": "Bearer " + token("viewer")})[0] == 200
    assert request(secured, "GET", "/api/jobs", headers={"Authorization": "Bearer " + token("rack-1")})[0] == 403
    assert request(secured, "POST", "/api/session", {"token": "nobody-0123456789abcdef"})[0] == 401
    assert request(secured, "POST", "/api/session", {"token": token("rack-1")})[0] == 401  # no dashboard for workers

    viewer = sign_in(secured, "viewer")
    assert request(secured, "GET", "/api/session", headers={"Cookie": viewer})[2]["name"] == "viewer"
    assert "reference" in request(secured, "GET", "/api/scenes", headers={"Cookie": viewer})[2]["scenes"]
    status, _, body = request(secured, "POST", "/api/jobs", {"scene": "fluid_only"}, headers={"Cookie": viewer})
    assert status == 403 and "role read" in body["error"]
    # Signed out, the cookie opens nothing.
    status, headers, _ = request(secured, "DELETE", "/api/session", headers={"Cookie": viewer})
    assert status == 200 and "Max-Age=0" in headers["Set-Cookie"]
    assert request(secured, "GET", "/api/jobs", headers={"Cookie": viewer})[0] == 401


def test_a_signed_in_submitter_submits_and_cancels_from_the_dashboard(secured):
    alice = sign_in(secured, "alice")
    status, _, job = request(secured, "POST", "/api/jobs",
                             {"scene": "fluid_only", "overrides": ["run.sim_time_s=0.05", "output.snapshot_interval_s=1e-4", "seed=305"],
                              "labels": {"from": "dashboard"}}, headers={"Cookie": alice})
    assert status == 200, job
    assert job["owner"] == "alice" and job["labels"] == {"from": "dashboard"}
    assert job["scene"]["run"]["sim_time_s"] == 0.05

    # Another site's page cannot use alice's session, even if the browser sent the cookie.
    status, _, body = request(secured, "POST", f"/api/jobs/{job['job_id']}/cancel", b"",
                              headers={"Cookie": alice, "Origin": "http://evil.example"})
    assert status == 403 and "another site" in body["error"]
    bob = sign_in(secured, "bob")
    status, _, body = request(secured, "POST", f"/api/jobs/{job['job_id']}/cancel", b"", headers={"Cookie": bob})
    assert status == 403 and "'alice'" in body["error"]
    status, _, cancelled = request(secured, "POST", f"/api/jobs/{job['job_id']}/cancel", b"",
                                   headers={"Cookie": alice, "Origin": f"http://{secured.http}"})
    assert status == 200 and cancelled["state"] == "CANCELLED", cancelled

    # A bad scene is the server's usual 400, naming the field.
    status, _, body = request(secured, "POST", "/api/jobs", {"scene": "fluid_only", "overrides": ["wire.speed_m_per_s=-1"]},
                              headers={"Cookie": alice})
    assert status == 400 and "wire.speed_m_per_s" in body["error"]
    status, _, body = request(secured, "POST", "/api/jobs", {"scene": "../../etc/passwd"}, headers={"Cookie": alice})
    assert status == 404 and "not one of this server's" in body["error"]
