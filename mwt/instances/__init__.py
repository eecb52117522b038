"""Instances: point sets with an id, a content hash and their provenance.

- the kind registry (:mod:`mwt.instances.kinds`): :func:`make` generates any
  registered kind by name, :data:`KIND_SPECS` lists them with their family.
- generators, each seeded: random (:func:`uniform`, :func:`normal`,
  :func:`clustered`), greedy-bad (:func:`levcopoulos`, the GA paper's Example 1,
  and its variants), Delaunay-bad (:func:`kirkpatrick`, :func:`double_arc`),
  hard for exact solvers (:func:`regular_polygon`, :func:`wheel`,
  :func:`concentric`, :func:`near_cocircular`), structured
  (:func:`multiscale_clusters`, :func:`lines`, :func:`grid`, :func:`convex`).
- evolved instances: :func:`mwt.instances.evolve.evolve`.
- files: :func:`read_instance` / :func:`write_instance` for text, CSV, TSPLIB
  and JSON; errors are :class:`InstanceError` with file:line.
- the committed collections (``LD``, ``LEV``, ``TSPLIB``, the families, ``EVO``):
  :func:`load_instance`, :func:`load_collection`, :func:`list_instances`,
  :func:`regenerate`.
"""

# The registry first: every generator module registers its kinds on import.
from mwt.instances.kinds import FAMILIES, KIND_SPECS, KINDS, KindSpec, get_kind, make  # isort: skip
from mwt.instances.base import Instance, points_sha256
from mwt.instances.circles import concentric, near_cocircular, regular_polygon, wheel
from mwt.instances.collection import (
    list_instances,
    load_collection,
    load_instance,
    regenerate,
)
from mwt.instances.delaunay_bad import double_arc, kirkpatrick
from mwt.instances.generators import clustered, normal, uniform
from mwt.instances.io import InstanceError, read_instance, write_instance
from mwt.instances.levcopoulos import levcopoulos
from mwt.instances.structured import convex, grid, lines, multiscale_clusters

__all__ = [
    "FAMILIES",
    "KINDS",
    "KIND_SPECS",
    "Instance",
    "InstanceError",
    "KindSpec",
    "clustered",
    "concentric",
    "convex",
    "double_arc",
    "get_kind",
    "grid",
    "kirkpatrick",
    "levcopoulos",
    "lines",
    "list_instances",
    "load_collection",
    "load_instance",
    "make",
    "multiscale_clusters",
    "near_cocircular",
    "normal",
    "points_sha256",
    "read_instance",
    "regenerate",
    "regular_polygon",
    "uniform",
    "write_instance",
    "wheel",
]
