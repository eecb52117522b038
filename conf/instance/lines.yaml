# Structured: points on a few random lines with small jitter.
# n and seed may be lists (one instance per combination); params: the generator's
# own parameters (docs/instances.md), typed by the schema instance/lines_schema.
defaults:
  - lines_schema

kind: lines
n: 40
seed: 0
params: {}
