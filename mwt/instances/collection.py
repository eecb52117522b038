"""The committed instance collections in ``instances/`` and their manifest.

The collections and their recipes are in :mod:`mwt.instances.library` (``LD``,
``LEV``, ``TSPLIB``, ``GREEDYBAD``, ``DELAUNAYBAD``, ``HARDEXACT``, ``STRUCTURED``,
``EVO``). ``instances/manifest.csv`` has one row per instance (:data:`MANIFEST_COLUMNS`):

- ``id, collection, family, n, generator, seed, params`` (JSON, resolved), ``file``
  (relative to ``instances/``);
- ``sha256`` of the instance's points (:func:`~mwt.instances.base.points_sha256`) after
  the collection's documented duplicate handling ``dedupe``: ``none`` (the file has no
  duplicates) or ``keep_first`` (TSPLIB: a repeated point is dropped, the first
  occurrence kept; ``duplicates`` counts the dropped ones, so the file has
  ``n + duplicates`` points);
- the features and certified optima of :mod:`mwt.instances.features`.

:func:`load_instance` and :func:`load_collection` apply the documented handling and
check the hash. ``mwt instances build [--collection X]`` regenerates the files bit for
bit from the recipes and re-certifies every optimum (:func:`build`); ``--check``
builds into a temporary folder and compares (:func:`check`).
"""

from __future__ import annotations

import csv
import difflib
import io
import json
import os
import re
import shutil
import tempfile
from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from mwt.atomic import atomic_write_text
from mwt.instances.base import Instance
from mwt.instances.evolve import trace_csv
from mwt.instances.features import FEATURE_COLUMNS, instance_features
from mwt.instances.io import InstanceError, read_instance, read_raw, write_instance
from mwt.instances.kinds import KIND_SPECS, make
from mwt.instances.library import (  # noqa: F401 (re-exported: the collections' constants)
    LD_COUNT,
    LD_SIZES,
    LEV_SIZES,
    RECIPES,
    TSPLIB_NAMES,
    Member,
    ld_seed,
)

if TYPE_CHECKING:
    import pandas as pd

BASE_COLUMNS = (
    "id",
    "collection",
    "family",
    "n",
    "generator",
    "seed",
    "params",
    "file",
    "sha256",
    "duplicates",
    "dedupe",
)
MANIFEST_COLUMNS = BASE_COLUMNS + FEATURE_COLUMNS
#: Columns that differ between builds on different machines (not compared by ``check``).
MEASURED_COLUMNS = ("exact_seconds",)
DEDUPE_POLICIES = ("none", "keep_first")


def instances_dir() -> Path:
    """``$MWT_INSTANCES`` if set, else the repository's ``instances/`` folder."""
    env = os.environ.get("MWT_INSTANCES")
    return Path(env) if env else Path(__file__).resolve().parents[2] / "instances"


def tsplib_source_dir() -> Path:
    """Where ``build`` copies the TSPLIB files from: ``$MWT_TSPLIB``, else the shared
    data folder beside the repository (``../shared/data/tsplib``)."""
    env = os.environ.get("MWT_TSPLIB")
    if env:
        return Path(env)
    repo = Path(__file__).resolve().parents[2]
    for up in (repo.parent, repo.parent.parent):
        if (up / "shared" / "data" / "tsplib").is_dir():
            return up / "shared" / "data" / "tsplib"
    return repo.parent / "shared" / "data" / "tsplib"


def _manifest_rows(root: Path | None = None) -> list[dict[str, str]]:
    path = (root or instances_dir()) / "manifest.csv"
    try:
        with open(path, newline="", encoding="utf-8") as f:
            return list(csv.DictReader(f))
    except OSError as exc:
        raise InstanceError(f"cannot read the instance manifest: {exc.strerror}", path) from None


_INT_COLUMNS = ("hull_size", "holes_faces")
_FLOAT_COLUMNS = tuple(
    c for c in FEATURE_COLUMNS if c not in _INT_COLUMNS and c not in ("certificate",)
)


