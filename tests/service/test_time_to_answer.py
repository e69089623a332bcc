"""tests/bench/time_to_answer.py against a real server, in miniature: two replicas of the
fracture-only scene side by side to a 50 % relative error, then nothing left running."""
import importlib.util
import pathlib

import kerf

BENCH = pathlib.Path(__file__).resolve().parents[1] / "bench" / "time_to_answer.py"
SCENE = pathlib.Path(__file__).resolve().parents[2] / "engine" / "scenes" / "fracture_only.json"


def load_bench():
    spec = importlib.util.spec_from_file_location("time_to_answer", BENCH)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_replicas_run_to_the_target_and_are_stopped_there(make_server):
    server = make_server(workers=2).start()
    bench = load_bench()
    overrides = {"wire.speed_m_per_s": 20, "run.warmup": "fixed", "output.progress_interval_s": 0.1}
    out = bench.measure(server.address, str(SCENE), overrides, replicas=2, target=0.5,
                        max_sim_time=2e-3, poll_s=0.1, stream=None)
    assert out["reached"], out
    assert out["rel_error"] <= 0.5
    assert 0.0 < out["removal_rate_m_per_s"]
    # Stopped at the target, long before the 2 ms each replica was allowed.
    assert out["sim_time_per_replica_s"] < 2e-3
    assert out["events"] > 0 and 0.0 < out["estimator_efficiency"] < 3.0
    with kerf.Client(server.address) as c:
        live = [j for j in c.jobs(labels={"bench": "time_to_answer"}) if not j.done]
    assert not live, [j.state for j in live]
