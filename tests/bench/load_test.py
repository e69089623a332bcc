"""The load test: run by hand, not by ctest, on a quiet machine.

    /usr/bin/python3 tests/bench/load_test.py build/release/bin [--clients 50] [--seconds 60]
                                              [--workers 2] [--out FILE] [--smoke]

It starts a real kerf-server on loopback as a lab would run it (a token file, remote workers
only, on their own port) and `--workers` kerf-workers of one slot each, then `--clients`
clients, each its own thread and channel, that for `--seconds` do what users do, in turn:
submit a short scene (a new seed, or one already asked: a cache hit or an attach), watch one
of their jobs to its end, query the result database, list the jobs. Afterwards it waits for
every job to end and reports:
  - p50 / p99 / max latency of each call, in ms (the Python client's own cost included: an
    upper bound; the clients share one interpreter's lock);
  - the server's peak memory (VmRSS, sampled every 0.2 s) and at the end;
  - jobs submitted, ended SUCCEEDED, and lost (not known to the server, or not SUCCEEDED):
    lost must be 0, and the script exits 1 otherwise.
--smoke runs 4 clients for 3 s with one worker, for CI: it shows the test runs and loses
nothing, and times nothing. Uses Debian's /usr/bin/python3 (grpcio, protobuf).
"""
import argparse
import json
import os
import random
import statistics
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "clients", "python"))
# The messages of the build whose binaries are measured (<build>/python beside <build>/bin).
if len(sys.argv) > 1 and not sys.argv[1].startswith("-"):
    os.environ.setdefault("KERF_PROTO_PYTHON", os.path.join(os.path.abspath(sys.argv[1]), "..", "python"))
import kerf  # noqa: E402
from kerf import errors  # noqa: E402

SCENES = os.path.join(os.path.dirname(__file__), "..", "..", "engine", "scenes")
FLUID = os.path.join(SCENES, "fluid_only.json")
TOKENS = {"lab": ("submit", "load-test-submit-0123456789abcdef"), "rack": ("worker", "load-test-worker-0123456789abcdef")}


def rss_kib(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


def start(bin_dir, work, workers):
    tokens = os.path.join(work, "tokens")
    with open(tokens, "w") as f:
        f.writelines(f"{name} {role} {secret}\n" for name, (role, secret) in TOKENS.items())
    os.chmod(tokens, 0o600)
    server = subprocess.Popen([os.path.join(bin_dir, "kerf-server"), "--listen", "127.0.0.1:0", "--worker-listen",
                               "127.0.0.1:0", "--workers", "0", "--token-file", tokens, "--max-queue", "100000",
                               "--db", os.path.join(work, "kerf.db"), "--data-dir", os.path.join(work, "data")],
                              stdout=subprocess.PIPE, stderr=open(os.path.join(work, "server.log"), "w"), text=True)
    line = server.stdout.readline()
    address = line.split("listening on ")[1].split(",")[0]
    worker_address = line.split(", workers on ")[1].split(",")[0]
    env = {**os.environ, "KERF_TOKEN": TOKENS["rack"][1]}
    started = [subprocess.Popen([os.path.join(bin_dir, "kerf-worker"), "--server", worker_address, "--name", f"w{i}",
                                 "--scratch", os.path.join(work, f"w{i}")], env=env, stdout=subprocess.DEVNULL,
                                stderr=open(os.path.join(work, f"w{i}.log"), "w")) for i in range(workers)]
    return server, address, started


class Tally:
    def __init__(self):
        self.lock = threading.Lock()
        self.latency_ms = {}
        self.jobs = set()
        self.refusals = {}

    def timed(self, kind, call):
        t0 = time.perf_counter()
        try:
            return call()
        except errors.KerfError as e:
            with self.lock:
                name = e.code.name if e.code is not None else type(e).__name__
                self.refusals[f"{kind} {name}"] = self.refusals.get(f"{kind} {name}", 0) + 1
            return None
        finally:
            with self.lock:
                self.latency_ms.setdefault(kind, []).append((time.perf_counter() - t0) * 1e3)


def client_loop(address, token_file, seconds, tally, index):
    rng = random.Random(index)
    mine = []
    with kerf.Client(address, token_file=token_file) as client:
        end = time.time() + seconds
        while time.time() < end:
            # A new seed most of the time; now and then one already asked (a hit, or an attach).
            seed = rng.randrange(10**6) if rng.random() < 0.7 or not mine else rng.choice(mine)[1]
            job = tally.timed("submit", lambda: client.submit(FLUID, {"run.sim_time_s": 2e-6, "seed": seed}))
            if job is not None:
                mine.append((job.id, seed))
                with tally.lock:
                    tally.jobs.add(job.id)
            if mine and rng.random() < 0.3:
                job_id = rng.choice(mine)[0]
                tally.timed("watch to the end", lambda: client.job(job_id).wait())
            tally.timed("query", lambda: client.query(limit=100))
            tally.timed("list", lambda: client.jobs(limit=50))


def percentile(values, q):
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(q * len(ordered)))]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("bin_dir")
    p.add_argument("--clients", type=int, default=50)
    p.add_argument("--seconds", type=float, default=60.0)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--out", default=None, help="also write the report as JSON here")
    p.add_argument("--smoke", action="store_true")
    a = p.parse_args()
    if a.smoke:
        a.clients, a.seconds, a.workers = 4, 3.0, 1
    with tempfile.TemporaryDirectory(prefix="kerf-load-") as work:
        server, address, workers = start(a.bin_dir, work, a.workers)
        token_file = os.path.join(work, "client.token")
        with open(token_file, "w") as f:
            f.write(TOKENS["lab"][1])
        peak = [0]
        sampling = threading.Event()

        def sample():
            while not sampling.wait(0.2):
                peak[0] = max(peak[0], rss_kib(server.pid))

        sampler = threading.Thread(target=sample)
        sampler.start()
        tally = Tally()
        threads = [threading.Thread(target=client_loop, args=(address, token_file, a.seconds, tally, i))
                   for i in range(a.clients)]
        t0 = time.time()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        load_s = time.time() - t0
        # Every job to its end.
        with kerf.Client(address, token_file=token_file) as client:
            deadline = time.time() + 600
            states = {}
            for job_id in sorted(tally.jobs):
                while True:
                    try:
                        state = client.job(job_id).state
                    except errors.NotFound:
                        state = "LOST"
                    if state not in ("QUEUED", "RUNNING") or time.time() > deadline:
                        break
                    time.sleep(0.1)
                states[job_id] = state
        sampling.set()
        sampler.join()
        rss_end = rss_kib(server.pid)
        for w in workers:
            w.terminate()
        for w in workers:
            w.wait(timeout=60)
        server.terminate()
        server.wait(timeout=60)
    succeeded = sum(1 for s in states.values() if s == "SUCCEEDED")
    report = {
        "clients": a.clients, "seconds": round(load_s, 1), "workers": a.workers,
        "latency_ms": {kind: {"calls": len(v), "p50": round(statistics.median(v), 2), "p99": round(percentile(v, 0.99), 2),
                              "max": round(max(v), 2)} for kind, v in sorted(tally.latency_ms.items())},
        "refusals": tally.refusals,
        "server_rss_mib": {"peak": round(peak[0] / 1024, 1), "end": round(rss_end / 1024, 1)},
        "jobs": {"submitted": len(states), "succeeded": succeeded, "lost": len(states) - succeeded},
    }
    print(json.dumps(report, indent=2))
    if a.out:
        with open(a.out, "w") as f:
            json.dump(report, f, indent=2)
    return 0 if report["jobs"]["lost"] == 0 and report["jobs"]["submitted"] > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
