# Hard for exact solvers: an odd wheel (regular (n-1)-gon + centre, perturbed); n even.
# n and seed may be lists (one instance per combination); params: the generator's
# own parameters (docs/instances.md), typed by the schema instance/wheel_schema.
defaults:
  - wheel_schema

kind: wheel
n: 40
seed: 0
params: {}
