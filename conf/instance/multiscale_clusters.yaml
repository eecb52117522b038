# Structured: Gaussian clusters whose scales span orders of magnitude.
# n and seed may be lists (one instance per combination); params: the generator's
# own parameters (docs/instances.md), typed by the schema instance/multiscale_clusters_schema.
defaults:
  - multiscale_clusters_schema

kind: multiscale_clusters
n: 40
seed: 0
params: {}
