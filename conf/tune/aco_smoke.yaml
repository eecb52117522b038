# @package _global_
# aco_ld in miniature (well under a minute): 3 training instances x 2 seeds, C = 60
# cycles, K = 20 ants, 16 trials; validation on 2 held-out instances x 5 seeds.
defaults:
  - aco_ld

name: aco_smoke

instance:
  ids: [LD40-1, LD40-2, LD80-1]

budget:
  cycles: 60
  ants: 20

n_trials: 16
sampler:
  tpe: {n_startup_trials: 6}
pruner:
  wilcoxon: {p_threshold: 0.1, n_startup_steps: 3}

validation:
  instance:
    ids: [LD40-5, LD40-6, LD80-5]
  repeats: 5
