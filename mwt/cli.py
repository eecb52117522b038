"""The ``mwt`` command.

::

    mwt instances generate KIND --n N [--seed S] [--param k=v ...] --out FILE
    mwt instances kinds
    mwt instances list [--collection NAME]
    mwt instances build [--collection NAME ...] [--check] [--no-certify] [--tsplib DIR]
    mwt instances evolve --n N --target greedy|delaunay|solver [--solver NAME --param k=v]
              [--steps S] [--seed S] [--checkpoint FILE] --out FILE
    mwt solve FILE --solver greedy [--weight squared] [--seed S] [--param k=v ...]
              [--plot out.png] [--json out.json] [--dedupe]
    mwt draw FILE [--solver NAME | --edges EDGES] [--highlight EDGES] --out PNG
    mwt validate FILE --edges EDGES
    mwt run ...    (the experiment runner, mwt.runner.app)
    mwt tune +tune=NAME ...   (Optuna tuning studies, mwt.tuning.app)
    mwt validate-tuning +tune=NAME ...   (tuned vs papers vs defaults on held-out instances)
    mwt report NAME [--base DIR] [--out DIR] [--where EXPR]   (tables, statistics, figures)
    mwt export NAME --format parquet|csv|iohprofiler [--edges] [--out DIR]

FILE is a point file (text, CSV, TSPLIB ``.tsp``, JSON) or the id of a
committed instance (``mwt instances list``). Exit codes: 0 success, 2 bad
input (the message names the problem and its file:line), 1 any other
failure. Outputs are computed fully, then written atomically: on an error no
output file is left behind.
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mwt.store.files import StoreError

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_BAD_INPUT = 2
EXIT_BROKEN_PIPE = 128 + 13  # 128 + SIGPIPE, as a shell reports a command killed by it

FORWARDED = {
    "run": ("mwt.runner.app", "the experiment runner"),
    "tune": ("mwt.tuning.app", "the Optuna tuner"),
    "validate-tuning": ("mwt.tuning.validate_app", "the held-out validation of a tuning study"),
}


class CliError(Exception):
    """A failure to report on stderr with an exit code."""

    def __init__(self, message: str, code: int = EXIT_BAD_INPUT):
        super().__init__(message)
        self.code = code


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``mwt`` console script. Returns the exit code."""
    args_list = list(sys.argv[1:] if argv is None else argv)
    if args_list and args_list[0] in FORWARDED:
        return _forward(args_list[0], args_list[1:])
    parser = _parser()
    args = parser.parse_args(args_list)
    with warnings.catch_warnings():
        warnings.showwarning = _show_warning
        return _run(args)


def _show_warning(message: Warning | str, *args: Any, **kwargs: Any) -> None:
    """A warning as one line (``mwt: warning: <path>: corrupt record ...``), no source line."""
    print(f"mwt: warning: {message}", file=sys.stderr)


def _run(args: argparse.Namespace) -> int:
    try:
        code = int(args.func(args))
        sys.stdout.flush()  # a closed pipe shows here, not at interpreter exit
        return code
    except BrokenPipeError:
        return _closed_pipe()
    except CliError as exc:
        return _fail(str(exc), exc.code)
    except (ValueError, StoreError) as exc:  # InstanceError, parameters, solvers, studies
        return _fail(str(exc), EXIT_BAD_INPUT)
    except IsADirectoryError as exc:  # an output path naming a folder: the user's path
        return _fail(f"{exc.filename}: is a folder; give a file name", EXIT_BAD_INPUT)
    except OSError as exc:
        where = f"{exc.filename}: " if exc.filename else ""
        return _fail(f"{where}{exc.strerror or exc}", EXIT_FAILURE)
    except Exception as exc:  # a bug: say so briefly; MWT_DEBUG=1 shows the traceback
        if os.environ.get("MWT_DEBUG"):
            raise
        return _fail(f"internal error: {type(exc).__name__}: {exc} (MWT_DEBUG=1 for details)", 1)


def _closed_pipe() -> int:
    """The reader of stdout went away (``mwt instances list | head``): stop quietly.

    stdout is pointed at /dev/null so that the interpreter's final flush does
    not complain either; the status is the shell's for a SIGPIPE'd command.
    """
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    os.close(devnull)
    return EXIT_BROKEN_PIPE


