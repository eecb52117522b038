# @package _global_
# Dorzan et al. (2012), section V: LD40/80/120/160 instances 1-4, alpha=1, beta in {1,5},
# rho in {0.10,0.25,0.50}, elit in {0,1}, criterion 1, C=1000 cycles, K=50 ants,
# 30 seeds, squared weight (see design notes). 16 x 12 x 30 = 5,760 runs, plus the
# baselines the report sets beside them: greedy, Delaunay and the certified optimum
# (exact) on every instance. The elitist-weight sweep is conf/experiment/dorzan2012_elitist.
defaults:
  - override /instance: collection
  - override /solver: aco

name: dorzan2012
weight: squared
repeats: 30

instance:
  name: LD
  ids: [LD40-1, LD40-2, LD40-3, LD40-4, LD80-1, LD80-2, LD80-3, LD80-4,
        LD120-1, LD120-2, LD120-3, LD120-4, LD160-1, LD160-2, LD160-3, LD160-4]

solver:
  alpha: 1.0
  criterion: 1
  cycles: 1000
  ants: 50

grid:
  beta: [1.0, 5.0]
  rho: [0.10, 0.25, 0.50]
  elitist: [false, true]

parts:
  paper: {}                       # the top-level solver and grid
  greedy: {solver: {name: greedy}, grid: {}}
  delaunay: {solver: {name: delaunay}, grid: {}}
  exact: {solver: {name: exact}, grid: {}}
