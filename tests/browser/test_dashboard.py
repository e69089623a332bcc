"""The dashboard in a real browser (headless chromium): what a user would check by eye. The
job appears in the table; following it, the state, progress and figures come live, the kerf is
drawn from its snapshots with its shapes unsquashed, and the finished job shows the result
`kerf result` gives. A screenshot of the page is left in the test's folder."""
import json

from conftest import SCENES

FLUID = str(SCENES / "fluid_only.json")


def test_the_dashboard_follows_a_job_live_to_its_result(dashboard_server, browser, kerf, tmp_path):
    submitted = kerf(dashboard_server, "submit", FLUID, "--set", "run.sim_time_s=6e-5", "--set", "seed=37",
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
    browser.screenshot(tmp_path / "finished.png")
    # The page said nothing was wrong.
    assert browser.run("return document.getElementById('job-error').hidden") is True

    # A job the server does not know: the page says so, in the server's words.
    browser.open(f"http://{dashboard_server.http}/?job=job-nosuchjob")
    error = browser.wait_for("""const e = document.getElementById('job-error');
                                return !e.hidden && e.textContent;""")
    assert "job-nosuchjob" in error and "not known to this server" in error
