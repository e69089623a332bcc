"""python3 -m kerf: the verbs of the C++ `kerf` CLI, plus `sweep` and `plot`.

Same options, JSON shapes, one-line errors (`kerf: VERB: CODE: message` on stderr) and exit
codes as clients/cpp (README there): 0 ok (for a job: it SUCCEEDED), 1 the job FAILED or was
CANCELLED, 2 usage or INVALID_ARGUMENT, 3 NOT_FOUND, 4 unreachable (UNAVAILABLE, a deadline),
5 RESOURCE_EXHAUSTED with the queue full (the same request passes later), 6 not finished
(result or download of a queued or running job), 7 any other error, 8 RESOURCE_EXHAUSTED over
a limit of the server (it never passes as it is), 9 UNAUTHENTICATED or PERMISSION_DENIED. The
server is --server, else $KERF_SERVER, else 127.0.0.1:50051; its token --token-file, else
$KERF_TOKEN, else the file $KERF_TOKEN_FILE; a TLS server's CA --ca, else $KERF_CA.
"""
import argparse
import csv
import json
import math
import sys
import time

from kerf import errors

EXIT_OK, EXIT_JOB_FAILED, EXIT_USAGE, EXIT_NOT_FOUND, EXIT_UNREACHABLE, EXIT_EXHAUSTED = 0, 1, 2, 3, 4, 5
EXIT_NOT_FINISHED, EXIT_OTHER, EXIT_OVER_LIMIT, EXIT_NOT_ALLOWED = 6, 7, 8, 9
_BY_CODE = {"INVALID_ARGUMENT": EXIT_USAGE, "NOT_FOUND": EXIT_NOT_FOUND, "UNAVAILABLE": EXIT_UNREACHABLE,
            "DEADLINE_EXCEEDED": EXIT_UNREACHABLE, "RESOURCE_EXHAUSTED": EXIT_EXHAUSTED,
            "UNAUTHENTICATED": EXIT_NOT_ALLOWED, "PERMISSION_DENIED": EXIT_NOT_ALLOWED}
# The query columns of the C++ CLI (clients/cpp/result_columns.cpp), in its order.
QUERY_COLUMNS = ["hash", "model_version", "job_id", "grains.grit", "grains.count", "wire.speed_m_per_s",
                 "wire.pressure_pa", "sim_time_s", "removal_rate_m_per_s", "removal_rate_stderr_m_per_s", "rz_m",
                 "preston_m2_per_n", "removal_events", "wall_s", "finished_unix_s", "host", "artifact_bytes"]
FINISHED_JOB_VERBS = ("result", "download")


class Usage(Exception):
    """A command line that parses but does not make sense (a bad k=v, range or number)."""


def exit_code(verb, error):
    if isinstance(error, errors.SceneError):
        return EXIT_USAGE
    name = error.code.name if error.code is not None else ""
    if isinstance(error, errors.JobNotFinished) or (name == "FAILED_PRECONDITION" and verb in FINISHED_JOB_VERBS):
        return EXIT_NOT_FINISHED
    if name == "RESOURCE_EXHAUSTED" and getattr(error, "refusal", None) != "queue-full":
        return EXIT_OVER_LIMIT  # over a limit (the trailer says so, or gRPC's message size): never passes
    return _BY_CODE.get(name, EXIT_OTHER)


def report(verb, error):
    """One line on stderr: the status code name for a server's error, none for the client's own."""
    text = error.message if isinstance(error, (errors.SceneError, errors.JobNotFinished)) or error.code is None \
        else f"{error.code.name}: {error.message}"
    print(f"kerf: {verb}: {' '.join(text.split())}", file=sys.stderr)
    return exit_code(verb, error)


# --- parsing values -------------------------------------------------------------------------

def key_value(text, what="--set"):
    key, sep, value = text.partition("=")
    if not sep or not key:
        raise Usage(f"{what} {text!r}: expected key=value")
    return key, value


def range_bounds(text):
    field, value = key_value(text, "--range")
    low, sep, high = value.partition(":")
    if not sep:
        raise Usage(f"--range {text!r}: expected FIELD=MIN:MAX (either bound may be empty)")
    try:
        return field, (float(low) if low.strip() else None, float(high) if high.strip() else None)
    except ValueError:
        raise Usage(f"--range {text!r}: the bounds must be numbers") from None


