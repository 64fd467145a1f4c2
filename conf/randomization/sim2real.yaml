# The paper's randomization plus what a policy for a real robot is trained with (docs/guide.md, "A
# policy for a real robot"): randomization=sim2real, for example with robot=g1 (its deployed gains).
defaults:
  - default
  - _self_
gains: {enabled: true}
motor_strength: {enabled: true}
payload: {enabled: true}
observation_noise: {enabled: true}
encoder_offset: {enabled: true}
latency: {enabled: true}
