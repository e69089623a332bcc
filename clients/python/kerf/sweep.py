"""Parametric sweeps on kerf-server: a grid of scenes times replicas, one table of means.

    table = kerf.sweep(client, "engine/scenes/reference.json",
                       {"wire.speed_m_per_s": [5, 10, 20]}, replicas=3, run__sim_time_s=1e-4)
    table.to_csv("speed.csv"); print(kerf.fit.preston(table))

Everything is submitted before anything is awaited, so that the server's workers stay busy and
cache hits (the same physics run before, by anyone) come back at once; then the jobs are polled
to their end with a progress line on stderr. Only the standard library: this module is imported
by `import kerf`, which must work without grpc (the client is the caller's).

Note: `kerf.sweep` is this module's function (the package rebinds the name), so import the
rest by name: `from kerf.sweep import SweepTable`.
"""
import csv
import itertools
import sys
import time

from kerf import errors, fit

# Resolved scene values every row carries, grid key or not: the Preston fit and the plots need them.
AXES = ("wire.speed_m_per_s", "wire.pressure_pa", "grains.grit")
STATS = ("n", "failed", "cached", "removal_rate_m_per_s", "removal_rate_ci95_m_per_s", "rz_m", "rz_ci95_m",
         "preston_m2_per_n", "removal_events_mean", "wall_s_mean")


def grid_points(grid):
    """The points of a grid: {dotted.path: [values]} is the cartesian product in key order;
    a list of dicts is taken as the points themselves."""
    if isinstance(grid, dict):
        keys = list(grid)
        for key, values in grid.items():
            if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
                raise TypeError(f"grid[{key!r}] must be a list of values, not {values!r}")
        return [dict(zip(keys, combo)) for combo in itertools.product(*(list(grid[k]) for k in keys))]
    points = [dict(p) for p in grid]
    for p in points:
        if not isinstance(p, dict):
            raise TypeError(f"a grid given as a list holds dicts of dotted.path: value, not {p!r}")
    return points


class Run:
    """One replica of one point: the seed it ran with, its job and, when it succeeded, its result."""

    def __init__(self, point_index, point, seed, job):
        self.point_index, self.point, self.seed, self.job = point_index, point, seed, job
        self.cached = job.cached  # as submitted: answered from the store
        self.result = None

    def as_row(self):
        r = self.result or {}
        return {**self.point, "seed": self.seed, "job_id": self.job.id, "hash": self.job.hash,
                "state": self.job.state, "cached": self.cached,
                **{k: r.get(k) for k in ("removal_rate_m_per_s", "removal_rate_stderr_m_per_s", "rz_m",
                                         "preston_m2_per_n", "removal_events", "wall_s", "state_digest")}}


class SweepTable:
    """One row (a dict) per grid point, in grid order: the point's values, the resolved
    wire speed, pressure and grit, the replica count n (succeeded runs), failed and cached
    counts, and means with 95 % half-widths (Student t over replicas) of the removal rate and
    Rz, the mean Preston coefficient, events and wall time. `runs` holds every run."""

    def __init__(self, rows, runs=()):
        self.rows = list(rows)
        self.runs = list(runs)

    @property
    def columns(self):
        seen = {}
        for row in self.rows:
            seen.update(dict.fromkeys(row))
        return list(seen)

    @property
    def cached(self):
        """How many runs were answered from the result store."""
        return sum(1 for r in self.runs if r.cached) if self.runs else sum(int(r["cached"]) for r in self.rows)

    def __iter__(self):
        return iter(self.rows)

    def __len__(self):
        return len(self.rows)

    def __getitem__(self, i):
        return self.rows[i]

    def __repr__(self):
        return f"SweepTable({len(self.rows)} points, {len(self.runs)} runs, columns={self.columns})"

    def to_csv(self, path):
        with open(path, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=self.columns)
            w.writeheader()
            for row in self.rows:
                w.writerow({k: repr(v) if isinstance(v, float) else v for k, v in row.items()})
        return path

    @classmethod
    def from_csv(cls, path):
        """A table written by to_csv (numbers read back as numbers), e.g. for kerf.plots."""
        with open(path, newline="") as f:
            return cls([{k: _number(v) for k, v in row.items()} for row in csv.DictReader(f)])


def _number(text):
    """int, float or the text itself: how a CSV cell or a --grid value is read."""
    if text in ("True", "False"):
        return text == "True"
    for kind in (int, float):
        try:
            return kind(text)
        except (TypeError, ValueError):
            pass
    return text


def _resolved(result, path):
    node = result.get("scene", {})
    for part in path.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node


def _summary(point, runs):
    ok = [r.result for r in runs if r.result is not None]
    row = dict(point)
    for axis in AXES:
        if axis not in row and ok:
            row[axis] = _resolved(ok[0], axis)
    rr, rr_half = fit.mean_ci95(r["removal_rate_m_per_s"] for r in ok)
    rz, rz_half = fit.mean_ci95(r["rz_m"] for r in ok)
    row.update(n=len(ok), failed=len(runs) - len(ok), cached=sum(1 for r in runs if r.cached),
               removal_rate_m_per_s=rr, removal_rate_ci95_m_per_s=rr_half, rz_m=rz, rz_ci95_m=rz_half,
               preston_m2_per_n=fit.mean_ci95(r["preston_m2_per_n"] for r in ok)[0],
               removal_events_mean=fit.mean_ci95(r["removal_events"] for r in ok)[0],
               wall_s_mean=fit.mean_ci95(r["wall_s"] for r in ok)[0])
    return row