def grid_values(text):
    from kerf.sweep import _number

    key, values = key_value(text, "--grid")
    items = [v for v in values.split(",") if v.strip()]
    if not items:
        raise Usage(f"--grid {text!r}: expected key=v1,v2,...")
    return key, [_number(v.strip()) for v in items]


def read_scene(path):
    """The scene argument: a file, or '-' for standard input."""
    if path != "-":
        return path
    from google.protobuf import json_format

    from kerf.v1 import scene_pb2

    try:
        return json_format.Parse(sys.stdin.read(), scene_pb2.Scene())
    except json_format.ParseError as e:
        raise errors.SceneError(f"scene -: {str(e).splitlines()[0]}") from None


# --- output ---------------------------------------------------------------------------------

def json_safe(value):
    """NaN and infinities as null: they are not JSON."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    return value


def dumps(value):
    return json.dumps(json_safe(value))


def job_key_json(job):
    return {"job_id": job.id, "hash": job.hash, "cached": job.cached}


def submitted_json(job):
    return {**job_key_json(job), "attached": job.attached}


def outcome_json(job, result):
    return {**job_key_json(job), "state": job.state, "error": job.error or None,
            "result": result if job.state == "SUCCEEDED" else None}


def compact(x):
    return f"{x:.4g}" if isinstance(x, float) else str(x)


def outcome_text(job, result):
    lines = [f"job {job.id}: {job.state}{' (cached)' if job.cached else ''}"
             + (f": {' '.join(job.error.split())}" if job.error else ""), f"{'hash':<18}{job.hash}"]
    if result is not None and job.state == "SUCCEEDED":
        r = result
        lines += [f"{'removal rate':<18}{compact(float(r['removal_rate_m_per_s']))} +- "
                  f"{compact(float(r['removal_rate_stderr_m_per_s']))} m/s",
                  f"{'Rz':<18}{compact(float(r['rz_m']))} m",
                  f"{'Preston':<18}{compact(float(r['preston_m2_per_n']))} m^2/N",
                  f"{'simulated time':<18}{compact(float(r['sim_time_s']))} s in {r['steps']} steps",
                  f"{'removal events':<18}{r['removal_events']}",
                  f"{'wall time':<18}{compact(float(r['wall_s']))} s"]
        for key, title in (("stop_reason", "stop reason"), ("state_digest", "state digest")):
            if r.get(key):
                lines.append(f"{title:<18}{r[key]}")
    return "\n".join(lines) + "\n"


def table_text(header, rows):
    """Columns padded to their widest cell; numbers right-aligned."""
    cells = [[compact(v) if v is not None else "-" for v in row] for row in rows]
    widths = [max([len(h)] + [len(r[i]) for r in cells]) for i, h in enumerate(header)]
    numeric = [all(isinstance(row[i], (int, float)) or row[i] is None for row in rows) for i in range(len(header))]

    def line(values):
        return "  ".join(v.rjust(w) if n else v.ljust(w) for v, w, n in zip(values, widths, numeric)).rstrip()

    return "\n".join([line(header)] + [line(r) for r in cells]) + "\n"


def job_json(job):
    """A job as the C++ CLI's `list --json` prints it."""
    import dataclasses

    from kerf.client import progress_event

    m = job.message
    return {"job_id": job.id, "hash": job.hash, "model_version": job.model_version, "state": job.state,
            "cached": job.cached, "priority": m.priority, "labels": dict(sorted(job.labels.items())),
            "snapshot_interval_s": m.snapshot_interval_s, "submitted_unix_s": m.submitted_unix_s,
            "started_unix_s": m.started_unix_s, "finished_unix_s": m.finished_unix_s, "error": job.error or None,
            "attempts": m.attempts, "worker": m.worker, "progress": dataclasses.asdict(progress_event(m.progress))}


class ProgressLine:
    """A job's progress on stderr: redrawn in place on a terminal, else a line at most every
    2 s and at every change of state (the C++ CLI's rule, so that logs stay short)."""

    def __init__(self, stream=sys.stderr):
        self.stream, self.tty, self.last = stream, stream.isatty(), 0.0

    def state(self, event):
        self._write(f"{event.job_id}: {event.state}", force=True)

    def progress(self, p):
        percent = 100.0 * p.sim_time_s / p.target_sim_time_s if p.target_sim_time_s > 0 else 0.0
        self._write(f"{percent:5.1f}%  t = {p.sim_time_s:.4g} s  {p.steps} steps  {p.removal_events} events  "
                    f"rate {p.removal_rate_m_per_s:.3g} +- {p.removal_rate_stderr_m_per_s:.2g} m/s")

    def _write(self, text, force=False):
        now = time.monotonic()
        if self.tty:
            self.stream.write("\r\x1b[K" + text + ("\n" if force else ""))
        elif force or now - self.last >= 2.0:
            self.stream.write(text + "\n")
            self.last = now
        self.stream.flush()


