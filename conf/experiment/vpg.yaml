# @package _global_
# VPG on the paper's reward (Table 2, the ablation of §4.4).
defaults:
  - override /algo: vpg
  - override /reward: paper
experiment_name: vpg
