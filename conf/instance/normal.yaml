# Normally distributed points (both coordinates N(mean, sd^2)).
# n and seed may be lists (one instance per combination); params: the generator's
# own parameters (docs/instances.md), typed by the schema instance/normal_schema.
defaults:
  - normal_schema

kind: normal
n: 40
seed: 0
params: {}
