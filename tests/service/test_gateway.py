"""The HTTP gateway (kerf-server --http): the dashboard's JSON API and event streams agree with
the gRPC service, bad requests are refused without harm, and a stopping server ends its streams.
Plain urllib and sockets: what a browser or curl would send."""
import http.client
import json
import pathlib
import socket
import subprocess
import urllib.error
import urllib.request

import pytest

from conftest import SCENES

FLUID = str(SCENES / "fluid_only.json")
SHORT = ["--set", "run.sim_time_s=2e-6"]
WEB = pathlib.Path(__file__).resolve().parents[2] / "clients" / "web"


@pytest.fixture
def gateway(make_server):
    return make_server(extra=["--http", "127.0.0.1:0"]).start()


def get(server, path):
    """(status, headers, body bytes) of GET path."""
    try:
        with urllib.request.urlopen(f"http://{server.http}{path}", timeout=30) as answer:
            return answer.status, answer.headers, answer.read()
    except urllib.error.HTTPError as e:
        return e.code, e.headers, e.read()


def get_json(server, path, status=200):
    code, headers, body = get(server, path)
    assert code == status, body
    assert headers["Content-Type"] == "application/json"
    return json.loads(body)


def events(server, path, until=None):
    """The (event, data) pairs of an event stream, to its end (or until `until` says stop)."""
    connection = http.client.HTTPConnection(server.http, timeout=60)
    connection.request("GET", path)
    answer = connection.getresponse()
    assert answer.status == 200 and answer.headers["Content-Type"] == "text/event-stream"
    out, name = [], None
    while True:
        line = answer.readline()
        if not line:
            break
        line = line.decode().rstrip("\n")
        if line.startswith("event: "):
            name = line[len("event: "):]
        elif line.startswith("data: "):
            out.append((name, json.loads(line[len("data: "):])))
            if until and until(out):
                break
    connection.close()
    return out


def submit(kerf, server, *args):
    done = kerf(server, "submit", FLUID, *args, "--json")
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def test_the_api_answers_what_the_grpc_service_does(kerf, gateway):
    ids = []
    for seed in (31, 32, 33):
        outcome = json.loads(kerf(gateway, "submit", FLUID, *SHORT, "--set", f"seed={seed}",
                                  "--label", "study=gw", "--watch", "--json").stdout)
        assert outcome["state"] == "SUCCEEDED"
        ids.append(outcome["job_id"])
    listed = get_json(gateway, "/api/jobs")
    cli = json.loads(kerf(gateway, "list", "--json").stdout)
    assert [j["job_id"] for j in listed["jobs"]] == [j["job_id"] for j in cli] == ids[::-1]
    assert listed["next_page_token"] == ""
    first = listed["jobs"][0]
    assert first["state"] == "SUCCEEDED" and first["labels"] == {"study": "gw"} and first["cached"] is False
    assert int(first["progress"]["steps"]) > 0  # protobuf's JSON: 64-bit integers as strings
    assert first["scene"]["grains"]["grit"]  # the resolved scene, every default written out

    # Filters and pages, as List's.
    assert get_json(gateway, "/api/jobs?state=RUNNING")["jobs"] == []
    assert len(get_json(gateway, "/api/jobs?state=SUCCEEDED&label=study%3Dgw")["jobs"]) == 3
    page = get_json(gateway, "/api/jobs?limit=2")
    assert [j["job_id"] for j in page["jobs"]] == ids[:0:-1] and page["next_page_token"]
    rest = get_json(gateway, f"/api/jobs?limit=2&page_token={page['next_page_token']}")
    assert [j["job_id"] for j in rest["jobs"]] == ids[:1] and rest["next_page_token"] == ""
    for bad, words in (("state=DONE", "state = DONE"), ("label=nokey", "label = nokey"),
                       ("limit=-1", "limit = -1"), ("limit=2x", "limit = 2x"), ("page_token=x", "page_token 'x'")):
        assert words in get_json(gateway, f"/api/jobs?{bad}", status=400)["error"]

    # One job, and its result: the numbers of `kerf result --json`, to the bit.
    assert get_json(gateway, f"/api/jobs/{ids[0]}")["hash"] == cli[-1]["hash"]
    result = get_json(gateway, f"/api/jobs/{ids[0]}/result")
    expected = json.loads(kerf(gateway, "result", ids[0], "--json").stdout)["result"]
    assert result["job"]["job_id"] == ids[0]
    for key in ("removal_rate_m_per_s", "rz_m", "sim_time_s", "state_digest"):
        assert result["result"][key] == expected[key], key
    missing = get_json(gateway, "/api/jobs/job-nosuchjob", status=404)["error"]
    assert "job-nosuchjob" in missing
    assert "job-nosuchjob" in get_json(gateway, "/api/jobs/job-nosuchjob/result", status=404)["error"]


