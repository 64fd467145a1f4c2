# Skeleton map for BVH files with the CMU / LAFAN1 / Mixamo joint names (Hips, LeftUpLeg, LeftLeg, ...).
# Each of our joint groups takes the rotation of the named source joint (humanoid_rl/motion/bvh.py).
up: y
joints:
  root: Hips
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
