# Hill climbing over edge flips (docs/local_search.md). Schema solver/hc_schema: every
# parameter with its declared default (mwt/solvers/hc.py; table in docs/parameters.md).
# List here only what differs.
defaults:
  - hc_schema

name: hc
