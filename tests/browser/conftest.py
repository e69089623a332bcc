"""Fixtures of the browser test: a kerf-server with its dashboard (the service tests' Server),
and a headless chromium. ctest runs it with Debian's /usr/bin/python3 and sets KERF_SERVER_BIN
and KERF_CLI; deploy/install-deps.sh installs chromium and chromium-driver."""
import pathlib
import sys

import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "service"))
from server_process import Server, cli_runner  # noqa: E402

from webdriver import CHROMEDRIVER, CHROMIUM, Browser  # noqa: E402

SCENES = pathlib.Path(__file__).resolve().parents[2] / "engine" / "scenes"


@pytest.fixture
def dashboard_server(tmp_path):
    s = Server(tmp_path, extra=["--http", "127.0.0.1:0"]).start()
    yield s
    if s.alive():
        s.stop()


@pytest.fixture
def browser():
    for program in (CHROMIUM, CHROMEDRIVER):
        if not pathlib.Path(program).exists():
            pytest.fail(f"{program} is missing: deploy/install-deps.sh installs chromium and chromium-driver")
    b = Browser()
    yield b
    b.close()


@pytest.fixture
def kerf():
    return cli_runner()
