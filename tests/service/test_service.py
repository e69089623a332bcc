"""kerf-server driven by the real kerf CLI, as a lab uses it: submit, watch, the cache, dedup,
cancel, a restart with queued and running jobs, downloads, queries, and every kind of bad input
(the code, the message, and the server still serving)."""
import concurrent.futures
import json
import subprocess
import time

import pytest

from conftest import SCENES

FLUID = str(SCENES / "fluid_only.json")
SHORT = ["--set", "run.sim_time_s=2e-6"]
# Long enough to be caught running (about 4 s in a release build), progress every 0.1 s.
LONG = ["--set", "run.sim_time_s=1.5e-4", "--set", "output.progress_interval_s=0.1"]

CONTRACT = ["removal_rate_m_per_s", "removal_rate_stderr_m_per_s", "rz_m", "preston_m2_per_n", "sim_time_s",
            "steps", "wall_s", "removal_events", "state_digest"]


def as_json(result):
    assert result.stdout.strip(), f"no output; stderr: {result.stderr}"
    return json.loads(result.stdout)


def submit(kerf, server, *args):
    result = kerf(server, "submit", FLUID, *args, "--json")
    assert result.returncode == 0, result.stderr
    return as_json(result)


def wait_for_state(kerf, server, job_id, states, timeout=120):
    end = time.time() + timeout
    while time.time() < end:
        jobs = as_json(kerf(server, "list", "--json"))
        job = next((j for j in jobs if j["job_id"] == job_id), None)
        if job and job["state"] in states and (job["state"] != "RUNNING" or job.get("progress", {}).get("steps", 0) > 0):
            return job
        time.sleep(0.05)
    raise AssertionError(f"{job_id} never reached {states}")


def straight_run(kerf_sim, *sets):
    args = [kerf_sim, "run", FLUID, "--json"]
    for s in sets:
        args += ["--set", s]
    return json.loads(subprocess.run(args, capture_output=True, text=True, check=True).stdout)


def test_submit_watch_then_the_same_physics_is_a_cache_hit(kerf, server, kerf_sim):
    first = kerf(server, "submit", FLUID, *SHORT, "--watch", "--json")
    assert first.returncode == 0, first.stderr
    done = as_json(first)
    assert done["state"] == "SUCCEEDED" and done["cached"] is False and len(done["hash"]) == 64
    for key in CONTRACT:
        assert key in done["result"], key
    # The server runs exactly what kerf-sim runs.
    assert done["result"]["state_digest"] == straight_run(kerf_sim, "run.sim_time_s=2e-6")["state_digest"]

    # Spelled differently (1e1 for 10, a label, another priority): the same physics, answered at once.
    again = submit(kerf, server, "--set", "run.sim_time_s=0.000002", "--set", "wire.speed_m_per_s=1e1",
                   "--label", "study=cache", "--priority", "3")
    assert again["cached"] is True and again["hash"] == done["hash"] and again["job_id"] != done["job_id"]
    fetched = kerf(server, "result", again["job_id"], "--json")
    assert fetched.returncode == 0
    assert as_json(fetched)["result"]["state_digest"] == done["result"]["state_digest"]

    # A watch of a finished job returns its result and ends.
    watched = kerf(server, "watch", done["job_id"], "--json")
    assert watched.returncode == 0 and as_json(watched)["result"]["steps"] == done["result"]["steps"]

    # Changing the physics is a different hash and a new run.
    other = submit(kerf, server, *SHORT, "--set", "seed=9")
    assert other["hash"] != done["hash"] and other["cached"] is False


def test_no_cache_runs_again_to_the_same_bits(kerf, server):
    runs = [as_json(kerf(server, "submit", FLUID, *SHORT, "--no-cache", "--watch", "--json")) for _ in range(2)]
    assert runs[0]["job_id"] != runs[1]["job_id"]
    assert not runs[0]["cached"] and not runs[1]["cached"]
    a, b = runs[0]["result"], runs[1]["result"]
    for key in ("state_digest", "steps", "removal_rate_m_per_s", "rz_m", "removal_events"):
        assert a[key] == b[key], key


