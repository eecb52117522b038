# Hill climbing over edge flips to a local optimum, schema solver/hc_schema = mwt's
# HcParams (types, defaults; docs/local_search.md). variant: first | best | random.
# Unlisted fields (max_evaluations, time_limit, target_weight) keep HcParams' defaults.
defaults:
  - hc_schema

name: hc
start: delaunay
variant: first
