# GMWT (Qin, Wang & Gong). Schema solver/ga_schema: every parameter with its declared
# default (mwt/solvers/ga.py; table in docs/parameters.md). List here only what differs.
defaults:
  - ga_schema

name: ga
