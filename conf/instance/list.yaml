# The union of several instance configs: items is a list of {kind: ..., ...}.
defaults:
  - list_schema

kind: list
items: []