def _fail(message: str, code: int) -> int:
    print(f"mwt: error: {message}", file=sys.stderr)
    return code


# --- argument parsing -----------------------------------------------------------


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="mwt", description="Minimum weight triangulation experiments."
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    inst = sub.add_parser("instances", help="generate, evolve, list and build instances")
    isub = inst.add_subparsers(dest="instances_command", required=True, metavar="ACTION")
    gen = isub.add_parser("generate", help="generate a point set and write it to a file")
    gen.add_argument("kind", help="an instance kind (mwt instances kinds)")
    gen.add_argument("--n", type=int, required=True, help="number of points")
    gen.add_argument("--seed", type=int, default=None, help="seed")
    gen.add_argument("--param", action="append", default=[], metavar="K=V", help="extra parameter")
    gen.add_argument("--id", default=None, help="instance id (default: from kind, n, seed)")
    gen.add_argument("--format", default=None, help="text, csv, tsplib or json (default: suffix)")
    gen.add_argument("--out", required=True, type=Path, help="output file")
    gen.set_defaults(func=_cmd_generate)
    knd = isub.add_parser("kinds", help="list the instance kinds, their family and parameters")
    knd.set_defaults(func=_cmd_kinds)
    lst = isub.add_parser("list", help="list the committed instances (with --collection: features)")
    lst.add_argument("--collection", default=None, help="one collection (e.g. LD, TSPLIB, EVO)")
    lst.set_defaults(func=_cmd_list)
    bld = isub.add_parser(
        "build", help="rebuild collections bit for bit and re-certify their optima (maintainers)"
    )
    bld.add_argument(
        "--collection",
        action="append",
        default=None,
        help="a collection to rebuild (repeatable; default: all but EVO, whose evolution "
        "takes minutes)",
    )
    bld.add_argument(
        "--check", action="store_true", help="build into a temporary folder and compare only"
    )
    bld.add_argument(
        "--no-certify", action="store_true", help="keep the features; do not re-solve the optima"
    )
    bld.add_argument("--tsplib", type=Path, default=None, help="copy the TSPLIB files from here")
    bld.add_argument("--root", type=Path, default=None, help="output folder (default instances/)")
    bld.set_defaults(func=_cmd_build)
    evo = isub.add_parser(
        "evolve", help="evolve a point set on which a method is far from the optimum"
    )
    evo.add_argument("--n", type=int, required=True, help="number of points")
    evo.add_argument(
        "--target", default="greedy", help="greedy, delaunay or solver (with --solver)"
    )
    evo.add_argument("--solver", default=None, help="the solver whose mean gap is maximised")
    evo.add_argument("--param", action="append", default=[], metavar="K=V", help="its parameter")
    evo.add_argument("--solver-seeds", type=int, default=3, help="seeds 0..k-1 per evaluation")
    evo.add_argument("--weight", default="euclidean", help="euclidean or squared")
    evo.add_argument("--steps", type=int, default=200, help="generations of the (1+4) EA")
    evo.add_argument("--offspring", type=int, default=4, help="mutants per step")
    evo.add_argument("--seed", type=int, default=0, help="seed (start set and moves)")
    evo.add_argument("--lo", type=float, default=0.0, help="box [lo, hi]^2")
    evo.add_argument("--hi", type=float, default=1000.0)
    evo.add_argument("--checkpoint", type=Path, default=None, help="resume from / save to")
    evo.add_argument("--trace", type=Path, default=None, help="write the trace (CSV)")
    evo.add_argument("--id", default=None, help="instance id")
    evo.add_argument("--format", default=None, help="text, csv, tsplib or json (default: suffix)")
    evo.add_argument("--out", required=True, type=Path, help="output point file")
    evo.add_argument("--no-progress", action="store_true", help="no progress bar")
    evo.set_defaults(func=_cmd_evolve)

    solve = sub.add_parser("solve", help="triangulate a point file and report its weight")
    _input_args(solve)
    _solver_args(solve, default="greedy")
    solve.add_argument("--plot", type=Path, default=None, help="write a PNG of the triangulation")
    solve.add_argument("--json", type=Path, default=None, help="write the result (with edges)")
    solve.set_defaults(func=_cmd_solve)

    draw = sub.add_parser("draw", help="draw a triangulation (solved, or from an edge file)")
    _input_args(draw)
    _solver_args(draw, default=None)
    draw.add_argument("--edges", type=Path, default=None, help="edge file to draw instead")
    draw.add_argument("--highlight", type=Path, default=None, help="edge file to highlight")
    draw.add_argument("--title", default=None)
    draw.add_argument("--out", type=Path, required=True, help="output PNG")
    draw.set_defaults(func=_cmd_draw)

    val = sub.add_parser("validate", help="check that an edge file triangulates a point file")
    _input_args(val)
    val.add_argument("--edges", type=Path, required=True, help="edge file (i j lines or JSON)")
    val.set_defaults(func=_cmd_validate)

    rep = sub.add_parser(
        "report",
        help="tables, statistics and figures of a study into reports/NAME/",
        description="Render study NAME (docs/analysis.md): the papers' tables, statistics, "
        "anytime performance and figures, as index.md, index.html, tables/ (CSV, Markdown, "
        "LaTeX) and figures/ (PNG, SVG).",
    )
    rep.add_argument("name", help="the study (experiment name) under --base")
    _base_arg(rep)
    rep.add_argument(
        "--out", type=Path, default=Path("reports"), help="reports folder (default: reports/)"
    )
    rep.add_argument("--no-optima", action="store_true", help="do not look up certified optima")
    rep.add_argument(
        "--where",
        default=None,
        metavar="EXPR",
        help="report only the runs for which EXPR holds, e.g. 'elitist_weight == 1' "
        "(parameters by name; also instance_id, n, solver, part, seed, weight); "
        "written to OUT/NAME/<EXPR>/ (or OUT/NAME/LABEL/ with --label)",
    )
    rep.add_argument(
        "--label",
        default=None,
        help="folder name of a --where report instead of the expression, e.g. 'e=25'",
    )
    rep.add_argument("--top", type=int, default=4, help="best settings per instance (default 4)")
    rep.add_argument(
        "--save-optima",
        action="store_true",
        help="store newly solved optima of committed instances in instances/optima.csv "
        "(default: in the study's own optima.csv, leaving committed files alone)",
    )
    rep.set_defaults(func=_cmd_report)

    exp = sub.add_parser(
        "export",
        help="the run table and traces (parquet, csv) or IOHprofiler files of a study",
        description="Export study NAME: --format parquet|csv writes runs.EXT (one row per run, "
        "all fields but the edges and the trace) and traces.EXT (long format); --edges adds "
        "edges.EXT; --format iohprofiler writes the files IOHanalyzer reads.",
    )
    exp.add_argument("name", help="the study (experiment name) under --base")
    _base_arg(exp)
    exp.add_argument("--format", dest="fmt", default="parquet", help="parquet, csv or iohprofiler")
    exp.add_argument("--out", type=Path, default=None, help="folder (default exports/NAME/FORMAT/)")
    exp.add_argument("--edges", action="store_true", help="also write the edge lists")
    exp.set_defaults(func=_cmd_export)

    for name, (module, what) in FORWARDED.items():
        sub.add_parser(name, help=f"{what} ({module}); the rest of the line is passed on")
    return parser


