# @package _global_
# The ablation of Table 2: {PPO, VPG} x {r (eq. 11), r' (eq. 15)}, three seeds each. Every job
# trains, then runs the walking test on its best checkpoint; when the last job returns,
# results.md in the sweep directory holds the table (mean ± std over seeds).
#   python -m humanoid_rl.train +experiment=ablation train.max_iterations=300     # a GPU: 8192 worlds, ~8 min a job on an H100
#   python -m humanoid_rl.train +experiment=ablation hydra.launcher.n_jobs=4      # 4 jobs at a time
# A job's directory is named by its cell (ppo_paper_s0, ...), so the sweep can also be run a part at a
# time into one directory: a cell on the command line narrows it, and each part rewrites the table
# over all the jobs there (with train.resume=auto an unfinished job goes on where it stopped):
#   python -m humanoid_rl.train +experiment=ablation hydra.sweep.dir=runs/sweeps/abl train.resume=auto algo=ppo reward=paper
defaults:
  - override /hydra/launcher: joblib
experiment_name: ablation
train:
  evaluate: true
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      algo: ppo,vpg
      reward: paper,alive
      seed: 0,1,2
  sweep:
    subdir: ${algo.name}_${reward.kind}_s${seed}
  launcher:
    n_jobs: 1
  callbacks:
    results:
      _target_: humanoid_rl.results.WriteResults
