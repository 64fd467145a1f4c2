# The training loop. An iteration collects env.num_envs x steps_per_env frames, then updates.
max_iterations: auto     # auto: 30000 on a GPU (§3.1's cap, the early stop ends it sooner), 60 on a CPU
max_minutes: null        # wall-clock budget of this invocation (stops after the iteration that passes it); null: none
steps_per_env: 24        # env steps of every world per iteration
lr: 1.0e-3               # Adam (§4.2)
lr_schedule: adaptive    # constant | linear (to 0 at max_iterations) | adaptive (rsl_rl: follows the KL, from lr)
desired_kl: 0.01         # adaptive: each actor step's KL is steered towards this
max_grad_norm: 1.0
checkpoint_every: 100    # iterations between iter_NNNNNN.pt and last.pt (last.pt also at the end); best.pt whenever
                         #   the mean episode return beats its record (§4.2)
log_every: 10            # iterations between lines in train.log
progress: true           # progress bar on stderr
resume: null             # a run directory (or checkpoint file) to continue from; auto: the run directory's newest checkpoint if it has one
                         #   (a sweep with a fixed hydra.sweep.dir then goes on where each job stopped)
init_policy: null        # a new run's actor and observation normalization start from this checkpoint's (fine-tuning,
                         #   e.g. pretrained/ppo_walk.pt); its critic, optimizers and progress start fresh
critic_warmup: 0         # iterations at a run's start in which only the critic learns (for init_policy's fresh critic)
evaluate: false          # after training, the walking test (eval.*) on best.pt into <run>/eval/
walk_test_every: 0       # during training, the walking test (eval.*) of the current actor every N iterations; 0: never
                         #   (logged under walk/; a pass saves checkpoints/walking.pt; the first one is the time to walk)
walk_test_stop_on_fail: true   # a walking test during training ends once it can no longer pass (the same verdict)
stop_after_walking: null  # stop N iterations after the walking test first passed (0: at that pass); null: don't
compile_policy: false    # the collector runs the actor through torch.compile (TorchRL's compile_policy)
cudagraph_policy: false  # the collector replays the actor as a CUDA graph (TorchRL's cudagraph_policy; CUDA only)
compile_update: false    # the update's critic and actor losses and the adaptive rate's KL through torch.compile
stagger_episodes: true   # the first episodes end at random times in (0, env.episode_s], so the worlds' time-outs don't come together
early_stop:
  patience: 500          # iterations without improvement of the smoothed mean reward; <= 0: never
  min_delta: 0.002
  smoothing: 0.9
obs_norm:
  enabled: true          # TorchRL VecNorm on the observation
  decay: 0.9999
