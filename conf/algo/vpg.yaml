# VPG (paper §2.1.1, §4.4): ReinforceLoss on the discounted reward-to-go (eq. 3-5), same actor
# network and tuning as PPO. On-policy: one pass over each batch.
name: vpg
gamma: 0.99             # as PPO, so the ablation compares the algorithms alone
lmbda: 1.0              # the reward-to-go
clip_epsilon: 0.2       # (PPO only)
entropy_coeff: 0.0
critic_coeff: 1.0
normalize_advantage: false   # eq. 4 weighs log-probabilities by the raw reward-to-go
baseline: false              # true: subtract the critic's value (a variance-reduced VPG)
update: critic_first
epochs: 1
minibatches: 4
symmetry:               # left-right symmetry (agents/symmetry.py)
  augment: false        # each minibatch with its mirrored twin
  loss_coeff: 0.0       # the mirror loss's weight
