# The Levcopoulos set of the GA paper (Qin, Wang & Gong, section 4, Example 1);
# params.jitter (with a seed) and params.pulling give its variants (greedy-bad family).
# n and seed may be lists (one instance per combination); params: the generator's
# own parameters (docs/instances.md), typed by the schema instance/levcopoulos_schema.
defaults:
  - levcopoulos_schema

kind: levcopoulos
n: 12
seed: null
params: {}
