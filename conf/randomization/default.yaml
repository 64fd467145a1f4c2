# Domain randomization (paper §4.1.1). Friction and masses are drawn per world at start-up.
friction:
  enabled: true
  range: [0.25, 1.75]
mass:
  enabled: true
  range: [0.95, 1.05]
  links: [legs]   # the base (and links welded to it) and every link below a hip joint; or link-name patterns
push:
  enabled: true
  interval_s: 5.0
  max_velocity: 0.5   # m/s velocity change of the base (an impulse; 12.5 N s on 25 kg at most)
