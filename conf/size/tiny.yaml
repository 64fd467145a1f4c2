# @package _global_
# A training run of seconds per iteration on two CPU cores: 4 worlds on flat ground, short rollouts,
# small networks, one epoch. For trying the pipeline end to end, the tests and the fault benchmark;
# it does not learn to walk.
#   python -m humanoid_rl.train +experiment=ppo +size=tiny device=cpu train.max_iterations=3
defaults:
  - override /terrain: flat
env:
  num_envs: 4
train:
  steps_per_env: 8
  progress: false
agent:
  actor_hidden: [32, 32]
  critic_hidden: [32, 32]
algo:
  minibatches: 2
  epochs: 1
