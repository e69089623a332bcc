"""Fixtures of the service tests: a real kerf-server on an ephemeral loopback port, and the
real clients. ctest runs them with Debian's /usr/bin/python3 and sets KERF_SERVER_BIN,
KERF_CLI (the kerf executable) and KERF_SIM."""
import pathlib

import pytest

from server_process import Server, binary, cli_runner, server_factory

SCENES = pathlib.Path(__file__).resolve().parents[2] / "engine" / "scenes"


@pytest.fixture
def server(tmp_path):
    s = Server(tmp_path).start()
    yield s
    if s.alive():
        s.stop()


@pytest.fixture
def make_server(tmp_path):
    """For tests that start, stop and restart servers themselves."""
    yield from server_factory(tmp_path)


@pytest.fixture
def kerf():
    """Runs the kerf CLI: kerf(server, *args) -> CompletedProcess."""
    return cli_runner()


@pytest.fixture
def kerf_sim():
    return binary("KERF_SIM")
