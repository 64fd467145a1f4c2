# @package _global_
# PPO on the paper's reward r = w_I r_I + w_C r_C (Table 2).
defaults:
  - override /algo: ppo
  - override /reward: paper
experiment_name: ppo
