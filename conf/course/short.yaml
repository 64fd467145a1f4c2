# A short course for quick checks (and the CPU test): straight on, then 45 degrees left.
settle_s: 1.0
segments:
  - {seconds: 2, speed: 1.0}
  - {seconds: 3, speed: 1.0, turn_deg: 45}
