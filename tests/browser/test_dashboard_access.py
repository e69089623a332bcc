"""The dashboard of a server with a token file, in headless chromium: the sign-in form first,
and nothing of the API asked before it; a wrong token refused in the server's words; a submit
token signs in, submits a built-in scene from the form (a job that runs to SUCCEEDED in the
list) and cancels its own job from the list; a read token sees neither the form nor a cancel
button; and a session that ends brings the form back."""
import json
import urllib.request

from conftest import token

# A job that runs for minutes (cancelled before then), with few enough snapshots for the server.
LONG = "run.sim_time_s=0.05\noutput.snapshot_interval_s=1e-4"


def api(server, method, path, body=None, name="alice"):
    """One API request with a token (Authorization: Bearer), as a script sends it."""
    data = json.dumps(body).encode() if body is not None else (b"" if method == "POST" else None)
    request = urllib.request.Request(f"http://{server.http}{path}", data=data, method=method,
                                     headers={"Authorization": f"Bearer {token(name)}",
                                              "Content-Type": "application/json"})
    with urllib.request.urlopen(request, timeout=30) as answer:
        return json.loads(answer.read())


def visible(element_id):
    """A script: the element's text once it is shown (it and every ancestor), else false."""
    return f"const e = document.getElementById('{element_id}'); return e.checkVisibility() && e.textContent;"


def is_visible(browser, element_id):
    return browser.run(f"return document.getElementById('{element_id}').checkVisibility()")


def sign_in(browser, secret):
    browser.run("""document.getElementById('sign-in-token').value = arguments[0];
                   document.querySelector('#sign-in button[type=submit]').click();""", secret)


def submit(browser, scene, overrides, labels=""):
    browser.run("""document.getElementById('submit-scene').value = arguments[0];
                   document.getElementById('submit-overrides').value = arguments[1];
                   document.getElementById('submit-labels').value = arguments[2];
                   document.getElementById('submit-button').click();""", scene, overrides, labels)


def followed_after_submit(browser, previous):
    """The job the page follows once it is another than `previous`: the one just submitted."""
    outcome = browser.wait_for(f"""const id = document.getElementById('job-id').textContent;
                                   if (id && id !== '{previous}') return ['job', id];
                                   const e = document.getElementById('submit-error');
                                   return e.checkVisibility() && ['error', e.textContent];""")
    assert outcome[0] == "job", outcome[1]
    return outcome[1]


def row_cells(job_id):
    """A script: the texts of the job's row in the list, once it is there."""
    return f"""const r = document.querySelector('#jobs tr[data-job="{job_id}"]');
               return r && [...r.cells].map((c) => c.textContent);"""


def row_state(browser, job_id, state, timeout_s=30):
    return browser.wait_for(f"""const r = document.querySelector('#jobs tr[data-job="{job_id}"]');
                                return r && r.cells[1].textContent === '{state}';""", timeout_s=timeout_s)


def cancel_buttons(browser):
    return browser.run("return document.querySelectorAll('#jobs button.cancel').length")


