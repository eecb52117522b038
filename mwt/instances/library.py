"""The recipes of the committed collections: which instances, from which generator,
with which parameters and seeds. :mod:`mwt.instances.collection` builds, loads and
re-certifies them; docs/instances.md describes each.

| collection | family | members |
|---|---|---|
| ``LD`` | random | the ACO paper's naming: ``LDn-i``, uniform on [0, 1000]^2, seed 1000 n + i |
| ``LEV`` | greedy-bad | the GA paper's Levcopoulos set ``LEVn`` |
| ``TSPLIB`` | real | 13 EUC_2D files, verbatim; duplicate points: the first is kept |
| ``GREEDYBAD`` | greedy-bad | Levcopoulos variants: jitter sizes and more pulling vertices |
| ``DELAUNAYBAD`` | delaunay-bad | ``kirkpatrick`` and ``double_arc`` at n = 20 .. 160 |
| ``HARDEXACT`` | hard-exact | perturbed polygons, odd wheels, concentric rings, near-cocircular |
| ``STRUCTURED`` | structured | multi-scale clusters, jittered lines, integer grids, convex |
| ``EVO`` | evolved | ``mwt instances evolve`` output: greedy-hard and ACO-hard at n = 40, 80, 160 |
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

LD_SIZES = (40, 80, 120, 160, 200)
LD_COUNT = 10
LEV_SIZES = (25, 49, 100, 200, 400)
TSPLIB_NAMES = (
    "eil51",
    "berlin52",
    "kroA100",
    "eil101",
    "ch130",
    "pr144",
    "ch150",
    "d198",
    "a280",
    "rd400",
    "rl1304",
    "usa13509",
    "d15112",
)
FAMILY_SIZES = (40, 80, 160)
FAMILY_SEEDS = (1, 2)
GREEDYBAD_SIZES = (49, 100, 200)
GREEDYBAD_JITTERS = (0.001, 0.01, 0.1)
DELAUNAYBAD_SIZES = (20, 40, 80, 160)


@dataclass(frozen=True)
class Member:
    """One instance of a collection: an id and how to make it.

    ``kind`` is a registered generator, ``"tsplib"`` (a file copied verbatim) or
    ``"evolve"`` (:func:`mwt.instances.evolve.evolve` with ``params``).
    """

    id: str
    kind: str
    n: int
    seed: int | None = None
    params: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Recipe:
    """A collection: its name, one line, and its members in manifest order."""

    name: str
    description: str
    members: Callable[[], list[Member]]
    #: the rebuild runs minutes of evolution: only when the collection is named
    slow: bool = False


def ld_seed(n: int, i: int) -> int:
    """The documented seed of ``LDn-i``."""
    return 1000 * n + i


def _ld() -> list[Member]:
    return [
        Member(f"LD{n}-{i}", "uniform", n, ld_seed(n, i))
        for n in LD_SIZES
        for i in range(1, LD_COUNT + 1)
    ]


def _lev() -> list[Member]:
    return [Member(f"LEV{n}", "levcopoulos", n) for n in LEV_SIZES]


def _tsplib() -> list[Member]:
    return [Member(name, "tsplib", 0) for name in TSPLIB_NAMES]


def _greedybad() -> list[Member]:
    out = []
    for n in GREEDYBAD_SIZES:
        for j in GREEDYBAD_JITTERS:
            out.append(Member(f"LEV{n}-j{j:g}-s1", "levcopoulos", n, 1, {"jitter": j}))
    for n in GREEDYBAD_SIZES[:2]:
        s = 2 * math.isqrt(n)
        out.append(Member(f"LEV{n}-p{s}", "levcopoulos", n, None, {"pulling": s}))
    return out


def _family(kinds: tuple[str, ...], sizes: tuple[int, ...]) -> Callable[[], list[Member]]:
    def members() -> list[Member]:
        return [
            Member(f"{kind}-n{n}-s{seed}", kind, n, seed)
            for kind in kinds
            for n in sizes
            for seed in FAMILY_SEEDS
        ]

    return members


def _evo() -> list[Member]:
    from mwt.instances.evolve import EVO_MEMBERS

    return list(EVO_MEMBERS)


RECIPES: dict[str, Recipe] = {
    r.name: r
    for r in (
        Recipe("LD", "the ACO paper's uniform sets (our seeds)", _ld),
        Recipe("LEV", "the GA paper's Levcopoulos set", _lev),
        Recipe("TSPLIB", "13 TSPLIB EUC_2D files, verbatim (duplicates: keep the first)", _tsplib),
        Recipe("GREEDYBAD", "Levcopoulos variants: jitter and pulling count", _greedybad),
        Recipe(
            "DELAUNAYBAD",
            "Delaunay Omega(n): arc + centre, two facing arcs",
            _family(("kirkpatrick", "double_arc"), DELAUNAYBAD_SIZES),
        ),
        Recipe(
            "HARDEXACT",
            "hard for exact solvers: polygons, odd wheels, rings, near-cocircular",
            _family(("regular_polygon", "wheel", "concentric", "near_cocircular"), FAMILY_SIZES),
        ),
        Recipe(
            "STRUCTURED",
            "multi-scale clusters, jittered lines, integer grids, convex position",
            _family(("multiscale_clusters", "lines", "grid", "convex"), FAMILY_SIZES),
        ),
        Recipe("EVO", "evolved: greedy-hard and ACO-hard (mwt instances evolve)", _evo, slow=True),
    )
}
