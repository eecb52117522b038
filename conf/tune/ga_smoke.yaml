# @package _global_
# ga_ld in miniature (well under a minute): 3 training instances x 2 seeds, 150
# generations of a population of 20, 16 trials; validation on 3 held-out instances x 5 seeds.
defaults:
  - ga_ld

name: ga_smoke

instance:
  ids: [LD40-1, LD40-2, LD80-1]

budget:
  generations: 150
  popsize: 20

n_trials: 16
sampler:
  tpe: {n_startup_trials: 6}
pruner:
  wilcoxon: {p_threshold: 0.1, n_startup_steps: 3}

validation:
  instance:
    ids: [LD40-5, LD40-6, LD80-5]
  repeats: 5
