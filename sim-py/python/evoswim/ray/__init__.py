"""evoswim.ray: each generation of an evoswim run spread over a Ray cluster.

`drive(run)` runs an `evoswim.Evolution` or `evoswim.Training` to its end: each
generation's `ask()` is cut into batches, the batches are evaluated by a pool of
Ray actors (or by plain Ray tasks with `actors=0`), and the outcomes are told
back as they arrive. The generation's context (settings, creature, paths) goes
to the object store once and each actor fetches it once, not with every batch.

Every outcome is a function of its candidate and the context alone, and the GA
takes outcomes back by index, so the run is the one `evoswim evolve` (or
`train`) makes on one machine, bit for bit, whatever the nodes, actors or batch
size. A batch lost with its node (or actor) is evaluated again elsewhere:
actors' batches by the driver, tasks' by Ray's retries. With `checkpoint`, the
run's state is written after every generation, so a killed driver resumes
where it stopped (`python -m evoswim.ray ... --checkpoint FILE`).
"""
from __future__ import annotations

import math
import os
import sys
import time
import uuid
from collections import deque
from typing import Callable, Optional, Union

import ray

import evoswim

__all__ = ["drive", "Evaluator", "evaluate_batch", "write_checkpoint"]

# What a lost node or a dead worker raises: the batch is run again elsewhere.
_LOST = tuple(
    getattr(ray.exceptions, name)
    for name in (
        "RayActorError",
        "ActorUnavailableError",
        "WorkerCrashedError",
        "NodeDiedError",
        "ObjectLostError",
        "OwnerDiedError",
        "LocalRayletDiedError",
    )
    if hasattr(ray.exceptions, name)
)


@ray.remote(num_cpus=1, max_restarts=0)
class Evaluator:
    """One worker of the pool: keeps the generation's context it fetched last."""

    def __init__(self):
        self._key = None
        self._context = None

    def ready(self) -> str:
        return ray.get_runtime_context().get_node_id()

    def evaluate(self, key, context_box, indices, candidates):
        # `context_box` is `[ObjectRef]`: a reference inside a list is not resolved
        # by Ray, so the context is fetched here once per generation.
        if key != self._key:
            self._context = ray.get(context_box[0])
            self._key = key
        return indices, evoswim.evaluate(candidates, self._context)


@ray.remote(num_cpus=1, max_retries=-1)
def evaluate_batch(context, indices, candidates):
    """A batch as a plain Ray task (retried by Ray when its worker or node is lost)."""
    return indices, evoswim.evaluate(candidates, context)


def write_checkpoint(path: str, run) -> None:
    """Writes `run.state()` to `path` atomically (a whole file or the old one)."""
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(run.state())
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


class _Progress:
    """Progress on stderr: tqdm on a terminal (when installed), else a plain line a
    generation in the command line's words; nothing when quiet."""

    def __init__(self, run, quiet: bool):
        self.total = run.generations
        self.first = run.generation
        self.start = time.monotonic()
        self.bar = None
        self.quiet = quiet
        if not quiet and sys.stderr.isatty():
            try:
                from tqdm import tqdm

                self.bar = tqdm(total=self.total, initial=self.first, unit="generation", file=sys.stderr)
            except ImportError:
                pass

    def generation(self, done: int, best: float, mean: float) -> None:
        if self.quiet:
            return
        if self.bar is not None:
            self.bar.update(done - self.bar.n)
            self.bar.set_postfix_str(f"best {best:.3f} mean {mean:.3f}")
            return
        elapsed = time.monotonic() - self.start
        left = elapsed / max(done - self.first, 1) * (self.total - done)
        print(
            f"generation {done}/{self.total} best {best:.4f} mean {mean:.4f} "
            f"elapsed {elapsed:.1f} s left {left:.1f} s",
            file=sys.stderr,
            flush=True,
        )

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _batches(asked, size: int):
    for k in range(0, len(asked), size):
        part = asked[k : k + size]
        yield ([i for i, _ in part], [c for _, c in part])


class _Actors:
    """The actor pool: up to two batches in flight on each live actor; an actor
    lost with its node is replaced (used once it is up) and its batches queued
    again."""

    def __init__(self, n: int):
        self.n = n
        self.live = {}  # actor -> batches in flight
        self.starting = {}  # ready ref -> actor
        self.replaced = 0
        for _ in range(n):
            self._start()

    def _start(self):
        a = Evaluator.remote()
        self.starting[a.ready.remote()] = a

    def lose(self, actor):
        if actor in self.live:
            del self.live[actor]
            try:
                ray.kill(actor, no_restart=True)
            except Exception:
                pass
            self.replaced += 1
            if self.replaced > 10 * self.n + 10:
                raise RuntimeError("evoswim.ray: workers keep dying; giving up")
            self._start()

    def wait_up(self, timeout: float, stats: dict):
        """Waits up to `timeout` seconds for the pool's actors to start, so the
        first generation is not left to the first one up; goes on with those up."""
        if not self.starting or timeout <= 0:
            return
        ready, _ = ray.wait(list(self.starting), num_returns=len(self.starting), timeout=timeout)
        for ref in ready:
            actor = self.starting.pop(ref)
            self.live[actor] = 0
            try:
                ray.get(ref)
            except _LOST:
                self.lose(actor)
        if len(self.live) >= self.n and "actors_up_seconds" not in stats:
            stats["actors_up_seconds"] = time.monotonic() - stats["_start"]

    def free(self):
        ready = [a for a, load in self.live.items() if load < 2]
        return min(ready, key=lambda a: self.live[a]) if ready else None

    def stop(self):
        for a in list(self.live) + list(self.starting.values()):
            try:
                ray.kill(a, no_restart=True)
            except Exception:
                pass
        self.live.clear()
        self.starting.clear()