def test_concurrent_identical_submits_run_once(kerf, server):
    blocker = submit(kerf, server, *LONG)  # the one worker is busy: the next jobs queue
    wait_for_state(kerf, server, blocker["job_id"], {"RUNNING"})
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        jobs = list(pool.map(lambda _: submit(kerf, server, *SHORT, "--set", "seed=21"), range(4)))
    assert len({j["job_id"] for j in jobs}) == 1, jobs
    assert sorted(j["attached"] for j in jobs) == [False, True, True, True]  # one queued it
    assert kerf(server, "cancel", blocker["job_id"]).returncode == 0
    done = as_json(kerf(server, "watch", jobs[0]["job_id"], "--json"))
    assert done["state"] == "SUCCEEDED"


def test_cancel_a_running_job(kerf, server):
    job = submit(kerf, server, *LONG, "--set", "seed=31")
    wait_for_state(kerf, server, job["job_id"], {"RUNNING"})
    assert kerf(server, "cancel", job["job_id"]).returncode == 0
    outcome = kerf(server, "result", job["job_id"], "--json")
    assert outcome.returncode == 1  # not a succeeded job
    assert as_json(outcome)["state"] == "CANCELLED"
    # A cancelled run is not a result: asked again, it runs.
    assert submit(kerf, server, *LONG, "--set", "seed=31")["cached"] is False


def test_a_restart_runs_queued_jobs_and_resumes_the_running_one(kerf, make_server, kerf_sim):
    first = make_server().start()
    running = submit(kerf, first, *LONG, "--set", "seed=41")
    wait_for_state(kerf, first, running["job_id"], {"RUNNING"})
    queued = [submit(kerf, first, *SHORT, "--set", f"seed={s}") for s in (42, 43)]
    assert first.stop() == 0  # SIGTERM: checkpoint, requeue, close the database

    second = make_server().start()
    resumed = as_json(kerf(second, "watch", running["job_id"], "--json"))
    assert resumed["state"] == "SUCCEEDED", resumed
    straight = straight_run(kerf_sim, "run.sim_time_s=1.5e-4", "output.progress_interval_s=0.1", "seed=41")
    assert resumed["result"]["state_digest"] == straight["state_digest"]
    assert resumed["result"]["steps"] == straight["steps"]
    for job in queued:
        assert as_json(kerf(second, "watch", job["job_id"], "--json"))["state"] == "SUCCEEDED"
    listed = {j["job_id"]: j for j in as_json(kerf(second, "list", "--json"))}
    assert listed[running["job_id"]]["attempts"] == 2


def test_download_gives_the_run_record(kerf, server, tmp_path):
    h5py = pytest.importorskip("h5py")
    done = as_json(kerf(server, "submit", FLUID, *SHORT, "--watch", "--json"))
    target = tmp_path / "record.h5"
    got = kerf(server, "download", done["job_id"], "--out", str(target))
    assert got.returncode == 0, got.stderr
    with h5py.File(target, "r") as f:
        assert f.attrs["format"] in (b"kerf-run", "kerf-run")
        assert f["result"].attrs["state_digest"] in (done["result"]["state_digest"],
                                                     done["result"]["state_digest"].encode())
        assert len(f["time_series/t"]) > 0


def test_query_filters_the_result_database(kerf, server):
    for speed in (5, 10, 20):
        assert kerf(server, "submit", FLUID, *SHORT, "--set", f"wire.speed_m_per_s={speed}",
                    "--watch").returncode == 0
    rows = as_json(kerf(server, "query", "--range", "wire.speed_m_per_s=6:20", "--json"))
    assert sorted(r["wire.speed_m_per_s"] for r in rows) == [10, 20]
    csv = kerf(server, "query", "--range", "wire.speed_m_per_s=:5", "--csv").stdout.strip().splitlines()
    assert len(csv) == 2 and "wire.speed_m_per_s" in csv[0]
    bad = kerf(server, "query", "--range", "wire.sped=1:2")
    assert bad.returncode == 2 and "wire.sped" in bad.stderr


