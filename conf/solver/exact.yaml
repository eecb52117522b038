# The exact MWT solver with a certificate. Schema solver/exact_schema: every parameter
# with its declared default (mwt/solvers/exact.py; docs/parameters.md).
defaults:
  - exact_schema

name: exact
