# The 16-joint humanoid (assets/humanoid16.urdf, written by assets/make_humanoid16.py).
# Per-joint entries are fnmatch patterns over the URDF's joint names; the first match wins. No `roles`:
# this robot's joint names are the role names of humanoid_rl/robot/roles.py (left_knee, right_hip_pitch, ...).
# Sign conventions: hip/shoulder pitch > 0 swings the limb backwards; knee and elbow > 0 flex;
# left hip/shoulder roll > 0 moves the limb outwards, the right side mirrors it.
name: humanoid16
description: assets/humanoid16.urdf   # a URDF or an MJCF
base_link: pelvis
feet: [left_foot, right_foot]
end_effectors: [left_hand, right_hand, left_foot, right_foot]
spawn_height: 0.745    # m: pelvis height at the default pose with the soles on z = 0 (0.739), the studs' 4 mm and 2 mm
                       #   of air; a reset adds the highest ground under the feet
action_scale: 0.5      # rad: PD target = offset + action_scale * action, the offset being the clip's pose now
                       #   (env.action_offset=reference, the default) or default_pose (env.action_offset=default)
armature: 0.01         # kg m^2 per joint (reflected rotor inertia); keeps the stiff PD loops stable
sole_spheres:          # an nx x ny grid of sphere studs under each foot's box sole, their lowest points `below` m
  grid: [2, 2]         #   under it (the box still collides; massless). MuJoCo gives a flat box on a heightfield
  radius: 0.015        #   ill-defined contact points and the robot falls; null: the box alone (a checkpoint whose
  below: 0.004         #   config lacks the key). See docs/training-notes.md, 2026-12-15: box soles on a heightfield
stiffness:             # N m / rad
  "*_hip_yaw": 80
  "*_hip_roll": 120
  "*_hip_pitch": 200
  "*_knee": 250
  "*_ankle_pitch": 200
  "*_shoulder_*": 30
  "*_elbow": 20
damping:               # N m s / rad
  "*_hip_*": 5
  "*_knee": 6
  "*_ankle_pitch": 5
  "*_shoulder_*": 1
  "*_elbow": 1
default_pose:          # rad; a slight crouch with flat feet (hip + knee + ankle = 0)
  "*_hip_pitch": -0.2
  "*_knee": 0.4
  "*_ankle_pitch": -0.2