def test_the_result_database_answers_as_query_does(kerf, gateway):
    ids = {}
    for speed in (5, 10, 20):
        outcome = submit(kerf, gateway, *SHORT, "--set", f"wire.speed_m_per_s={speed}", "--set", "seed=45", "--watch")
        assert outcome["state"] == "SUCCEEDED"
        ids[speed] = outcome["job_id"]
    every = get_json(gateway, "/api/results")
    cli = json.loads(kerf(gateway, "query", "--json").stdout)
    assert [r["job_id"] for r in every["rows"]] == [r["job_id"] for r in cli] == [ids[20], ids[10], ids[5]]
    assert every["next_page_token"] == ""
    row = every["rows"][0]
    assert row["scene"]["wire"]["speed_m_per_s"] == 20 and row["result"]["sim_time_s"] > 0
    assert row["result"]["removal_rate_m_per_s"] == cli[0]["removal_rate_m_per_s"]  # to the bit

    # Ranges with either bound, grits, pages: QueryResults' own filters.
    def job_ids(query):
        return [r["job_id"] for r in get_json(gateway, f"/api/results?{query}")["rows"]]
    assert job_ids("range=wire.speed_m_per_s%3D6%3A") == [ids[20], ids[10]]
    assert job_ids("range=wire.speed_m_per_s=:10") == [ids[10], ids[5]]
    assert job_ids("range=wire.speed_m_per_s=6:12&range=sim_time_s=0:1") == [ids[10]]
    grit = row["scene"]["grains"]["grit"]
    assert len(job_ids(f"grit={grit}")) == 3 and job_ids("grit=F1200") == []
    page = get_json(gateway, "/api/results?limit=2")
    assert [r["job_id"] for r in page["rows"]] == [ids[20], ids[10]] and page["next_page_token"]
    assert job_ids(f"limit=2&page_token={page['next_page_token']}") == [ids[5]]
    for bad, words in (("range=speed", "range = speed is not FIELD=MIN:MAX"),
                       ("range=wire.speed_m_per_s=a:b", "range = wire.speed_m_per_s=a:b is not"),
                       ("range=colour=1:2", "colour"), ("limit=x", "limit = x")):
        assert words in get_json(gateway, f"/api/results?{bad}", status=400)["error"], bad


def test_an_event_stream_follows_a_job_to_its_end(kerf, gateway):
    job = submit(kerf, gateway, "--set", "run.sim_time_s=2e-5", "--set", "seed=34", "--snapshots", "2e-6")
    stream = events(gateway, f"/api/jobs/{job['job_id']}/events")
    names = [name for name, _ in stream]
    # The final state, then the result, then the end: Watch's order.
    assert names[0] == "job" and names[-3:] == ["job", "result", "end"] and names.count("result") == 1
    assert stream[-3][1]["state"] == "SUCCEEDED"
    times = [data["sim_time_s"] for name, data in stream if name == "progress"]
    assert times == sorted(times)
    snapshots = [data for name, data in stream if name == "snapshot"]
    assert snapshots, names
    for snap in snapshots:
        assert snap["window_length_m"] > 0 and snap["grains"] and snap["surface"]
        for polygon in snap["grains"] + snap["surface"] + [snap["wire"]]:
            assert len(polygon["x"]) == len(polygon["y"]) >= 3
    assert [s["t"] for s in snapshots] == sorted(s["t"] for s in snapshots)
    result = dict(stream)["result"]
    expected = json.loads(kerf(gateway, "result", job["job_id"], "--json").stdout)["result"]
    assert result["state_digest"] == expected["state_digest"]

    # A finished job's stream is its state, last progress and result at once; ?snapshots=0
    # leaves snapshots out.
    again = events(gateway, f"/api/jobs/{job['job_id']}/events?snapshots=0")
    assert [name for name, _ in again] == ["job", "progress", "result", "end"]
    assert again[2][1] == result
    quiet = submit(kerf, gateway, "--set", "run.sim_time_s=1e-5", "--set", "seed=35", "--snapshots", "2e-6")
    assert "snapshot" not in [name for name, _ in events(gateway, f"/api/jobs/{quiet['job_id']}/events?snapshots=0")]
    code, _, body = get(gateway, "/api/jobs/job-nosuchjob/events")
    assert code == 404 and b"job-nosuchjob" in body


