# clips/t1_walk.txt: the Booster T1 (robot=t1, which selects this clip) walking DeepMimic's humanoid3d walk
# (motion capture, MIT: clips/LICENSE-DeepMimic) at 0.58 m/s on a 1.27 s cycle, its feet planted:
# python -m humanoid_rl.clips import-deepmimic humanoid3d_walk.txt --robot t1 --out clips/t1_walk.txt
path: clips/t1_walk.txt
command_speed: [0.4, 0.8]   # m/s: the commanded speeds this clip is trained for (env.command.speed_range)
