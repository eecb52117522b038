"""The ``progress`` argument of the iterative solvers (ACO, GA)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

#: ``callback(done, total, best)``, called by the core now and then.
ProgressCallback = Callable[[int, int, float], Any]


def progress_callback(progress: Any, desc: str, unit: str) -> tuple[ProgressCallback | None, Any]:
    """The callable for the core, and the tqdm bar to close afterwards.

    ``True`` shows a bar (``desc``, counting ``unit``s, with the best weight so
    far); a callable is passed on as is; ``None`` or ``False`` means no progress.
    """
    if progress is None or progress is False:
        return None, None
    if progress is True:
        from tqdm import tqdm

        bar = tqdm(total=0, unit=unit, desc=desc)

        def update(done: int, total: int, best: float) -> None:
            bar.total = total
            bar.n = done
            bar.set_postfix(best=f"{best:.6g}", refresh=False)
            bar.refresh()

        return update, bar
    if callable(progress):
        return progress, None
    raise ValueError(f"progress must be None, a bool or a callable, got {progress!r}")
