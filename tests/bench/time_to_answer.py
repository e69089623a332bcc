"""Wall time to an answer: how long a kerf-server takes to give the removal rate of one point
with a relative standard error of at most --target (default 10 %), with replicas of the point
running side by side on the server's workers, and what that time is made of.

    /usr/bin/python3 tests/bench/time_to_answer.py --server HOST:PORT [--replicas 2]
        [--scene engine/scenes/reference.json] [--set KEY=VALUE ...] [--target 0.1]
        [--max-sim-time 0.05] [--out answer.json]

Debian's /usr/bin/python3 (it has grpcio and protobuf); PYTHONPATH=clients/python.
The replicas (seeds 1..N, every one run afresh: skip_cache) are watched through their
progress streams; the pooled rate is the replicas' rates weighted by their simulated time,
its standard error the same weights' combination of theirs (each run's run.rate_estimator's:
the event log's by default).
When it is at most --target of the rate, every replica is cancelled and the time since the
first submission is the answer. Its parts, which multiply back to it:

    wall = sim time per replica x steps per simulated second x wall per step

and the estimator's efficiency 1 / (events x relative error^2): 1 for removal by independent
events of one size, below 1 when events come in clusters or differ in size.
"""
import argparse
import json
import sys
import threading
import time

import kerf
from kerf import client as kclient


class Replica:
    """One run of the point: its job and the latest progress its stream sent."""

    def __init__(self, seed, job):
        self.seed, self.job = seed, job
        self.progress = None
        self.ended = threading.Event()

    def follow(self):
        try:
            for event in self.job.watch(snapshots=False):
                if isinstance(event, kclient.ProgressEvent):
                    self.progress = event
        except Exception:  # a cancelled job's stream may end with an error: it is over either way
            pass
        self.ended.set()


def pooled(replicas):
    """(rate, standard error, relative error) of the replicas' progress, or None until every
    replica has an error estimate."""
    ps = [r.progress for r in replicas]
    if any(p is None or p.removal_rate_stderr_m_per_s <= 0.0 or p.sim_time_s <= 0.0 for p in ps):
        return None
    weights = [p.sim_time_s for p in ps]
    total = sum(weights)
    rate = sum(w * p.removal_rate_m_per_s for w, p in zip(weights, ps)) / total
    stderr = sum((w * p.removal_rate_stderr_m_per_s) ** 2 for w, p in zip(weights, ps)) ** 0.5 / total
    if rate <= 0.0:
        return None
    return rate, stderr, stderr / rate


def measure(server, scene, overrides, replicas=2, target=0.1, max_sim_time=0.05, poll_s=0.5,
            stream=sys.stderr):
    """Runs the replicas to the target and returns the answer and its parts (a dict)."""
    with kerf.Client(server) as c:
        start = time.monotonic()
        runs = []
        for seed in range(1, replicas + 1):
            job = c.submit(scene, overrides={**overrides, "seed": seed, "run.sim_time_s": max_sim_time},
                           skip_cache=True, labels={"bench": "time_to_answer"})
            runs.append(Replica(seed, job))
        watchers = [threading.Thread(target=r.follow, daemon=True) for r in runs]
        for w in watchers:
            w.start()
        answer = None
        while True:
            answer = pooled(runs)
            if answer and answer[2] <= target:
                break
            if all(r.ended.is_set() for r in runs):
                break  # every replica reached --max-sim-time (or failed) first
            if stream:
                p = answer[2] if answer else float("nan")
                t = sum(r.progress.sim_time_s for r in runs if r.progress)
                stream.write(f"\rtime_to_answer: {time.monotonic() - start:7.1f} s wall, "
                             f"{t * 1e3:.3f} ms simulated, relative error {p:.3f}   ")
                stream.flush()
            time.sleep(poll_s)
        wall = time.monotonic() - start
        for r in runs:
            if not r.job.done:
                r.job.cancel()
        for r in runs:
            r.ended.wait(timeout=60)  # a cancelled run checkpoints and stops within a second
        if stream:
            stream.write("\n")
        ps = [r.progress for r in runs if r.progress]
        sim = sum(p.sim_time_s for p in ps)
        steps = sum(p.steps for p in ps)
        events = sum(p.removal_events for p in ps)
        run_wall = sum(p.wall_s for p in ps)
        states = [r.job.refresh().state for r in runs]
        out = {
            "target_rel_error": target,
            "reached": bool(answer and answer[2] <= target),
            "wall_s": wall,
            "replicas": replicas,
            "removal_rate_m_per_s": answer[0] if answer else None,
            "removal_rate_stderr_m_per_s": answer[1] if answer else None,
            "rel_error": answer[2] if answer else None,
            "sim_time_per_replica_s": sim / max(len(ps), 1),
            "steps_per_sim_s": steps / sim if sim > 0 else None,
            "wall_per_step_s": run_wall / steps if steps > 0 else None,
            "events_per_sim_s": events / sim if sim > 0 else None,
            "events": events,
            "estimator_efficiency": (1.0 / (events * answer[2] ** 2)) if answer and events > 0 else None,
            "overhead_s": wall - run_wall / max(len(ps), 1),
            "job_states": states,
        }
        return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--server", required=True, help="HOST:PORT of a kerf-server")
    parser.add_argument("--scene", default="engine/scenes/reference.json")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="a scene value for every replica, e.g. wire.speed_m_per_s=20")
    parser.add_argument("--replicas", type=int, default=2, help="runs side by side (the server's workers)")
    parser.add_argument("--target", type=float, default=0.1, help="relative standard error of the rate")
    parser.add_argument("--max-sim-time", type=float, default=0.05, help="s per replica, at most")
    parser.add_argument("--out", help="also write the answer here (JSON)")
    args = parser.parse_args(argv)
    overrides = {}
    for s in args.set:
        key, sep, value = s.partition("=")
        if not sep:
            parser.error(f"--set {s!r}: expected KEY=VALUE")
        overrides[key] = value
    out = measure(args.server, args.scene, overrides, args.replicas, args.target, args.max_sim_time)
    out["scene"], out["set"] = args.scene, overrides
    text = json.dumps(out, indent=2)
    print(text)
    if args.out:
        with open(args.out, "w") as f:
            f.write(text + "\n")
    if out["reached"]:
        p = out
        print(f"time to a {args.target:.0%} answer: {p['wall_s']:.0f} s = "
              f"{p['sim_time_per_replica_s'] * 1e3:.3f} ms per replica x {p['steps_per_sim_s']:.3g} steps/s "
              f"x {p['wall_per_step_s'] * 1e6:.2f} us/step (+ {p['overhead_s']:.1f} s); "
              f"{p['events_per_sim_s'] * 1e-3:.0f} events per ms, efficiency {p['estimator_efficiency']:.2f}",
              file=sys.stderr)
    return 0 if out["reached"] else 1


if __name__ == "__main__":
    sys.exit(main())
