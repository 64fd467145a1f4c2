# A reference that follows the command's speed: generated clips of one gait at several speeds and
# the stand. Each world follows the clip whose speed is nearest its command's, and goes over to
# another clip at the same phase of the cycle when a new command's speed is nearer that one's.
# Use with env.command.direction_frame=heading to train turning back as well as turning away.
family:
  - {path: clips/stand.txt, speed: 0.0}
  - {path: clips/walk.txt, speed: 0.4}        # 1.0 s cycle
  - {path: clips/walk_mid.txt, speed: 0.7}    # 0.85 s (python -m humanoid_rl.clips generate --speed 0.7 --period 0.85
                                              #   --clearance 0.055 --duty 0.575 --pelvis-height 0.7125)
  - {path: clips/walk_fast.txt, speed: 1.0}   # 0.7 s
command_speed: [0.3, 1.2]   # m/s (env.command.speed_range): the walking clips' speeds and a little past
stand_fraction: 0.1         # env.command.stand_fraction: a tenth of the training commands are "stand still"