def test_a_finished_jobs_snapshots_come_from_its_run_record(kerf, gateway, tmp_path):
    import h5py
    import numpy as np

    job = submit(kerf, gateway, "--set", "run.sim_time_s=1e-5", "--set", "seed=38",
                 "--set", "output.snapshot_interval_s=2e-6", "--watch")
    assert job["state"] == "SUCCEEDED"
    record = tmp_path / "run.h5"
    assert kerf(gateway, "download", job["job_id"], "--out", str(record)).returncode == 0
    with h5py.File(record, "r") as f:
        count = int(f["snapshots"].attrs["count"])
        first_t = float(f["snapshots/0"].attrs["t"])
        last = f[f"snapshots/{count - 1}"]
        last_grains = np.asarray(last["grain_vertices"][()])
        last_t = float(last.attrs["t"])
    assert count >= 3
    latest = get_json(gateway, f"/api/jobs/{job['job_id']}/snapshot")
    assert (latest["index"], latest["count"]) == (count - 1, count)
    snap = latest["snapshot"]
    assert snap["t"] == last_t and snap["window_length_m"] == pytest.approx(200e-6, rel=1e-15)
    xs = np.concatenate([g["x"] for g in snap["grains"]])
    ys = np.concatenate([g["y"] for g in snap["grains"]])
    assert np.array_equal(np.column_stack([xs, ys]), last_grains)  # the record's vertices, to the bit
    assert get_json(gateway, f"/api/jobs/{job['job_id']}/snapshot?index=0")["snapshot"]["t"] == first_t
    assert get_json(gateway, f"/api/jobs/{job['job_id']}/snapshot?index=-{count}")["index"] == 0
    for bad, words in ((str(count), f"index = {count} is not a snapshot"), ("x", "index = x is not a whole number")):
        error = get_json(gateway, f"/api/jobs/{job['job_id']}/snapshot?index={bad}", status=400)["error"]
        assert words in error and (bad == "x" or f"0 to {count - 1}" in error), error

    # A scene that records no snapshots still records its end: one, at the final time.
    none = submit(kerf, gateway, "--set", "run.sim_time_s=2e-6", "--set", "seed=39",
                  "--set", "output.snapshot_interval_s=0", "--watch")
    only = get_json(gateway, f"/api/jobs/{none['job_id']}/snapshot")
    assert (only["index"], only["count"]) == (0, 1) and only["snapshot"]["t"] == pytest.approx(2e-6, rel=1e-3)
    assert "job-nosuchjob" in get_json(gateway, "/api/jobs/job-nosuchjob/snapshot", status=404)["error"]


