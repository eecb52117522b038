# Tuned by `mwt tune` (study aco_smoke, 2026-12-16): trial 14 of 16,
# mean gap 1.06735 % to the optimum over 3 training instances x 2 seeds,
# squared weight, budget cycles=60, ants=20. Use: mwt run solver=tuned/aco_smoke ...
# Every parameter is listed, so this setting does not move when conf/solver/ changes.
defaults:
  - /solver/aco_schema@_here_
  - _self_

name: aco
# tuned
alpha: 2.618941763577607
beta: 2.9688562522245525
rho: 0.02024429389000764
elitist: true
elitist_weight: 0.3602278076893717
criterion: 2
heuristic: inverse_distance
# fixed during the tuning (solver config and budget)
ants: 20
cycles: 60
tau0: null
q: 1.0
local_search: none
local_search_scope: iteration_best
candidates: all
time_limit: null
target_weight: null
stagnation: null
progress_every: 10
