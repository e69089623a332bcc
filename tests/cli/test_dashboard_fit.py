"""The dashboard's Preston line and its interval (clients/web/dashboard.mjs, run under Node)
against kerf.fit's (clients/python/kerf/fit.py) on the same points: the slope, the 95 % half
width and the Student t they use, for every point count a chart meets."""
import json
import math
import pathlib
import random
import shutil
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "clients" / "python"))

from kerf import fit  # noqa: E402

DASHBOARD = ROOT / "clients" / "web" / "dashboard.mjs"


def dashboard(cases):
    """throughOrigin and t975 of the dashboard for each (xs, ys), as Node computes them."""
    node = shutil.which("node") or shutil.which("nodejs")
    assert node, "node is needed (deploy/install-deps.sh installs nodejs)"
    script = (f"const m = await import({json.dumps(DASHBOARD.as_uri())});"
              "const cases = JSON.parse(process.argv[1]);"
              "console.log(JSON.stringify(cases.map(([xs, ys]) => {"
              "  const f = m.throughOrigin(xs, ys);"
              "  return {k: f.k, half: Number.isNaN(f.half) ? null : f.half, t: m.t975(xs.length - 1)}; })));")
    out = subprocess.run([node, "--input-type=module", "-e", script, json.dumps(cases)],
                         capture_output=True, text=True, timeout=60, check=True)
    return json.loads(out.stdout)


def test_the_dashboards_preston_interval_is_kerf_fits():
    rng = random.Random(7)
    cases = []
    for n in list(range(2, 41)) + [60, 200]:
        xs = [rng.uniform(0.2e5, 4e5) for _ in range(n)]  # lapping pressure, Pa
        ys = [5e-9 * x * rng.uniform(0.6, 1.4) for x in xs]  # removal rate, m/s
        cases.append((xs, ys))
    for (xs, ys), js in zip(cases, dashboard(cases)):
        k, half = fit.through_origin(xs, ys)
        assert math.isclose(js["k"], k, rel_tol=1e-12), len(xs)
        assert math.isclose(js["half"], half, rel_tol=1e-12), (len(xs), js["half"], half)
        assert js["t"] == fit.t975(len(xs) - 1), len(xs)
