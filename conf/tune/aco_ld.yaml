# @package _global_
# Tune ACO-MWT (Dorzan et al.) on the paper's training set: LD40/80/120/160 instances 1-4,
# 2 seeds each, the paper's colony (C = 1000 cycles, K = 50 ants) and weight (squared).
# 100 trials of TPE raced with the Wilcoxon pruner; validation on LD 5-10 of the same
# sizes (24 held-out instances x 30 seeds) against the paper's best setting (Table V:
# beta = 5, elit = 1; rho = 0.50 tops 6 of the 13 instances it wins with beta = 5) and
# the declared defaults (rho = 0.25). Long: run it with n_workers=2 (docs/tuning.md).
defaults:
  - override /instance: collection
  - override /solver: aco

name: aco_ld
weight: squared
repeats: 2

instance:
  name: LD
  ids: [LD40-1, LD40-2, LD40-3, LD40-4, LD80-1, LD80-2, LD80-3, LD80-4,
        LD120-1, LD120-2, LD120-3, LD120-4, LD160-1, LD160-2, LD160-3, LD160-4]

budget:
  cycles: 1000
  ants: 50

space:
  alpha: {low: 0.0, high: 3.0}
  beta: {low: 0.0, high: 12.0}
  rho: {low: 0.01, high: 1.0, log: true}
  elitist: {choices: [false, true]}
  elitist_weight: {low: 0.1, high: 100.0, log: true, when: {elitist: true}}  # up to 2K ants (REPRODUCTION.md, the e sweep)
  criterion: {choices: [1, 2, 3]}
  heuristic: {choices: [inverse_distance, inverse_weight]}

# The paper's best setting and the declared defaults are the first two trials.
enqueue:
  - {alpha: 1.0, beta: 5.0, rho: 0.5, elitist: true, elitist_weight: 1.0, criterion: 1,
     heuristic: inverse_distance}
  - {alpha: 1.0, beta: 5.0, rho: 0.25, elitist: true, elitist_weight: 1.0, criterion: 1,
     heuristic: inverse_distance}

n_trials: 100
sampler:
  name: tpe
  seed: 0
  tpe: {n_startup_trials: 12}
pruner:
  name: wilcoxon
  wilcoxon: {p_threshold: 0.1, n_startup_steps: 8}

validation:
  instance:
    kind: collection
    name: LD
    ids: [LD40-5, LD40-6, LD40-7, LD40-8, LD40-9, LD40-10,
          LD80-5, LD80-6, LD80-7, LD80-8, LD80-9, LD80-10,
          LD120-5, LD120-6, LD120-7, LD120-8, LD120-9, LD120-10,
          LD160-5, LD160-6, LD160-7, LD160-8, LD160-9, LD160-10]
  repeats: 30
  settings:
    paper: {alpha: 1.0, beta: 5.0, rho: 0.5, elitist: true, criterion: 1}
