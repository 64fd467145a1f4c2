# python -m humanoid_rl.view [checkpoint=<run dir or .pt>] [key=value ...] [training-config overrides]
# The live browser viewer. Overrides of the training config (terrain=flat, ...) change the
# checkpoint's stored config before its one world is built.
checkpoint: null       # a run directory (its best.pt) or a .pt; null: the robot's shipped policy (humanoid_rl/cli.py)
device: cpu
port: 8080
host: 127.0.0.1
