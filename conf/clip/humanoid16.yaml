# The 16-joint humanoid's default clip: clips/walk_fast.txt (conf/clip/walk_fast.yaml).
defaults:
  - walk_fast
  - _self_
