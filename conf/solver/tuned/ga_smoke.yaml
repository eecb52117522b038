# Tuned by `mwt tune` (study ga_smoke, 2026-12-16): trial 6 of 16,
# mean gap 3.36894 % to the optimum over 3 training instances x 2 seeds,
# euclidean weight, budget generations=150, popsize=20. Use: mwt run solver=tuned/ga_smoke ...
# Every parameter is listed, so this setting does not move when conf/solver/ changes.
defaults:
  - /solver/ga_schema@_here_
  - _self_

name: ga
# tuned
C1: 0.13888362150418893
C2: 0.874365811007079
Pc: 0.8903133523745421
Pm: 0.39914122739199753
selection: tournament
tournament_size: 2
mutation: per_string
# fixed during the tuning (solver config and budget)
popsize: 20
generations: 150
C: 0.4
eps: null
init: random_insertion
init_flips: null
local_search: none
time_limit: null
target_weight: null
