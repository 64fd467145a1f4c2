# The Booster T1's default clip: clips/t1_walk.txt (conf/clip/t1_walk.yaml).
defaults:
  - t1_walk
  - _self_
