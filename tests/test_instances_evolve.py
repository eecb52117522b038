"""The instance evolver: it raises the target's gap, is deterministic and resumes."""

from __future__ import annotations

import json

import numpy as np
import pytest

import mwt
from mwt.instances import load_instance
from mwt.instances.evolve import EVO_MEMBERS, evolve, mutate


def _gap(points, target):
    opt = mwt.solve(points, "exact").weight
    return mwt.solve(points, target).weight / opt - 1.0


@pytest.mark.parametrize("target", ["greedy", "delaunay"])
def test_evolution_raises_the_gap_above_its_start(target):
    inst = evolve(12, 3, target=target, steps=25)
    trace = inst.metadata["trace"]
    assert len(trace["step"]) == 26 and trace["step"][-1] == 25
    assert trace["evaluations"][-1] == 1 + 25 * 4
    assert trace["best_gap"] == sorted(trace["best_gap"])  # the best never gets worse
    assert trace["best_gap"][-1] > 1.5 * trace["best_gap"][0] + 1e-3
    assert inst.n == 12 and mwt.solve(inst, "greedy").valid
    assert inst.metadata["gap"] == pytest.approx(_gap(inst.points, target), abs=0)
    assert (inst.points >= 0).all() and (inst.points <= 1000).all()  # stays in its box


def test_evolution_is_deterministic_and_resumes_where_it_stopped(tmp_path):
    ck = tmp_path / "evo.json"
    whole = evolve(10, 5, steps=20)
    first = evolve(10, 5, steps=8, checkpoint=ck)
    assert json.loads(ck.read_text())["step"] == 8
    assert first.metadata["trace"]["step"][-1] == 8
    resumed = evolve(10, 5, steps=20, checkpoint=ck)
    assert np.array_equal(resumed.points, whole.points)
    assert resumed.metadata["trace"] == whole.metadata["trace"]
    again = evolve(10, 5, steps=20, checkpoint=ck)  # already done: nothing more to do
    assert np.array_equal(again.points, whole.points)
    with pytest.raises(ValueError, match="other arguments .*target"):
        evolve(10, 5, target="delaunay", steps=20, checkpoint=ck)
    with pytest.raises(ValueError, match="beyond steps=10"):
        evolve(10, 5, steps=10, checkpoint=ck)


def test_a_solver_setting_can_be_the_target():
    inst = evolve(
        10,
        1,
        target="solver",
        solver="aco",
        solver_params={"ants": 3, "cycles": 4},
        solver_seeds=2,
        steps=3,
    )
    assert inst.metadata["params"]["solver"] == "aco"
    assert inst.metadata["trace"]["best_gap"][-1] >= inst.metadata["trace"]["best_gap"][0]
    with pytest.raises(ValueError, match="unknown parameter.*betta"):
        evolve(10, 1, target="solver", solver="aco", solver_params={"betta": 1})
    with pytest.raises(ValueError, match="needs a solver name"):
        evolve(10, 1, target="solver")
    with pytest.raises(ValueError, match="unknown target 'gt'"):
        evolve(10, 1, target="gt")


@pytest.mark.parametrize("move", ["jitter", "move", "insert_delete", "replace"])
def test_every_move_changes_the_set_and_stays_in_the_box(move):
    rng = np.random.default_rng(0)
    pts = np.random.default_rng(1).uniform(0, 10, size=(20, 2))
    out = mutate(rng, pts, move, 0.0, 10.0)
    assert out.shape == pts.shape and not np.array_equal(out, pts)
    assert (out >= 0).all() and (out <= 10).all()
    changed = int((out != pts).any(axis=1).sum())
    assert changed == (20 if move == "jitter" else 1)


def test_the_evo_collection_holds_what_its_recipe_evolved():
    from mwt.instances.collection import instances_dir

    for m in EVO_MEMBERS:
        inst = load_instance(m.id)
        assert inst.n == m.n and inst.metadata["params"] == m.params | {
            k: v for k, v in inst.metadata["params"].items() if k not in m.params
        }
        rows = (instances_dir() / "EVO" / f"{m.id}.trace.csv").read_text().splitlines()
        assert rows[0] == "step,evaluations,best_gap,move"
        step, _, best, _ = rows[-1].split(",")
        assert int(step) == m.params["steps"] and len(rows) == m.params["steps"] + 2
        assert float(best) > float(rows[1].split(",")[2])  # evolution raised the gap
        if m.params["target"] == "greedy":  # the last best gap is the instance's gap
            assert float(best) == _gap(inst.points, "greedy")


@pytest.mark.slow
def test_an_evolved_instance_regenerates_bit_for_bit():
    from mwt.instances import regenerate

    assert regenerate("evo-greedy-n40").sha256 == load_instance("evo-greedy-n40").sha256
