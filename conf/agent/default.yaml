# Actor (Gaussian policy, eq. 14) and critic networks. PPO and VPG share the actor's shape (§4.4).
actor_hidden: [512, 256, 128]
critic_hidden: [512, 256, 128]
activation: elu          # elu | relu | tanh | silu
std:
  mode: fixed            # fixed: eq. 14's fixed covariance; learned: a state-independent parameter
  init: 0.25             # action units (x robot.action_scale rad around the default pose)