def list_instances(collection: str | None = None) -> pd.DataFrame:
    """The manifest (optionally one collection's rows) as a DataFrame: ``params``
    decoded to dicts, ``certificate`` to dicts, ``seed`` and the integer features
    nullable, the optima and gaps float (NaN where not available)."""
    import pandas as pd  # imported here: it is slow to import and only needed here

    rows = _manifest_rows()
    if collection is not None:
        _check_collection(collection, rows)
        rows = [r for r in rows if r["collection"] == collection]
    df = pd.DataFrame(rows, columns=list(MANIFEST_COLUMNS))
    df["n"] = df["n"].astype(int)
    df["duplicates"] = df["duplicates"].astype(int)
    df["seed"] = pd.array([int(s) if s else None for s in df["seed"]], dtype="Int64")
    df["params"] = [json.loads(p) for p in df["params"]]
    for c in _INT_COLUMNS:
        df[c] = pd.array([int(v) if v else None for v in df[c]], dtype="Int64")
    for c in _FLOAT_COLUMNS:
        df[c] = [float(v) if v else float("nan") for v in df[c]]
    df["certificate"] = [json.loads(v) if v else {} for v in df["certificate"]]
    return df


def _check_collection(name: str, rows: list[dict[str, str]]) -> None:
    names = sorted({r["collection"] for r in rows})
    if name not in names:
        raise InstanceError(f"unknown collection {name!r}; choose one of {', '.join(names)}")


def manifest_row(id: str) -> dict[str, str]:
    """The manifest row of ``id``; an unknown id raises InstanceError listing close matches."""
    rows = _manifest_rows()
    for row in rows:
        if row["id"] == id:
            return row
    ids = [r["id"] for r in rows]
    close = difflib.get_close_matches(id, ids, n=5, cutoff=0.6)
    hint = (
        f"close matches: {', '.join(close)}"
        if close
        else (f"collections: {', '.join(sorted({r['collection'] for r in rows}))}")
    )
    raise InstanceError(f"unknown instance id {id!r}; {hint}")


def load_instance(id: str, *, dedupe: bool | None = None) -> Instance:
    """Load a committed instance by id, checking its sha256 against the manifest.

    ``dedupe=None`` (default) applies the collection's documented duplicate handling
    (the manifest's ``dedupe`` column); ``True`` keeps the first of repeated points,
    ``False`` makes a duplicate an error naming both lines.
    """
    row = manifest_row(id)
    path = instances_dir() / row["file"]
    policy = row.get("dedupe") or "none"
    drop = policy == "keep_first" if dedupe is None else bool(dedupe)
    inst = read_instance(path, dedupe=drop, id=id)
    if inst.sha256 != row["sha256"]:
        raise InstanceError(
            f"coordinates changed: sha256 {inst.sha256[:12]}… but the manifest says "
            f"{row['sha256'][:12]}…",
            path,
        )
    metadata = {
        **inst.metadata,
        "collection": row["collection"],
        "family": row.get("family", ""),
        "generator": row["generator"],
        "seed": int(row["seed"]) if row["seed"] else None,
        "params": json.loads(row["params"]),
        "manifest_sha256": row["sha256"],
        "dedupe": policy,
    }
    return Instance(id, inst.points, metadata)


def load_collection(
    name: str,
    ids: Iterable[int | str] | int | str | None = None,
    n: Iterable[int] | int | None = None,
    *,
    dedupe: bool | None = None,
    as_frame: bool = False,
) -> Any:
    """Instances of collection ``name`` in manifest order.

    ``n`` keeps the given sizes; ``ids`` keeps instance numbers (``2`` matches
    ``LD40-2`` and ``kirkpatrick-n40-s2``) or full ids. ``load_collection("LD",
    n=[40, 80], ids=[1, 2])`` gives LD40-1, LD40-2, LD80-1, LD80-2. Duplicates are
    handled as the manifest documents (see :func:`load_instance`).

    ``as_frame=True`` returns the manifest rows (:func:`list_instances`: features,
    optima, certificates) as a DataFrame indexed by id, with the loaded
    :class:`Instance` in the column ``instance``.
    """
    rows = _manifest_rows()
    _check_collection(name, rows)
    rows = [r for r in rows if r["collection"] == name]
    if n is not None:
        sizes = {int(n)} if isinstance(n, int | np.integer) else {int(v) for v in n}
        rows = [r for r in rows if int(r["n"]) in sizes]
    if ids is not None:
        wanted = [ids] if isinstance(ids, int | str | np.integer) else list(ids)
        numbers = {int(w) for w in wanted if not isinstance(w, str)}
        full = {w for w in wanted if isinstance(w, str)}
        rows = [r for r in rows if r["id"] in full or _number_of(r["id"]) in numbers]
        unknown = full - {r["id"] for r in rows}
        if unknown:
            raise InstanceError(f"ids not in collection {name!r} (with this n): {sorted(unknown)}")
    if not rows:
        raise InstanceError(f"no instance of collection {name!r} matches n={n!r}, ids={ids!r}")
    instances = [load_instance(r["id"], dedupe=dedupe) for r in rows]
    if not as_frame:
        return instances
    df = list_instances(name).set_index("id", drop=False)
    df = df.loc[[inst.id for inst in instances]].copy()
    df["instance"] = instances
    return df