class _Progress:
    """done/total on one stderr line: redrawn in place on a terminal, else every few seconds."""

    def __init__(self, total, stream, every_s=2.0):
        self.total, self.stream, self.every_s = total, stream, every_s
        self.tty = bool(stream) and hasattr(stream, "isatty") and stream.isatty()
        self.last_text, self.last_time = None, 0.0

    def show(self, done, running, cached, failed, final=False):
        if not self.stream:
            return
        text = f"sweep: {done}/{self.total} done ({cached} cached), {running} running, {failed} failed"
        now = time.monotonic()
        if self.tty:
            self.stream.write("\r" + text + ("\n" if final else ""))
        elif final or (text != self.last_text and now - self.last_time >= self.every_s):
            self.stream.write(text + "\n")
            self.last_time = now
        self.last_text = text
        self.stream.flush()


def _base_seed(scene, overrides):
    if "seed" in overrides:
        return int(overrides["seed"])
    return scene.seed if scene.HasField("seed") else 1  # the engine's default seed


def _submit(client, base, point, seed, options, pending_jobs):
    """Submits one run; a full queue is waited out, a limit on the scene itself is raised."""
    while True:
        try:
            return client.submit(base, overrides={**options["overrides"], **point, "seed": seed},
                                 priority=options["priority"], labels=options["labels"],
                                 skip_cache=options["skip_cache"])
        except errors.ResourceExhausted as refused:
            waiting = [j for j in pending_jobs() if not j.done]
            if refused.refusal == "over-limit" or (refused.refusal is None and not waiting):
                # Grains, simulated time: no waiting lifts it. (A server that does not say which
                # refusal it is: a full queue is believed only while our own jobs wait.)
                raise
            if waiting:
                _wait_for_any(waiting)
            else:
                _wait_for_room()  # the queue is full of other clients' jobs


def _wait_for_any(jobs, poll_s=0.2):
    while True:
        for job in jobs:
            if job.refresh().done:
                return
        time.sleep(poll_s)


def _wait_for_room(pause_s=1.0):
    """A pause before submitting again into a queue that others fill: a job of theirs must
    start for room to open, and a run takes seconds, so a second's pause costs little."""
    time.sleep(pause_s)


def sweep(client, base, grid, replicas=1, *, overrides=None, priority=0, labels=None, skip_cache=False,
          progress=True, poll_s=0.1, **keyword_overrides):
    """Runs every grid point `replicas` times on the server and returns a SweepTable.

    base: the scene (dict, JSON file or Scene); grid: {dotted.path: [values]} (cartesian
    product) or a list of {dotted.path: value} points; replicas vary `seed`: replica r runs
    with seed s0 + r, s0 the point's seed (grid, overrides, base scene, else 1, the default).
    overrides / keyword overrides (wire__pressure_pa=2e5) apply to every run. Jobs that fail
    are counted in the row's `failed`, not raised; a full queue is waited out; any other
    refused submit raises (runs already submitted go on, and their results land in the cache).
    progress: True for stderr (looked up at the call, so that a redirected stderr is honoured),
    a stream, or None/False."""
    from kerf import client as client_module  # grpc is needed from here on, not at import

    common = client_module.override_strings(overrides, **keyword_overrides)
    common = dict(s.split("=", 1) for s in common)
    if progress is True:
        progress = sys.stderr
    options = {"overrides": common, "priority": priority, "labels": labels, "skip_cache": skip_cache}
    points = grid_points(grid)
    base = client_module.scene_message(base)  # read (and checked) once, not once a run
    s0 = _base_seed(base, common)
    runs = []
    for i, point in enumerate(points):
        first = int(point["seed"]) if "seed" in point else s0
        for r in range(replicas):
            job = _submit(client, base, point, first + r, options, lambda: [x.job for x in runs])
            runs.append(Run(i, point, first + r, job))

    _await(runs, _Progress(len(runs), progress), poll_s)
    results = {}
    for run in runs:
        if run.job.state == "SUCCEEDED":
            if run.job.id not in results:
                results[run.job.id] = run.job.result(wait=False)
            run.result = results[run.job.id]
        elif progress:
            progress.write(f"sweep: {run.job.id} {point_text(run.point)} seed={run.seed}: {run.job.state}"
                           f"{': ' + run.job.error if run.job.error else ''}\n")
    rows = [_summary(p, [r for r in runs if r.point_index == i]) for i, p in enumerate(points)]
    return SweepTable(rows, runs)


def point_text(point):
    return " ".join(f"{k}={v}" for k, v in point.items())


def _await(runs, shown, poll_s):
    """Polls the unfinished jobs (each job id once) until all have ended, backing off to 1 s."""
    by_id = {}
    for run in runs:
        by_id.setdefault(run.job.id, []).append(run)
    interval = poll_s
    while True:
        pending = [rs for rs in by_id.values() if not rs[0].job.done]
        for rs in pending:
            rs[0].job.refresh()
            for other in rs[1:]:
                other.job = rs[0].job
        done = sum(len(rs) for rs in by_id.values() if rs[0].job.done)
        running = sum(len(rs) for rs in by_id.values() if rs[0].job.state == "RUNNING")
        failed = sum(len(rs) for rs in by_id.values() if rs[0].job.state in ("FAILED", "CANCELLED"))
        cached = sum(1 for r in runs if r.cached)
        finished = done == len(runs)
        shown.show(done, running, cached, failed, final=finished)
        if finished:
            return
        time.sleep(interval)
        interval = min(1.0, interval * 1.5)
