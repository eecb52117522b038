# Delaunay-bad: two facing arcs on concentric circles.
# n and seed may be lists (one instance per combination); params: the generator's
# own parameters (docs/instances.md), typed by the schema instance/double_arc_schema.
defaults:
  - double_arc_schema

kind: double_arc
n: 40
seed: 0
params: {}