_NUMBER = re.compile(r"-s?(\d+)$")


def _number_of(id: str) -> int | None:
    """The instance number of an id: ``LD40-2`` -> 2, ``wheel-n40-s2`` -> 2."""
    m = _NUMBER.search(id)
    return int(m.group(1)) if m else None


def regenerate(id: str) -> Instance:
    """Generate a committed instance again from its manifest row (generator, n, seed,
    params). Evolved instances re-run their evolution (minutes)."""
    row = manifest_row(id)
    if row["generator"] == "tsplib":
        raise InstanceError(f"instance {id!r} is a TSPLIB file, not generated")
    seed = int(row["seed"]) if row["seed"] else None
    inst = _make(Member(id, row["generator"], int(row["n"]), seed, json.loads(row["params"])))
    return Instance(id, inst.points, {**inst.metadata, "collection": row["collection"]})


# --- building the collections ---------------------------------------------------------


def _make(m: Member, tsplib_dir: Path | None = None) -> Instance:
    """The instance of a recipe member."""
    if m.kind == "tsplib":
        src = (tsplib_dir or instances_dir() / "TSPLIB") / f"{m.id}.tsp"
        return read_instance(src, dedupe=True, id=m.id)
    if m.kind == "evolve":
        from mwt.instances.evolve import evolve

        return evolve(**m.params, id=m.id)
    params = dict(m.params)
    if m.seed is not None:
        params["seed"] = m.seed
    return make(m.kind, n=m.n, id=m.id, **params)


def _family_of(kind: str) -> str:
    if kind == "tsplib":
        return "real"
    if kind == "evolve":
        return "evolved"
    return KIND_SPECS[kind].family


def _write_member(coll: str, m: Member, inst: Instance, root: Path, tsplib_dir: Path | None):
    """Write the member's file(s) under ``root``; return its manifest row (no features)."""
    if m.kind == "tsplib":
        rel = f"{coll}/{m.id}.tsp"
        src = (tsplib_dir or instances_dir() / "TSPLIB") / f"{m.id}.tsp"
        (root / coll).mkdir(parents=True, exist_ok=True)
        if src.resolve() != (root / rel).resolve():
            shutil.copyfile(src, root / rel)
        n_file = len(read_raw(root / rel).array())
        params: dict[str, Any] = {}
        generator, seed, policy = "tsplib", "", "keep_first"
    else:
        rel = f"{coll}/{m.id}.txt"
        meta = {k: v for k, v in inst.metadata.items() if k not in ("roles", "trace")}
        write_instance(Instance(m.id, inst.points, meta), root / rel)
        if "trace" in inst.metadata:
            atomic_write_text(root / f"{coll}/{m.id}.trace.csv", trace_csv(inst.metadata["trace"]))
        n_file = inst.n
        params = dict(inst.metadata.get("params", {}))
        generator = str(inst.metadata["generator"])
        seed = "" if inst.metadata.get("seed") is None else inst.metadata["seed"]
        policy = "none"
    return {
        "id": m.id,
        "collection": coll,
        "family": _family_of(m.kind),
        "n": inst.n,
        "generator": generator,
        "seed": seed,
        "params": json.dumps(params, sort_keys=True),
        "file": rel,
        "sha256": inst.sha256,
        "duplicates": n_file - inst.n,
        "dedupe": policy,
    }


def _cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v)
    return str(v)


