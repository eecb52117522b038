# @package _global_
# qin1997 in miniature: the paper's GA (2000 generations) on its three examples, with
# 2 seeds instead of 20 and two values per sweep: 15 runs, about 4 s on one core.
defaults:
  - qin1997

name: qin1997_smoke
repeats: 2

parts:
  popsize:
    grid:
      popsize: [10, 30]
  adaptive_C:
    grid:
      C: [0.2, 0.4]
