"""kerf-server over TLS (--tls-cert, --tls-key), with a CA made by the test: the Python client,
the C++ CLI and a kerf-worker that trust the CA get through, with their tokens; a client that
does not, or speaks plain TCP, does not; the dashboard is served over HTTPS with a Secure
session cookie."""
import http.client
import json
import ssl
import subprocess

import pytest

import kerf
from kerf import errors

from conftest import SCENES, token
from server_process import binary

FLUID = str(SCENES / "fluid_only.json")


@pytest.fixture
def tls_server(make_server, token_file, tls_files):
    ca, cert, key, _ = tls_files
    return make_server(workers=1, extra=["--token-file", str(token_file), "--tls-cert", str(cert), "--tls-key", str(key),
                                         "--http", "127.0.0.1:0"]).start()


def write_token(tmp_path, name):
    path = tmp_path / f"{name}.token"
    path.write_text(token(name) + "\n")
    return str(path)


def test_clients_that_trust_the_ca_get_through_and_others_do_not(tls_server, tls_files, tmp_path, kerf_cli):
    ca, _, _, other_ca = tls_files
    with kerf.Client(tls_server.address, token_file=write_token(tmp_path, "alice"), ca_file=str(ca)) as alice:
        job = alice.submit(FLUID, {"run.sim_time_s": 2e-6, "seed": 401})
        assert job.wait().state == "SUCCEEDED"
        digest = job.result()["state_digest"]
    expected = subprocess.run([binary("KERF_SIM"), "run", FLUID, "--set", "run.sim_time_s=2e-6", "--set", "seed=401",
                               "--json"], capture_output=True, text=True, check=True)
    assert digest == json.loads(expected.stdout)["state_digest"]

    # Plain TCP to a TLS port, or TLS checked against another CA: no answer, only UNAVAILABLE.
    for ca_file in (None, str(other_ca)):
        with kerf.Client(tls_server.address, timeout=5, token_file=write_token(tmp_path, "viewer"),
                         ca_file=ca_file) as stranger:
            with pytest.raises(errors.Unavailable):
                stranger.jobs()

    listed = kerf_cli(tls_server.address, "--ca", str(ca), "list", "--json", env={"KERF_TOKEN": token("viewer")})
    assert listed.returncode == 0 and job.id in listed.stdout, listed.stderr
    untrusted = kerf_cli(tls_server.address, "list", env={"KERF_TOKEN": token("viewer"), "KERF_CA": str(other_ca)})
    assert untrusted.returncode == 4, untrusted


def test_a_worker_runs_jobs_over_tls(make_server, token_file, tls_files, tmp_path):
    ca, cert, key, _ = tls_files
    server = make_server(workers=0, extra=["--token-file", str(token_file), "--tls-cert", str(cert), "--tls-key",
                                           str(key)]).start()
    with kerf.Client(server.address, token_file=write_token(tmp_path, "bob"), ca_file=str(ca)) as bob:
        job = bob.submit(FLUID, {"run.sim_time_s": 2e-6, "seed": 402})
        worker = subprocess.run(
            [binary("KERF_WORKER_BIN"), "--server", server.address, "--ca", str(ca), "--token-file",
             write_token(tmp_path, "rack-1"), "--max-jobs", "1", "--scratch", str(tmp_path / "scratch")],
            capture_output=True, text=True, timeout=300)
        assert worker.returncode == 0, worker.stderr
        assert job.refresh().state == "SUCCEEDED" and job.worker.startswith("rack-1 (")


def test_the_dashboard_is_served_over_https_with_a_secure_cookie(tls_server, tls_files):
    ca, _, _, other_ca = tls_files
    trusted = ssl.create_default_context(cafile=str(ca))
    connection = http.client.HTTPSConnection(tls_server.http, timeout=30, context=trusted)
    connection.request("POST", "/api/session", body=json.dumps({"token": token("alice")}),
                       headers={"Content-Type": "application/json"})
    answer = connection.getresponse()
    answer.read()
    connection.close()
    assert answer.status == 200
    cookie = answer.headers["Set-Cookie"]
    assert "Secure" in cookie and "HttpOnly" in cookie and "SameSite=Strict" in cookie

    connection = http.client.HTTPSConnection(tls_server.http, timeout=30, context=trusted)
    connection.request("GET", "/api/jobs", headers={"Cookie": cookie.split(";")[0]})
    assert connection.getresponse().status == 200
    connection.close()

    with pytest.raises(ssl.SSLCertVerificationError):
        untrusted = http.client.HTTPSConnection(tls_server.http, timeout=30,
                                                context=ssl.create_default_context(cafile=str(other_ca)))
        untrusted.request("GET", "/healthz")
    # Plain HTTP to the TLS port gets no answer at all, and the server goes on.
    plain = http.client.HTTPConnection(tls_server.http, timeout=30)
    with pytest.raises((http.client.RemoteDisconnected, ConnectionError)):
        plain.request("GET", "/healthz")
        plain.getresponse()
    connection = http.client.HTTPSConnection(tls_server.http, timeout=30, context=trusted)
    connection.request("GET", "/healthz")
    assert connection.getresponse().status == 200


def test_a_bad_certificate_or_key_stops_the_server_naming_the_file(tmp_path, token_file, tls_files):
    _, cert, key, _ = tls_files
    not_pem = tmp_path / "not.pem"
    not_pem.write_text("hello\n")
    for extra, named in ((["--tls-cert", str(not_pem), "--tls-key", str(key)], "not.pem"),
                         (["--tls-cert", str(cert)], "--tls-key"),
                         (["--tls-cert", str(cert), "--tls-key", str(tmp_path / "absent.key")], "absent.key")):
        run = subprocess.run([binary("KERF_SERVER_BIN"), "--token-file", str(token_file), "--db", str(tmp_path / "t.db"),
                              "--data-dir", str(tmp_path / "d"), *extra], capture_output=True, text=True, timeout=60)
        assert run.returncode == 2 and named in run.stderr, (extra, run)