def _base_arg(p: argparse.ArgumentParser) -> None:
    from mwt.store.files import BASE_ENV, experiments_base

    p.add_argument(
        "--base",
        default=None,
        help=f"experiments folder (default: ${BASE_ENV} or ./experiments: {experiments_base()})",
    )


def _input_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", help="point file (text, CSV, .tsp, JSON) or a committed instance id")
    p.add_argument("--format", default=None, help="text, csv, tsplib or json (default: suffix)")
    p.add_argument("--dedupe", action="store_true", help="drop duplicate points (keep the first)")


def _solver_args(p: argparse.ArgumentParser, default: str | None) -> None:
    p.add_argument("--solver", default=default, help="solver name (see mwt.SOLVERS)")
    p.add_argument("--weight", default="euclidean", help="euclidean or squared")
    p.add_argument("--seed", type=int, default=None, help="seed of stochastic solvers")
    p.add_argument("--param", action="append", default=[], metavar="K=V", help="solver parameter")


def parse_params(items: Sequence[str]) -> dict[str, Any]:
    """``["k=3", "rho=0.5", "name=x"]`` -> ``{"k": 3, "rho": 0.5, "name": "x"}``.

    Values are read as JSON (numbers, lists), ``true``/``false``/``none``, else strings.
    """
    out: dict[str, Any] = {}
    for item in items:
        key, sep, raw = item.partition("=")
        key = key.strip()
        if not sep or not key.isidentifier():
            raise CliError(f"--param {item!r}: expected NAME=VALUE")
        lowered = raw.strip().lower()
        if lowered in ("true", "false"):
            value: Any = lowered == "true"
        elif lowered in ("none", "null"):
            value = None
        else:
            try:
                value = json.loads(raw)
            except json.JSONDecodeError:
                value = raw
        out[key] = value
    return out


