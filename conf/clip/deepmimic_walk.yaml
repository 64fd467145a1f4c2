# clips/deepmimic_walk.txt: DeepMimic's humanoid3d walk (motion capture), retargeted with contact
# (python -m humanoid_rl.clips import-deepmimic humanoid3d_walk.txt --out clips/deepmimic_walk.txt).
# 0.66 m/s at a 1.27 s cycle.
path: clips/deepmimic_walk.txt
command_speed: [0.5, 0.8]   # m/s: around the clip's own speed (env.command.speed_range)
