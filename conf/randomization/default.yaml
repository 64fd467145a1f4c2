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
# What sim-to-real work adds (docs/guide.md, "A policy for a real robot"); off here, where they would
# change the paper's setup. randomization=sim2real turns them all on.
gains:                # each world's PD stiffness and damping scaled, drawn once
  enabled: false
  stiffness: [0.8, 1.2]
  damping: [0.8, 1.2]
motor_strength:       # each world's joint torque limits (the robot's efforts) scaled, drawn once
  enabled: false
  range: [0.8, 1.2]
payload:              # kg added to the base, and its centre of mass moved by up to com m on each axis
  enabled: false
  mass: [-1.0, 3.0]
  com: 0.05
observation_noise:    # uniform noise each step on what the policy sees (half-widths)
  enabled: false
  joint_pos: 0.01     # rad
  joint_vel: 1.5      # rad/s
  ang_vel: 0.2        # rad/s, every body's (the base's is the IMU's gyro)
  orientation: 0.05   # the bodies' rotation-matrix columns (they carry the gravity direction)
encoder_offset:       # each world's constant error of each measured joint angle, up to range rad
  enabled: false
  range: 0.02
latency:              # each world's PD targets act 0..max_substeps physics substeps late (of sim.substeps)
  enabled: false
  max_substeps: 2
