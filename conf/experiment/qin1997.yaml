# @package _global_
# Qin, Wang & Gong (1997): the three examples of section 4 (the Levcopoulos set, a
# 12-point and a 40-point set) with the greedy baseline, plus the population sweep of
# section 5.1 and the adaptive-constant sweep of section 5.2 on Example 3, 20 runs each.
# The paper does not publish the 12- and 40-point coordinates: we draw them uniformly in
# [0,200]^2 (its GT totals, 1814 and 4110, suggest a box of that size). The Levcopoulos
# set is LEV49, whose GT weight comes closest to the paper's 528.21 (docs/instances.md).
# Beside the paper's greedy (GT): Delaunay and the certified optimum (exact).
defaults:
  - override /solver: ga

name: qin1997
weight: euclidean
repeats: 20

parts:
  examples:
    instance:
      kind: list
      items: &examples
        - {kind: collection, name: LEV, ids: [LEV49]}
        - {kind: uniform, n: 12, seed: 1997, params: {lo: 0.0, hi: 200.0}}
        - {kind: uniform, n: 40, seed: 1997, params: {lo: 0.0, hi: 200.0}}
  greedy:
    instance: {kind: list, items: *examples}
    solver: {name: greedy}
  delaunay:
    instance: {kind: list, items: *examples}
    solver: {name: delaunay}
  exact:
    instance: {kind: list, items: *examples}
    solver: {name: exact}
  popsize:
    instance: {kind: uniform, n: 40, seed: 1997, params: {lo: 0.0, hi: 200.0}}
    grid:
      popsize: [10, 20, 30, 40, 50, 60, 80]
  adaptive_C:
    instance: {kind: uniform, n: 40, seed: 1997, params: {lo: 0.0, hi: 200.0}}
    grid:
      C: [0.1, 0.2, 0.3, 0.4, 0.5]
