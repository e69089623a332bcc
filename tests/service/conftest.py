"""Fixtures of the service tests: a real kerf-server on an ephemeral loopback port, and the
real clients. ctest runs them with Debian's /usr/bin/python3 and sets KERF_SERVER_BIN,
KERF_CLI (the kerf executable) and KERF_SIM."""
import os
import pathlib
import signal
import subprocess

import pytest

SCENES = pathlib.Path(__file__).resolve().parents[2] / "engine" / "scenes"


def _binary(variable):
    path = os.environ.get(variable)
    if not path or not pathlib.Path(path).exists():
        pytest.fail(f"{variable} must point at the executable (ctest sets it)")
    return path


class Server:
    """One kerf-server process over a database and data folder that outlive it (restarts)."""

    def __init__(self, work, workers=1, extra=()):
        self.work = pathlib.Path(work)
        self.workers = workers
        self.extra = list(extra)
        self.proc = None
        self.address = None

    def start(self):
        self.proc = subprocess.Popen(
            [_binary("KERF_SERVER_BIN"), "--listen", "127.0.0.1:0", "--db", str(self.work / "kerf.db"),
             "--data-dir", str(self.work / "data"), "--workers", str(self.workers), *self.extra],
            stdout=subprocess.PIPE, stderr=open(self.work / "server.log", "a"), text=True)
        line = self.proc.stdout.readline()
        if "listening on " not in line:
            self.proc.kill()
            raise AssertionError(f"kerf-server did not start: {line!r}\n{(self.work / 'server.log').read_text()}")
        self.address = line.split("listening on ")[1].split(",")[0]
        return self

    def alive(self):
        return self.proc is not None and self.proc.poll() is None

    def stop(self, timeout=60):
        """SIGTERM, the graceful stop; returns the exit code."""
        if not self.alive():
            return self.proc.returncode if self.proc else None
        self.proc.send_signal(signal.SIGTERM)
        return self.proc.wait(timeout=timeout)

    def kill(self):
        if self.alive():
            self.proc.kill()
            self.proc.wait()


@pytest.fixture
def server(tmp_path):
    s = Server(tmp_path).start()
    yield s
    if s.alive():
        s.stop()


@pytest.fixture
def make_server(tmp_path):
    """For tests that start, stop and restart servers themselves."""
    made = []

    def make(workers=1, extra=()):
        s = Server(tmp_path, workers, extra)
        made.append(s)
        return s

    yield make
    for s in made:
        if s.alive():
            s.stop()


@pytest.fixture
def kerf():
    """Runs the kerf CLI: kerf(server, *args) -> CompletedProcess."""
    path = _binary("KERF_CLI")

    def run(srv, *args, timeout=300):
        return subprocess.run([path, "--server", srv.address, *args], capture_output=True, text=True,
                              timeout=timeout)

    return run


@pytest.fixture
def kerf_sim():
    return _binary("KERF_SIM")