def follow(job, quiet=False):
    """Watches the job to its end; returns (job, result dict or None)."""
    from kerf.client import ProgressEvent, ResultEvent, StateEvent

    shown = None if quiet else ProgressLine()
    result = None
    for event in job.watch(snapshots=False):
        if isinstance(event, StateEvent) and shown:
            shown.state(event)
        elif isinstance(event, ProgressEvent) and shown:
            shown.progress(event)
        elif isinstance(event, ResultEvent):
            result = event.result
    if not job.done:
        job.refresh()
    if job.state == "SUCCEEDED" and result is None:
        result = job.result(wait=False)
    return job, result


def print_outcome(a, job, result):
    print(dumps(outcome_json(job, result)) if a.json else outcome_text(job, result), end="\n" if a.json else "")
    return EXIT_OK if job.state == "SUCCEEDED" else EXIT_JOB_FAILED


def submitted_text(job):
    """The id, then 'cached' or 'attached' on a line of its own, as `kerf submit` prints it."""
    return job.id + ("\ncached" if job.cached else "") + ("\nattached" if job.attached else "")


def submit_remark(job):
    return (" (cached)" if job.cached else "") + (" (attached)" if job.attached else "")


# --- verbs ----------------------------------------------------------------------------------

def cmd_submit(client, a):
    job = client.submit(read_scene(a.scene), overrides=dict(key_value(s) for s in a.set), priority=a.priority,
                        labels=dict(key_value(s, "--label") for s in a.label), snapshot_interval_s=a.snapshots,
                        skip_cache=a.no_cache)
    if not a.watch:
        print(dumps(submitted_json(job)) if a.json else submitted_text(job))
        return EXIT_OK
    print(f"job {job.id}{submit_remark(job)}", file=sys.stderr)
    return print_outcome(a, *follow(job))


def cmd_watch(client, a):
    print(f"job {a.job}", file=sys.stderr)
    return print_outcome(a, *follow(client.job(a.job)))


def cmd_result(client, a):
    job = client.job(a.job)
    try:
        result = job.result(wait=False)
    except (errors.JobFailed, errors.JobCancelled):
        result = None
    except errors.JobNotFinished:
        raise errors.JobNotFinished(f"job {a.job} is {job.state}, not finished (kerf watch waits for it)") from None
    return print_outcome(a, job, result)


def cmd_list(client, a):
    from kerf.v1 import service_pb2

    known = service_pb2.JobState.Value.keys()
    for state in a.state:
        if state not in known:
            raise Usage(f"--state {state}: one of {', '.join(known)}")
    jobs = client.jobs(states=a.state, labels=dict(key_value(s, "--label") for s in a.label), limit=a.limit)
    if a.json:
        print(dumps([job_json(j) for j in jobs]))
        return EXIT_OK
    rows = []
    for j in jobs:
        p = j.progress
        percent = f"{100 * p.sim_time_s / p.target_sim_time_s:.1f}%" if p and p.target_sim_time_s > 0 else "-"
        submitted = time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime(j.message.submitted_unix_s))
        rows.append([j.id, j.state, j.hash[:12], j.message.priority,
                     ",".join(f"{k}={v}" for k, v in sorted(j.labels.items())), submitted, percent])
    print(table_text(["id", "state", "hash", "priority", "labels", "submitted", "progress"], rows), end="")
    return EXIT_OK


def cmd_cancel(client, a):
    job = client.job(a.job).cancel()
    print(f"job {job.id}: {job.state}")
    return EXIT_OK


