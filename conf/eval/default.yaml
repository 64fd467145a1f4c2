# The walking test (humanoid_rl/evaluation/walking.py): episodes under the training
# randomization (rough ground, friction, mass, pushes, from the checkpoint's config) with a fixed
# command, deterministic policy.
episodes: 32             # worlds, one episode each
seconds: 20.0
command: [0.8660254, 0.5]   # m/s, world frame: the paper's c = [sqrt(3)/2, 1/2], 30 degrees left
reset_mode: null         # null: as in training; reference | zero (the paper's start)
seed: 0
course: null             # a course of commands (conf/course/<name>.yaml, or a path): the steering test instead
output: null             # folder for metrics.json and trace.npz; null: runs/eval/<date_time> (training: its run/eval)
criteria:                # walking = all three hold
  max_fall_rate: 0.05
  max_velocity_error: 0.15     # m/s, after settle_s
  max_heading_error_deg: 15.0  # after settle_s
  settle_s: 3.0
