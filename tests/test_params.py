"""One declaration per parameter (mwt/solvers/params.py): the check and its
error format, the derived parameter object, Hydra schema and yaml, the
generated docs table and Rust defaults, and the run key of a parameter added
later (key_omit_default)."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from omegaconf import OmegaConf
from runner_helpers import compose_study

import mwt
from mwt.runner.config import CONF_DIR, solver_schema
from mwt.runner.plan import build_plan
from mwt.solvers import SOLVERS, ParamSpec, generate, get_solver

ROOT = Path(__file__).resolve().parents[1]


def test_check_types_ranges_choices_and_one_error_format() -> None:
    rho = ParamSpec("rho", float, 0.25, low=0.0, high=1.0, low_open=True)
    assert rho.check(1) == 1.0 and isinstance(rho.check(1), float)
    assert rho.check(np.float32(0.5)) == 0.5 and type(rho.check(np.float32(0.5))) is float
    for bad in (0.0, 1.5, float("nan"), True, "0.5", None):
        with pytest.raises(ValueError, match=r"^solver\.rho = .*: allowed float in \(0, 1\]$"):
            rho.check(bad, where="solver.")
    ants = ParamSpec("ants", int, 50, low=1)
    assert ants.check(np.int64(3)) == 3 and type(ants.check(np.int64(3))) is int
    for bad in (0, 2.0, False):
        with pytest.raises(ValueError, match=r"^ants = .*: allowed int in \[1, inf\)$"):
            ants.check(bad)
    crit = ParamSpec("criterion", int, 1, choices=(1, 2, 3))
    with pytest.raises(ValueError, match="allowed one of 1, 2, 3"):
        crit.check(4)
    elit = ParamSpec("elitist", bool, True)
    assert elit.check(1) is True and elit.check(np.bool_(False)) is False
    with pytest.raises(ValueError, match="allowed true or false"):
        elit.check(2)
    tau0 = ParamSpec("tau0", float, None, low=0.0, low_open=True, optional=True)
    assert tau0.check(None) is None
    with pytest.raises(ValueError, match=r"allowed float in \(0, inf\) or null"):
        tau0.check(0)
    mode = ParamSpec("mode", str, "a", choices=("a", "b"))
    with pytest.raises(ValueError, match="allowed one of 'a', 'b'"):
        mode.check("c")
    with pytest.raises(ValueError, match="declared default of x"):
        ParamSpec("x", float, -1.0, low=0.0)
    with pytest.raises(TypeError, match="optional"):
        ParamSpec("y", float, None)


def test_solver_spec_exposes_the_declaration() -> None:
    aco = get_solver("aco")
    assert aco.param_spec("beta").default == 5.0 and aco.param_spec("beta").symbol == "β"
    with pytest.raises(ValueError, match=r"has no parameter 'betta'; allowed: alpha, beta"):
        aco.param_spec("betta")
    for spec in SOLVERS.values():
        defaults = dataclasses.asdict(spec.params_type())
        assert defaults == {p.name: p.default for p in spec.param_specs}
    with pytest.raises(
        ValueError, match=r"^ga: tournament_size = 9: allowed int in \[1, popsize = 8\]"
    ):
        mwt.solve(
            np.random.default_rng(0).uniform(size=(12, 2)), "ga", popsize=8, tournament_size=9
        )


@pytest.mark.parametrize("name", sorted(SOLVERS))
def test_schema_and_yaml_give_the_declared_defaults(name: str, tmp_path: Path) -> None:
    spec = get_solver(name)
    schema = OmegaConf.to_container(OmegaConf.structured(solver_schema(name, spec.params_type)))
    assert schema == {"name": name, **{p.name: p.default for p in spec.param_specs}}
    # The yaml lists only what differs from the declaration (nothing, for these).
    conf = yaml.safe_load((CONF_DIR / "solver" / f"{name}.yaml").read_text())
    listed = {k: v for k, v in conf.items() if k not in ("defaults", "name")}
    for k, v in listed.items():
        assert v != spec.param_spec(k).default, (
            f"conf/solver/{name}.yaml repeats the default of {k}"
        )
    plan = build_plan(compose_study(tmp_path, [f"solver={name}", "instance.n=8"]))
    assert plan.runs[0].params == spec.run_params(spec.make_params(**listed))


def test_generated_docs_and_rust_defaults_are_current() -> None:
    assert generate.stale() == [], "run `python -m mwt.solvers.generate`"
    out = subprocess.run(
        [sys.executable, "-m", "mwt.solvers.generate", "--check"], capture_output=True, text=True
    )
    assert out.returncode == 0, out.stdout
    # The core's parameter structs get their Default only from the generated files.
    for spec in SOLVERS.values():
        if spec.rust is None:
            continue
        impls = [
            p.relative_to(ROOT).as_posix()
            for p in (ROOT / "crates").rglob("*.rs")
            if f"impl Default for {spec.rust.name} " in p.read_text()
        ]
        assert impls == [spec.rust.path]


def test_a_parameter_added_later_keeps_the_run_keys_at_its_default(tmp_path: Path) -> None:
    # The GA's progress_every came with issue 10 (key_omit_default): at its
    # default the key and record are those of older records.
    ga = get_solver("ga")
    assert ga.param_spec("progress_every").key_omit_default
    base = ["solver=ga", "instance=collection", "instance.ids=[LD40-1]"]
    old = build_plan(compose_study(tmp_path, base)).runs[0]
    assert "progress_every" not in old.params
    same = build_plan(compose_study(tmp_path, [*base, "solver.progress_every=10"])).runs[0]
    assert same.key == old.key
    other = build_plan(compose_study(tmp_path, [*base, "solver.progress_every=5"])).runs[0]
    assert other.key != old.key and other.params["progress_every"] == 5


def test_ga_adaptive_constants_reach_the_core_under_their_names() -> None:
    pts = np.random.default_rng(4).uniform(0, 1000, size=(25, 2))
    run = {"popsize": 10, "generations": 15, "seed": 2}
    default = mwt.solve(pts, "ga", **run)
    explicit = mwt.solve(pts, "ga", C1=0.4, C2=0.4, **run)
    assert default.weight == explicit.weight and np.array_equal(default.edges, explicit.edges)
    c = mwt.solve(pts, "ga", C=0.1, **run)
    c12 = mwt.solve(pts, "ga", C=0.9, C1=0.1, C2=0.1, **run)
    assert np.array_equal(c.trace["population_mean"], c12.trace["population_mean"])
    assert not np.array_equal(c.trace["population_mean"], default.trace["population_mean"])


def test_make_params_checks_a_setting_once_and_still_refuses_a_bad_one() -> None:
    aco, ga = get_solver("aco"), get_solver("ga")
    good = aco.make_params(weight="squared", criterion=1, alpha=2, elitist=1)
    again = aco.make_params(weight="squared", criterion=1, alpha=2, elitist=1)
    assert again == good and again is not good  # a fresh object from the checked values
    assert isinstance(again.alpha, float) and again.elitist is True
    # values equal (and hash-equal) to checked ones but of a refused type still fail
    with pytest.raises(ValueError, match="criterion = True"):
        aco.make_params(weight="squared", criterion=True, alpha=2, elitist=1)
    with pytest.raises(ValueError, match="criterion = 1.0"):
        aco.make_params(weight="squared", criterion=1.0, alpha=2, elitist=1)
    # the relations between parameters are checked with the setting
    ga.make_params(weight="euclidean", popsize=10, tournament_size=4)
    with pytest.raises(ValueError, match="tournament_size"):
        ga.make_params(weight="euclidean", popsize=10, tournament_size=40)