def cmd_query(client, a):
    from google.protobuf import json_format

    from kerf.client import result_dict, row_dict

    model = a.model_version
    messages = client.query_messages(dict(range_bounds(r) for r in a.range), a.grit, model, a.limit)
    rows = [row_dict(m) for m in messages]
    if a.json:
        out = [{**{c: row.get(c) for c in QUERY_COLUMNS},
                "scene": json_format.MessageToDict(m.scene, preserving_proto_field_name=True),
                "result": result_dict(m.result)} for m, row in zip(messages, rows)]
        print(dumps(out))
    elif a.csv:
        w = csv.writer(sys.stdout, lineterminator="\n")
        w.writerow(QUERY_COLUMNS)
        for row in rows:
            w.writerow([repr(v) if isinstance(v, float) else v for v in (row.get(c) for c in QUERY_COLUMNS)])
    else:
        shown = ["hash", "grains.grit", "grains.count", "wire.speed_m_per_s", "wire.pressure_pa", "sim_time_s",
                 "removal_rate_m_per_s", "removal_rate_stderr_m_per_s", "rz_m", "preston_m2_per_n",
                 "removal_events", "wall_s"]
        print(table_text(shown, [[(r.get(c)[:12] if c == "hash" else r.get(c)) for c in shown] for r in rows]),
              end="")
    return EXIT_OK


def cmd_download(client, a):
    path = client.download(a.job, a.out)
    print(f"{path} {path.stat().st_size} bytes")
    return EXIT_OK


def cmd_sweep(client, a):
    from kerf import fit
    from kerf.sweep import sweep

    if not a.grid:
        raise Usage("sweep needs at least one --grid key=v1,v2,...")
    grid = dict(grid_values(g) for g in a.grid)
    table = sweep(client, read_scene(a.scene), grid, replicas=a.replicas,
                  overrides=dict(key_value(s) for s in a.set), priority=a.priority,
                  labels=dict(key_value(s, "--label") for s in a.label), skip_cache=a.no_cache)
    if a.csv:
        table.to_csv(a.csv)
    kp = None
    if len({r.get("wire.pressure_pa") for r in table}) * len({r.get("wire.speed_m_per_s") for r in table}) > 1:
        try:
            kp = fit.preston(table)
        except ValueError:
            kp = None
    if a.json:
        print(dumps({"rows": table.rows, "runs": len(table.runs), "cached": table.cached,
                     "preston": None if kp is None else {"kp_m2_per_n": kp.kp_m2_per_n,
                                                         "ci95_m2_per_n": kp.ci95_m2_per_n,
                                                         "points": kp.points}}))
    else:
        keys = [k for k in table.columns if k in grid]
        header = keys + ["n", "cached", "rate m/s", "+- m/s", "Rz m", "+- m"]
        rows = [[r.get(k) for k in keys] + [r["n"], r["cached"], r["removal_rate_m_per_s"],
                                            r["removal_rate_ci95_m_per_s"], r["rz_m"], r["rz_ci95_m"]]
                for r in table]
        print(table_text(header, rows), end="")
        print(f"{len(table.runs)} runs, {table.cached} from the cache; intervals: 95 %, Student t over replicas")
        if kp is not None:
            print(f"Preston: {kp}")
    return EXIT_OK if all(r["failed"] == 0 for r in table) else EXIT_JOB_FAILED


def cmd_plot(client, a):
    import pathlib

    from kerf.plots import service as plots

    source = pathlib.Path(a.input)
    out = pathlib.Path(a.out) if a.out else source.with_suffix(".png")
    size = (a.width / a.dpi, a.height / a.dpi)
    if source.suffix == ".csv":
        from kerf.sweep import STATS, SweepTable

        table = SweepTable.from_csv(source)
        x = a.x
        if x is None:
            varying = [k for k in table.columns if k not in STATS and len({repr(r.get(k)) for r in table}) > 1]
            preferred = [k for k in ("wire.speed_m_per_s", "wire.pressure_pa") if k in varying]
            if not (preferred or varying):
                raise Usage(f"plot {source}: no column varies; give --x FIELD")
            x = (preferred or varying)[0]
        plots.rate_and_roughness(table, x, out, size=size, dpi=a.dpi)
    elif a.snapshot is not None:
        plots.snapshot(source, out, index=a.snapshot, size=size, dpi=a.dpi)
    else:
        plots.surface_position(source, out, size=size, dpi=a.dpi)
    print(out)
    return EXIT_OK


# --- the command line -----------------------------------------------------------------------

