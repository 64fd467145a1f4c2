# PPO (paper §2.1.2, §4.2): ClipPPOLoss on GAE advantages.
name: ppo
gamma: 0.99             # §4.2 has 0.998 (see docs/training-notes.md for the change)
lmbda: 0.95             # GAE lambda; 1.0 is eq. 7's Monte-Carlo advantage
clip_epsilon: 0.2       # eq. 6, §4.2
entropy_coeff: 0.0      # the fixed covariance (eq. 14) has a constant entropy
critic_coeff: 1.0
normalize_advantage: true
baseline: false         # (VPG only)
update: critic_first    # §3.1: critic epochs, recompute advantages, then actor epochs; or joint
epochs: 5
minibatches: 4
symmetry:               # left-right symmetry (agents/symmetry.py)
  augment: false        # each minibatch with its mirrored twin
  loss_coeff: 0.0       # the mirror loss's weight
