# clips/walk.txt: a slow walk, 0.4 m/s at a 1.0 s cycle.
path: clips/walk.txt
command_speed: [0.3, 0.5]   # m/s: the commanded speeds this clip is trained for (env.command.speed_range)
