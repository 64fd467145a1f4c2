# clips/g1_walk.txt: the Unitree G1 (robot=g1, which selects this clip) at 1.0 m/s on a 0.7 s cycle:
# python -m humanoid_rl.clips generate --robot g1 --out clips/g1_walk.txt --speed 1.0 --period 0.7
#   --pelvis-height 0.73 --duty 0.55 --clearance 0.06
path: clips/g1_walk.txt
command_speed: [0.8, 1.2]   # m/s: the commanded speeds this clip is trained for (env.command.speed_range)
