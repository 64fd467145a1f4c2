# humanoid_rl's primary config. Groups: robot, sim, terrain, randomization, clip, env, reward.
# Experiments (conf/experiment/*.yaml) are added with +experiment=NAME and are not listed here.
defaults:
  - robot: humanoid16
  - sim: default
  - terrain: rough
  - randomization: default
  - clip: walk
  - env: default
  - reward: paper
  - _self_

device: auto    # auto | cpu | cuda | cuda:N
seed: 0
