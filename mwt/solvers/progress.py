"""The ``progress`` argument of the iterative solvers (ACO, GA)."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

#: ``callback(done, total, best)``, called by the core now and then.
ProgressCallback = Callable[[int, int, float], Any]


@contextmanager
def progress_callback(progress: Any, desc: str, unit: str) -> Iterator[ProgressCallback | None]:
    """The callable to hand to the core while the block runs.

    ``True`` shows a tqdm bar (``desc``, counting ``unit``s, with the best
    weight so far), closed when the block ends; a callable is passed on as
    is; ``None`` or ``False`` means no progress.
    """
    if progress is None or progress is False:
        yield None
    elif progress is True:
        from tqdm import tqdm

        bar = tqdm(total=0, unit=unit, desc=desc)

        def update(done: int, total: int, best: float) -> None:
            bar.total = total
            bar.n = done
            bar.set_postfix(best=f"{best:.6g}", refresh=False)
            bar.refresh()

        try:
            yield update
        finally:
            bar.close()
    elif callable(progress):
        yield progress
    else:
        raise ValueError(f"progress must be None, a bool or a callable, got {progress!r}")
