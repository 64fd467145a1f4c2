# The Unitree G1 (29 joints) as it is deployed: the PD gains a real G1 runs its RL policies on, those of
# Unitree's own deployment config for the real robot (unitreerobotics/unitree_rl_gym,
# deploy/deploy_real/configs/g1.yaml, BSD-3-Clause): hips 100, knees 150, ankles 40 N m/rad (damping 2,
# 4, 2); waist 150 (3); shoulder pitch and roll 100 (2), shoulder yaw and elbow 50 (2), wrists 20 (1).
# Action scales: mjlab's 0.25 x effort / stiffness per joint, so that a full action asks each joint for
# about a quarter of its effort whatever its gain (a fixed 0.25 rad gives a 40 N m/rad ankle 10 N m).
# At these gains the ankles give 40 N m/rad against the 227 (m g h) the G1 needs to stand still at its
# default pose: it does not stand without a policy, which must balance it as on the real robot.
# robot=g1_stiff is the same robot on 3.6-9x stiffer leg servos (what pretrained/g1_walk.pt was trained on).
#
# The MJCF, efforts and armatures are mjlab 1.6.0's (Apache-2.0; assets/g1/README.md; the 4-bar waist and
# ankles count two 5020 motors). The default pose is mjlab's "knees bent" keyframe.
name: g1
description: assets/g1/g1.xml
base_link: pelvis
feet: [left_ankle_roll_link, right_ankle_roll_link]
end_effectors: [left_wrist_yaw_link, right_wrist_yaw_link, left_ankle_roll_link, right_ankle_roll_link]
spawn_height: 0.762    # m: pelvis height in the knees-bent pose with the foot capsules on z = 0 (0.757) plus 5 mm
action_scale: {rule: effort_over_stiffness, factor: 0.25}   # rad per unit action, per joint (mjlab's)
sole_spheres: null     # the feet are 7 capsules each: no box soles to stud
stiffness:             # N m / rad (Unitree's deploy_real/configs/g1.yaml)
  "*_hip_pitch_joint": 100.0
  "*_hip_roll_joint": 100.0
  "*_hip_yaw_joint": 100.0
  "*_knee_joint": 150.0
  "*_ankle_*_joint": 40.0
  "waist_*_joint": 150.0
  "*_shoulder_pitch_joint": 100.0
  "*_shoulder_roll_joint": 100.0
  "*_shoulder_yaw_joint": 50.0
  "*_elbow_joint": 50.0
  "*_wrist_*_joint": 20.0
damping:               # N m s / rad (the same file)
  "*_hip_pitch_joint": 2.0
  "*_hip_roll_joint": 2.0
  "*_hip_yaw_joint": 2.0
  "*_knee_joint": 4.0
  "*_ankle_*_joint": 2.0
  "waist_*_joint": 3.0
  "*_shoulder_pitch_joint": 2.0
  "*_shoulder_roll_joint": 2.0
  "*_shoulder_yaw_joint": 2.0
  "*_elbow_joint": 2.0
  "*_wrist_*_joint": 1.0
armature:              # kg m^2, the motors' reflected inertia
  "*_hip_roll_joint": 0.025102
  "*_knee_joint": 0.025102
  "*_hip_pitch_joint": 0.010178
  "*_hip_yaw_joint": 0.010178
  waist_yaw_joint: 0.010178
  "*_ankle_*_joint": 0.0072195
  "waist_roll_joint": 0.0072195
  "waist_pitch_joint": 0.0072195
  "*_wrist_pitch_joint": 0.00425
  "*_wrist_yaw_joint": 0.00425
  "*": 0.00361
effort:                # N m (the MJCF has no actuators)
  "*_hip_roll_joint": 139
  "*_knee_joint": 139
  "*_hip_pitch_joint": 88
  "*_hip_yaw_joint": 88
  waist_yaw_joint: 88
  "*_ankle_*_joint": 50
  "waist_roll_joint": 50
  "waist_pitch_joint": 50
  "*_wrist_pitch_joint": 5
  "*_wrist_yaw_joint": 5
  "*": 25
default_pose:          # rad
  "*_hip_pitch_joint": -0.312
  "*_knee_joint": 0.669
  "*_ankle_pitch_joint": -0.363
  "*_elbow_joint": 0.6
  "*_shoulder_pitch_joint": 0.2
  left_shoulder_roll_joint: 0.2
  right_shoulder_roll_joint: -0.2
roles:
  left_hip_yaw: left_hip_yaw_joint
  left_hip_roll: left_hip_roll_joint
  left_hip_pitch: left_hip_pitch_joint
  left_knee: left_knee_joint
  left_ankle_pitch: left_ankle_pitch_joint
  left_ankle_roll: left_ankle_roll_joint
  right_hip_yaw: right_hip_yaw_joint
  right_hip_roll: right_hip_roll_joint
  right_hip_pitch: right_hip_pitch_joint
  right_knee: right_knee_joint
  right_ankle_pitch: right_ankle_pitch_joint
  right_ankle_roll: right_ankle_roll_joint
  waist_yaw: waist_yaw_joint
  waist_roll: waist_roll_joint
  waist_pitch: waist_pitch_joint
  left_shoulder_pitch: left_shoulder_pitch_joint
  left_shoulder_roll: left_shoulder_roll_joint
  left_shoulder_yaw: left_shoulder_yaw_joint
  left_elbow: left_elbow_joint
  left_wrist_roll: left_wrist_roll_joint
  left_wrist_pitch: left_wrist_pitch_joint
  left_wrist_yaw: left_wrist_yaw_joint
  right_shoulder_pitch: right_shoulder_pitch_joint
  right_shoulder_roll: right_shoulder_roll_joint
  right_shoulder_yaw: right_shoulder_yaw_joint
  right_elbow: right_elbow_joint
  right_wrist_roll: right_wrist_roll_joint
  right_wrist_pitch: right_wrist_pitch_joint
  right_wrist_yaw: right_wrist_yaw_joint
