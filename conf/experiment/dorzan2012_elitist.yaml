# @package _global_
# The elitist weight e of the ACO paper's elit = 1 setting, which the paper does not
# state. Table V puts elit = 1 in 97.1 % of the best settings; with e = 1 (one extra
# deposit e*Q/L_best against the K = 50 ants' own) the two rules barely differ. This
# adds e in {5, 25, 100} (100 is about 2K, and n..2.5n on LD40..LD160) for the six
# elit = 1 settings on LD40 and LD80 instances 1-2 with seeds 0-9 (what the campaign of
# REPRODUCTION.md ran), into the same study as dorzan2012, whose e = 1 and elit = 0 runs of
# those seeds it shares: 720 more runs. Add LD120/LD160 ids for the larger sweep.
# Report: `mwt report dorzan2012` (Table V by e).
defaults:
  - dorzan2012

parts:
  elitist_weight:
    instance:
      kind: collection
      name: LD
      ids: [LD40-1, LD40-2, LD80-1, LD80-2]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
    grid:
      beta: [1.0, 5.0]
      rho: [0.10, 0.25, 0.50]
      elitist: [true]
      elitist_weight: [5.0, 25.0, 100.0]
