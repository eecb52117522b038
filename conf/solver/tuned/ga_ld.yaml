# Tuned by `mwt tune` (study ga_ld, 2026-12-16): trial 94 of 100,
# mean gap 0.0460371 % to the optimum over 16 training instances x 2 seeds,
# euclidean weight, budget generations=2000, popsize=50. Use: mwt run solver=tuned/ga_ld ...
# Every parameter is listed, so this setting does not move when conf/solver/ changes.
defaults:
  - /solver/ga_schema@_here_
  - _self_

name: ga
# tuned
C1: 0.7564887809915005
C2: 0.9473410770476339
Pc: 0.24189744158198892
Pm: 0.0014555037809488136
selection: linear_scaling
mutation: per_edge
# fixed during the tuning (solver config and budget)
popsize: 50
generations: 2000
C: 0.4
eps: null
init: random_insertion
init_flips: null
tournament_size: 2
local_search: none
time_limit: null
target_weight: null
progress_every: 10
