# humanoid_rl's primary config. Groups: robot, sim, terrain, randomization, clip, env, reward,
# algo, agent, train, logger, eval. Experiments (conf/experiment/*.yaml) are added with
# +experiment=NAME, and +size=tiny (conf/size/tiny.yaml) shrinks any of them to a CPU smoke run;
# neither is listed here.
defaults:
  - robot: humanoid16
  - sim: default
  - terrain: rough
  - randomization: default
  - clip: ${robot}   # each robot's own walking clip (conf/clip/<robot>.yaml); clip=... picks another
  - env: default
  - reward: paper
  - algo: ppo
  - agent: default
  - train: default
  - logger: default
  - eval: default     # the walking test, run after training when train.evaluate=true
  - _self_

device: auto    # auto | cpu | cuda | cuda:N
seed: 0
experiment_name: default

hydra:
  run:
    dir: runs/${experiment_name}/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: runs/sweeps/${experiment_name}/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}          # the job's parameters are in its config.yaml and in results.md
  job:
    chdir: false
