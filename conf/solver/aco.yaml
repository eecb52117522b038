# ACO-MWT (Dorzan et al.). Schema solver/aco_schema: every parameter with its declared
# default (mwt/solvers/aco.py; table in docs/parameters.md). List here only what differs.
defaults:
  - aco_schema

name: aco
