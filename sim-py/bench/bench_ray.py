"""One generation of stage 1 over a local Ray cluster of one-CPU nodes, timed;
and Ray's cost per batch. For BENCHMARKS.md ("Past one machine").

    unshare --net sh -c 'ip link set lo up && .venv/bin/python sim-py/bench/bench_ray.py --nodes 2'

Prints one JSON object: `evaluations_per_second` of the generation (the
driver's whole `drive`, actors started, context shipped), `seconds`, and the
per-batch figures from batches of one 1-step evaluation: `batch_round_trip_ms`
(one actor, one batch in flight: submit, run, result, tell) and
`pool_ms_per_batch` (as many actors as nodes, two batches in flight each:
the driver's own time a batch, where it does not overlap the workers).
`evaluations_per_second_pool_up` leaves out the actors' start
(`actors_up_seconds`), paid once a run.
"""
import argparse
import json
import sys
import time

import ray
from ray.cluster_utils import Cluster

import evoswim
import evoswim.ray as er


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--nodes", type=int, default=2)
    p.add_argument("--population", type=int, default=200)
    p.add_argument("--steps", type=int, default=500)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--batch-size", type=int, default=None)
    a = p.parse_args()
    cluster = Cluster(
        initialize_head=True,
        head_node_args={"num_cpus": 1, "node_ip_address": "127.0.0.1", "include_dashboard": False},
    )
    try:
        for _ in range(a.nodes - 1):
            cluster.add_node(num_cpus=1, node_ip_address="127.0.0.1")
        cluster.wait_for_nodes()
        ray.init(address=cluster.address, log_to_driver=False, logging_level="ERROR")
        settings = {"seed": a.seed, "population": a.population, "generations": 1, "steps": a.steps}
        run = evoswim.Evolution(settings)
        stats = {}
        t = time.perf_counter()
        er.drive(run, actors=a.nodes, batch_size=a.batch_size, quiet=True, stats=stats)
        seconds = time.perf_counter() - t
        up = stats["actors_up_seconds"]

        def per_batch(actors):
            # Batches of one candidate of one step (the evaluation ~nothing), timed
            # over the second generation, the pool up.
            tiny = {"seed": a.seed, "population": 200, "generations": 2, "steps": 1}
            marks = []
            r = evoswim.Evolution(tiny)
            er.drive(r, actors=actors, batch_size=1, quiet=True, on_generation=lambda _: marks.append(time.perf_counter()))
            return (marks[1] - marks[0]) / r.history()[1]["evaluated"]

        one, many = per_batch(1), per_batch(a.nodes)
        print(
            json.dumps(
                {
                    "nodes": a.nodes,
                    "population": a.population,
                    "steps": a.steps,
                    "evaluations": run.evaluations,
                    "seconds": seconds,
                    "actors_up_seconds": up,
                    "evaluations_per_second": run.evaluations / seconds,
                    "evaluations_per_second_pool_up": run.evaluations / (seconds - up),
                    "batch_round_trip_ms": one * 1e3,
                    "pool_ms_per_batch": many * 1e3,
                    "history": run.history(),
                }
            )
        )
    finally:
        ray.shutdown()
        cluster.shutdown()


if __name__ == "__main__":
    sys.exit(main())
