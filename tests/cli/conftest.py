"""Shared fixtures of the kerf-sim command-line tests (run by ctest with /usr/bin/python3)."""
import os
import pathlib
import subprocess

import pytest


@pytest.fixture(scope="session")
def kerf_sim():
    path = os.environ.get("KERF_SIM")
    if not path or not pathlib.Path(path).exists():
        pytest.fail("KERF_SIM must point at the kerf-sim executable (ctest sets it)")

    def run(*args, check=True):
        result = subprocess.run([path, *args], capture_output=True, text=True, timeout=600)
        if check and result.returncode != 0:
            raise AssertionError(f"kerf-sim {' '.join(args)} exited {result.returncode}:\n{result.stderr}")
        return result

    return run