def test_signing_in_submitting_and_cancelling_on_a_server_with_tokens(token_server, browser, tmp_path):
    browser.open(f"http://{token_server.http}/")
    assert browser.wait_for("return document.getElementById('sign-in-token').checkVisibility()")
    assert browser.run("return document.getElementById('sign-in-token').type") == "password"
    assert not is_visible(browser, "views") and not is_visible(browser, "sign-out")

    # A token the server does not know: refused, in its words.
    sign_in(browser, "nobody-0123456789abcdef")
    assert "not one this server knows" in browser.wait_for(visible("sign-in-error"))
    assert not is_visible(browser, "views")
    # Until signed in, the page asked the API nothing but who is signed in (and the sign-in).
    asked = browser.run("""return performance.getEntriesByType('resource').map((e) => new URL(e.name).pathname)
                                  .filter((p) => p.startsWith('/api/'));""")
    assert set(asked) == {"/api/session"}, asked
    browser.screenshot(tmp_path / "sign-in.png")

    sign_in(browser, token("alice"))
    assert browser.wait_for(visible("viewer")) == "signed in as alice (submit)"
    assert is_visible(browser, "sign-out") and not is_visible(browser, "sign-in-section")
    # The page keeps no token: not in its input, not in storage, not in a cookie a script reads.
    assert browser.run("""return [document.getElementById('sign-in-token').value, localStorage.length,
                                  sessionStorage.length, document.cookie];""") == ["", 0, 0, ""]

    # The form: the server's scenes, the reference one chosen at first.
    scenes = browser.wait_for("return [...document.getElementById('submit-scene').options].map((o) => o.value)")
    assert {"fluid_only", "reference"} <= set(scenes), scenes
    assert browser.run("return document.getElementById('submit-scene').value") == "reference"
    # A line without '=' is the page's own error (nothing is sent); a value out of range the server's.
    submit(browser, "fluid_only", "run.sim_time_s 2e-6")
    assert browser.wait_for(visible("submit-error")) == \
        """override line 1 "run.sim_time_s 2e-6" has no '=': write key=value"""
    submit(browser, "fluid_only", "wire.speed_m_per_s=-1")
    refused = browser.wait_for(f"const t = document.getElementById('submit-error').textContent; "
                               f"return t.includes('wire.speed_m_per_s') && t;")
    assert "has no '='" not in refused
    assert not is_visible(browser, "job-section")  # neither was submitted

    submit(browser, "fluid_only", "run.sim_time_s=2e-6\n\n seed = 61 \n", "from=dashboard")
    job_id = followed_after_submit(browser, "")
    assert job_id.startswith("job-")
    row = browser.wait_for(row_cells(job_id))
    assert row[6] == "from=dashboard"
    # The new job is followed, and runs to its end in the list.
    assert row_state(browser, job_id, "SUCCEEDED", timeout_s=120)
    assert browser.wait_for("return document.getElementById('job-state').textContent === 'SUCCEEDED'")
    job = api(token_server, "GET", f"/api/jobs/{job_id}")
    assert job["owner"] == "alice" and job["scene"]["run"]["sim_time_s"] == 2e-6 and job["scene"]["seed"] == 61
    assert cancel_buttons(browser) == 0 and not is_visible(browser, "job-cancel")  # finished: nothing to cancel

    # A long job of alice's: cancelled with its row's button.
    submit(browser, "fluid_only", LONG)
    long = followed_after_submit(browser, job_id)
    browser.wait_for(f"""return document.querySelector('#jobs tr[data-job="{long}"] button.cancel') !== null""")
    assert browser.wait_for(visible("job-cancel")) == "cancel"  # the followed job has one too
    browser.screenshot(tmp_path / "submitted.png")
    browser.run(f"""document.querySelector('#jobs tr[data-job="{long}"] button.cancel').click();""")
    assert row_state(browser, long, "CANCELLED")
    assert browser.wait_for("return document.getElementById('job-state').textContent === 'CANCELLED'")
    assert browser.wait_for("return !document.getElementById('job-cancel').checkVisibility()")
    assert not is_visible(browser, "cancel-error") and cancel_buttons(browser) == 0

    # A read token: no submit form, and no cancel button, even on a running job.
    running = api(token_server, "POST", "/api/jobs", {"scene": "fluid_only", "overrides": LONG.split("\n")})["job_id"]
    browser.run("document.getElementById('sign-out').click()")
    assert browser.wait_for("return document.getElementById('sign-in-token').checkVisibility()")
    assert not is_visible(browser, "views") and not is_visible(browser, "sign-in-error")
    sign_in(browser, token("viewer"))
    assert browser.wait_for(visible("viewer")) == "signed in as viewer (read)"
    assert browser.wait_for(row_cells(running))[1] in ("QUEUED", "RUNNING")
    assert not is_visible(browser, "submit-section") and cancel_buttons(browser) == 0
    browser.run(f"""document.querySelector('#jobs tr[data-job="{running}"]').click();""")
    assert browser.wait_for("return document.getElementById('job-state').textContent") in ("QUEUED", "RUNNING")
    assert not is_visible(browser, "job-cancel")

    # The session ends (signed out from another tab): the page's next request, refused 401,
    # brings the sign-in form back.
    browser.run("fetch('/api/session', {method: 'DELETE'});")
    assert browser.wait_for("return document.getElementById('sign-in-token').checkVisibility()", timeout_s=10)
    assert not is_visible(browser, "views") and not is_visible(browser, "viewer")
    assert browser.wait_for(visible("sign-in-error"))
    assert api(token_server, "POST", f"/api/jobs/{running}/cancel")["state"] == "CANCELLED"
