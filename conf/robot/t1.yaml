# The Booster T1 (23 joints: head 2, arms 4 + 4, waist yaw, legs 6 + 6), MuJoCo Menagerie's MJCF with its
# visual meshes taken out (assets/t1/README.md). Its base link is the chest (Trunk); the waist yaw joint
# carries the legs. Efforts are the file's actuatorfrcrange and the armature its 0.005 kg m^2. The gains
# are this project's: under the file's own position servos (kp 75, kv 5 on every joint) the robot, held at
# its default pose without a policy, has tipped 42 degrees forward after 2 s and is falling; 200 N m/rad on
# hips, knees and waist and 300 on the ankles (m g h of the 31.6 kg robot is about 170 N m/rad) hold it
# (tests/test_t1.py). The default pose is the file's "home" keyframe.
name: t1
description: assets/t1/t1.xml
base_link: Trunk
feet: [left_foot_link, right_foot_link]
end_effectors: [left_hand_link, right_hand_link, left_foot_link, right_foot_link]
spawn_height: 0.670    # m: the keyframe's 0.665 plus 5 mm
action_scale: 0.25     # rad
sole_spheres: null     # sole studs are not set up for this robot: the box soles collide as they are
stiffness:             # N m / rad
  "*_Hip_*": 200.0
  "*_Knee_*": 200.0
  "*_Ankle_*": 300.0
  Waist: 200.0
  "*": 40.0            # head and arms
damping:               # N m s / rad
  "*_Hip_*": 5.0
  "*_Knee_*": 5.0
  "*_Ankle_*": 4.0
  Waist: 5.0
  "*": 1.0
armature:
  "*": 0.005
default_pose:          # rad: the keyframe "home"
  "*_Hip_Pitch": -0.2
  "*_Knee_Pitch": 0.4
  "*_Ankle_Pitch": -0.2
  Left_Shoulder_Roll: -1.4
  Right_Shoulder_Roll: 1.4
  Left_Elbow_Yaw: -0.4
  Right_Elbow_Yaw: 0.4
roles:                 # the T1's "Elbow_Pitch" turns the upper arm about its length: a shoulder yaw
  left_hip_yaw: Left_Hip_Yaw
  left_hip_roll: Left_Hip_Roll
  left_hip_pitch: Left_Hip_Pitch
  left_knee: Left_Knee_Pitch
  left_ankle_pitch: Left_Ankle_Pitch
  left_ankle_roll: Left_Ankle_Roll
  right_hip_yaw: Right_Hip_Yaw
  right_hip_roll: Right_Hip_Roll
  right_hip_pitch: Right_Hip_Pitch
  right_knee: Right_Knee_Pitch
  right_ankle_pitch: Right_Ankle_Pitch
  right_ankle_roll: Right_Ankle_Roll
  waist_yaw: Waist
  left_shoulder_pitch: Left_Shoulder_Pitch
  left_shoulder_roll: Left_Shoulder_Roll
  left_shoulder_yaw: Left_Elbow_Pitch
  left_elbow: Left_Elbow_Yaw
  right_shoulder_pitch: Right_Shoulder_Pitch
  right_shoulder_roll: Right_Shoulder_Roll
  right_shoulder_yaw: Right_Elbow_Pitch
  right_elbow: Right_Elbow_Yaw
