# Tuned by `mwt tune` (study aco_ld, 2026-12-16): trial 71 of 100,
# mean gap 1.24092 % to the optimum over 16 training instances x 2 seeds,
# squared weight, budget cycles=1000, ants=50. Use: mwt run solver=tuned/aco_ld ...
# Every parameter is listed, so this setting does not move when conf/solver/ changes.
defaults:
  - /solver/aco_schema@_here_
  - _self_

name: aco
# tuned
alpha: 2.267752338340823
beta: 3.8536579969533187
rho: 0.010136791607634412
elitist: true
elitist_weight: 54.21245952838799
criterion: 1
heuristic: inverse_weight
# fixed during the tuning (solver config and budget)
ants: 50
cycles: 1000
tau0: null
q: 1.0
local_search: none
local_search_scope: iteration_best
candidates: all
start: rng
time_limit: null
target_weight: null
stagnation: null
progress_every: 10
