# Hard for exact solvers: points at random angles on a circle, radius perturbed by eps.
# n and seed may be lists (one instance per combination); params: the generator's
# own parameters (docs/instances.md), typed by the schema instance/near_cocircular_schema.
defaults:
  - near_cocircular_schema

kind: near_cocircular
n: 40
seed: 0
params: {}
