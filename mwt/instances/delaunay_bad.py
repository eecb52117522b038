"""Point sets on which the Delaunay triangulation is Omega(n) times the optimum.

The ACO paper (Dorzán et al., §I, Fig. 1) cites Kirkpatrick (1980) and Manacher and
Zobrist (1979) for "Delaunay may be longer by a factor of Omega(n)"; Kirkpatrick's
bound holds for point sets in convex position (Levcopoulos and Lingas cite it so).
Neither note was available to us, so the two constructions below are derived from the
mechanism and documented here; docs/instances.md tabulates the measured gaps.

**The mechanism.** Put k points p_1..p_k on an arc of a circle C and a point q
strictly inside C, on the far side of every chord p_i p_{i+1}. Of the circles through
p_i and p_{i+1}, C is one; the circle through p_i, p_{i+1} and q lies inside C on q's
side of the chord, so every other p_j (on C, on that side) is strictly outside it:
every triangle p_i p_{i+1} q is Delaunay, and Delaunay is the fan of k long edges
from q. The optimum instead triangulates the thin circular segment of the arc with
short edges and needs only two long edges to reach q.

- :func:`kirkpatrick`: n - 1 points on an arc, q the circle's centre (convex position).
  Delaunay >= (n - 1) r, optimum <= 2 r + O(arc length * log n): the ratio grows
  linearly in n.
- :func:`double_arc`: two facing arcs, one on C and one on a slightly smaller
  concentric circle. Delaunay fans between them with about n long edges; the optimum
  needs three long edges.

The seed draws the arc points' angles (the ends of each arc are fixed) and moves each
radially by a relative amount in ``[-jitter, jitter]`` (default 1e-9), which breaks
the exact cocircularity of an arc without changing the fan.
"""

from __future__ import annotations

import numpy as np

from mwt.instances.base import Instance
from mwt.instances.generators import check_n_seed, check_positive, check_range
from mwt.instances.kinds import kind


def _arc(
    rng: np.random.Generator, k: int, centre_deg: float, angle: float, r: float, jitter: float
) -> np.ndarray:
    """``k`` points on the arc of ``angle`` degrees centred on ``centre_deg``: both ends
    and ``k - 2`` sorted uniform angles between them; radius ``r`` times
    ``1 + U(-jitter, jitter)``."""
    half = angle / 2.0
    inner = np.sort(rng.uniform(-half, half, size=k - 2))
    theta = np.radians(centre_deg + np.concatenate([[-half], inner, [half]]))
    radius = r * (1.0 + rng.uniform(-jitter, jitter, size=k))
    return np.column_stack([radius * np.cos(theta), radius * np.sin(theta)])


@kind("delaunay-bad", "n - 1 points on a circular arc and its centre: Delaunay is the fan")
def kirkpatrick(
    n: int,
    seed: int,
    angle: float = 20.0,
    radius: float = 1000.0,
    jitter: float = 1e-9,
    *,
    id: str | None = None,
) -> Instance:
    """n - 1 points on an arc of ``angle`` degrees (0 < angle < 180) of the circle of
    ``radius`` about the origin, centred on the -x direction, and the origin itself
    (the last point). Convex position, no three collinear."""
    check_n_seed(n, seed)
    angle = check_range("angle", angle, 0.0, 179.0, open_low=True)
    radius = check_positive("radius", radius)
    jitter = check_range("jitter", jitter, 0.0, 1e-3)
    rng = np.random.default_rng(seed)
    pts = np.vstack([_arc(rng, n - 1, 180.0, angle, radius, jitter), [[0.0, 0.0]]])
    params = {"angle": angle, "radius": radius, "jitter": jitter}
    meta = {"generator": "kirkpatrick", "n": n, "seed": seed, "params": params}
    return Instance(id or f"kirkpatrick-n{n}-s{seed}", pts, meta)


@kind("delaunay-bad", "two facing arcs on concentric circles: Delaunay fans across")
def double_arc(
    n: int,
    seed: int,
    angle: float = 30.0,
    gap: float = 0.05,
    radius: float = 1000.0,
    jitter: float = 1e-9,
    *,
    id: str | None = None,
) -> Instance:
    """``ceil(n / 2)`` points on an arc of ``angle`` degrees of the circle of ``radius``
    about the origin, centred on -x, and ``floor(n / 2)`` on the arc of the same angle
    of the concentric circle of radius ``radius * (1 - gap)``, centred on +x (n >= 4).
    Convex position, no three collinear."""
    check_n_seed(n, seed)
    if n < 4:
        raise ValueError(f"parameter 'n' must be an integer >= 4, got {n!r}")
    angle = check_range("angle", angle, 0.0, 90.0, open_low=True)
    gap = check_range("gap", gap, 0.0, 0.5, open_low=True)
    radius = check_positive("radius", radius)
    jitter = check_range("jitter", jitter, 0.0, 1e-3)
    rng = np.random.default_rng(seed)
    left = _arc(rng, n - n // 2, 180.0, angle, radius, jitter)
    right = _arc(rng, n // 2, 0.0, angle, radius * (1.0 - gap), jitter)
    params = {"angle": angle, "gap": gap, "radius": radius, "jitter": jitter}
    meta = {"generator": "double_arc", "n": n, "seed": seed, "params": params}
    return Instance(id or f"double_arc-n{n}-s{seed}", np.vstack([left, right]), meta)
