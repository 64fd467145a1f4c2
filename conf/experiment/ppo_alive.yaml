# @package _global_
# PPO on the alive reward r' (eq. 15; Table 2).
defaults:
  - override /algo: ppo
  - override /reward: alive
experiment_name: ppo_alive
