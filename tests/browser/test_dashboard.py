"""The dashboard in a real browser (headless chromium): what a user would check by eye. The
job appears in the table; following it, the state, progress and figures come live, the kerf is
drawn from its snapshots with its shapes unsquashed, and the finished job shows the result
`kerf result` gives. The removal-rate curve grows while a job runs, and a finished job's ends
on its result's rate. A screenshot of the page is left in the test's folder."""
import json
import re
import urllib.request

import pytest

from conftest import SCENES, Server

FLUID = str(SCENES / "fluid_only.json")
FRACTURE = str(SCENES / "fracture_only.json")


def test_the_dashboard_follows_a_job_live_to_its_result(dashboard_server, browser, kerf, tmp_path):
    # Rates from the start (run.warmup=fixed): these runs are shorter than the wire's landing.
    submitted = kerf(dashboard_server, "submit", FLUID, "--set", "run.sim_time_s=6e-5", "--set", "seed=37",
                     "--set", "run.warmup=fixed",
                     "--snapshots", "2e-6", "--label", "study=browser", "--json")
    assert submitted.returncode == 0, submitted.stderr
    job_id = json.loads(submitted.stdout)["job_id"]

    browser.open(f"http://{dashboard_server.http}/")
    row = browser.wait_for(f"""const r = document.querySelector('#jobs tr[data-job="{job_id}"]');
                               return r && [...r.cells].map((c) => c.textContent);""")
    assert row[0] == job_id and row[1] in ("QUEUED", "RUNNING", "SUCCEEDED") and row[6] == "study=browser"
    assert browser.run("return document.getElementById('server-status').dataset.ok") == "true"

    # Follow it by clicking its row, as a user does.
    browser.run(f"""document.querySelector('#jobs tr[data-job="{job_id}"]').click();""")
    assert browser.wait_for("return document.getElementById('job-id').textContent") == job_id
    grains = browser.wait_for("return document.querySelectorAll('#kerf-view path.grain').length")
    assert grains % 3 == 0 and grains > 0  # each grain and its two periodic images
    # The silicon's blocks are 25 um squares: drawn at one scale for x and y they stay square.
    width, height = browser.run("""const b = document.querySelector('#kerf-view path.surface').getBoundingClientRect();
                                   return [b.width, b.height];""")
    assert width > 10 and abs(width - height) <= 1.0, (width, height)
    assert "grains" in browser.run("return document.getElementById('kerf-caption').textContent")
    browser.screenshot(tmp_path / "running.png")

    # The end: the state, a full bar, and the result's figures, equal to what the CLI prints.
    assert browser.wait_for("""const s = document.getElementById('job-state').textContent;
                               return s === 'SUCCEEDED' && s;""", timeout_s=120) == "SUCCEEDED"
    figures = browser.wait_for("""const d = [...document.querySelectorAll('#job-figures dt')];
                                  return d.some((t) => t.textContent === 'state digest') &&
                                         Object.fromEntries(d.map((t) => [t.textContent, t.nextSibling.textContent]));""")
    result = json.loads(kerf(dashboard_server, "result", job_id, "--json").stdout)["result"]
    assert figures["state digest"] == result["state_digest"]
    assert figures["steps"] == f"{result['steps']:,}"
    assert browser.run("return document.getElementById('job-progress-bar').style.width") == "100%"
    # Finished, the kerf comes from the run record, and a slider steps through its snapshots.
    last = browser.wait_for("""const c = document.getElementById('record-controls');
                               return !c.hidden && document.getElementById('snapshot-label').textContent;""")
    count = int(last.split(" of ")[1])
    assert last == f"{count} of {count}" and 590 <= count <= 610  # 6e-5 s recorded every 1e-7 s (the default)
    late_caption = browser.run("return document.getElementById('kerf-caption').textContent")
    browser.run("""const s = document.getElementById('snapshot-index');
                   s.value = '0'; s.dispatchEvent(new Event('input'));""")
    assert browser.wait_for("""const l = document.getElementById('snapshot-label').textContent;
                               return l.startsWith('1 of') && l;""") == f"1 of {count}"
    early_caption = browser.run("return document.getElementById('kerf-caption').textContent")
    assert early_caption != late_caption and early_caption.startswith("t = ")
    # The removal-rate curve, finished, is the run record's: one point a recorded row (the
    # first row's rate is not defined yet, and is not drawn).
    series = json.loads(urllib.request.urlopen(
        f"http://{dashboard_server.http}/api/jobs/{job_id}/time_series?max_points=1000", timeout=30).read())
    chart = browser.wait_for("""const c = document.getElementById('rate-chart');
                                return c.dataset.source === 'record' && {...c.dataset};""")
    drawn = sum(1 for rate in series["removal_rate_m_per_s"] if rate is not None)
    assert int(chart["points"]) == drawn and drawn >= 20, (chart, drawn)
    # This slurry-only scene removes nothing: the caption says so, on a rate's scale.
    assert "no material removed" in browser.run("return document.getElementById('rate-caption').textContent")
    assert float(chart["rateHigh"]) == 1e-9
    browser.screenshot(tmp_path / "finished.png")
    # The page said nothing was wrong.
    assert browser.run("return document.getElementById('job-error').hidden") is True

    # A job the server does not know: the page says so, in the server's words.
    browser.open(f"http://{dashboard_server.http}/?job=job-nosuchjob")
    error = browser.wait_for("""const e = document.getElementById('job-error');
                                return !e.hidden && e.textContent;""")
    assert "job-nosuchjob" in error and "not known to this server" in error


