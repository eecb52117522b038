# A committed collection (instances/manifest.csv): ids and/or a size filter, e.g.
# `instance=collection instance.name=LD instance.n=[40,80] instance.ids=[LD40-1,LD80-1]`.
# Collections: LD, LEV, TSPLIB, GREEDY, DELAUNAY, EXACT, STRUCT, EVO (mwt instances list).
defaults:
  - collection_schema

kind: collection
name: LD
n: null
ids: null
