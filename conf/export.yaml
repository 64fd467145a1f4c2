# python -m humanoid_rl.export [checkpoint=<run dir or .pt>] [out=exported/] [policy_checkpoint=<file.pt>]
# The actor for deployment (policy.onnx, policy.pt, policy.json), from the checkpoint's own
# training config: an exported policy carries the physics it was trained in, so export takes no
# training-config overrides.
checkpoint: null       # a run directory (its best.pt) or a .pt; null: the robot's shipped policy (humanoid_rl/cli.py)
out: null              # folder for policy.onnx, policy.pt and policy.json; null: exported/ (or none with policy_checkpoint)
policy_checkpoint: null   # also write the policy alone (actor, normalization, config) to this .pt file
