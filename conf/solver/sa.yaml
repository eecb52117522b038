# Simulated annealing over edge flips, schema solver/sa_schema = mwt's SaParams
# (types, defaults; docs/local_search.md). T_0 from an initial acceptance
# probability p0 of the mean uphill flip, geometric cooling T <- alpha T, one sweep
# (m moves, m interior edges) per temperature, down to t_final_ratio * T_0.
# Unlisted fields (t0, stagnation, max_evaluations, time_limit, ...) keep SaParams' defaults.
defaults:
  - sa_schema

name: sa
start: random
p0: 0.5
alpha: 0.95
sweeps: 1.0
t_final_ratio: 0.001