def rate_at_curve_end(browser):
    """The removal rate where the drawn curve ends, read back from the picture: its last
    vertex's height on the chart's rate axis."""
    chart = browser.run("const c = document.getElementById('rate-chart'); return {...c.dataset};")
    line = browser.run("return document.querySelector('#rate-chart path.rate').getAttribute('d')")
    y = float(re.findall(r"[ML]([-\d.]+) ([-\d.]+)", line)[-1][1])
    low, high = float(chart["rateLow"]), float(chart["rateHigh"])
    top, height = float(chart["plotTop"]), float(chart["plotHeight"])
    return high - (y - top) / height * (high - low), (high - low) / height  # the rate, and one unit of the picture


def test_the_rate_curve_grows_live_and_ends_on_the_result(dashboard_server, browser, kerf, tmp_path):
    # Live: a long job's curve gains points from its progress as it runs.
    long = json.loads(kerf(dashboard_server, "submit", FLUID, "--set", "run.sim_time_s=0.05", "--set", "seed=43",
                           "--set", "run.warmup=fixed",
                           "--set", "output.snapshot_interval_s=1e-4", "--json").stdout)["job_id"]
    browser.open(f"http://{dashboard_server.http}/?job={long}")
    first = int(browser.wait_for("""const c = document.getElementById('rate-chart');
                                    return c.dataset.source === 'live' && Number(c.dataset.points) >= 2 &&
                                           c.dataset.points;""", timeout_s=60))
    assert int(browser.wait_for(f"""const n = Number(document.getElementById('rate-chart').dataset.points);
                                    return n > {first} && n;""", timeout_s=60)) > first
    assert browser.run("return document.getElementById('rate-caption').textContent").count("live") == 1
    # A server without tokens: no sign-in, and anyone may submit and cancel.
    assert browser.run("""return ['sign-in-section', 'viewer', 'sign-out', 'submit-section', 'job-cancel']
                              .map((id) => document.getElementById(id).checkVisibility());""") == [False, False, False, True, True]
    assert browser.wait_for(f"""return document.querySelector('#jobs tr[data-job="{long}"] button.cancel') !== null""")
    assert kerf(dashboard_server, "cancel", long).returncode == 0

    # Finished: a run with removal draws its recorded curve, which ends on the result's rate.
    # 150 us: the event log has its 5 cascades, and so an error band, from ~110 us on.
    done = kerf(dashboard_server, "submit", FRACTURE, "--set", "run.sim_time_s=1.5e-4", "--set", "seed=44",
                "--set", "run.warmup=fixed", "--watch", "--json")
    assert done.returncode == 0, done.stderr
    finished = json.loads(done.stdout)
    result = finished["result"]
    assert result["removal_events"] >= 1 and result["removal_rate_m_per_s"] > 0
    browser.open(f"http://{dashboard_server.http}/?job={finished['job_id']}")
    browser.wait_for("return document.getElementById('rate-chart').dataset.source === 'record'")
    rate, unit = rate_at_curve_end(browser)
    assert abs(rate - result["removal_rate_m_per_s"]) <= unit, (rate, unit, result["removal_rate_m_per_s"])
    labels = browser.run("return [...document.querySelectorAll('#rate-chart text')].map((t) => t.textContent)")
    assert "0 s" in labels and "0 m/s" in labels, labels
    assert "no material removed" not in browser.run("return document.getElementById('rate-caption').textContent")
    assert browser.run("return document.querySelector('#rate-chart path.band').getAttribute('d')").endswith("Z")
    browser.screenshot(tmp_path / "rate.png")


