import os
from typing import Callable, Optional, Union

from evoswim import Evolution, Training

Run = Union[Evolution, Training]

def drive(
    run: Run,
    *,
    actors: Optional[int] = None,
    batch_size: Optional[int] = None,
    checkpoint: Optional[Union[str, "os.PathLike[str]"]] = None,
    quiet: bool = False,
    on_generation: Optional[Callable[[Run], None]] = None,
    stats: Optional[dict] = None,
    startup_timeout: float = 10.0,
) -> Run: ...
def write_checkpoint(path: str, run: Run) -> None: ...
