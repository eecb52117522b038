"""Statistics on constructed studies whose answer is known, checked against direct
scipy / statsmodels calls."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from mwt.analysis.stats import a12, friedman_test, holm, paired_comparison


def _runs(settings: dict[str, np.ndarray], instances: int = 1) -> pd.DataFrame:
    """Runs of one solver: ``settings[label][i, s]`` = weight on instance i, seed s."""
    rows = []
    for label, w in settings.items():
        w = np.atleast_2d(w)
        for i in range(instances):
            for s, v in enumerate(w[i % len(w)]):
                rows.append(
                    {
                        "status": "ok",
                        "solver": "aco",
                        "instance_id": f"I{i + 1}",
                        "weight": "squared",
                        "seed": s,
                        "setting": label,
                        "best_weight": float(v),
                    }
                )
    return pd.DataFrame(rows)


def test_a12_counts_wins_and_half_ties() -> None:
    assert a12([1, 2], [3, 4]) == 1.0
    assert a12([3, 4], [1, 2]) == 0.0
    assert a12([1, 1], [1, 1]) == 0.5
    assert a12([1, 3], [2, 2]) == 0.5  # one win, one loss against each


def test_clearly_better_setting_is_significant_and_agrees_with_scipy() -> None:
    rng = np.random.default_rng(1)
    base = 100 + rng.normal(0, 1, 30)
    good = base - 5 + rng.normal(0, 0.5, 30)  # same seeds, clearly smaller
    equal = base + rng.normal(0, 1e-3, 30) * rng.choice([-1, 1], 30)
    df = _runs({"base": base, "good": good, "equal": equal})
    out = paired_comparison(df, baseline="base").set_index("setting")
    direct = stats.wilcoxon(good - base)
    assert out.loc["good", "test"] == "wilcoxon"
    assert out.loc["good", "pairs"] == 30
    assert out.loc["good", "p"] == pytest.approx(direct.pvalue)
    assert out.loc["good", "statistic"] == pytest.approx(direct.statistic)
    assert out.loc["good", "a12"] == 1.0
    assert out.loc["good", "verdict"] == "better"
    assert out.loc["equal", "verdict"] == "no significant difference"
    from statsmodels.stats.multitest import multipletests

    raw = out["p"].to_numpy()
    assert np.allclose(out["p_holm"], multipletests(raw, method="holm")[1])
    # The same data against the good setting: the base is worse.
    rev = paired_comparison(df, baseline="best").set_index("setting")
    assert set(rev["baseline"]) == {"good"}
    assert rev.loc["base", "verdict"] == "worse"
    assert rev.loc["base", "a12"] == 0.0


def test_identical_settings_give_p_one() -> None:
    w = np.arange(10.0)
    out = paired_comparison(_runs({"a": w, "b": w.copy()}), baseline="a")
    assert out["p"].iloc[0] == 1.0 and out["a12"].iloc[0] == 0.5


def test_unpaired_seeds_use_mann_whitney() -> None:
    df = _runs({"a": np.arange(10.0), "b": np.arange(10.0) + 20})
    df.loc[df["setting"] == "b", "seed"] += 100  # no common seed
    out = paired_comparison(df, baseline="a")
    direct = stats.mannwhitneyu(np.arange(10.0) + 20, np.arange(10.0), alternative="two-sided")
    assert out["test"].iloc[0] == "mannwhitneyu"
    assert out["p"].iloc[0] == pytest.approx(direct.pvalue)
    assert out["verdict"].iloc[0] == "worse"


def test_baseline_by_parameter_values() -> None:
    df = _runs({"5-0.25-1": np.arange(5.0), "1-0.25-1": np.arange(5.0) + 1})
    df["param.beta"] = np.where(df["setting"] == "5-0.25-1", 5.0, 1.0)
    out = paired_comparison(df, baseline={"beta": 5.0})
    assert list(out["baseline"]) == ["5-0.25-1"] and list(out["setting"]) == ["1-0.25-1"]
    with pytest.raises(ValueError, match="no column"):
        paired_comparison(df, baseline={"gamma": 1})


def test_holm_matches_the_textbook_steps() -> None:
    p = [0.01, 0.04, 0.03, np.nan]
    # sorted 0.01, 0.03, 0.04 times 3, 2, 1 with running maximum: 0.03, 0.06, 0.06
    assert np.allclose(holm(p)[:3], [0.03, 0.06, 0.06]) and np.isnan(holm(p)[3])


def test_friedman_finds_the_better_setting_across_instances() -> None:
    rng = np.random.default_rng(2)
    k = 12  # instances
    rows = []
    for i in range(k):
        level = 1000 * (i + 1)
        for label, shift in (("good", -30.0), ("mid1", 0.0), ("mid2", 0.0), ("mid3", 0.0)):
            rows.append(
                {
                    "instance_id": f"I{i}",
                    "weight": "squared",
                    "solver": "aco",
                    "setting": label,
                    "average": level + shift + rng.normal(0, 1),
                }
            )
    table = pd.DataFrame(rows)
    res = friedman_test(table)
    matrix = table.pivot(index="instance_id", columns="setting", values="average")
    direct = stats.friedmanchisquare(*[matrix[c] for c in ["good", "mid1", "mid2", "mid3"]])
    assert res.statistic == pytest.approx(direct.statistic)
    assert res.p == pytest.approx(direct.pvalue)
    assert res.ranks.index[0] == "good" and res.ranks.iloc[0] == 1.0
    groups = res.groups.set_index("setting")["group"]
    # "good" shares no group with the three equal settings, which share one.
    assert set(groups["good"]).isdisjoint(groups["mid1"])
    assert set(groups["mid1"]) & set(groups["mid2"]) & set(groups["mid3"])
    assert res.p_matrix.loc["good", "mid1"] < 0.05
    assert res.p_matrix.loc["mid1", "mid2"] > 0.05


def test_friedman_needs_two_settings_on_two_instances() -> None:
    one = pd.DataFrame(
        {"instance_id": ["a"], "weight": ["w"], "solver": ["aco"], "setting": ["s"], "average": [1]}
    )
    with pytest.raises(ValueError, match="at least 2 settings"):
        friedman_test(one)
