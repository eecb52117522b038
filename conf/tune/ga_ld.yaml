# @package _global_
# Tune GMWT (Qin, Wang & Gong) on LD40/80/120/160 instances 1-4, 2 seeds each, Euclidean
# weight (the paper's), the default run length (2000 generations) and population (50):
# with a budget in generations a larger population is always better, so popsize stays
# fixed. 100 trials of TPE raced with the Wilcoxon pruner; validation on LD 5-10 of the
# same sizes x 30 seeds against the paper's recommendation (section 5: C = 0.4,
# Pc = 0.5-0.6, Pm = 0.001-0.1; their middle values are the declared defaults).
defaults:
  - override /instance: collection
  - override /solver: ga

name: ga_ld
weight: euclidean
repeats: 2

instance:
  name: LD
  ids: [LD40-1, LD40-2, LD40-3, LD40-4, LD80-1, LD80-2, LD80-3, LD80-4,
        LD120-1, LD120-2, LD120-3, LD120-4, LD160-1, LD160-2, LD160-3, LD160-4]

budget:
  generations: 2000
  popsize: 50

space:
  C1: {low: 0.0, high: 1.0}
  C2: {low: 0.0, high: 1.0}
  Pc: {low: 0.0, high: 1.0}
  Pm: {low: 0.0001, high: 0.5, log: true}
  selection: {choices: [random, roulette, linear_scaling, rank, tournament]}
  tournament_size: {low: 2, high: 8, when: {selection: tournament}}
  mutation: {choices: [per_edge, per_string]}

# The paper's recommendation (= the declared defaults) is the first trial.
enqueue:
  - {C1: 0.4, C2: 0.4, Pc: 0.55, Pm: 0.01, selection: random, mutation: per_edge}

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
    paper: {C: 0.4, Pc: 0.55, Pm: 0.01, selection: random, mutation: per_edge}
