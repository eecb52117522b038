# Clustered points: k Gaussian clusters of one scale.
# n and seed may be lists (one instance per combination); params: the generator's
# own parameters (docs/instances.md), typed by the schema instance/clustered_schema.
defaults:
  - clustered_schema

kind: clustered
n: 40
seed: 0
params: {}
