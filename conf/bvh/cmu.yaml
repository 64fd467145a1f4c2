# Skeleton map for BVH files with the LAFAN1 / Mixamo / CMU-in-BVH joint names (Hips, LeftUpLeg, LeftLeg, ...).
# The importer finds these limbs by their names without a map; a map names joints whose names don't tell
# (humanoid_rl/motion/bvh.py, find_limbs). Keys: {left,right}_{hip,knee,ankle,toe,shoulder,elbow,wrist},
# each a joint of the file (hip: the thigh's top joint, shoulder: the upper arm's); `up` fixes the up axis.
joints:
  left_hip: LeftUpLeg
  left_knee: LeftLeg
  left_ankle: LeftFoot
  left_shoulder: LeftArm
  left_elbow: LeftForeArm
  right_hip: RightUpLeg
  right_knee: RightLeg
  right_ankle: RightFoot
  right_shoulder: RightArm
  right_elbow: RightForeArm
