# Structured: Valtr's random convex polygon (the optimum is the polygon DP).
# n and seed may be lists (one instance per combination); params: the generator's
# own parameters (docs/instances.md), typed by the schema instance/convex_schema.
defaults:
  - convex_schema

kind: convex
n: 40
seed: 0
params: {}
