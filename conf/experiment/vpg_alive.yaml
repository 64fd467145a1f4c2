# @package _global_
# VPG on the alive reward r' (eq. 15; Table 2).
defaults:
  - override /algo: vpg
  - override /reward: alive
experiment_name: vpg_alive
