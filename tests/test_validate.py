"""The independent validator: accepts triangulations, rejects corruptions
and names what is wrong."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from point_strategies import point_sets

from mwt import _core
from mwt.validation import validate


def _orient(p: np.ndarray, a: int, b: int, c: int) -> float:
    (ax, ay), (bx, by), (cx, cy) = p[a], p[b], p[c]
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


def _neighbours(edges: np.ndarray, n: int) -> list[set[int]]:
    nb: list[set[int]] = [set() for _ in range(n)]
    for a, b in edges:
        nb[int(a)].add(int(b))
        nb[int(b)].add(int(a))
    return nb


def _inside(pts: np.ndarray, a: int, b: int, c: int, tol: float) -> list[int]:
    """Points strictly inside the ccw triangle (a, b, c), with a margin."""
    return [
        p
        for p in range(len(pts))
        if p not in (a, b, c)
        and min(_orient(pts, a, b, p), _orient(pts, b, c, p), _orient(pts, c, a, p)) > -tol
    ]


def _convex_quad(pts: np.ndarray, edges: np.ndarray) -> tuple[int, int, int, int] | None:
    """An edge (a, b) with its two face triangles (a, b, c) and (b, a, d) whose
    union is strictly convex (all decided with a clear floating-point margin)."""
    nb = _neighbours(edges, len(pts))
    scale = float(np.ptp(pts, axis=0).max()) ** 2
    tol = 1e-6 * scale
    for a, b in edges:
        a, b = int(a), int(b)
        common = nb[a] & nb[b]
        left = [c for c in common if _orient(pts, a, b, c) > tol]
        right = [d for d in common if _orient(pts, a, b, d) < -tol]
        left = [c for c in left if not _inside(pts, a, b, c, tol)]
        right = [d for d in right if not _inside(pts, b, a, d, tol)]
        for c in left:
            for d in right:
                if _orient(pts, c, d, a) * _orient(pts, c, d, b) < -tol * tol:
                    return a, b, c, d
    return None


def _problems(rep: object) -> str:
    return "\n".join(rep.problems)  # type: ignore[attr-defined]


def test_small_cases() -> None:
    tri = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    rep = validate(tri, np.array([[0, 1], [1, 2], [2, 0]]))
    assert rep.valid and rep.problems == []
    assert (rep.n_points, rep.n_edges, rep.expected_edges) == (3, 3, 3)
    rep = validate(tri, np.array([[0, 1], [1, 2]]))
    assert not rep.valid
    assert "hull edge (0, 2) is missing" in _problems(rep)
    assert "2 edges, but every triangulation" in _problems(rep)


def test_square_diagonals_cross() -> None:
    sq = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]])
    rep = validate(sq, np.array([[0, 1], [1, 2], [2, 3], [3, 0], [0, 2], [1, 3]]))
    assert not rep.valid
    assert "edges (0, 2) and (1, 3) cross" in _problems(rep)


def test_collinear_hull_points_are_vertices() -> None:
    # 0-1-2 on the bottom side; a triangle skipping point 1 is wrong.
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [1.0, 1.0]])
    good = validate(pts, np.array([[0, 1], [1, 2], [2, 3], [3, 0], [1, 3]]))
    assert good.valid, good.problems
    bad = validate(pts, np.array([[0, 2], [2, 3], [3, 0], [1, 3], [0, 1]]))
    assert not bad.valid
    assert "edge (0, 2) passes through point 1" in _problems(bad)


def test_out_of_range_and_self_loop_raise() -> None:
    tri = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    with pytest.raises(ValueError, match="outside 0..3"):
        validate(tri, np.array([[0, 1], [1, 3], [2, 0]]))
    with pytest.raises(ValueError, match="outside 0..3"):
        validate(tri, np.array([[0, 1], [-1, 2], [2, 0]]))
    with pytest.raises(ValueError, match="itself"):
        validate(tri, np.array([[0, 1], [1, 1], [2, 0]]))


def test_bad_points_raise() -> None:
    with pytest.raises(ValueError, match="duplicates"):
        validate(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 0.0]]), np.zeros((0, 2)))


@settings(max_examples=150, deadline=None)
@given(point_sets())
def test_delaunay_is_valid(pts: np.ndarray) -> None:
    edges = _core.delaunay(pts)
    rep = validate(pts, edges)
    assert rep.valid, rep.problems
    assert rep.n_edges == rep.expected_edges == len(edges)


@settings(max_examples=100, deadline=None)
@given(point_sets(min_n=4))
def test_rejects_removed_edge(pts: np.ndarray) -> None:
    edges = _core.delaunay(pts)
    for k in {0, len(edges) // 2, len(edges) - 1}:
        rep = validate(pts, np.delete(edges, k, axis=0))
        assert not rep.valid
        assert f"{len(edges) - 1} edges, but every triangulation" in _problems(rep)


@settings(max_examples=100, deadline=None)
@given(point_sets(min_n=4))
def test_rejects_added_crossing_edge(pts: np.ndarray) -> None:
    edges = _core.delaunay(pts)
    quad = _convex_quad(pts, edges)
    assume(quad is not None)
    a, b, c, d = quad  # type: ignore[misc]
    rep = validate(pts, np.vstack([edges, [[c, d]]]))
    assert not rep.valid
    e, f = sorted([(min(a, b), max(a, b)), (min(c, d), max(c, d))])
    assert f"edges ({e[0]}, {e[1]}) and ({f[0]}, {f[1]}) cross" in _problems(rep)
    # Flipping instead of adding keeps it a triangulation.
    flipped = [tuple(x) for x in edges.tolist() if set(x) != {a, b}] + [(c, d)]
    assert validate(pts, np.array(flipped)).valid


@settings(max_examples=100, deadline=None)
@given(point_sets(min_n=4))
def test_rejects_duplicate_edge(pts: np.ndarray) -> None:
    edges = _core.delaunay(pts)
    rep = validate(pts, np.vstack([edges, edges[:1]]))
    assert not rep.valid
    a, b = sorted(edges[0].tolist())
    assert f"edge ({a}, {b}) is listed 2 times" in _problems(rep)


def test_rejects_edge_through_point_on_grid() -> None:
    # A 5x4 integer grid: every edge of length 2 along a row passes through a point.
    pts = np.array([[x, y] for x in range(5) for y in range(4)], dtype=np.float64)
    edges = _core.delaunay(pts)
    a = 0  # (0, 0)
    b = 2 * 4  # (2, 0), through point 4 = (1, 0)
    rep = validate(pts, np.vstack([edges, [[a, b]]]))
    assert not rep.valid
    assert "edge (0, 8) passes through point 4" in _problems(rep)
    # Replacing the two halves by the long edge is rejected too.
    halves = {(0, 4), (4, 8)}
    kept = [e for e in edges.tolist() if tuple(sorted(e)) not in halves] + [[0, 8]]
    rep = validate(pts, np.array(kept))
    assert not rep.valid
    assert "passes through point 4" in _problems(rep)


def _outcome(pts: np.ndarray, edges: np.ndarray, weight: str | None) -> tuple:
    """What the core's validator says of ``edges`` (its dict, or its error)."""
    try:
        return ("ok", _core.validate(pts, edges, weight))
    except ValueError as e:
        return ("error", str(e))


