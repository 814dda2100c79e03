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
(`actors_up_seconds`), paid once a run. Beside them, `evoswim evolve
--threads NODES` of the same generation (`cli`), and the CPU time of both:
`ray_cpu_seconds` (every Ray process and the driver, over `drive`, the
actors' start included) against the CLI's, `cpu_overhead` their ratio less 1:
a figure the machine's other load hardly moves, where wall time on a shared
machine moves by 2x. `idle_cpu_per_second`: the cluster's daemons' CPU with
nothing to run, and `cpu_overhead_less_idle` the overhead without it.
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import ray
from ray.cluster_utils import Cluster

import evoswim
import evoswim.ray as er


TICK = os.sysconf("SC_CLK_TCK")
ROOT = Path(__file__).resolve().parents[2]


def ray_cpu() -> dict:
    """CPU time (user + system) of every Ray process on this machine and of this
    driver, by pid: what the Ray path costs whatever else the machine runs."""
    total = {}
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            cmd = Path(f"/proc/{pid}/cmdline").read_bytes()
            if b"ray" not in cmd and int(pid) != os.getpid():
                continue
            fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
            total[pid] = (int(fields[11]) + int(fields[12])) / TICK
        except (OSError, ValueError, IndexError):
            pass
    return total


def cpu_since(before: dict) -> float:
    """CPU used since `before` by the processes alive now (new ones wholly)."""
    return sum(t - before.get(pid, 0.0) for pid, t in ray_cpu().items())


def cli_generation(a, threads: int):
    """`evoswim evolve` of the same generation: its seconds and CPU time."""
    exe = Path(os.environ.get("EVOSWIM_BIN", ROOT / "target" / "release" / "evoswim"))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    p = subprocess.run(
        [str(exe), "evolve", "--seed", str(a.seed), "--population", str(a.population), "--generations", "1",
         "--steps", str(a.steps), "--threads", str(threads), "--out", "/dev/null", "--quiet"],
        capture_output=True, text=True, check=True,
    )
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime
    d = json.loads(p.stdout)
    return {"seconds": d["seconds"], "evaluations_per_second": d["evaluations_per_second"], "cpu_seconds": cpu}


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
        cli = cli_generation(a, a.nodes)
        cpu0 = ray_cpu()
        used = []
        t = time.perf_counter()
        # Read at the generation's end, before `drive` stops its actors.
        er.drive(run, actors=a.nodes, batch_size=a.batch_size, quiet=True, stats=stats,
                 on_generation=lambda _: used.append(cpu_since(cpu0)))
        seconds = time.perf_counter() - t
        ray_cpu_used = used[0]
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
        # The cluster's own CPU while nothing runs (raylets, GCS, agents), per second.
        cpu0, t = ray_cpu(), time.perf_counter()
        time.sleep(5)
        idle = cpu_since(cpu0) / (time.perf_counter() - t)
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
                    "ray_cpu_seconds": ray_cpu_used,
                    "cli": cli,
                    "cpu_overhead": ray_cpu_used / cli["cpu_seconds"] - 1,
                    "idle_cpu_per_second": idle,
                    "cpu_overhead_less_idle": (ray_cpu_used - idle * seconds) / cli["cpu_seconds"] - 1,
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
