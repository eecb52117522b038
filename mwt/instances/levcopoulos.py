"""The point set of Levcopoulos (1987), as described in the GA paper.

Qin, Wang & Gong, §4 Example 1: a sink vertex P_s = (0, -1), a blocking
vertex P_b = (1, 1), floor(sqrt n) pulling vertices (0, -i), i = 1..floor(sqrt n),
and n - floor(sqrt n) - 1 crowd vertices on the segment (3, 3)-(4, 4). The
point counts add up to n only if the sink is the pulling vertex i = 1 (the
paper also calls P_s "the highest pulling vertex"), which is our reading.

The set is degenerate (the pulling vertices are collinear, the crowd and P_b
too), so the paper perturbs it:

- the pulling vertices keep their y = -i and move in x onto the circular arc
  through P_s and P_l = (0, -floor(sqrt n)) (the lowest pulling vertex) that
  is tangent at P_l to the line P_l P_b; the arc bulges towards +x;
- the crowd vertices keep their x (evenly spaced in [3, 4], both ends
  included) and move in y onto the circular arc through P_u = (4, 4) (the
  highest crowd vertex) and P_b that is tangent at P_u to the line P_u P_s;
  the arc bulges below the diagonal.

The tangencies make P_b see every pulling vertex and P_s every crowd vertex.
The greedy triangulation connects every pulling vertex to P_b and every crowd
vertex to P_l, weight Omega(n sqrt n); a good triangulation connects the crowd
to P_s and the pulling vertices to P_u. See docs/instances.md for the n whose
greedy weight comes closest to the paper's 528.21.
"""

from __future__ import annotations

import math

import numpy as np

from mwt.instances.base import Instance
from mwt.instances.generators import check_int, check_n_seed, check_range, in_general_position
from mwt.instances.kinds import kind

_MAX_ATTEMPTS = 100


@kind("greedy-bad", "Levcopoulos (1987): greedy joins every crowd vertex to P_l, Omega(sqrt n)")
def levcopoulos(
    n: int,
    seed: int | None = None,
    jitter: float = 0.0,
    pulling: int | None = None,
    *,
    id: str | None = None,
) -> Instance:
    """The perturbed Levcopoulos set with ``n >= 5`` points.

    Point order: pulling vertices i = 1..s (index 0 is the sink P_s, index
    s - 1 is P_l), then P_b, then the crowd from x = 3 to x = 4 (the last is
    P_u). ``metadata["roles"]`` lists the indices of each role.

    Variants (defaults give the GA paper's set, ids ``LEVn``):

    - ``pulling``: the number s of pulling vertices (default ``floor(sqrt n)``,
      the paper's; 2 <= s <= n - 3).
    - ``jitter``: every point moves by an independent uniform offset in
      ``[-jitter, jitter]^2`` times the crowd spacing ``1 / (c - 1)``
      (``0 <= jitter <= 1``; needs a ``seed``). A draw with three collinear points
      is redrawn.
    """
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 5:
        raise ValueError(f"parameter 'n' must be an integer >= 5, got {n!r}")
    n = int(n)
    s = math.isqrt(n) if pulling is None else check_int("pulling", pulling, 2, n - 3)
    jitter = check_range("jitter", jitter, 0.0, 1.0)
    if jitter > 0 and seed is None:
        raise ValueError("parameter 'jitter' > 0 needs a 'seed'")
    if seed is not None:
        check_n_seed(n, seed)
    c = n - s - 1
    pulling_pts = _pulling_vertices(s)
    blocking = np.array([[1.0, 1.0]])
    crowd = _crowd_vertices(c)
    pts = np.concatenate([pulling_pts, blocking, crowd])
    if jitter > 0:
        pts = _jittered(pts, jitter / (c - 1), int(seed))  # type: ignore[arg-type]
    roles = {
        "sink": 0,
        "blocking": s,
        "lowest_pulling": s - 1,
        "highest_crowd": n - 1,
        "pulling": list(range(s)),
        "crowd": list(range(s + 1, n)),
    }
    default_id = f"LEV{n}" + (f"-p{s}" if pulling is not None else "")
    if jitter > 0:
        default_id += f"-j{jitter:g}-s{seed}"
    metadata = {
        "generator": "levcopoulos",
        "n": n,
        "seed": seed,
        "params": {"jitter": jitter, "pulling": pulling},
        "roles": roles,
    }
    return Instance(id or default_id, pts, metadata)


def _jittered(pts: np.ndarray, scale: float, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    for _ in range(_MAX_ATTEMPTS):
        moved = pts + rng.uniform(-scale, scale, size=pts.shape)
        if in_general_position(moved):
            return moved
    raise ValueError(f"levcopoulos: no jitter draw in general position in {_MAX_ATTEMPTS} tries")


def _pulling_vertices(s: int) -> np.ndarray:
    """(x_i, -i), i = 1..s, on the circle through (0, -1) and (0, -s) tangent at
    (0, -s) to the line towards P_b = (1, 1)."""
    ys = -np.arange(1, s + 1, dtype=np.float64)
    # Centre on the bisector y = -(1 + s)/2 and on the normal (1 + s, -1) at (0, -s).
    cx, cy = (1.0 - s * s) / 2.0, -(1.0 + s) / 2.0
    r2 = cx * cx + (-s - cy) ** 2
    xs = cx + np.sqrt(np.maximum(r2 - (ys - cy) ** 2, 0.0))
    xs[0] = 0.0
    xs[-1] = 0.0
    return np.column_stack([xs, ys])


def _crowd_vertices(c: int) -> np.ndarray:
    """(x_k, y_k), x_k = 3 + k/(c-1), on the circle through P_b = (1, 1) and
    P_u = (4, 4) tangent at P_u to the line towards P_s = (0, -1)."""
    xs = 3.0 + np.arange(c, dtype=np.float64) / (c - 1)
    xs[-1] = 4.0
    # Centre on the bisector x + y = 5 and on the normal (5, -4) at (4, 4): (-11, 16).
    cx, cy = -11.0, 16.0
    r2 = (4.0 - cx) ** 2 + (4.0 - cy) ** 2
    ys = cy - np.sqrt(r2 - (xs - cx) ** 2)
    ys[-1] = 4.0
    return np.column_stack([xs, ys])
