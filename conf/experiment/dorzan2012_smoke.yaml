# @package _global_
# dorzan2012 in miniature: the paper's colony (C=1000 cycles, K=50 ants, squared weight)
# on 3 of its 16 instances, 8 of its 12 settings and 2 of its 30 seeds: 48 runs (and the
# greedy, Delaunay and exact baselines on the 3 instances: 57 in all), about
# 25 s on one core and 13 s with `-m hydra/launcher=local runner.shards=2`.
defaults:
  - dorzan2012

name: dorzan2012_smoke
repeats: 2

instance:
  ids: [LD40-1, LD40-2, LD80-1]

grid:
  beta: [1.0, 5.0]
  rho: [0.10, 0.50]
  elitist: [false, true]
