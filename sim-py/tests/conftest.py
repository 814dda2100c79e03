"""Shared helpers of the Python package's tests: the `evoswim` binary to compare
with, and a local Ray cluster of one-CPU nodes (run inside a private network
namespace holding only `lo`: see scripts/py-test.mjs)."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
CREATURE = ROOT / "public" / "creatures" / "swimmer-seed1.json"
FOLLOWER = ROOT / "public" / "creatures" / "s-curve-follower.json"
PATH = ROOT / "public" / "paths" / "s-curve.json"
# What differs between two runs of the same flags: timings, threads, Ray's.
VARYING = {"seconds", "evaluations_per_second", "threads", "ray"}


def evoswim_bin() -> Path:
    if os.environ.get("EVOSWIM_BIN"):
        return Path(os.environ["EVOSWIM_BIN"])
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    return target / "release" / "evoswim"


@pytest.fixture(scope="session")
def cli():
    """Runs the `evoswim` binary: (exit code, parsed JSON or None, stderr)."""
    exe = evoswim_bin()
    assert exe.exists(), f"{exe}: build the CLI first (cargo build --release)"

    def run(*args):
        p = subprocess.run([str(exe), *map(str, args)], cwd=ROOT, capture_output=True, text=True, timeout=600)
        out = json.loads(p.stdout) if p.returncode == 0 else None
        return p.returncode, out, p.stderr

    return run


def ray_cli(*args, env=None, timeout=300):
    """Runs `python -m evoswim.ray ARGS`: the CompletedProcess."""
    return subprocess.run(
        [sys.executable, "-m", "evoswim.ray", *map(str, args)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=timeout,
        env=env,
    )


def same_json(a: dict, b: dict):
    """Two runs' JSON, the fields that vary aside."""
    strip = lambda d: {k: v for k, v in d.items() if k not in VARYING}
    assert strip(a) == strip(b)
