# humanoid_rl's primary config. Groups: robot, sim, terrain, randomization.
# Experiments (conf/experiment/*.yaml) are added with +experiment=NAME and are not listed here.
defaults:
  - robot: humanoid16
  - sim: default
  - terrain: rough
  - randomization: default
  - _self_

device: auto    # auto | cpu | cuda | cuda:N
seed: 0