def test_int32_and_int64_edges_validate_the_same() -> None:
    # The solvers' int32 edges go to the validator uncopied: each case, valid
    # or not, must come out exactly as with int64 edges (weight included).
    pts = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0], [1.0, 0.5]])
    good = _core.delaunay(pts).astype(np.int64)
    cases = {
        "valid": good,
        "missing edge": good[1:],
        "duplicate": np.vstack([good, good[:1]]),
        "crossing": np.vstack([good, [[0, 2], [1, 3]]]),
        "out of range": np.vstack([good, [[0, 5]]]),
        "negative": np.vstack([good, [[-1, 2]]]),
        "self loop": np.vstack([good, [[3, 3]]]),
        "empty": np.zeros((0, 2), np.int64),
    }
    seen = set()
    for name, e64 in cases.items():
        e32 = e64.astype(np.int32)
        for weight in (None, "euclidean", "squared"):
            out32, out64 = _outcome(pts, e32, weight), _outcome(pts, e64, weight)
            assert out32 == out64, name
            if out64[0] == "ok" and weight is not None:
                total = _core.total_weight(pts, e64, weight)
                assert out64[1]["total_weight"] == total == _core.total_weight(pts, e32, weight)
            if weight is None:
                assert out64[0] == "error" or "total_weight" not in out64[1]
        seen.add(out64[0] if out64[0] == "error" else out64[1]["valid"])
    assert seen == {True, False, "error"}  # the cases cover all three outcomes
    assert validate(pts, good.astype(np.int32)) == validate(pts, good)
    with pytest.raises(ValueError, match="manhattan"):
        _core.validate(pts, good, "manhattan")


def test_validate_weighed_is_validate_and_total_weight() -> None:
    from mwt.validation import validate_weighed

    pts = np.random.default_rng(3).uniform(0, 100, (40, 2))
    edges = _core.delaunay(pts)
    for weight in ("euclidean", "squared"):
        rep, total = validate_weighed(pts, edges, weight)
        assert rep == validate(pts, edges) and rep.valid
        assert total == _core.total_weight(pts, edges.astype(np.int64), weight)
    rep, _ = validate_weighed(pts, edges[1:].tolist(), "euclidean")  # a list, not an array
    assert not rep.valid and rep == validate(pts, edges[1:])
