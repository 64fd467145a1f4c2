# The steering test's course (humanoid_rl/evaluation/course.py): python -m humanoid_rl.evaluate
# checkpoint=... eval.course=default. Each segment holds a command for `seconds`: a speed (m/s, or
# slow / fast: the lowest / highest training speed, env.command.speed_range) and a turn of the
# commanded direction relative to the segment before (degrees, left > 0). 27 s in all; the path
# leads at most about 24 m from the start, so a robot stays on the 60 m heightfield.
settle_s: 2.0        # after each change, the errors start counting this much later
segments:
  - {seconds: 3, speed: 1.0}                 # straight on
  - {seconds: 4, speed: 1.0, turn_deg: 45}   # 45 degrees left
  - {seconds: 4, speed: 1.0, turn_deg: -90}  # 90 right
  - {seconds: 4, speed: 1.0, turn_deg: 90}   # 90 left
  - {seconds: 4, speed: 1.0, turn_deg: -45}  # 45 right: the start direction again
  - {seconds: 4, speed: slow}                # the slowest trained speed
  - {seconds: 4, speed: fast}                # the fastest
