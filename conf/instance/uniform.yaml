# Uniform points in [lo, hi)^2 (the ACO paper's generator).
# n and seed may be lists (one instance per combination); params: the generator's
# own parameters (docs/instances.md), typed by the schema instance/uniform_schema.
defaults:
  - uniform_schema

kind: uniform
n: 40
seed: 0
params:
  lo: 0.0
  hi: 1000.0
