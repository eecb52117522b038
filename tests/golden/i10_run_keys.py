"""Wrote i10_run_keys.json on the tree before the redesign of issue 10:
``python tests/golden/i10_run_keys.py > tests/golden/i10_run_keys.json``
(tests/test_run_keys.py checks it)."""

import hashlib
import json
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from runner_helpers import compose_study

from mwt.runner.plan import build_plan

LD = ["instance=collection", "instance.ids=[LD40-1]"]
STUDIES = {
    "aco_beta_grid": ["solver=aco", *LD, "repeats=2", "+grid.beta=[1.0,5.0]", "weight=squared"],
    "aco_options": [
        "solver=aco",
        *LD,
        "solver.candidates=local",
        "solver.local_search=flip",
        "solver.stagnation=20",
    ],
    "ga_C_grid": ["solver=ga", *LD, "repeats=2", "+grid.C=[0.1,0.4]"],
    "ga_C1": ["solver=ga", *LD, "solver.C1=0.2", "solver.selection=rank"],
    "greedy": ["solver=greedy", *LD],
    "delaunay": ["solver=delaunay", *LD, "weight=squared"],
    "exact": ["solver=exact", *LD],
    "dorzan2012_smoke": ["+experiment=dorzan2012_smoke"],
    "qin1997_smoke": ["+experiment=qin1997_smoke"],
}
out = {}
with tempfile.TemporaryDirectory() as d:
    for name, ov in STUDIES.items():
        plan = build_plan(compose_study(Path(d), ov))
        keys = [r.key for r in plan.runs]
        out[name] = {
            "overrides": ov,
            "n_runs": len(keys),
            "keys_sha": hashlib.sha256("\n".join(sorted(keys)).encode()).hexdigest(),
            "first": {"key": keys[0], "params": plan.runs[0].params, "seed": plan.runs[0].seed},
        }
print(json.dumps(out, indent=1, sort_keys=True))
