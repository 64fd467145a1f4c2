# python -m humanoid_rl.evaluate checkpoint=<run dir or .pt> [eval.episodes=64 eval.seconds=20 ...]
# The env is rebuilt from the config stored in the checkpoint; this file only says how to test it.
defaults:
  - eval: default
  - _self_

checkpoint: ???
device: auto

hydra:
  run:
    dir: runs/eval/${now:%Y-%m-%d_%H-%M-%S}
  job:
    chdir: false
