"""The service benchmark: run by hand, not by ctest, on a quiet machine.

    /usr/bin/python3 tests/bench/service_bench.py build/release/bin [--out FILE] [--smoke]

It starts a real kerf-server on loopback (one worker) and measures, from a Python client:
  1. submit-to-answer latency of a cache hit (1000 submits of a scene already in the store),
     p50 / p99 / max; the Python client's own cost is included, so this is an upper bound;
  2. the server's overhead on a running job against kerf-sim alone: the same scene run
     alternately by kerf-sim and by the server (with a watcher attached, snapshots streamed),
     5 times each, medians of the engine's wall time and of submit-to-result;
  3. the server's memory (VmRSS) with 100 watchers on one job that do not read their streams;
  4. a remote worker's overhead: a second server that runs nothing itself (--workers 0) and one
     kerf-worker on the same machine, the same scene alternately by kerf-sim and through the
     worker, 5 times each, medians (the record's upload and the lease poll included).
--smoke runs each part once at a tiny size (20 cache hits, 1 run each way, 5 watchers for a
second), for CI: it shows that the benchmark runs and prints its counters, and times nothing.
Uses Debian's /usr/bin/python3 (grpcio, protobuf).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "clients", "python"))
import grpc  # noqa: E402
from google.protobuf import json_format  # noqa: E402
from kerf.v1 import scene_pb2, service_pb2, service_pb2_grpc  # noqa: E402

SCENES = os.path.join(os.path.dirname(__file__), "..", "..", "engine", "scenes")


def rss_kib(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError("no VmRSS")


def start_server(bin_dir, work, workers=1):
    proc = subprocess.Popen([os.path.join(bin_dir, "kerf-server"), "--listen", "127.0.0.1:0", "--db",
                             os.path.join(work, "kerf.db"), "--data-dir", os.path.join(work, "data"),
                             "--workers", str(workers)], stdout=subprocess.PIPE, text=True)
    line = proc.stdout.readline()
    address = line.split("listening on ")[1].split(",")[0]
    return proc, address


def scene(name):
    with open(os.path.join(SCENES, name)) as f:
        return json_format.Parse(f.read(), scene_pb2.Scene())


def wait_done(stub, job_id):
    for event in stub.Watch(service_pb2.WatchRequest(job_id=job_id)):
        if event.HasField("result"):
            return event.result
        if event.HasField("job") and event.job.state in (service_pb2.JobState.FAILED, service_pb2.JobState.CANCELLED):
            raise RuntimeError(event.job.error)
    return stub.GetResult(service_pb2.GetResultRequest(job_id=job_id)).result


# How much of each part: the measurement by hand, or CI's smoke run.
SIZES = {"full": {"hits": 1000, "repeats": 5, "watchers": 100, "watch_s": 2.0, "stalled_s": 4.0},
         "smoke": {"hits": 20, "repeats": 1, "watchers": 5, "watch_s": 0.2, "stalled_s": 0.2}}


def cache_hit_latency(stub, size):
    request = service_pb2.SubmitRequest(scene=scene("fluid_only.json"), overrides=["run.sim_time_s=2e-7"])
    wait_done(stub, stub.Submit(request).job_id)
    for _ in range(min(50, size["hits"])):  # warm the channel
        stub.Submit(request)
    times = []
    for _ in range(size["hits"]):
        t = time.perf_counter()
        job = stub.Submit(request)
        times.append((time.perf_counter() - t) * 1e3)
        assert job.cached
    times.sort()
    n = len(times)
    return {"p50_ms": times[n // 2], "p99_ms": times[min(n - 1, (99 * n) // 100)], "max_ms": times[-1]}


def overhead(stub, bin_dir, work, sets, size):
    sim, served, end_to_end = [], [], []
    for k in range(size["repeats"]):
        out = subprocess.run([os.path.join(bin_dir, "kerf-sim"), "run", os.path.join(SCENES, "fluid_only.json"),
                              "--json", "--out", os.path.join(work, f"sim{k}.h5")] +
                             sum((["--set", s] for s in sets), []), capture_output=True, text=True, check=True)
        sim.append(json.loads(out.stdout)["wall_s"])
        request = service_pb2.SubmitRequest(scene=scene("fluid_only.json"), overrides=sets, skip_cache=True,
                                            snapshot_interval_s=1e-6)
        t = time.perf_counter()
        result = wait_done(stub, stub.Submit(request).job_id)
        end_to_end.append(time.perf_counter() - t)
        served.append(result.wall_s)
    m_sim, m_served, m_e2e = (statistics.median(x) for x in (sim, served, end_to_end))
    return {"kerf_sim_wall_s": m_sim, "server_engine_wall_s": m_served, "server_submit_to_result_s": m_e2e,
            "engine_overhead": m_served / m_sim - 1.0, "end_to_end_overhead": m_e2e / m_sim - 1.0}


def remote_overhead(bin_dir, work, sets, size):
    remote_work = os.path.join(work, "remote")
    os.makedirs(remote_work)
    server, address = start_server(bin_dir, remote_work, workers=0)
    worker = subprocess.Popen([os.path.join(bin_dir, "kerf-worker"), "--server", address, "--name", "bench"],
                              stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    try:
        worker.stdout.readline()
        stub = service_pb2_grpc.JobServiceStub(grpc.insecure_channel(address))
        report = overhead(stub, bin_dir, remote_work, sets, size)
        return {"kerf_sim_wall_s": report["kerf_sim_wall_s"], "worker_engine_wall_s": report["server_engine_wall_s"],
                "worker_submit_to_result_s": report["server_submit_to_result_s"],
                "engine_overhead": report["engine_overhead"], "end_to_end_overhead": report["end_to_end_overhead"]}
    finally:
        worker.terminate()
        worker.wait(timeout=30)
        server.terminate()
        server.wait(timeout=30)


def watcher_memory(stub, pid, size):
    request = service_pb2.SubmitRequest(scene=scene("fluid_only.json"), overrides=["run.sim_time_s=2e-4",
                                        "output.progress_interval_s=0.1"], skip_cache=True, snapshot_interval_s=2e-8)
    before = rss_kib(pid)
    job = stub.Submit(request)  # about 5 s of wall time, a snapshot every 20 ns of it
    time.sleep(1.0)
    alone = rss_kib(pid)
    watchers = size["watchers"]
    calls = [stub.Watch(service_pb2.WatchRequest(job_id=job.job_id)) for _ in range(watchers)]
    for call in calls:
        next(call)  # the stream is open; from now on nobody reads it
    time.sleep(size["watch_s"])
    with_watchers = rss_kib(pid)
    time.sleep(size["stalled_s"])  # the job goes on publishing progress and snapshots nobody reads
    later = rss_kib(pid)
    stub.Cancel(service_pb2.CancelRequest(job_id=job.job_id))
    for call in calls:
        call.cancel()
    return {"rss_idle_kib": before, "rss_one_job_kib": alone, "stalled_watchers": watchers,
            "rss_stalled_watchers_kib": with_watchers, "stalled_s": size["stalled_s"],
            "rss_stalled_later_kib": later, "per_watcher_kib": (with_watchers - alone) / watchers,
            "growth_while_stalled_kib": later - with_watchers}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("bin_dir")
    parser.add_argument("--out")
    parser.add_argument("--smoke", action="store_true", help="each part once at a tiny size (CI)")
    args = parser.parse_args()
    size = SIZES["smoke" if args.smoke else "full"]
    sets = ["run.sim_time_s=1e-6" if args.smoke else "run.sim_time_s=1e-4"]
    with tempfile.TemporaryDirectory() as work:
        proc, address = start_server(args.bin_dir, work)
        try:
            stub = service_pb2_grpc.JobServiceStub(grpc.insecure_channel(address))
            report = {"cache_hit": cache_hit_latency(stub, size),
                      "overhead": overhead(stub, args.bin_dir, work, sets, size),
                      "memory": watcher_memory(stub, proc.pid, size),
                      "remote_worker": remote_overhead(args.bin_dir, work, sets, size)}
        finally:
            proc.terminate()
            proc.wait(timeout=30)
    text = json.dumps(report, indent=2)
    print(text)
    if args.out:
        with open(args.out, "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
