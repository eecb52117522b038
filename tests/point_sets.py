"""Seeded point sets the solver tests share: uniform, clustered, and integer
grids (collinear runs, co-circular quadruples, ties everywhere)."""

from __future__ import annotations

import numpy as np


def uniform(n: int, seed: int) -> np.ndarray:
    return np.random.default_rng(seed).uniform(0, 1000, size=(n, 2))


def clustered(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    centres = rng.uniform(0, 1000, size=(4, 2))
    return centres[rng.integers(0, 4, size=n)] + rng.normal(0, 15, size=(n, 2))


def integer_grid(w: int, h: int) -> np.ndarray:
    # Collinear rows and columns, co-circular quadruples, equal weights.
    return np.array([(x, y) for x in range(w) for y in range(h)], dtype=np.float64)


def grid_with_random_integers(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.unique(rng.integers(0, 12, size=(n, 2)), axis=0).astype(np.float64)