def test_query_and_list_follow_the_pages_to_every_row(kerf, make_server):
    server = make_server(extra=["--max-query-rows", "2"]).start()  # answers of 2 rows at most
    ids = []
    for seed in (81, 82, 83, 84, 85):
        done = as_json(kerf(server, "submit", FLUID, *SHORT, "--set", f"seed={seed}", "--watch", "--json"))
        assert done["state"] == "SUCCEEDED"
        ids.append(done["job_id"])
    rows = as_json(kerf(server, "query", "--json"))
    assert [r["job_id"] for r in rows] == ids[::-1]  # all five, newest first, none twice
    newest = as_json(kerf(server, "query", "--json", "--limit", "3"))
    assert [r["job_id"] for r in newest] == ids[:1:-1]
    csv = kerf(server, "query", "--csv").stdout.strip().splitlines()
    assert len(csv) == 1 + 5
    # The jobs the same way: three pages for all five, two for the newest three.
    assert [j["job_id"] for j in as_json(kerf(server, "list", "--json"))] == ids[::-1]
    assert [j["job_id"] for j in as_json(kerf(server, "list", "--json", "--limit", "3"))] == ids[:1:-1]
    assert [j["job_id"] for j in as_json(kerf(server, "list", "--json", "--limit", "0"))] == ids[::-1]


def test_bad_input_gets_its_code_and_message_and_the_server_keeps_serving(kerf, make_server, tmp_path):
    server = make_server(extra=["--max-queue", "1"]).start()
    cases = []
    bad_value = kerf(server, "submit", FLUID, "--set", "wire.speed_m_per_s=-3")
    cases.append((bad_value, 2, ["INVALID_ARGUMENT", "wire.speed_m_per_s = -3", "(0, 100]"]))
    bad_key = kerf(server, "submit", FLUID, "--set", "wire.sped=3")
    cases.append((bad_key, 2, ["INVALID_ARGUMENT", "wire.sped"]))
    typo = tmp_path / "typo.json"
    typo.write_text('{"wire": {"speeed_m_per_s": 3}}')
    cases.append((kerf(server, "submit", str(typo)), 2, ["speeed_m_per_s"]))
    cases.append((kerf(server, "result", "job-doesnotexist"), 3, ["NOT_FOUND", "job-doesnotexist"]))
    over = kerf(server, "submit", FLUID, "--set", "grains.count=3000", "--set", "window.length_um=5000")
    cases.append((over, 8, ["RESOURCE_EXHAUSTED", "grains.count = 3000"]))  # a limit: never passes
    huge = tmp_path / "huge.json"
    huge.write_text(json.dumps({"grains": {"grit": "F" * (2 << 20)}}))
    cases.append((kerf(server, "submit", str(huge)), 8, ["RESOURCE_EXHAUSTED"]))
    # The queue holds one job: with the worker busy and one waiting, the next is refused.
    blocker = submit(kerf, server, *LONG, "--set", "seed=51")
    wait_for_state(kerf, server, blocker["job_id"], {"RUNNING"})
    submit(kerf, server, *SHORT, "--set", "seed=52")
    cases.append((kerf(server, "submit", FLUID, *SHORT, "--set", "seed=53"), 5, ["RESOURCE_EXHAUSTED", "limit is 1"]))
    for result, code, phrases in cases:
        assert result.returncode == code, (result.args, result.stderr)
        line = result.stderr.strip()
        assert "\n" not in line, f"more than one line: {line!r}"
        for phrase in phrases:
            assert phrase in line, (phrase, line)
    assert server.alive()
    assert kerf(server, "list").returncode == 0
    assert kerf(server, "cancel", blocker["job_id"]).returncode == 0


def test_an_absent_server_is_one_clear_line(kerf, tmp_path):
    class Nowhere:
        address = "127.0.0.1:1"
    result = kerf(Nowhere, "list", timeout=60)
    assert result.returncode == 4 and "127.0.0.1:1" in result.stderr


def test_health_and_reflection_answer(server):
    grpc = pytest.importorskip("grpc")
    channel = grpc.insecure_channel(server.address)
    identity = lambda b: b  # noqa: E731
    check = channel.unary_unary("/grpc.health.v1.Health/Check", request_serializer=identity,
                                response_deserializer=identity)
    assert check(b"", timeout=10) == b"\x08\x01"  # HealthCheckResponse{status: SERVING}
    reflect = channel.stream_stream("/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo",
                                    request_serializer=identity, response_deserializer=identity)
    answer = b"".join(reflect(iter([b"\x3a\x00"]), timeout=10))  # ServerReflectionRequest{list_services: ""}
    assert b"kerf.v1.JobService" in answer


