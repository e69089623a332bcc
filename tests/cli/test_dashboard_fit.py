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


def test_the_student_t_table_meets_the_closed_forms_and_the_expansion():
    # kerf.fit.t975 reads the table the engine and the dashboard read (student_t_975.json):
    # the closed forms at 1, 2 and 4 degrees of freedom, and A&S 26.7.5 far out.
    p = 0.975
    a = 4 * p * (1 - p)
    q = math.cos(math.acos(math.sqrt(a)) / 3) / math.sqrt(a)
    assert math.isclose(fit.t975(1), math.tan(math.pi * (p - 0.5)), abs_tol=1e-6)
    assert math.isclose(fit.t975(2), (2 * p - 1) / math.sqrt(2 * p * (1 - p)), abs_tol=1e-6)
    assert math.isclose(fit.t975(4), 2 * math.sqrt(q - 1), abs_tol=1e-6)
    z = 1.959963984540054
    g = [(z ** 3 + z) / 4, (5 * z ** 5 + 16 * z ** 3 + 3 * z) / 96,
         (3 * z ** 7 + 19 * z ** 5 + 17 * z ** 3 - 15 * z) / 384,
         (79 * z ** 9 + 776 * z ** 7 + 1482 * z ** 5 - 1920 * z ** 3 - 945 * z) / 92160]
    for dof in range(30, 3000):
        expansion = z + sum(gi / dof ** (i + 1) for i, gi in enumerate(g))
        assert math.isclose(fit.t975(dof), expansion, abs_tol=2e-5), dof
    assert all(fit.t975(d) > fit.t975(d + 1) for d in range(1, 3000))
    assert math.isnan(fit.t975(0))
