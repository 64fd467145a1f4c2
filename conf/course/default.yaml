# The steering test's course (humanoid_rl/evaluation/course.py): python -m humanoid_rl.evaluate
# checkpoint=... eval.course=default. Each segment holds a command for `seconds`: a speed (m/s, or
# slow / fast: the lowest / highest training speed, env.command.speed_range) and a turn of the
# commanded direction relative to the segment before (degrees, left > 0). 31 s in all.
settle_s: 2.0        # after each change, the errors start counting this much later
segments:
  - {seconds: 5, speed: 1.0}                 # straight on
  - {seconds: 4, speed: 1.0, turn_deg: 45}   # 45 degrees left
  - {seconds: 4, speed: 1.0, turn_deg: -90}  # 90 right
  - {seconds: 4, speed: 1.0, turn_deg: 90}   # 90 left
  - {seconds: 4, speed: 1.0, turn_deg: -45}  # 45 right: the start direction again
  - {seconds: 5, speed: slow}                # the slowest trained speed
  - {seconds: 5, speed: fast}                # the fastest
