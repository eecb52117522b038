"""The instance-kind registry: one place to add a generator.

A kind is a function ``generator(n, seed, <parameters>, *, id=None) -> Instance``
registered with the :func:`kind` decorator::

    @kind("delaunay-bad", "n - 1 points on a circular arc and its centre")
    def kirkpatrick(n: int, seed: int, angle: float = 20.0, *, id: str | None = None):
        ...

Its parameters (name, annotation, default) are read from the signature once, at
registration, and everything else derives from that: :func:`make` checks the names, the
runner's Hydra schema ``instance/<kind>_schema`` types them (``mwt.runner.config``),
``mwt instances generate`` and ``mwt instances kinds`` list them, and the tests check
every kind's promises (seeded determinism, the stated n, general position where
:attr:`KindSpec.general_position` says so). A new kind needs its function, the
decorator and a ``conf/instance/<kind>.yaml``.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from mwt.instances.base import Instance

#: Families, in the order docs and tables list them.
FAMILIES = ("random", "greedy-bad", "delaunay-bad", "hard-exact", "structured")

Generator = Callable[..., Instance]


@dataclass(frozen=True)
class KindSpec:
    """A registered instance kind.

    Attributes:
        name: the kind's name (the generator function's name).
        family: one of :data:`FAMILIES`.
        description: one line.
        generate: the generator function.
        general_position: with its default parameters the kind promises no duplicate
            and no three collinear points (tested).
        params: the parameters besides ``n``, ``seed`` and ``id`` (``inspect.Parameter``,
            with their annotations and defaults).
        seeded: the generator takes a ``seed``; ``seed_required``: without a default.
    """

    name: str
    family: str
    description: str
    generate: Generator
    general_position: bool
    params: tuple[inspect.Parameter, ...]
    seeded: bool
    seed_required: bool

    def param_names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.params)

    def make(self, **params: Any) -> Instance:
        """Generate; unknown or missing parameters raise ValueError naming them."""
        accepted = kind_params(self.name)
        unknown = sorted(set(params) - set(accepted))
        if unknown:
            raise ValueError(
                f"unknown parameter(s) {', '.join(unknown)} for instance kind {self.name!r}; "
                f"allowed: {', '.join(accepted)}"
            )
        missing = [
            name
            for name, p in accepted.items()
            if p.default is inspect.Parameter.empty and name not in params
        ]
        if missing:
            raise ValueError(f"instance kind {self.name!r} needs parameter(s) {', '.join(missing)}")
        return self.generate(**params)


KIND_SPECS: dict[str, KindSpec] = {}

#: name -> generator function (the registry's functions; kept for callers of 0.1).
KINDS: dict[str, Generator] = {}


def kind(
    family: str, description: str, *, general_position: bool = True
) -> Callable[[Generator], Generator]:
    """Register the decorated generator as the instance kind of its function name."""
    if family not in FAMILIES:
        raise ValueError(f"unknown family {family!r}; choose one of {', '.join(FAMILIES)}")

    def register(fn: Generator) -> Generator:
        sig = inspect.signature(fn)
        names = list(sig.parameters)
        if not names or names[0] != "n" or "id" not in names:
            raise TypeError(f"instance kind {fn.__name__}: signature must be (n, [seed], ..., id)")
        seed = sig.parameters.get("seed")
        spec = KindSpec(
            name=fn.__name__,
            family=family,
            description=description,
            generate=fn,
            general_position=general_position,
            params=tuple(
                p for name, p in sig.parameters.items() if name not in ("n", "seed", "id")
            ),
            seeded=seed is not None,
            seed_required=seed is not None and seed.default is inspect.Parameter.empty,
        )
        KIND_SPECS[spec.name] = spec
        KINDS[spec.name] = fn
        return fn

    return register


def get_kind(name: str) -> KindSpec:
    """The registered kind ``name``; ValueError listing the kinds otherwise."""
    try:
        return KIND_SPECS[name]
    except KeyError:
        raise ValueError(
            f"unknown instance kind {name!r}; choose one of {', '.join(KIND_SPECS)}"
        ) from None


def kind_params(kind: str) -> dict[str, inspect.Parameter]:
    """Every parameter ``kind`` accepts, ``n`` and ``seed`` included (name -> Parameter)."""
    return dict(inspect.signature(get_kind(kind).generate).parameters)


def make(kind: str, **params: Any) -> Instance:
    """Generate an instance: ``make("uniform", n=40, seed=1)``.

    Unknown kinds, unknown parameters and missing required parameters raise
    ValueError naming them and what is allowed.
    """
    return get_kind(kind).make(**params)
