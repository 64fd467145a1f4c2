# The G1 on stiff servos (robot=g1_stiff) walks the G1's clip: clips/g1_walk.txt (conf/clip/g1_walk.yaml).
defaults:
  - g1_walk
  - _self_
