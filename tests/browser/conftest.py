"""Fixtures of the browser test: a kerf-server with its dashboard (the service tests' Server),
one with a token file too, and a headless chromium. ctest runs it with Debian's
/usr/bin/python3 and sets KERF_SERVER_BIN and KERF_CLI; deploy/install-deps.sh installs
chromium and chromium-driver."""
import os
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


# NAME ROLE TOKEN, as in a server's token file (tests/security has more).
TOKENS = {"alice": ("submit", "alice-3b8d1f6a9c2e4b7d0f5a"), "viewer": ("read", "viewer-8e2c5a7f1d3b9e6c4a0f")}


def token(name):
    return TOKENS[name][1]


@pytest.fixture
def token_server(tmp_path):
    tokens = tmp_path / "tokens"
    tokens.write_text("".join(f"{name} {role} {t}\n" for name, (role, t) in TOKENS.items()))
    os.chmod(tokens, 0o600)  # the server refuses a token file every user can read
    s = Server(tmp_path, extra=["--token-file", str(tokens), "--http", "127.0.0.1:0"]).start()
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
