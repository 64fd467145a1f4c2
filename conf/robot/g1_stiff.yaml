# The Unitree G1 on stiff servos (robot=g1_stiff): conf/robot/g1.yaml with every joint at 30 Hz on its
# armature, the legs at 3.6-9x the stiffness the real robot is deployed with. For simulation studies: at these gains
# the G1 stands at its default pose without a policy (tests/test_g1.py), and pretrained/g1_walk.pt was
# trained on them (docs/results.md). Not a policy a real G1 can run: that is robot=g1, the deployed gains.
#
# The MJCF, efforts and armatures are mjlab 1.6.0's (Apache-2.0; assets/g1/README.md;
# mjlab/asset_zoo/robots/unitree_g1/g1_constants.py; the 4-bar waist and ankles count two 5020 motors), and
# so is the rule for the gains: each joint a PD loop of damping ratio 2 on its armature. mjlab tunes it to
# 10 Hz for its 50 Hz policies; here it is 30 Hz (9x mjlab's stiffness): at 10 Hz the two ankles give
# 57 N m/rad against the 227 (m g h) that the G1 needs to stand at its default pose, and it falls within 2 s
# without a policy (the same in plain MuJoCo); at 30 Hz it stands. The default pose is mjlab's "knees bent"
# keyframe.
name: g1_stiff
description: assets/g1/g1.xml
base_link: pelvis
feet: [left_ankle_roll_link, right_ankle_roll_link]
end_effectors: [left_wrist_yaw_link, right_wrist_yaw_link, left_ankle_roll_link, right_ankle_roll_link]
spawn_height: 0.762    # m: pelvis height in the knees-bent pose with the foot capsules on z = 0 (0.757) plus 5 mm
action_scale: 0.25     # rad
sole_spheres: null     # the feet are 7 capsules each: no box soles to stud
stiffness:             # N m / rad: armature x (2 pi 30 Hz)^2
  "*_hip_roll_joint": 891.89
  "*_knee_joint": 891.89
  "*_hip_pitch_joint": 361.61
  "*_hip_yaw_joint": 361.61
  waist_yaw_joint: 361.61
  "*_ankle_*_joint": 256.51
  "waist_roll_joint": 256.51
  "waist_pitch_joint": 256.51
  "*_wrist_pitch_joint": 151.0
  "*_wrist_yaw_joint": 151.0
  "*": 128.26            # shoulders, elbows, wrist roll (5020 motors)
damping:               # N m s / rad: 2 x damping ratio 2 x armature x (2 pi 30 Hz)
  "*_hip_roll_joint": 18.926
  "*_knee_joint": 18.926
  "*_hip_pitch_joint": 7.674
  "*_hip_yaw_joint": 7.674
  waist_yaw_joint: 7.674
  "*_ankle_*_joint": 5.443
  "waist_roll_joint": 5.443
  "waist_pitch_joint": 5.443
  "*_wrist_pitch_joint": 3.204
  "*_wrist_yaw_joint": 3.204
  "*": 2.722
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
