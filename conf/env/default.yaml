# HumanoidWalkEnv. Commands are planar velocities in the world frame (paper §2, §4.3).
num_envs: auto                 # worlds: auto = 8192 on a GPU (1.24x the training samples/s of 4096 on an H100), 64 on a CPU
episode_s: 20.0
reset_mode: reference          # reference: DeepMimic's reference-state initialization; zero: the paper's start
autoreset: true                # done worlds reset inside the step (no host sync per step; TorchRL native auto-reset); false: TorchRL resets them
action_offset: reference       # PD target = this + robot.action_scale * action: reference (the clip's pose now) | default (pose)
target_frames: [0, 6]          # reference poses in the observation: now and 0.1 s ahead
command:
  speed_range: ${clip.command_speed}   # m/s, [low, high]; by default the speeds the clip is made for
  direction_range: [-1.0472, 1.0472]   # rad from direction_frame's x (+-60 degrees)
  direction_frame: world       # world: from world +x; heading: from the robot's facing direction when drawn
  stand_fraction: ${oc.select:clip.stand_fraction,0.0}   # training: this fraction of the commands is 0 m/s (a family with a stand)
  resample_s: 5.0              # training: re-drawn this often (<= 0: never)
  fixed: null                  # evaluation: [0.8660254, 0.5], the paper's c = [sqrt(3)/2, 1/2]
