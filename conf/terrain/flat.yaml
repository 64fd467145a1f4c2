defaults:
  - rough
  - _self_
kind: flat