# --- commands ----------------------------------------------------------------------


def _load(args: argparse.Namespace) -> Any:
    from mwt.instances import load_instance, read_instance
    from mwt.instances.collection import manifest_row

    path = Path(args.file)
    if path.exists():
        return read_instance(path, format=args.format, dedupe=args.dedupe)
    try:
        manifest_row(args.file)
    except ValueError as exc:
        raise CliError(f"{args.file}: no such file, and {exc}") from None
    # A committed instance: its collection's documented duplicate handling, or --dedupe.
    return load_instance(args.file, dedupe=True if args.dedupe else None)


def _cmd_generate(args: argparse.Namespace) -> int:
    from mwt.atomic import atomic_write_text
    from mwt.instances import make
    from mwt.instances.io import detect_format, format_instance

    params = parse_params(args.param)
    params["n"] = args.n
    if args.seed is not None:
        params["seed"] = args.seed
    if args.id is not None:
        params["id"] = args.id
    inst = make(args.kind, **params)
    text = format_instance(inst, detect_format(args.out, args.format))
    atomic_write_text(args.out, text)
    print(f"wrote {inst.id} (n={inst.n}, sha256 {inst.sha256[:12]}) to {args.out}")
    return EXIT_OK


def _cmd_kinds(args: argparse.Namespace) -> int:
    from mwt.instances.kinds import FAMILIES, KIND_SPECS

    for family in FAMILIES:
        for spec in (s for s in KIND_SPECS.values() if s.family == family):
            seed = "seed, " if spec.seed_required else ("[seed], " if spec.seeded else "")
            params = ", ".join(
                f"{p.name}={p.default!r}" if p.default is not p.empty else p.name
                for p in spec.params
            )
            gp = "" if spec.general_position else "  (not in general position)"
            print(f"{spec.name:20s} {family:13s} n, {seed}{params}")
            print(f"{'':20s} {spec.description}{gp}")
    return EXIT_OK


#: Columns of ``mwt instances list --collection X`` (the manifest has more).
LIST_COLUMNS = (
    "id",
    "family",
    "n",
    "hull_size",
    "greedy_gap",
    "delaunay_gap",
    "skeleton_share",
    "holes_faces",
    "exact_seconds",
    "optimum_euclidean",
    "optimum_squared",
)


def _cmd_list(args: argparse.Namespace) -> int:
    from mwt.instances import list_instances

    if args.collection is None:
        df = list_instances()
        groups = df.groupby("collection", sort=False)
        summary = groups.agg(
            instances=("id", "size"),
            n_min=("n", "min"),
            n_max=("n", "max"),
            families=("family", lambda f: ", ".join(dict.fromkeys(f))),
        )
        print(summary.to_string())
        print("\nmwt instances list --collection NAME shows the instances and their features")
        return EXIT_OK
    try:
        df = list_instances(args.collection)
    except ValueError as exc:
        raise CliError(str(exc)) from None
    shown = df[list(LIST_COLUMNS)].copy()
    for c in ("greedy_gap", "delaunay_gap"):
        shown[c] = [f"{100 * v:.2f}%" if v == v else "" for v in shown[c]]
    shown["skeleton_share"] = [f"{v:.2f}" if v == v else "" for v in shown["skeleton_share"]]
    for c in ("optimum_euclidean", "optimum_squared"):
        shown[c] = [f"{v:.10g}" if v == v else "n/a" for v in shown[c]]
    print(shown.to_string(index=False))
    return EXIT_OK


