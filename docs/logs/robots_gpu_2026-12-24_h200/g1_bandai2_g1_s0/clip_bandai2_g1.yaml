# A clip family made from a batch import (runs/mocap/bandai2_g1) by `python -m humanoid_rl.clips family`:
# for each asked speed, the plausible clip nearest it. Sources:
#   0.492 m/s: <dataset>/dataset-2_walk_elderly_004.bvh
#   0.750 m/s: <dataset>/dataset-2_walk_exhausted_002.bvh
#   1.000 m/s: <dataset>/dataset-2_walk_youthful_018.bvh
# Use as clip=NAME (this file's name) with env.command.direction_frame=heading for steering.
family:
- path: runs/mocap/bandai2_g1_family/dataset-2_walk_elderly_004.txt
  speed: 0.492
- path: runs/mocap/bandai2_g1_family/dataset-2_walk_exhausted_002.txt
  speed: 0.75
- path: runs/mocap/bandai2_g1_family/dataset-2_walk_youthful_018.txt
  speed: 1.0
command_speed:
- 0.39
- 1.2
stand_fraction: 0.0
