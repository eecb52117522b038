# Hard for exact solvers: points on nested concentric circles.
# n and seed may be lists (one instance per combination); params: the generator's
# own parameters (docs/instances.md), typed by the schema instance/concentric_schema.
defaults:
  - concentric_schema

kind: concentric
n: 40
seed: 0
params: {}
