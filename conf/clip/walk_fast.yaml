# clips/walk_fast.txt: 1.0 m/s at a 0.7 s cycle, the speed of the paper's test command
# c = [sqrt(3)/2, 1/2] (|c| = 1 m/s).
path: clips/walk_fast.txt
command_speed: [0.8, 1.2]   # m/s: the commanded speeds this clip is trained for (env.command.speed_range)
