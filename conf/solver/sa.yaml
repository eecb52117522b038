# Simulated annealing over edge flips (docs/local_search.md). Schema solver/sa_schema:
# every parameter with its declared default (mwt/solvers/sa.py; table in
# docs/parameters.md). List here only what differs.
defaults:
  - sa_schema

name: sa
