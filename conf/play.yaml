# python -m humanoid_rl.play [checkpoint=<run dir or .pt>] [key=value ...] [training-config overrides]
# A headless video of a policy. Overrides of the training config (terrain=flat,
# randomization.push.enabled=false, ...) change the checkpoint's stored config before the env is built.
checkpoint: null       # a run directory (its best.pt) or a .pt; null: the robot's shipped policy (humanoid_rl/cli.py)
device: cpu
seconds: 10.0
width: 640
height: 480
fps: 30
output: walk.mp4
frames_dir: null       # also write every frame as a PNG into this folder
command: [0.8660254, 0.5]   # m/s, world frame: the paper's c = [sqrt(3)/2, 1/2]
seed: 0
