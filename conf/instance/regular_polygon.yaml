# Hard for exact solvers: a perturbed regular n-gon.
# n and seed may be lists (one instance per combination); params: the generator's
# own parameters (docs/instances.md), typed by the schema instance/regular_polygon_schema.
defaults:
  - regular_polygon_schema

kind: regular_polygon
n: 40
seed: 0
params: {}