def test_a_finished_jobs_time_series_comes_from_its_run_record(kerf, gateway, tmp_path):
    import h5py
    import numpy as np

    # Rates from the start (run.warmup=fixed): 20 us is within the wire's landing.
    job = submit(kerf, gateway, "--set", "run.sim_time_s=2e-5", "--set", "seed=40", "--set", "run.warmup=fixed", "--watch")
    assert job["state"] == "SUCCEEDED"
    record = tmp_path / "run.h5"
    assert kerf(gateway, "download", job["job_id"], "--out", str(record)).returncode == 0
    with h5py.File(record, "r") as f:
        columns = {name: np.asarray(f["time_series"][name][()]) for name in f["time_series"]}
    rows = len(columns["t"])
    assert rows >= 20, rows
    url = f"/api/jobs/{job['job_id']}/time_series"

    whole = get_json(gateway, f"{url}?max_points={rows}")
    assert (whole["count"], whole["stride"]) == (rows, 1)
    assert set(whole) == set(columns) | {"count", "stride"}
    for name, values in columns.items():
        # To the bit; a rate not yet defined (the first row's NaN) comes as null.
        assert np.array_equal(np.asarray(whole[name], dtype=values.dtype), values, equal_nan=True), name

    # Thinned: evenly spaced rows from the first, and the last, never more than asked.
    thinned = get_json(gateway, f"{url}?max_points=7")
    stride = thinned["stride"]
    picked = list(range(0, rows - 1, stride)) + [rows - 1]
    assert len(picked) <= 7 and stride == -(-(rows - 1) // 6)
    assert thinned["t"] == columns["t"][picked].tolist()
    assert thinned["steps"] == columns["steps"][picked].tolist()
    # The default is a plot's worth: every row of a run this short.
    assert get_json(gateway, url)["count"] == rows and len(get_json(gateway, url)["t"]) == rows

    # The curve ends on the result: the last row is the run's final removal rate.
    result = get_json(gateway, f"/api/jobs/{job['job_id']}/result")["result"]
    assert whole["removal_rate_m_per_s"][-1] == result["removal_rate_m_per_s"]
    assert whole["t"][-1] == pytest.approx(result["sim_time_s"], rel=1e-12)

    for bad in ("1", "x", "100001"):
        error = get_json(gateway, f"{url}?max_points={bad}", status=400)["error"]
        assert f"max_points = {bad} is not a whole number in [2, 100000]" in error, error
    assert "job-nosuchjob" in get_json(gateway, "/api/jobs/job-nosuchjob/time_series", status=404)["error"]
    # A job still waiting or running has no record to read yet (live, its progress events are the curve).
    long = submit(kerf, gateway, "--set", "run.sim_time_s=0.05", "--set", "seed=41",
                  "--set", "output.snapshot_interval_s=1e-4")
    error = get_json(gateway, f"/api/jobs/{long['job_id']}/time_series", status=409)["error"]
    assert "once the job has ended" in error, error
    assert kerf(gateway, "cancel", long["job_id"]).returncode == 0


def raw(server, data):
    host, port = server.http.rsplit(":", 1)
    with socket.create_connection((host, int(port)), timeout=30) as s:
        s.sendall(data)
        chunks = []
        while chunk := s.recv(65536):
            chunks.append(chunk)
    return b"".join(chunks)


def test_bad_requests_are_refused_and_the_server_keeps_serving(kerf, gateway):
    assert raw(gateway, b"\x16\x03\x01\x02\x00 TLS hello?\r\n\r\n").startswith(b"HTTP/1.1 400 ")
    assert raw(gateway, b"GET / HTTP/1.1\r\nX: " + b"a" * 20000 + b"\r\n\r\n").startswith(b"HTTP/1.1 431 ")
    posted = raw(gateway, b"POST /api/jobs HTTP/1.1\r\nContent-Length: 2\r\n\r\n{}")
    assert posted.startswith(b"HTTP/1.1 400 ") and b"names no scene" in posted
    put = raw(gateway, b"PUT /api/results HTTP/1.1\r\nContent-Length: 2\r\n\r\n{}")
    assert put.startswith(b"HTTP/1.1 405 ") and b"Allow: GET, HEAD\r\n" in put
    for path in ("/nothing", "/../../etc/passwd", "/api/jobs/x/y", "/api/jobsx"):
        code, _, body = get(gateway, path)
        assert code == 404, path
    head = raw(gateway, b"HEAD /healthz HTTP/1.1\r\n\r\n")
    assert head.startswith(b"HTTP/1.1 200 ") and head.endswith(b"\r\n\r\n")  # no body
    assert get(gateway, "/healthz")[2] == b"ok\n"
    assert gateway.alive() and kerf(gateway, "list").returncode == 0  # gRPC untouched


def test_the_dashboard_is_served_as_its_sources(gateway):
    code, headers, page = get(gateway, "/")
    assert code == 200 and headers["Content-Type"] == "text/html; charset=utf-8"
    assert page == (WEB / "index.html").read_bytes()
    for name, kind in (("dashboard.mjs", "text/javascript"), ("dashboard.css", "text/css"),
                       ("student_t_975.json", "application/json")):
        code, headers, body = get(gateway, "/" + name)
        assert code == 200 and headers["Content-Type"].startswith(kind)
        assert body == (WEB / name).read_bytes(), name  # the build embeds the files unchanged


def test_a_stopping_server_ends_its_streams_with_closed(kerf, gateway):
    job = submit(kerf, gateway, "--set", "run.sim_time_s=1.5e-4", "--set", "seed=36")
    seen = events(gateway, f"/api/jobs/{job['job_id']}/events",
                  until=lambda got: any(n == "progress" and d["steps"] != "0" for n, d in got))
    assert seen[0][0] == "job"
    early = get_json(gateway, f"/api/jobs/{job['job_id']}/result", status=409)["error"]
    assert "RUNNING" in early and "no result yet" in early
    assert "RUNNING" in get_json(gateway, f"/api/jobs/{job['job_id']}/snapshot", status=409)["error"]
    connection = http.client.HTTPConnection(gateway.http, timeout=60)
    connection.request("GET", f"/api/jobs/{job['job_id']}/events")
    answer = connection.getresponse()
    assert answer.readline().startswith(b"event: job")
    assert gateway.stop() == 0
    rest = answer.read().decode()
    assert "event: closed\ndata: {}\n\n" in rest  # the page reconnects later; the job is requeued
    connection.close()


def test_a_server_without_http_opens_no_gateway_and_a_bad_address_is_refused(server, tmp_path):
    assert server.http is None
    bad = subprocess.run([server.proc.args[0], "--listen", "127.0.0.1:0", "--db", str(tmp_path / "b.db"),
                          "--data-dir", str(tmp_path / "b"), "--http", "nowhere"],
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "--http nowhere" in bad.stderr
