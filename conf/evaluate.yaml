# python -m humanoid_rl.evaluate checkpoint=<run dir or .pt> [eval.episodes=64 eval.seconds=20 ...]
# The env is rebuilt from the config stored in the checkpoint (with `changes`); this file says how to test it.
defaults:
  - eval: default
  - _self_

checkpoint: ???
device: auto
changes: {}    # deep-merged into the checkpoint's config before the test, e.g. +changes.terrain.size=60
               #   or +changes.randomization.push.enabled=false (test it under other conditions)

hydra:
  run:
    dir: runs/eval/${now:%Y-%m-%d_%H-%M-%S}
  job:
    chdir: false
