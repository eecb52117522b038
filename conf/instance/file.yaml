# Point files (x y text/CSV, TSPLIB .tsp, JSON): `instance=file instance.path=[a.tsp,b.txt]`.
defaults:
  - file_schema

kind: file
path: ???
dedupe: false