def drive(
    run,
    *,
    actors: Optional[int] = None,
    batch_size: Optional[int] = None,
    checkpoint: Optional[Union[str, os.PathLike]] = None,
    quiet: bool = False,
    on_generation: Optional[Callable[[object], None]] = None,
    stats: Optional[dict] = None,
    startup_timeout: float = 10.0,
):
    """Runs `run` (an `evoswim.Evolution` or `evoswim.Training`) to its end on the
    Ray cluster this process is connected to (`ray.init` first).

    actors: the size of the actor pool (None: the cluster's CPUs); 0: plain Ray
    tasks instead. batch_size: candidates a batch (None: a quarter of a
    generation's share of each worker). checkpoint: a file the run's state is
    written to after every generation. on_generation(run): called after each.
    stats: a dict to count in: `lost_batches` (run again after their worker or
    node was lost), `replaced_actors` and `actors_up_seconds` (from the start
    until the whole pool was up). startup_timeout: how long the first
    generation waits for the pool's actors to start (then it goes on with
    those up, and the others join when they are).
    Returns `run`, which it changed; the result does not depend on any of these.
    """
    if actors is None:
        actors = max(1, int(ray.cluster_resources().get("CPU", 1)))
    workers = max(actors, 1) if actors > 0 else max(1, int(ray.cluster_resources().get("CPU", 1)))
    pool = _Actors(actors) if actors > 0 else None
    progress = _Progress(run, quiet)
    tag = uuid.uuid4().hex
    stats = {} if stats is None else stats
    stats.setdefault("lost_batches", 0)
    stats.setdefault("replaced_actors", 0)
    stats["_start"] = time.monotonic()
    try:
        if pool is not None and not run.done:
            pool.wait_up(startup_timeout, stats)
        while not run.done:
            generation = run.generation
            asked = run.ask()
            size = batch_size or max(1, math.ceil(len(asked) / (4 * workers)))
            context = ray.put(run.context())
            queue = deque(_batches(asked, size))
            if pool is None:
                _generation_by_tasks(run, context, queue, stats)
            else:
                _generation_by_actors(run, pool, (tag, generation), context, queue, stats)
            if run.generation == generation:
                raise RuntimeError(f"generation {generation} did not end: outcomes missing")
            if checkpoint is not None:
                write_checkpoint(os.fspath(checkpoint), run)
            last = run.history()[-1]
            progress.generation(last["generation"] + 1, last["best"], last["mean"])
            if on_generation is not None:
                on_generation(run)
    finally:
        progress.close()
        stats.pop("_start", None)
        if pool is not None:
            stats["replaced_actors"] = pool.replaced
            pool.stop()
    return run


def _generation_by_tasks(run, context, queue, stats):
    inflight = {evaluate_batch.remote(context, i, c): (i, c) for i, c in queue}
    queue.clear()
    while inflight:
        ready, _ = ray.wait(list(inflight), num_returns=1)
        batch = inflight.pop(ready[0])
        try:
            indices, outcomes = ray.get(ready[0])
        except _LOST:
            # Ray's retries are spent (or the owner lost the result): once more.
            stats["lost_batches"] += 1
            inflight[evaluate_batch.remote(context, *batch)] = batch
            continue
        run.tell_batch(indices, outcomes)


def _generation_by_actors(run, pool: _Actors, key, context, queue, stats):
    inflight = {}  # ref -> (actor, batch)

    def dispatch():
        while queue:
            actor = pool.free()
            if actor is None:
                return
            batch = queue.popleft()
            ref = actor.evaluate.remote(key, [context], *batch)
            inflight[ref] = (actor, batch)
            pool.live[actor] += 1

    dispatch()
    while inflight or queue:
        waiting = list(inflight) + list(pool.starting)
        if not waiting:
            raise RuntimeError("evoswim.ray: no workers left")
        ready, _ = ray.wait(waiting, num_returns=1)
        ref = ready[0]
        if ref in pool.starting:
            actor = pool.starting.pop(ref)
            try:
                ray.get(ref)
            except _LOST:
                pool.live[actor] = 0
                pool.lose(actor)
            else:
                pool.live[actor] = 0
                if "actors_up_seconds" not in stats and len(pool.live) >= pool.n:
                    stats["actors_up_seconds"] = time.monotonic() - stats["_start"]
        else:
            actor, batch = inflight.pop(ref)
            try:
                indices, outcomes = ray.get(ref)
            except _LOST:
                stats["lost_batches"] += 1
                queue.appendleft(batch)
                pool.lose(actor)
            else:
                if actor in pool.live:
                    pool.live[actor] -= 1
                run.tell_batch(indices, outcomes)
        dispatch()
