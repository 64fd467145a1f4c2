# python -m humanoid_rl.evaluate [checkpoint=<run dir or .pt>] [eval.episodes=64 eval.seconds=20 ...]
# The env is rebuilt from the config stored in the checkpoint; this file says how to test it.
# Overrides of the training config (terrain=flat, terrain.size=60, randomization.push.enabled=false)
# change the checkpoint's config before the test (test it under other conditions).
defaults:
  - eval: default
  - _self_

checkpoint: null       # a run directory (its best.pt) or a .pt; null: the robot's shipped policy (humanoid_rl/cli.py)
device: auto
