# @package _global_
# dorzan2012 under the Euclidean weight (the squared weight is what the paper's
# magnitudes indicate; see docs/aco.md): the same 12 settings, 30 seeds and baselines
# on LD40 and LD80 instances 1-4. 8 x 12 x 30 = 2,880 ACO runs.
defaults:
  - dorzan2012

name: dorzan2012_euclidean
weight: euclidean

instance:
  ids: [LD40-1, LD40-2, LD40-3, LD40-4, LD80-1, LD80-2, LD80-3, LD80-4]
