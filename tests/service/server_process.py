"""A real kerf-server process on an ephemeral loopback port, over a database and data folder
that outlive it (restarts): shared by the service tests and the browser test."""
import os
import pathlib
import signal
import subprocess

import pytest


def binary(variable):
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
        self.http = None  # "HOST:PORT" of the dashboard, when started with --http
        self.worker_address = None  # "HOST:PORT" of --worker-listen, when given
        self.listen = "127.0.0.1:0"  # a fixed port, for tests whose clients outlive a restart

    def start(self):
        self.proc = subprocess.Popen(
            [binary("KERF_SERVER_BIN"), "--listen", self.listen, "--db", str(self.work / "kerf.db"),
             "--data-dir", str(self.work / "data"), "--workers", str(self.workers), *self.extra],
            stdout=subprocess.PIPE, stderr=open(self.work / "server.log", "a"), text=True)
        line = self.proc.stdout.readline()
        if "listening on " not in line:
            self.proc.kill()
            raise AssertionError(f"kerf-server did not start: {line!r}\n{(self.work / 'server.log').read_text()}")
        self.address = line.split("listening on ")[1].split(",")[0]
        for scheme in ("http", "https"):
            if f", dashboard {scheme}://" in line:
                self.http = line.split(f", dashboard {scheme}://")[1].rstrip().rstrip("/")
        if ", workers on " in line:
            self.worker_address = line.split(", workers on ")[1].split(",")[0]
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


def server_factory(work):
    """For a fixture: yields make(workers=1, extra=()) -> Server (not started), and stops
    every server it made that is still running when the test ends."""
    made = []

    def make(workers=1, extra=()):
        s = Server(work, workers, extra)
        made.append(s)
        return s

    yield make
    for s in made:
        if s.alive():
            s.stop()


def cli_runner():
    """The kerf CLI ($KERF_CLI) as a function: run(server, *args) -> CompletedProcess."""
    path = binary("KERF_CLI")

    def run(srv, *args, timeout=300):
        return subprocess.run([path, "--server", srv.address, *args], capture_output=True, text=True,
                              timeout=timeout)

    return run