def test_a_killed_server_resumes_from_its_last_periodic_checkpoint(kerf, make_server, kerf_sim):
    first = make_server(extra=["--checkpoint-interval", "0.3"]).start()
    job = submit(kerf, first, *LONG, "--set", "seed=61")
    running = wait_for_state(kerf, first, job["job_id"], {"RUNNING"})
    deadline = time.time() + 60
    while running["progress"]["wall_s"] < 1.0 and time.time() < deadline:  # past a checkpoint or three
        running = wait_for_state(kerf, first, job["job_id"], {"RUNNING"})
    first.kill()  # SIGKILL: no graceful stop, the record was left open

    second = make_server().start()
    resumed = as_json(kerf(second, "watch", job["job_id"], "--json"))
    assert resumed["state"] == "SUCCEEDED", resumed
    assert "resumes from its checkpoint" in (second.work / "server.log").read_text()
    straight = straight_run(kerf_sim, "run.sim_time_s=1.5e-4", "output.progress_interval_s=0.1", "seed=61")
    assert resumed["result"]["state_digest"] == straight["state_digest"]


def test_finished_jobs_past_keep_jobs_leave_the_table_and_their_results_stay(kerf, make_server):
    first = make_server().start()
    done = submit(kerf, first, *SHORT, "--set", "seed=71", "--watch")
    queued_long = submit(kerf, first, *LONG, "--set", "seed=72")
    assert first.stop() == 0
    time.sleep(0.5)
    # 0.2 s: every job that finished before this start is past it; the queued one is not finished.
    second = make_server(extra=["--keep-jobs", str(0.2 / 86400)]).start()
    gone = kerf(second, "watch", done["job_id"])
    assert gone.returncode == 3, gone  # NOT_FOUND: the job left the table
    assert "left the job table" in (second.work / "server.log").read_text()
    ids = [j["job_id"] for j in as_json(kerf(second, "list", "--json"))]
    assert queued_long["job_id"] in ids and done["job_id"] not in ids
    again = submit(kerf, second, *SHORT, "--set", "seed=71")
    assert again["cached"]  # its result stayed
    assert kerf(second, "cancel", queued_long["job_id"]).returncode == 0


def test_a_bad_server_option_names_the_flag_its_value_and_what_it_takes(tmp_path):
    from server_process import binary

    cases = {("--workers", "-1"): "a whole number in [0, 256] (0: remote workers only)",
             ("--worker-timeout", "0.5"): "seconds in [1, 3600]", ("--max-sim-time", "-1"): "seconds > 0",
             ("--max-record-gb", "lots"): "gigabytes in [0, 1e6] (0: no limit)", ("--listen", "nowhere"): "HOST:PORT",
             ("--max-query-rows", "0"): "a whole number >= 1"}
    for (flag, value), allowed in cases.items():
        run = subprocess.run([binary("KERF_SERVER_BIN"), "--db", str(tmp_path / "x.db"), "--data-dir",
                              str(tmp_path / "x"), flag, value], capture_output=True, text=True, timeout=60)
        assert run.returncode == 2, (flag, run.stderr)
        first = run.stderr.splitlines()[0]
        assert first == f"kerf-server: {flag} {value}: not a valid value; it takes {allowed}", first
        joined = subprocess.run([binary("KERF_SERVER_BIN"), f"--db={tmp_path / 'x.db'}", f"{flag}={value}"],
                                capture_output=True, text=True, timeout=60)  # --flag=value reads the same
        assert joined.returncode == 2 and joined.stderr.splitlines()[0] == first, joined.stderr
    assert not (tmp_path / "x.db").exists()  # refused before anything was opened
    helped = subprocess.run([binary("KERF_SERVER_BIN"), "--help"], capture_output=True, text=True, timeout=60)
    assert helped.returncode == 0 and all(flag in helped.stdout for flag, _ in cases)
