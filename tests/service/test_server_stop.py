"""How a kerf-server stops, and that one database has one server: a second server on a
database in use is refused and the first goes on; SIGHUP stops cleanly, as SIGTERM does; and a
second signal, while a clean stop waits for a remote worker that does not answer, stops the
server at once."""
import json
import signal
import subprocess
import time

from conftest import SCENES
from server_process import binary
from test_worker import Worker, job, submit, wait_for

FLUID = str(SCENES / "fluid_only.json")


def test_a_second_server_on_the_same_database_is_refused(make_server, kerf):
    first = make_server(workers=0).start()
    second = subprocess.run([binary("KERF_SERVER_BIN"), "--listen", "127.0.0.1:0", "--db", str(first.work / "kerf.db"),
                             "--data-dir", str(first.work / "data")], capture_output=True, text=True, timeout=60)
    assert second.returncode == 2
    assert "another kerf-server has this database" in second.stderr, second.stderr
    assert str(first.work / "kerf.db") + ".lock" in second.stderr
    assert kerf(first, "list", "--json").returncode == 0  # the first goes on
    assert first.stop() == 0


def test_sighup_stops_cleanly_and_the_next_server_takes_the_database(make_server, kerf):
    server = make_server(workers=0).start()
    queued = submit(kerf, server, FLUID, "--set", "run.sim_time_s=1e-5")["job_id"]
    server.proc.send_signal(signal.SIGHUP)
    assert server.proc.wait(timeout=60) == 0
    assert "SIGHUP: stopping" in (server.work / "server.log").read_text()
    again = make_server(workers=0).start()  # the lock went with the process
    assert job(kerf, again, queued)["state"] == "QUEUED"


def test_a_second_signal_stops_at_once_while_a_stop_waits_for_a_silent_worker(make_server, kerf, tmp_path):
    server = make_server(workers=0).start()
    worker = Worker(server, "silent", tmp_path)
    job_id = submit(kerf, server, FLUID, "--set", "run.sim_time_s=1e-3", "--set", "output.progress_interval_s=0.1")["job_id"]
    wait_for(lambda: job(kerf, server, job_id)["state"] == "RUNNING", what="the worker's lease")
    worker.proc.send_signal(signal.SIGSTOP)  # it holds its lease and answers nothing
    try:
        server.proc.send_signal(signal.SIGTERM)
        time.sleep(1.0)  # the clean stop now waits up to 10 s for the worker's checkpoint
        assert server.alive()
        started = time.monotonic()
        server.proc.send_signal(signal.SIGTERM)
        assert server.proc.wait(timeout=5) == 3
        assert time.monotonic() - started < 3.0
        assert "SIGTERM again: stopping now" in (server.work / "server.log").read_text()
    finally:
        worker.proc.send_signal(signal.SIGCONT)
        worker.kill()
    # The job is still the database's: running when the server went, it runs again next time.
    again = make_server(workers=0).start()
    assert json.loads(kerf(again, "list", "--json").stdout)[0]["job_id"] == job_id
