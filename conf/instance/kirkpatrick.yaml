# Delaunay-bad: n - 1 points on a circular arc and its centre (Delaunay is the fan).
# n and seed may be lists (one instance per combination); params: the generator's
# own parameters (docs/instances.md), typed by the schema instance/kirkpatrick_schema.
defaults:
  - kirkpatrick_schema

kind: kirkpatrick
n: 40
seed: 0
params: {}