def _cmd_build(args: argparse.Namespace) -> int:
    from mwt.instances.collection import build, check

    if args.check:
        problems = check(args.collection, certify=not args.no_certify)
        for p in problems:
            print(f"  {p}")
        what = ", ".join(args.collection) if args.collection else "every collection but EVO"
        if problems:
            raise CliError(f"{len(problems)} difference(s) rebuilding {what}", EXIT_FAILURE)
        print(f"rebuilt {what} bit for bit" + ("" if args.no_certify else ", optima re-certified"))
        return EXIT_OK
    path = build(
        args.collection,
        root=args.root,
        tsplib_dir=args.tsplib,
        certify=not args.no_certify,
        progress=True,
    )
    print(f"wrote {path}")
    return EXIT_OK


def _cmd_evolve(args: argparse.Namespace) -> int:
    from mwt.atomic import atomic_write_text
    from mwt.instances.base import Instance
    from mwt.instances.evolve import evolve, trace_csv
    from mwt.instances.io import detect_format, format_instance

    inst = evolve(
        args.n,
        args.seed,
        target=args.target,
        steps=args.steps,
        offspring=args.offspring,
        lo=args.lo,
        hi=args.hi,
        weight=args.weight,
        solver=args.solver,
        solver_params=parse_params(args.param),
        solver_seeds=args.solver_seeds,
        checkpoint=args.checkpoint,
        progress=not args.no_progress,
        id=args.id,
    )
    trace = inst.metadata["trace"]
    meta = {k: v for k, v in inst.metadata.items() if k != "trace"}
    text = format_instance(
        Instance(inst.id, inst.points, meta), detect_format(args.out, args.format)
    )
    outputs = [(args.out, text)]
    if args.trace is not None:
        outputs.append((args.trace, trace_csv(trace)))
    for path, body in outputs:
        atomic_write_text(path, body)
    start, best = trace["best_gap"][0], trace["best_gap"][-1]
    print(
        f"wrote {inst.id} (n={inst.n}) to {args.out}: {args.target} gap "
        f"{100 * start:.3f}% at the start, {100 * best:.3f}% after {trace['step'][-1]} steps"
    )
    return EXIT_OK


def _solve(args: argparse.Namespace, inst: Any) -> Any:
    import mwt

    return mwt.solve(
        inst, args.solver, weight=args.weight, seed=args.seed, **parse_params(args.param)
    )


def _cmd_solve(args: argparse.Namespace) -> int:
    inst = _load(args)
    result = _solve(args, inst)
    _print_result(inst, result)
    if not result.valid:
        for problem in result.validation.problems[:10]:
            print(f"  problem: {problem}", file=sys.stderr)
        raise CliError(f"solver {result.solver!r} returned an invalid triangulation", EXIT_FAILURE)
    outputs: list[tuple[Path, bytes]] = []
    if args.plot is not None:
        outputs.append((args.plot, _png(inst, {_title(inst, result): result.edges})))
    if args.json is not None:
        outputs.append((args.json, _result_json(inst, result).encode("utf-8")))
    _write_all(outputs)
    return EXIT_OK


def _cmd_draw(args: argparse.Namespace) -> int:
    from mwt.edgefile import read_edges

    inst = _load(args)
    if (args.edges is None) == (args.solver is None):
        raise CliError("give exactly one of --solver NAME or --edges FILE")
    if args.edges is not None:
        edges = read_edges(args.edges, inst.n)
        title = args.title or f"{inst.id}: {args.edges.name}"
    else:
        result = _solve(args, inst)
        edges = result.edges
        title = args.title or _title(inst, result)
    highlight = read_edges(args.highlight, inst.n) if args.highlight is not None else None
    _write_all([(args.out, _png(inst, {title: edges}, highlight=highlight))])
    print(f"wrote {args.out}")
    return EXIT_OK


def _study_base(name: str, base_arg: str | None) -> Path:
    from mwt.store.files import experiments_base

    base = experiments_base(base_arg)
    if not (base / name).is_dir():
        hint = "run it first: mwt run +experiment=..., or pass --base"
        raise CliError(f"no study {name!r} under {base}/ ({hint})")
    return base


