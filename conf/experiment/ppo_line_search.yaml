# @package _global_
# The paper's line search over w_I under w_I + w_C = 1 (§4.2): one PPO run per value, run in
# parallel by the joblib launcher (hydra.launcher.n_jobs=K). reward.w_command follows as 1 - w_I.
#   python -m humanoid_rl.train +experiment=ppo_line_search
defaults:
  - override /algo: ppo
  - override /reward: paper
  - override /hydra/launcher: joblib
experiment_name: ppo_line_search
train:
  evaluate: true       # each job's walking test lands in <job>/eval; results.md sums them up
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      reward.w_imitation: 0.1,0.3,0.5,0.7,0.9
  launcher:
    n_jobs: 2
  callbacks:
    results:
      _target_: humanoid_rl.results.WriteResults
