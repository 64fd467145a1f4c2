# TorchRL loggers, written into the run directory (tensorboard/, csv/).
backends: [tensorboard, csv]   # add wandb (pip install wandb) for Weights & Biases
project: humanoid_rl           # wandb project
wandb_mode: online             # wandb: online | offline