def _cmd_report(args: argparse.Namespace) -> int:
    from mwt.analysis import write_report

    base = _study_base(args.name, args.base)
    folder = write_report(
        args.name,
        base=base,
        out=args.out,
        optima=not args.no_optima,
        where=args.where,
        save_optima=args.save_optima,
        top=args.top,
        label=args.label,
    )
    print(f"wrote {folder}/index.md and index.html (tables/: CSV, Markdown, LaTeX; figures/)")
    return EXIT_OK


def _cmd_export(args: argparse.Namespace) -> int:
    from mwt.analysis import export

    base = _study_base(args.name, args.base)
    files = export(args.name, fmt=args.fmt, base=base, out=args.out, edges=args.edges)
    if not files:
        raise CliError(f"study {args.name!r}: no run to export in format {args.fmt}")
    shown = ", ".join(str(f) for f in files[:4]) + (
        f" and {len(files) - 4} more" if len(files) > 4 else ""
    )
    print(f"wrote {shown}")
    return EXIT_OK


def _cmd_validate(args: argparse.Namespace) -> int:
    from mwt.edgefile import read_edges
    from mwt.validation import validate

    inst = _load(args)
    report = validate(inst.points, read_edges(args.edges, inst.n))
    print(f"{inst.id}: {report.n_edges} edges (expected {report.expected_edges})")
    if report.valid:
        print("valid triangulation")
        return EXIT_OK
    for problem in report.problems:
        print(f"  problem: {problem}")
    raise CliError(f"{args.edges}: not a valid triangulation of {args.file}", EXIT_FAILURE)


# --- output helpers ---------------------------------------------------------------------


def _title(inst: Any, result: Any) -> str:
    return f"{inst.id} (n={inst.n}) {result.solver}: {result.weight:.6g} {result.weight_type}"


def _print_result(inst: Any, result: Any) -> None:
    source = inst.metadata.get("source", "collection")
    print(f"instance  {inst.id} (n={inst.n}, {source})")
    print(f"solver    {result.solver} {json.dumps(result.params)} seed={result.seed}")
    print(f"weight    {result.weight!r} ({result.weight_type})")
    print(f"edges     {result.n_edges} (expected {result.validation.expected_edges})")
    print(f"valid     {'yes' if result.valid else 'NO'}")
    print(f"seconds   {result.seconds:.4f}")


def _png(inst: Any, panels: dict[str, Any], highlight: Any = None) -> bytes:
    from mwt.draw import draw, figure_png, new_figure

    fig, axes = new_figure(len(panels))
    for ax, (title, edges) in zip(axes, panels.items(), strict=True):
        draw(inst.points, edges, ax, highlight=highlight, title=title)
    return figure_png(fig)


def _result_json(inst: Any, result: Any) -> str:
    doc = {
        "instance": inst.id,
        "instance_sha256": inst.sha256,
        "n": inst.n,
        "solver": result.solver,
        "weight_type": result.weight_type,
        "weight": result.weight,
        "seconds": result.seconds,
        "params": result.params,
        "seed": result.seed,
        "valid": result.valid,
        "problems": result.validation.problems,
        "evaluations": result.evaluations,
        "edges": np.asarray(result.edges).tolist(),
    }
    return json.dumps(doc) + "\n"


def _write_all(outputs: list[tuple[Path, bytes]]) -> None:
    """Write every output atomically; if one fails, remove the ones already written."""
    from mwt.atomic import atomic_write_bytes

    for path, _ in outputs:
        if path.is_dir():
            raise CliError(f"{path}: is a folder; give a file name (e.g. {path / 'out'}.json)")
    written: list[Path] = []
    try:
        for path, data in outputs:
            atomic_write_bytes(path, data)
            written.append(path)
    except BaseException:
        for path in written:
            path.unlink(missing_ok=True)
        raise


def _forward(name: str, argv: list[str]) -> int:
    module_name, what = FORWARDED[name]
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name is not None and module_name.startswith(exc.name):
            return _fail(
                f"'mwt {name}' needs {what} ({module_name}), which is not in this installation",
                EXIT_FAILURE,
            )
        return _fail(f"'mwt {name}' needs the Python package {exc.name!r}", EXIT_FAILURE)
    return int(module.main(argv))


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())


__all__ = ["main", "parse_params"]
