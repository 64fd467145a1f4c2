# @package _global_
# PPO on the paper's reward r = w_I r_I + w_C r_C (Table 2).
defaults:
  - override /algo: ppo
  - override /reward: paper
experiment_name: ppo
train:
  walk_test_every: 100   # the walking test during training: the first pass is the time to walk and saves checkpoints/walking.pt
eval:
  episodes: 64           # that test's episodes (the post-training test's too); 32 in the evaluation's own default
