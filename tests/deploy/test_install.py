"""`cmake --install` and the systemd units, as a lab's administrator would use them: the installed
programs run from the prefix alone, the installed Python package finds its generated messages
without PYTHONPATH tricks, the units pass `systemd-analyze verify`, and the command lines they
run (with their /etc/default files' options, as systemd expands them) make a server and a
worker that run a job and stop cleanly on SIGTERM. ctest sets KERF_BUILD_DIR; Debian's /usr/bin/python3
runs it (the package needs python3-grpcio)."""
import json
import os
import pathlib
import re
import shlex
import shutil
import signal
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
PYTHON = "/usr/bin/python3"


@pytest.fixture(scope="module")
def prefix(tmp_path_factory):
    build = os.environ.get("KERF_BUILD_DIR")
    if not build or not pathlib.Path(build, "CMakeCache.txt").exists():
        pytest.fail("KERF_BUILD_DIR must be a configured and built build folder (ctest sets it)")
    where = tmp_path_factory.mktemp("install") / "prefix"
    done = subprocess.run(["cmake", "--install", build, "--prefix", str(where)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return where


def clean_env(**extra):
    """The environment of a user of the installed kerf: no checkout on any path."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("KERF_") and k != "PYTHONPATH"}
    env.update(extra)
    return env


def python_dir(prefix):
    found = list(prefix.glob("lib/python3*/dist-packages"))
    assert len(found) == 1, found
    return found[0]


def test_the_installed_programs_run_from_the_prefix(prefix, tmp_path):
    for program in ("kerf-sim", "kerf-server", "kerf-worker", "kerf"):
        path = prefix / "bin" / program
        assert path.is_file() and os.access(path, os.X_OK), path
    assert not (prefix / "bin" / "kerf-bench").exists()  # a developer's tool, not installed
    scene = prefix / "share" / "kerf" / "scenes" / "reference.json"
    assert scene.is_file() and (prefix / "share" / "doc" / "kerf" / "README.md").is_file()
    assert (prefix / "share" / "doc" / "kerf" / "docs" / "model.md").is_file()
    run = subprocess.run([prefix / "bin" / "kerf-sim", "run", scene, "--set", "run.sim_time_s=1e-6", "--json"],
                         capture_output=True, text=True, cwd=tmp_path, env=clean_env(), timeout=120)
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout)["sim_time_s"] == pytest.approx(1e-6, rel=1e-3)


def test_the_installed_kerf_sim_plots_with_the_installed_package(prefix, tmp_path):
    # Its plots run `python3 -m kerf.plots...` with the package under the prefix on PYTHONPATH,
    # not the checkout's (a build tree's bin/kerf-python-path is not installed). The interpreter
    # it is given (KERF_PYTHON) notes the PYTHONPATH it was started with.
    assert not (prefix / "bin" / "kerf-python-path").exists()
    seen = tmp_path / "pythonpath.txt"
    python = tmp_path / "python3"
    python.write_text(f'#!/bin/sh\nprintf "%s" "$PYTHONPATH" > {seen}\nexec {PYTHON} "$@"\n')
    python.chmod(0o755)
    done = subprocess.run([prefix / "bin" / "kerf-sim", "accuracy", "--quick", "--out", str(tmp_path)],
                          capture_output=True, text=True, cwd=tmp_path, env=clean_env(KERF_PYTHON=str(python)),
                          timeout=600)
    assert done.returncode == 0, done.stderr
    assert "no plot" not in done.stderr.lower() and (tmp_path / "accuracy.png").stat().st_size > 0, done.stderr
    assert pathlib.Path(seen.read_text()).resolve() == python_dir(prefix).resolve()


def test_the_installed_python_package_finds_its_messages(prefix, tmp_path):
    site = python_dir(prefix)
    assert (site / "kerf" / "v1" / "service_pb2_grpc.py").is_file()
    assert not list(site.glob("kerf/**/__pycache__"))
    probe = ("import kerf, kerf.v1.service_pb2 as s, kerf.client; "
             "print(kerf.__file__); print(s.__file__)")
    done = subprocess.run([PYTHON, "-c", probe], capture_output=True, text=True, cwd=tmp_path,
                          env=clean_env(PYTHONPATH=str(site)))
    assert done.returncode == 0, done.stderr
    for line in done.stdout.split():
        assert pathlib.Path(line).is_relative_to(site), done.stdout  # the installed copy, not the checkout's
    usage = subprocess.run([PYTHON, "-m", "kerf", "--help"], capture_output=True, text=True, cwd=tmp_path,
                           env=clean_env(PYTHONPATH=str(site)))
    assert usage.returncode == 0 and "submit" in usage.stdout, usage.stderr


def installed_unit(prefix, tmp_path, name):
    """The installed unit with its paths moved into the test's folders."""
    text = (prefix / "share" / "kerf" / "deploy" / name).read_text()
    assert f"/usr/local/bin/{name.split('.')[0]}" in text
    return (text.replace("/usr/local", str(prefix)).replace("/var/lib/kerf", str(tmp_path / "state"))
            .replace("/var/cache/kerf-worker", str(tmp_path / "cache")))


@pytest.mark.parametrize("name", ["kerf-server.service", "kerf-worker.service"])
def test_the_units_pass_systemd_verify(prefix, tmp_path, name):
    analyze = shutil.which("systemd-analyze")
    assert analyze, "systemd-analyze is missing: deploy/install-deps.sh installs systemd"
    unit = tmp_path / name
    unit.write_text(installed_unit(prefix, tmp_path, name))
    done = subprocess.run([analyze, "verify", str(unit)], capture_output=True, text=True)
    # Any warning (an unknown key, a command that is not there) fails: verify only warns on many.
    unit_lines = [l for l in done.stderr.splitlines() if name in l]
    assert done.returncode == 0 and not unit_lines, done.stderr


def systemd_words(exec_start, environment):
    """ExecStart's words as systemd expands them: $NAME (unbraced, a word of its own) becomes
    the variable's value split at whitespace; ${NAME} would stay one word."""
    words = []
    for word in shlex.split(exec_start):
        name = re.fullmatch(r"\$([A-Za-z_][A-Za-z0-9_]*)", word)
        words.extend(environment.get(name.group(1), "").split() if name else [word])
    return words


def unit_command(prefix, tmp_path, name, **replace):
    """The command a unit runs, with the shipped /etc/default file's options, as systemd expands
    them; `replace` maps a pattern of those options to what the test needs instead."""
    unit = installed_unit(prefix, tmp_path, name)
    exec_start = re.search(r"^ExecStart=(.*)$", unit, re.M).group(1)
    defaults = (prefix / "share" / "kerf" / "deploy" / name.replace(".service", ".default")).read_text()
    environment = dict(re.findall(r"^([A-Z_]+)=(.*)$", defaults, re.M))
    for pattern, value in replace.items():
        environment = {k: re.sub(pattern, value, v) for k, v in environment.items()}
    return systemd_words(exec_start, environment), environment


def test_the_units_commands_make_a_lab_that_runs_a_job_and_stops_cleanly(prefix, tmp_path):
    # The server, as its unit starts it, with the shipped options (loopback), on free ports, and
    # running nothing itself, so that the job must go to the worker.
    server_words, environment = unit_command(prefix, tmp_path, "kerf-server.service", **{r"127\.0\.0\.1:\d+": "127.0.0.1:0"})
    assert "--listen 127.0.0.1:" in environment["KERF_SERVER_OPTIONS"]  # loopback unless told
    (tmp_path / "state").mkdir()  # systemd's StateDirectory=
    (tmp_path / "cache").mkdir()  # and CacheDirectory=
    server = subprocess.Popen(server_words + ["--workers", "0"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True, cwd=tmp_path / "state", env=clean_env())
    worker = None
    try:
        line = server.stdout.readline()
        assert "listening on " in line and ", dashboard http://" in line, (line, server.stderr.read())
        address = line.split("listening on ")[1].split(",")[0]
        worker_words, _ = unit_command(prefix, tmp_path, "kerf-worker.service", **{r"127\.0\.0\.1:\d+": address})
        worker = subprocess.Popen(worker_words, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                  cwd=tmp_path / "cache", env=clean_env())
        assert f"pulling jobs from {address}" in worker.stdout.readline()
        scene = prefix / "share" / "kerf" / "scenes" / "fluid_only.json"
        done = subprocess.run([prefix / "bin" / "kerf", "--server", address, "submit", scene, "--set",
                               "run.sim_time_s=2e-6", "--watch", "--json"], capture_output=True, text=True,
                              timeout=300, env=clean_env())
        assert done.returncode == 0, done.stderr
        assert json.loads(done.stdout)["state"] == "SUCCEEDED"
        for process in (worker, server):
            process.send_signal(signal.SIGTERM)  # the units' KillSignal
            assert process.wait(timeout=60) == 0  # well inside TimeoutStopSec
    finally:
        for process in (worker, server):
            if process is not None and process.poll() is None:
                process.kill()
    assert (tmp_path / "state" / "kerf.db").is_file()  # the unit's --db, in its state directory
    assert not list((tmp_path / "cache").iterdir())  # the worker leaves no record behind
