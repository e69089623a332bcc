"""Kill tests: a small study through a server that runs nothing itself and two kerf-workers,
while the server or a worker is killed outright (SIGKILL) at random moments, twenty times, each
killed process started again. Every job ends SUCCEEDED with kerf-sim's digest, and none is run
to completion twice (a worker says so once per completion it was answered for)."""
import json
import random
import signal
import socket
import subprocess
import time

import kerf

from conftest import SCENES
from server_process import Server, binary

FLUID = str(SCENES / "fluid_only.json")
CYCLES = 20
POINTS = [{"run.sim_time_s": 2e-5, "seed": 1000 + i} for i in range(8)]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Worker:
    def __init__(self, address, name, tmp_path):
        self.log = tmp_path / f"{name}.log"
        self.proc = subprocess.Popen([binary("KERF_WORKER_BIN"), "--server", address, "--name", name,
                                      "--scratch", str(tmp_path / f"{name}-scratch")],
                                     stdout=subprocess.DEVNULL, stderr=open(self.log, "a"))


def digest_of(point):
    args = [binary("KERF_SIM"), "run", FLUID, "--json"]
    for key, value in point.items():
        args += ["--set", f"{key}={value}"]
    return json.loads(subprocess.run(args, capture_output=True, text=True, check=True).stdout)["state_digest"]


def test_jobs_survive_twenty_kills_of_the_server_and_the_workers(tmp_path):
    rng = random.Random(20)
    listen, worker_listen = f"127.0.0.1:{free_port()}", f"127.0.0.1:{free_port()}"

    server = Server(tmp_path, 0, ["--worker-listen", worker_listen, "--worker-timeout", "2",
                                  "--checkpoint-interval", "0.2"])
    server.listen = listen
    server.start()
    workers = [Worker(worker_listen, f"w{i}", tmp_path) for i in range(2)]
    with kerf.Client(server.address) as client:
        ids = [client.submit(FLUID, point).id for point in POINTS]
    kills = {"server": 0, "worker": 0}
    for _ in range(CYCLES):
        time.sleep(rng.uniform(0.1, 1.0))
        if rng.random() < 0.5:
            server.kill()
            kills["server"] += 1
            server.start()
        else:
            w = rng.randrange(len(workers))
            workers[w].proc.send_signal(signal.SIGKILL)
            workers[w].proc.wait()
            kills["worker"] += 1
            workers[w] = Worker(worker_listen, f"w{w}", tmp_path)
    assert kills["server"] > 3 and kills["worker"] > 3, kills
    deadline = time.time() + 600
    with kerf.Client(server.address) as client:
        while True:
            jobs = [client.job(job_id) for job_id in ids]
            if all(j.done for j in jobs) or time.time() > deadline:
                break
            time.sleep(0.2)
        assert [j.state for j in jobs] == ["SUCCEEDED"] * len(ids), [(j.id, j.state, j.error) for j in jobs]
        for job, point in zip(jobs, POINTS):
            assert job.result()["state_digest"] == digest_of(point), job.id
    for w in workers:
        w.proc.terminate()
        w.proc.wait(timeout=60)
    server.stop()
    completions = "".join((tmp_path / f"w{i}.log").read_text() for i in range(len(workers)))
    for job_id in ids:
        assert completions.count(f"{job_id}: SUCCEEDED") <= 1, job_id