def build(
    collections: Iterable[str] | None = None,
    *,
    root: Path | None = None,
    tsplib_dir: Path | None = None,
    certify: bool = True,
    progress: bool = False,
    optima_path: Any = None,
) -> Path:
    """Regenerate the files and manifest rows of ``collections`` under ``root``.

    ``None`` means every collection except the slow ones (``EVO``: name it to re-run
    its evolution). Other collections' rows are kept as they are. With ``certify`` the
    exact solver re-solves every instance under both weights and each optimum must
    equal the cached one (:func:`~mwt.instances.features.instance_features`); without
    it, features are kept from the current manifest where the hash is unchanged.
    ``tsplib_dir``: where to copy the TSPLIB files from (default: the committed copies).
    """
    root = root or instances_dir()
    names = _names(collections)
    for name in names:
        if name not in RECIPES:
            raise InstanceError(f"unknown collection {name!r}; choose one of {', '.join(RECIPES)}")
    try:
        old = {r["id"]: r for r in _manifest_rows(root)}
    except InstanceError:
        old = {}
    try:
        committed = {r["id"]: r for r in _manifest_rows()}
    except InstanceError:
        committed = {}
    if tsplib_dir is None and "TSPLIB" in names and not (root / "TSPLIB").is_dir():
        tsplib_dir = instances_dir() / "TSPLIB"
    new_rows: dict[str, list[dict[str, Any]]] = {}
    for name in names:
        members = RECIPES[name].members()
        bar = _progress(members, f"build {name}", progress)
        rows = []
        for m in bar:
            inst = _make(m, tsplib_dir if m.kind == "tsplib" else None)
            row = _write_member(name, m, inst, root, tsplib_dir)
            if certify:
                row.update(instance_features(inst, optima_path=optima_path))
            else:
                prev = old.get(m.id) or committed.get(m.id)
                if prev is not None and prev.get("sha256") == row["sha256"]:
                    row.update({c: prev.get(c, "") for c in FEATURE_COLUMNS})
            rows.append(row)
        new_rows[name] = rows
    # Manifest order: the recipes' order; collections not rebuilt keep their rows.
    out: list[dict[str, Any]] = []
    for name in RECIPES:
        if name in new_rows:
            out.extend(new_rows[name])
        else:
            out.extend(r for r in old.values() if r["collection"] == name)
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(MANIFEST_COLUMNS), lineterminator="\n")
    writer.writeheader()
    for row in out:
        writer.writerow({c: _cell(row.get(c)) for c in MANIFEST_COLUMNS})
    atomic_write_text(root / "manifest.csv", buf.getvalue())
    return root / "manifest.csv"


def check(collections: Iterable[str] | None = None, *, certify: bool = True) -> list[str]:
    """Build ``collections`` into a temporary folder and compare with ``instances/``:
    every file byte for byte and every manifest cell except :data:`MEASURED_COLUMNS`.
    Returns the differences (empty: the committed data is reproduced). With
    ``certify``, every optimum is re-solved and compared with the cache."""
    committed = instances_dir()
    names = _names(collections)
    problems: list[str] = []
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        build(names, root=root, certify=certify, tsplib_dir=committed / "TSPLIB")
        for path in sorted(p for p in root.rglob("*") if p.is_file()):
            rel = path.relative_to(root)
            if rel.name == "manifest.csv":
                continue
            mine = committed / rel
            if not mine.is_file():
                problems.append(f"{rel}: missing from {committed}")
            elif mine.read_bytes() != path.read_bytes():
                problems.append(f"{rel}: differs from the rebuilt file")
        made = {r["id"]: r for r in _manifest_rows(root)}
        have = {r["id"]: r for r in _manifest_rows() if r["collection"] in names}
        for id in sorted(set(made) | set(have)):
            if id not in have or id not in made:
                side = "rebuilt" if id in made else "committed"
                problems.append(f"manifest: {id} only in the {side} one")
                continue
            for c in MANIFEST_COLUMNS:
                skip = c in MEASURED_COLUMNS or (not certify and c in FEATURE_COLUMNS)
                if not skip and made[id].get(c, "") != have[id].get(c, ""):
                    problems.append(
                        f"manifest: {id}.{c}: committed {have[id].get(c)!r}, "
                        f"rebuilt {made[id].get(c)!r}"
                    )
    return problems


def _names(collections: Iterable[str] | None) -> list[str]:
    """The collections to build: ``None`` = all but the slow ones (EVO)."""
    if collections is None:
        return [name for name, r in RECIPES.items() if not r.slow]
    return list(collections)


def _progress(items: list[Any], desc: str, on: bool) -> Any:
    if not on:
        return items
    from tqdm import tqdm

    return tqdm(items, desc=desc, unit="instance")
