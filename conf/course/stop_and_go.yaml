# The default course, then a stop and a start again: for a policy trained to stand (clip=family,
# whose stand clip the reference switches to at 0 m/s). 35 s in all.
settle_s: 2.0
segments:
  - {seconds: 3, speed: 1.0}                 # straight on
  - {seconds: 4, speed: 1.0, turn_deg: 45}   # 45 degrees left
  - {seconds: 4, speed: 1.0, turn_deg: -90}  # 90 right
  - {seconds: 4, speed: 1.0, turn_deg: 90}   # 90 left
  - {seconds: 4, speed: 1.0, turn_deg: -45}  # 45 right: the start direction again
  - {seconds: 4, speed: slow}                # the slowest trained walking speed
  - {seconds: 4, speed: fast}                # the fastest
  - {seconds: 4, speed: 0}                   # stop: stand still (no heading counted)
  - {seconds: 4, speed: 1.0}                 # and walk on
