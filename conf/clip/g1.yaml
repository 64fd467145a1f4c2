# The Unitree G1's default clip: clips/g1_walk.txt (conf/clip/g1_walk.yaml).
defaults:
  - g1_walk
  - _self_