def test_the_results_chart_shows_the_database_and_its_preston_fit(dashboard_server, browser, kerf, tmp_path):
    from kerf import fit

    grid = [(5, 1e5), (10, 1e5), (10, 2e5)]
    ids = []
    for speed, pressure in grid:
        done = kerf(dashboard_server, "submit", FRACTURE, "--set", "run.sim_time_s=6e-5", "--set", "seed=46",
                    "--set", f"wire.speed_m_per_s={speed}", "--set", f"wire.pressure_pa={pressure}", "--watch", "--json")
        assert done.returncode == 0, done.stderr
        ids.append(json.loads(done.stdout)["job_id"])
    rows = json.loads(kerf(dashboard_server, "query", "--json").stdout)
    assert sorted(r["job_id"] for r in rows) == sorted(ids)

    browser.open(f"http://{dashboard_server.http}/")
    chart = browser.wait_for("""const c = document.getElementById('results-chart');
                                return c.dataset.points === '3' && {...c.dataset};""")
    # The default view is Preston's: removal rate against p v, with the fit through the origin,
    # the same number kerf.fit gives for these rows.
    x = [r["wire.pressure_pa"] * r["wire.speed_m_per_s"] for r in rows]
    kp, _ = fit.through_origin(x, [r["removal_rate_m_per_s"] for r in rows])
    assert float(chart["kp"]) == pytest.approx(kp, rel=1e-12)
    assert "Preston fit through the origin: kp = " in browser.run(
        "return document.getElementById('results-caption').textContent")
    browser.run("document.getElementById('results-section').scrollIntoView()")
    browser.screenshot(tmp_path / "results.png")
    # Each dot sits where its run's numbers put it on the axes.
    dots = browser.run("""return [...document.querySelectorAll('#results-chart g.result')].map((g) => {
                              const c = g.querySelector('circle');
                              return [g.dataset.job, Number(c.getAttribute('cx')), Number(c.getAttribute('cy'))]; });""")
    by_job = {r["job_id"]: r for r in rows}
    left, width = float(chart["plotLeft"]), float(chart["plotWidth"])
    top, height = float(chart["plotTop"]), float(chart["plotHeight"])
    for job, cx, cy in dots:
        r = by_job[job]
        pv = r["wire.pressure_pa"] * r["wire.speed_m_per_s"]
        assert cx == pytest.approx(left + (pv - float(chart["xLow"])) / (float(chart["xHigh"]) - float(chart["xLow"])) * width, abs=0.01)
        assert cy == pytest.approx(top + (float(chart["yHigh"]) - r["removal_rate_m_per_s"]) /
                                   (float(chart["yHigh"]) - float(chart["yLow"])) * height, abs=0.01)
    # Another axis: roughness against wire speed, without a fit.
    browser.run("""const x = document.getElementById('results-x'); x.value = 'wire.speed_m_per_s';
                   const y = document.getElementById('results-y'); y.value = 'rz_m';
                   y.dispatchEvent(new Event('change'));""")
    assert browser.wait_for("return document.getElementById('results-chart').dataset.kp === '' && "
                            "document.getElementById('results-caption').textContent").startswith(
        "roughness Rz against wire speed, 3 runs")
    assert browser.run("return document.querySelectorAll('#results-chart path.fit').length") == 0
    # Clicking a run's dot follows that job.
    browser.run(f"""document.querySelector('#results-chart g.result[data-job="{ids[1]}"]')
                    .dispatchEvent(new MouseEvent('click', {{bubbles: true}}));""")
    assert browser.wait_for("return document.getElementById('job-id').textContent") == ids[1]


def test_the_results_chart_reads_every_page_of_the_database(tmp_path, browser, kerf):
    # One row a page: twelve runs are twelve pages, more than a chart that stopped at ten would read.
    server = Server(tmp_path, extra=["--http", "127.0.0.1:0", "--max-query-rows", "1"]).start()
    try:
        for seed in range(12):
            done = kerf(server, "submit", FLUID, "--set", "run.sim_time_s=2e-6", "--set", f"seed={700 + seed}",
                        "--watch", "--json")
            assert done.returncode == 0, done.stderr
        browser.open(f"http://{server.http}/")
        chart = browser.wait_for("""const c = document.getElementById('results-chart');
                                    return c.dataset.points === '12' && {...c.dataset};""")
        assert chart["points"] == "12"
    finally:
        server.stop()
