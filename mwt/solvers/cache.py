"""A solver's per-process cache of per-instance precomputations (least recently used out).

A solver whose runs share work that depends only on the instance (the ACO's
start and candidate edges and their conflicts) keeps the last ``size`` of them in
one :class:`PrecomputeCache` and declares it in its registration
(``SolverSpec.cache``). The size is a memory/time trade and changes no
result: a run gets the same precomputation whether it was kept or rebuilt.

Who sets it:

- ``mwt run``: ``runner.instance_cache=N`` for the study's duration (null, the
  default: the solver's own default; the runner's instance-major order needs
  only one entry);
- ``mwt tune``: ``instance_cache`` (null, the default: the number of training
  instances, since every trial cycles over all of them);
- Python: ``mwt.solvers.get_solver("aco").cache.size = N``, or
  ``with cache.resized(N): ...``.
"""

from __future__ import annotations

import contextlib
from collections import OrderedDict
from collections.abc import Callable, Hashable, Iterable, Iterator
from typing import Generic, TypeVar

T = TypeVar("T")


def check_size(size: object, where: str = "cache size") -> int:
    """``size`` as an int >= 1; ValueError saying what to give otherwise."""
    if isinstance(size, bool) or not isinstance(size, int) or size < 1:
        raise ValueError(f"{where} = {size!r}: give a whole number of entries >= 1")
    return size


class PrecomputeCache(Generic[T]):
    """The last ``size`` precomputations, by key (least recently used evicted first)."""

    def __init__(self, size: int, what: str) -> None:
        self._size = check_size(size)
        #: the size it was created with (the solver's default)
        self.default_size = self._size
        #: what one entry is, for messages and docs
        self.what = what
        self._entries: OrderedDict[Hashable, T] = OrderedDict()

    @property
    def size(self) -> int:
        """How many entries are kept; setting it evicts the oldest surplus at once."""
        return self._size

    @size.setter
    def size(self, size: int) -> None:
        self._size = check_size(size)
        self._evict()

    def get(self, key: Hashable, build: Callable[[], T]) -> T:
        """The entry of ``key``, built (and kept) if missing."""
        entry = self._entries.get(key)
        if entry is None:
            entry = build()
            self._entries[key] = entry
            self._evict()
        else:
            self._entries.move_to_end(key)
        return entry

    @contextlib.contextmanager
    def resized(self, size: int | None) -> Iterator[PrecomputeCache[T]]:
        """Keep ``size`` entries while the block runs (None: leave it), then the old size."""
        if size is None:
            yield self
            return
        old = self._size
        self.size = size
        try:
            yield self
        finally:
            self.size = old

    def clear(self) -> None:
        self._entries.clear()

    def __len__(self) -> int:
        return len(self._entries)

    def _evict(self) -> None:
        while len(self._entries) > self._size:
            self._entries.popitem(last=False)


@contextlib.contextmanager
def instance_cache(solvers: Iterable[str], size: int | None) -> Iterator[None]:
    """Keep ``size`` precomputations in the cache of each named solver that has one,
    while the block runs (None: the sizes stay as they are)."""
    from mwt.solvers import get_solver

    with contextlib.ExitStack() as stack:
        for name in sorted(set(solvers)):
            cache = get_solver(name).cache
            if cache is not None:
                stack.enter_context(cache.resized(size))
        yield
