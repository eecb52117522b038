# Structured: distinct integer grid points (not in general position).
# n and seed may be lists (one instance per combination); params: the generator's
# own parameters (docs/instances.md), typed by the schema instance/grid_schema.
defaults:
  - grid_schema

kind: grid
n: 40
seed: 0
params: {}
