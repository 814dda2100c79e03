"""python -m evoswim.ray evolve|train [flags of evoswim evolve|train] [Ray's flags]

The flags of `evoswim evolve` and `evoswim train` (the same names, defaults,
errors and exit codes: they are parsed by the command line's own declarations),
plus:

  --address ADDR     the cluster, as `ray.init` takes it: `auto`, `HOST:PORT`,
                     `ray://HOST:10001`; none: a local Ray started for the run
  --actors N         the actor pool's size (default: the cluster's CPUs);
                     0: plain Ray tasks instead of actors
  --batch-size N     candidates a batch (default: a quarter of a generation's
                     share of each worker); never changes a result
  --checkpoint FILE  the run's state after every generation; a run started
                     with an existing FILE resumes from it

`--threads` is taken and reported as `evoswim` reports it; each actor (or
task) evaluates its batch on one thread, and the pool's size is `--actors`.

One JSON object on stdout, the one `evoswim` prints with the same flags (with
`ray` fields added); the same `--out` genome; progress on stderr (nothing with
`--quiet`). Exit 0 on success, 2 on bad input with one `error:` line, 1 when
the run itself fails.
"""
from __future__ import annotations

import json
import os
import sys
import time

USAGE = "usage: python -m evoswim.ray <evolve|train> [options]  (see README.md)"

# Ray's flags: name -> (takes, lo, hi) for a whole number, or None for text.
_RAY_FLAGS = {
    "--address": None,
    "--actors": (0, 4096),
    "--batch-size": (1, 1_000_000),
    "--checkpoint": None,
}


class _Bad(Exception):
    pass


def _whole(flag: str, v: str, lo: int, hi: int) -> int:
    if not v.isdigit():
        raise _Bad(f"{flag}: {json.dumps(v)} is not a whole number >= 0")
    x = int(v)
    if x < lo or x > hi:
        raise _Bad(f"{flag}: {x} is out of range [{lo}, {hi}]")
    return x


def split_flags(argv):
    """Ray's own flags out of `argv`: (their values, the rest for evoswim's parser)."""
    mine, rest, k = {}, [], 0
    while k < len(argv):
        a = argv[k]
        name, eq, value = a.partition("=")
        if name in _RAY_FLAGS:
            if not eq:
                if k + 1 >= len(argv):
                    raise _Bad(f"{name}: needs a value")
                value = argv[k + 1]
                k += 1
            if name in mine:
                raise _Bad(f"{name}: given twice")
            rule = _RAY_FLAGS[name]
            mine[name] = value if rule is None else _whole(name, value, *rule)
        else:
            rest.append(a)
        k += 1
    return mine, rest


RAY_HELP = """
Ray's options:
      --address <ADDR>     The cluster, as ray.init takes it (auto, HOST:PORT, ray://HOST:10001) [default: a local Ray for the run]
      --actors <N>         Actors evaluating; 0: plain Ray tasks [default: the cluster's CPUs]
      --batch-size <N>     Candidates a batch (never changes a result) [default: a quarter of each worker's share]
      --checkpoint <FILE>  The run's state after every generation; resumes from it when it exists
(--threads is taken and reported; each actor evaluates on one thread.)
"""


class _quiet_fd2:
    """With --quiet, what Ray's C++ side prints while it starts (which network
    interface it found) goes nowhere; its failures still raise."""

    def __init__(self, quiet: bool):
        self.quiet = quiet

    def __enter__(self):
        if self.quiet:
            sys.stderr.flush()
            self.saved = os.dup(2)
            null = os.open(os.devnull, os.O_WRONLY)
            os.dup2(null, 2)
            os.close(null)

    def __exit__(self, *exc):
        if self.quiet:
            os.dup2(self.saved, 2)
            os.close(self.saved)


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        mine, rest = split_flags(argv)
    except _Bad as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if rest in ([], ["-h"], ["--help"], ["help"]):
        if rest:
            print(__doc__)
            return 0
        print(f"error: {USAGE}", file=sys.stderr)
        return 2

    from evoswim import _evoswim

    code, text, prepared = _evoswim._cli_prepare(rest)
    if code == 0:
        print(text.rstrip("\n") + "\n" + RAY_HELP)
        return 0
    if code != -1:
        print(text, file=sys.stderr)
        return code

    run = prepared.run
    checkpoint = mine.get("--checkpoint")
    if checkpoint is not None and os.path.exists(checkpoint):
        try:
            with open(checkpoint, encoding="utf-8") as f:
                state = f.read()
            restored = type(run).restore(state)
        except (OSError, UnicodeDecodeError, ValueError) as e:
            print(f"error: {checkpoint}: {e}", file=sys.stderr)
            return 2
        if not prepared.matches(restored):
            print(f"error: --checkpoint: {checkpoint} holds a run of other settings", file=sys.stderr)
            return 2
        run = restored
    resumed_at = run.generation

    import logging

    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    import ray

    import evoswim.ray as er

    try:
        with _quiet_fd2(prepared.quiet):
            ray.init(
                address=mine.get("--address"),
                logging_level=logging.ERROR,
                log_to_driver=False,
                include_dashboard=False,
                configure_logging=True,
            )
    except Exception as e:  # a wrong address, an unreachable cluster
        print(f"error: --address: cannot connect: {str(e).splitlines()[0] if str(e) else type(e).__name__}", file=sys.stderr)
        return 2
    try:
        start = time.monotonic()
        er.drive(
            run,
            actors=mine.get("--actors"),
            batch_size=mine.get("--batch-size"),
            checkpoint=checkpoint,
            quiet=prepared.quiet,
        )
        seconds = time.monotonic() - start
        code, text = prepared.finish(run, seconds)
        if code != 0:
            print(text, file=sys.stderr)
            return code
        info = {
            "nodes": sum(1 for n in ray.nodes() if n.get("Alive")),
            "cpus": ray.cluster_resources().get("CPU", 0),
            "actors": mine.get("--actors", int(ray.cluster_resources().get("CPU", 1))),
            "batch_size": mine.get("--batch-size"),
            "resumed_at": resumed_at,
        }
        # The command line's JSON as it is, the Ray fields added at its end.
        text = text.rstrip()
        assert text.endswith("}")
        print(text[:-1].rstrip() + ',\n  "ray": ' + json.dumps(info) + "\n}", flush=True)
        return 0
    except KeyboardInterrupt:
        return 130
    except Exception as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    finally:
        ray.shutdown()


if __name__ == "__main__":
    sys.exit(main())
