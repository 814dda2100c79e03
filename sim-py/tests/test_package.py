"""The package against the `evoswim` binary: the same numbers bit for bit, the
same messages for bad input, and the GIL released while evaluating."""
import json
import sys
import threading

import numpy as np
import pytest

import evoswim
from conftest import CREATURE, FOLLOWER, PATH, ROOT


def test_swim_is_the_cli_bit_for_bit(cli):
    code, want, _ = cli("swim", "--creature", CREATURE, "--steps", 120)
    assert code == 0
    assert evoswim.swim(str(CREATURE), steps=120) == want
    # A dict and a str of JSON are the same genome.
    text = CREATURE.read_text()
    assert evoswim.swim(json.loads(text), 120) == want
    assert evoswim.swim(text, 120) == want
    code, fixed, _ = cli("swim", "--creature", CREATURE, "--steps", 40, "--substeps", 8)
    assert evoswim.swim(CREATURE, 40, substeps=8) == fixed


def test_follow_is_the_cli_bit_for_bit(cli):
    code, want, _ = cli("follow", "--creature", FOLLOWER, "--path", PATH, "--steps", 150)
    assert code == 0
    assert evoswim.follow(str(FOLLOWER), str(PATH), steps=150) == want


@pytest.mark.parametrize(
    "make",
    [
        lambda tmp: ("missing.json", None),
        lambda tmp: (str(tmp / "bad.json"), '{"format": "evoswim-genome", "version": 9}'),
        lambda tmp: (str(tmp / "notjson.json"), "{ not json"),
    ],
)
def test_a_bad_genome_raises_the_cli_message(cli, tmp_path, make):
    name, text = make(tmp_path)
    if text is not None:
        (tmp_path / name.rsplit("/", 1)[-1]).write_text(text)
    code, _, err = cli("swim", "--creature", name, "--steps", 5)
    assert code == 2 and err.startswith("error: ") and err.count("\n") == 1
    with pytest.raises(ValueError) as e:
        evoswim.swim(name, steps=5)
    assert str(e.value) == err[len("error: ") :].rstrip("\n")


def test_bad_arguments_raise_value_error():
    with pytest.raises(ValueError, match=r"^steps: 0 is out of range \[1, 1000000\]$"):
        evoswim.swim(str(CREATURE), steps=0)
    with pytest.raises(ValueError, match="substeps"):
        evoswim.swim(str(CREATURE), steps=5, substeps=0)
    with pytest.raises(ValueError, match="population"):
        evoswim.Evolution({"seed": 1, "population": 1})
    with pytest.raises(ValueError, match="unknown field"):
        evoswim.Evolution({"seed": 1, "populaton": 10})
    with pytest.raises(ValueError):
        evoswim.follow(str(FOLLOWER), '{"format": "evoswim-path", "version": 1, "points": [[0,0,0]]}')
    with pytest.raises(TypeError):
        evoswim.swim(42)
    run = evoswim.Evolution({"seed": 1, "population": 4, "generations": 1, "steps": 5})
    with pytest.raises(ValueError, match="candidate 0"):
        evoswim.evaluate(["{}"], run.context())


def drive_locally(run):
    """Every generation evaluated by `evoswim.evaluate` in two uneven batches,
    told back last batch first: order and batching never change a result."""
    while not run.done:
        asked = run.ask()
        context = run.context()
        cut = len(asked) // 3
        for part in (asked[cut:], asked[:cut]):
            outcomes = evoswim.evaluate([c for _, c in part], context)
            run.tell_batch([i for i, _ in part], outcomes)
    return run


def test_one_generation_of_stage_1_is_the_cli(cli, tmp_path):
    out = tmp_path / "cli.json"
    flags = ["--seed", 13, "--population", 12, "--generations", 1, "--steps", 150]
    code, want, _ = cli("evolve", *flags, "--out", out, "--quiet")
    assert code == 0
    run = drive_locally(evoswim.Evolution({"seed": 13, "population": 12, "generations": 1, "steps": 150}))
    assert run.history() == want["history"]
    assert run.evaluations == want["evaluations"]
    made_by = "evoswim evolve --seed 13 --population 12 --generations 1 --steps 150"
    assert run.best(made_by)["genome"] + "\n" == out.read_text()
    # A run saved and restored goes on as the same run.
    again = evoswim.Evolution.restore(run.state())
    assert again.state() == run.state() and again.done


def test_one_generation_of_stage_2_is_the_cli(cli, tmp_path):
    out = tmp_path / "cli.json"
    flags = ["--seed", 5, "--population", 10, "--generations", 1, "--steps", 120]
    code, want, _ = cli("train", "--creature", CREATURE, "--path", PATH, *flags, "--out", out, "--quiet")
    assert code == 0
    run = drive_locally(
        evoswim.Training({"seed": 5, "population": 10, "generations": 1, "steps": 120}, str(CREATURE), str(PATH))
    )
    assert run.history() == want["history"]
    best = run.best()
    assert best["report"] == want["best"]
    assert json.loads(best["genome"])["brain"] == json.loads(out.read_text())["brain"]
    assert best["weights"].dtype == np.float32


def test_tell_takes_dicts_in_any_order():
    settings = {"seed": 3, "population": 6, "generations": 1, "steps": 60}
    a, b = evoswim.Evolution(settings), evoswim.Evolution(settings)
    drive_locally(a)
    asked = b.ask()
    outcomes = evoswim.evaluate([c for _, c in asked], b.context())
    assert isinstance(outcomes.fitness, np.ndarray) and outcomes.fitness.dtype == np.float64
    for (i, _), o in reversed(list(zip(asked, outcomes))):
        b.tell(i, o)
    assert b.state() == a.state()


def test_the_gil_is_released_while_evaluating():
    """With the interpreter's switch interval at 100 s, a thread gives up the GIL
    only when it blocks or leaves it on purpose: the main thread runs while the
    other is still inside `evaluate` only if `evaluate` released it, and then it
    evaluates too, the two at once."""
    run = evoswim.Evolution({"seed": 2, "population": 16, "generations": 1, "steps": 400, "interim_cull": False})
    asked = [c for _, c in run.ask()]
    context = run.context()
    alone = evoswim.evaluate(asked, context).to_json()
    state = {"inside": False}
    started = threading.Event()
    results = {}

    def worker():
        state["inside"] = True
        started.set()
        results["thread"] = evoswim.evaluate(asked, context).to_json()
        state["inside"] = False

    old = sys.getswitchinterval()
    sys.setswitchinterval(100.0)
    try:
        t = threading.Thread(target=worker)
        t.start()
        started.wait()
        seen_inside = state["inside"]
        results["main"] = evoswim.evaluate(asked[:2], context).to_json()
        t.join()
    finally:
        sys.setswitchinterval(old)
    assert seen_inside, "the main thread ran only after the other's evaluate returned"
    assert results["thread"] == alone
    assert json.loads(results["main"])["outcomes"] == json.loads(alone)["outcomes"][:2]


def test_help_says_what_the_cli_says():
    assert "Straight swimming, brain off" in evoswim.swim.__doc__
    assert "follows a path" in evoswim.follow.__doc__
    assert "the GIL released" in " ".join(evoswim.evaluate.__doc__.split())
    stubs = ROOT / "sim-py" / "python" / "evoswim" / "__init__.pyi"
    for name in ("def swim", "def follow", "def evaluate", "class Evolution", "class Training"):
        assert name in stubs.read_text()
