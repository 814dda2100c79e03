"""Stage 1 driven from user code, pycma-style: ask, evaluate, tell, until done.

    npm run --silent py -- examples/python/ask_tell.py [--seed N] [--population N]
        [--generations N] [--steps N] [--threads T] [--out FILE]

`evoswim.Evolution` holds the genetic algorithm (the core's own ask/tell); this
loop only decides where and how the candidates are evaluated. Here: a thread
pool, each thread scoring a slice of the generation with `evoswim.evaluate`,
which releases the GIL, so the threads run on every core at once. Swap the
pool for any framework's `map` (multiprocessing, Dask, Ray, DEAP's toolbox) and
the run stays the same, bit for bit: every outcome is a function of its
candidate and the generation's context alone, told back by index in any order.
The champion is the one `evoswim evolve` finds with the same flags.
"""
import argparse
import json
import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import evoswim


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--population", type=int, default=24)
    p.add_argument("--generations", type=int, default=5)
    p.add_argument("--steps", type=int, default=300)
    p.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    p.add_argument("--out", default=None, help="where to write the champion's genome")
    a = p.parse_args()

    es = evoswim.Evolution(
        {"seed": a.seed, "population": a.population, "generations": a.generations, "steps": a.steps}
    )
    with ThreadPoolExecutor(a.threads) as pool:
        while not es.done:
            asked = es.ask()  # [(index, genome JSON)]: this generation's candidates
            context = es.context()  # what their evaluations share
            slices = [asked[k :: a.threads] for k in range(a.threads) if asked[k :: a.threads]]
            scored = pool.map(lambda part: (part, evoswim.evaluate([g for _, g in part], context)), slices)
            fitness = []
            for part, outcomes in scored:
                es.tell_batch([i for i, _ in part], outcomes)  # by index, in any order
                fitness.extend(outcomes.fitness)
            last = es.history()[-1]
            print(
                f"generation {last['generation'] + 1}/{es.generations}: best {last['best']:.4f}, "
                f"mean {last['mean']:.4f}, median of the evaluated {np.median(fitness):.4f}"
            )
    best = es.best(
        f"evoswim evolve --seed {a.seed} --population {a.population} "
        f"--generations {a.generations} --steps {a.steps}"
    )
    print(json.dumps({"best_fitness": best["evaluation"]["fitness"], "generation": best["generation"]}))
    if a.out:
        with open(a.out, "w", encoding="utf-8") as f:
            f.write(best["genome"] + "\n")


if __name__ == "__main__":
    main()
