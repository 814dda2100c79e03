"""evoswim: evolved swimming creatures, the Rust core as a Python package.

Stage 1 (`Evolution`) evolves straight swimmers; stage 2 (`Training`) trains a
creature's brain to follow a path. Both are ask/tell: `ask()` gives the
generation's candidates by index, `evaluate(candidates, context)` scores a
batch (the GIL released), `tell` takes the outcomes back in any order.
`swim` and `follow` run one creature, as `evoswim swim` and `evoswim follow` do.
`evoswim.ray` spreads each generation over a Ray cluster.

Every result is the one the `evoswim` command line gives for the same input,
bit for bit; bad input raises `ValueError` with the command line's message.
"""
from ._evoswim import (
    Context,
    Evolution,
    Outcomes,
    Training,
    evaluate,
    follow,
    swim,
    version,
)

__version__ = version()
__all__ = [
    "Context",
    "Evolution",
    "Outcomes",
    "Training",
    "evaluate",
    "follow",
    "swim",
    "version",
]
