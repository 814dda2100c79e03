"""evoswim.ray on a real Ray cluster of one-CPU nodes on this machine: the same
run as `evoswim evolve` and `evoswim train` bit for bit, through a node lost
mid-run and through a driver killed and resumed from its checkpoint.

Every node listens on 127.0.0.1: run inside a private network namespace that
holds only `lo` (scripts/py-test.mjs does), where Ray cannot move a node to
the machine's own interface address. Every process is stopped by the test."""
import json
import os
import signal
import subprocess
import sys
import threading

import pytest

ray = pytest.importorskip("ray")
from ray.cluster_utils import Cluster

import evoswim
import evoswim.ray as er
from conftest import CREATURE, PATH, ROOT, ray_cli, same_json

EVOLVE = ["--seed", 13, "--population", 24, "--generations", 3, "--steps", 200]


def two_nodes():
    cluster = Cluster(
        initialize_head=True,
        head_node_args={"num_cpus": 1, "node_ip_address": "127.0.0.1", "include_dashboard": False},
    )
    worker = cluster.add_node(num_cpus=1, node_ip_address="127.0.0.1")
    cluster.wait_for_nodes()
    return cluster, worker


@pytest.fixture(scope="module")
def cluster():
    c, _ = two_nodes()
    yield c
    c.shutdown()


@pytest.fixture(scope="module")
def evolve_cli(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "evolve.json"
    code, want, err = cli("evolve", *EVOLVE, "--out", out, "--quiet")
    assert code == 0, err
    return want, out.read_bytes()


def test_two_nodes_evolve_as_the_cli(cluster, evolve_cli, tmp_path):
    want, genome = evolve_cli
    out = tmp_path / "ray.json"
    p = ray_cli("evolve", *EVOLVE, "--out", out, "--address", cluster.address, "--actors", 2, "--batch-size", 5, "--quiet")
    assert p.returncode == 0, p.stderr
    assert "generation" not in p.stderr and "Traceback" not in p.stderr
    got = json.loads(p.stdout)
    assert got["ray"]["nodes"] == 2 and got["ray"]["actors"] == 2
    same_json(got, want | {"out": str(out)})
    assert out.read_bytes() == genome


def test_two_nodes_train_by_tasks_as_the_cli(cluster, cli, tmp_path):
    flags = ["--creature", CREATURE, "--path", PATH, "--seed", 5, "--population", 12, "--generations", 2, "--steps", 120]
    code, want, err = cli("train", *flags, "--out", tmp_path / "cli.json", "--quiet")
    assert code == 0, err
    p = ray_cli("train", *flags, "--out", tmp_path / "ray.json", "--address", cluster.address, "--actors", 0, "--batch-size", 2)
    assert p.returncode == 0, p.stderr
    assert "generation 2/2 best" in p.stderr
    same_json(json.loads(p.stdout), want | {"out": str(tmp_path / "ray.json")})
    assert (tmp_path / "ray.json").read_bytes() == (tmp_path / "cli.json").read_bytes()


def test_bad_flags_are_the_cli_errors(cli, tmp_path):
    for args in (
        ["evolve", "--seed", 1, "--population", 1, "--out", tmp_path / "x.json"],
        ["evolve", "--population", 10, "--out", tmp_path / "x.json"],
        ["evolve", "--seed", 1, "--wat", "--out", tmp_path / "x.json"],
        ["train", "--creature", "missing.json", "--path", PATH, "--seed", 1, "--out", tmp_path / "x.json"],
    ):
        code, _, err = cli(*args)
        p = ray_cli(*args)
        assert (p.returncode, p.stderr, p.stdout) == (code, err, "") == (2, err, ""), args
    p = ray_cli("evolve", "--seed", 1, "--out", tmp_path / "x.json", "--actors", "many")
    assert (p.returncode, p.stderr) == (2, 'error: --actors: "many" is not a whole number >= 0\n')
    assert ray_cli("evolve", "--help").stdout.count("--address") == 1


@pytest.mark.parametrize("actors", [2, 0], ids=["actors", "tasks"])
def test_a_node_lost_mid_run_costs_its_batches_not_the_run(cli, tmp_path, actors):
    """The worker node's removal starts at the end of the first generation after
    which the pool is up, and has finished by the end of the next. Actors: the
    worker's actor has batches in flight then, which the driver runs again on
    the head. Tasks (`actors=0`): Ray's retries run again whatever was on it."""
    flags = ["--seed", 13, "--population", 24, "--generations", 5, "--steps", 200]
    code, want, err = cli("evolve", *flags, "--out", tmp_path / "cli.json", "--quiet")
    assert code == 0, err
    cluster, worker = two_nodes()
    try:
        ray.init(address=cluster.address, log_to_driver=False)
        run = evoswim.Evolution({"seed": 13, "population": 24, "generations": 5, "steps": 200})
        removal = threading.Thread(target=cluster.remove_node, args=(worker,))
        stats, removed_at = {}, []

        def on_generation(r):
            if not removed_at and ("actors_up_seconds" in stats or actors == 0):
                removal.start()
                removed_at.append(r.generation)
            elif len(removed_at) == 1:
                removal.join()
                removed_at.append(r.generation)

        # The pool is up before the first generation (however loaded the machine).
        er.drive(run, actors=actors, batch_size=2, quiet=True, on_generation=on_generation, stats=stats,
                 startup_timeout=120)
        assert len(removed_at) == 2 and removed_at[1] < 5, removed_at
        if actors:
            assert stats["lost_batches"] >= 1 and stats["replaced_actors"] >= 1
        assert len(ray.nodes()) == 2 and sum(n["Alive"] for n in ray.nodes()) == 1
        assert run.history() == want["history"]
        made_by = "evoswim evolve --seed 13 --population 24 --generations 5 --steps 200"
        assert run.best(made_by)["genome"] + "\n" == (tmp_path / "cli.json").read_text()
    finally:
        ray.shutdown()
        cluster.shutdown()


def test_a_killed_driver_resumes_from_its_checkpoint(cluster, evolve_cli, tmp_path):
    want, genome = evolve_cli
    out, checkpoint = tmp_path / "ray.json", tmp_path / "run.state"
    args = [sys.executable, "-m", "evoswim.ray", "evolve", *map(str, EVOLVE), "--out", str(out)]
    args += ["--address", cluster.address, "--actors", "2", "--checkpoint", str(checkpoint)]
    driver = subprocess.Popen(args, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    watchdog = threading.Timer(300, driver.kill)  # bounded even if the driver hangs
    watchdog.start()
    try:
        for line in driver.stderr:
            if line.startswith("generation 1/3"):
                driver.send_signal(signal.SIGKILL)
                break
    finally:
        watchdog.cancel()
        driver.kill()
        driver.wait(timeout=60)
        driver.stdout.close()
        driver.stderr.close()
    assert driver.returncode == -signal.SIGKILL
    assert not out.exists()
    stopped_at = json.loads(checkpoint.read_text())["generation"]
    assert 1 <= stopped_at < 3
    p = ray_cli(*args[3:], "--quiet")
    assert p.returncode == 0, p.stderr
    got = json.loads(p.stdout)
    assert got["ray"]["resumed_at"] == stopped_at
    same_json(got, want | {"out": str(out)})
    assert out.read_bytes() == genome
