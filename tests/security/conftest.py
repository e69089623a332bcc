"""Fixtures of the security tests: a real kerf-server with a token file (and, for TLS, a CA
and a server certificate made here with the openssl command), and the real clients. ctest runs
them with Debian's /usr/bin/python3 and sets KERF_SERVER_BIN, KERF_CLI, KERF_WORKER_BIN and
KERF_SIM, as for tests/service."""
import os
import pathlib
import subprocess
import sys

import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "service"))

from server_process import binary, server_factory  # noqa: E402

SCENES = pathlib.Path(__file__).resolve().parents[2] / "engine" / "scenes"

# NAME ROLE TOKEN: two submitters, a reader, a worker.
TOKENS = {
    "alice": ("submit", "alice-7f3a9c1e5b2d4f60a8e1"),
    "bob": ("submit", "bob-0c4e8a2f6b1d3e5f7a9c"),
    "viewer": ("read", "viewer-5e7a9c1b3d5f7a9c1e3b"),
    "rack-1": ("worker", "worker-9a1c3e5b7d9f1a3c5e7b"),
}


def token(name):
    return TOKENS[name][1]


@pytest.fixture
def token_file(tmp_path):
    path = tmp_path / "tokens"
    path.write_text("# the lab's tokens\n" + "".join(f"{n} {role} {t}\n" for n, (role, t) in TOKENS.items()))
    os.chmod(path, 0o600)
    return path


@pytest.fixture
def make_server(tmp_path):
    yield from server_factory(tmp_path)


@pytest.fixture(scope="session")
def tls_files(tmp_path_factory):
    """A CA, a server certificate it signed for 127.0.0.1 and localhost, and a second CA that
    signed nothing: (ca, cert, key, other_ca) paths."""
    d = tmp_path_factory.mktemp("tls")

    def openssl(*args):
        subprocess.run(["openssl", *args], check=True, capture_output=True, cwd=d)

    openssl("req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", "ca.key", "-out", "ca.pem",
            "-days", "2", "-subj", "/CN=kerf test CA")
    openssl("req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", "other.key", "-out", "other.pem",
            "-days", "2", "-subj", "/CN=another CA")
    openssl("req", "-newkey", "rsa:2048", "-nodes", "-keyout", "server.key", "-out", "server.csr",
            "-subj", "/CN=localhost")
    (d / "san.ext").write_text("subjectAltName=IP:127.0.0.1,DNS:localhost\n")
    openssl("x509", "-req", "-in", "server.csr", "-CA", "ca.pem", "-CAkey", "ca.key", "-CAcreateserial",
            "-out", "server.pem", "-days", "2", "-extfile", "san.ext")
    return d / "ca.pem", d / "server.pem", d / "server.key", d / "other.pem"


@pytest.fixture
def kerf_cli():
    """Runs the kerf CLI with an environment of its own: kerf_cli(address, *args, env=...)."""
    path = binary("KERF_CLI")

    def run(address, *args, env=None, timeout=300):
        environment = {k: v for k, v in os.environ.items() if not k.startswith("KERF_TOKEN") and k != "KERF_CA"}
        environment.update(env or {})
        return subprocess.run([path, "--server", address, *args], capture_output=True, text=True,
                              timeout=timeout, env=environment)

    return run