def parser():
    p = argparse.ArgumentParser(prog="kerf", description="The kerf-server client (python3 -m kerf).")
    p.add_argument("--server", help="HOST:PORT (default $KERF_SERVER, else 127.0.0.1:50051)")
    p.add_argument("--token-file", default=None, metavar="FILE",
                   help="the token for a server with tokens (default $KERF_TOKEN, else the file $KERF_TOKEN_FILE)")
    p.add_argument("--ca", default=None, metavar="FILE", help="check a TLS server against this CA (default $KERF_CA)")
    p.add_argument("--timeout", type=float, default=30.0, help="seconds for each unary call (default 30)")
    verbs = p.add_subparsers(dest="verb", required=True, metavar="VERB")

    def verb(name, handler, text):
        v = verbs.add_parser(name, help=text, description=text)
        v.set_defaults(handler=handler)
        return v

    def submit_options(v):
        v.add_argument("scene", help="scene JSON file, - for standard input")
        v.add_argument("--set", action="append", default=[], metavar="K=V", help="override by dotted path")
        v.add_argument("--no-cache", action="store_true", help="run again even if the result is stored")
        v.add_argument("--priority", type=int, default=0)
        v.add_argument("--label", action="append", default=[], metavar="K=V")

    v = verb("submit", cmd_submit, "submit a scene; with --watch, follow it to its end")
    submit_options(v)
    v.add_argument("--watch", action="store_true")
    v.add_argument("--json", action="store_true")
    v.add_argument("--snapshots", type=float, default=0.0, metavar="SECONDS",
                   help="simulated time between streamed snapshots (default 0: none)")
    for name, handler, text in (("watch", cmd_watch, "follow a job to its end"),
                                ("result", cmd_result, "a finished job's result, without waiting")):
        v = verb(name, handler, text)
        v.add_argument("job")
        v.add_argument("--json", action="store_true")
    v = verb("list", cmd_list, "jobs, newest first")
    v.add_argument("--state", action="append", default=[], type=str.upper)
    v.add_argument("--label", action="append", default=[], metavar="K=V")
    v.add_argument("--limit", type=int, default=100)
    v.add_argument("--json", action="store_true")
    v = verb("cancel", cmd_cancel, "cancel a queued or running job")
    v.add_argument("job")
    v = verb("query", cmd_query, "the lab's result database")
    v.add_argument("--range", action="append", default=[], metavar="FIELD=MIN:MAX")
    v.add_argument("--grit", action="append", default=[])
    v.add_argument("--model-version", default=None, metavar="V|*")
    v.add_argument("--limit", type=int, default=0)
    form = v.add_mutually_exclusive_group()
    form.add_argument("--json", action="store_true")
    form.add_argument("--csv", action="store_true")
    v = verb("download", cmd_download, "a succeeded job's HDF5 run record")
    v.add_argument("job")
    v.add_argument("--out", default=None, metavar="FILE", help="default JOB.h5")
    v = verb("sweep", cmd_sweep, "a grid of runs with replicas; a table of means and 95 %% intervals")
    submit_options(v)
    v.add_argument("--grid", action="append", default=[], metavar="K=V1,V2,...",
                   help="a grid axis; several --grid make the cartesian product")
    v.add_argument("--replicas", type=int, default=1, help="seeds per point (seed, seed+1, ...)")
    v.add_argument("--csv", default=None, metavar="FILE", help="write the table")
    v.add_argument("--json", action="store_true")
    v = verb("plot", cmd_plot, "a PNG from a run record (.h5) or a sweep table (.csv)")
    v.add_argument("input")
    v.add_argument("--out", default=None, metavar="PNG", help="default INPUT with .png")
    v.add_argument("--x", default=None, metavar="FIELD", help="the sweep column on the x axis")
    v.add_argument("--snapshot", type=int, default=None, metavar="K",
                   help="draw the record's snapshot K (-1: the last) instead of the surface position")
    v.add_argument("--width", type=int, default=800, help="pixels (default 800)")
    v.add_argument("--height", type=int, default=400, help="pixels (default 400)")
    v.add_argument("--dpi", type=int, default=100)
    return p


def main(argv=None):
    args = parser().parse_args(argv)
    try:
        client = None
        if args.verb != "plot":
            from kerf.client import Client

            client = Client(args.server, timeout=args.timeout, token_file=args.token_file, ca_file=args.ca)
        return args.handler(client, args)
    except Usage as e:
        print(f"kerf: {args.verb}: {e}", file=sys.stderr)
        return EXIT_USAGE
    except errors.KerfError as e:
        return report(args.verb, e)
    except KeyboardInterrupt:
        print(f"kerf: {args.verb}: interrupted", file=sys.stderr)
        return 130
    except (OSError, ValueError) as e:
        print(f"kerf: {args.verb}: {e}", file=sys.stderr)
        return EXIT_OTHER
