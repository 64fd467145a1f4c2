# Configs for bench/time_to_walk.py: each name's overrides are added to +experiment=ppo. The baseline
# is the candidate rough ground (docs/performance.md); each lever changes one thing from it.
baseline: [sim.ground_contact=feet, terrain.resolution=0.4]
# left-right symmetry (agents/symmetry.py): mirrored twins of each minibatch, the mirror loss
mirror_augment: [sim.ground_contact=feet, terrain.resolution=0.4, algo.symmetry.augment=true]
mirror_loss: [sim.ground_contact=feet, terrain.resolution=0.4, algo.symmetry.loss_coeff=1.0]
# the PPO schedule
epochs_3: [sim.ground_contact=feet, terrain.resolution=0.4, algo.epochs=3]
minibatches_2: [sim.ground_contact=feet, terrain.resolution=0.4, algo.minibatches=2]
lr_2e-3: [sim.ground_contact=feet, terrain.resolution=0.4, train.lr=2.0e-3]
kl_0.02: [sim.ground_contact=feet, terrain.resolution=0.4, train.desired_kl=0.02]
steps_16: [sim.ground_contact=feet, terrain.resolution=0.4, train.steps_per_env=16]
# the networks
narrow: [sim.ground_contact=feet, terrain.resolution=0.4, "agent.actor_hidden=[256,128,64]", "agent.critic_hidden=[256,128,64]"]
# more worlds at the same frames per update (8,192 x 24 = 16,384 x 12 = 32,768 x 6)
worlds_16k: [sim.ground_contact=feet, terrain.resolution=0.4, env.num_envs=16384, train.steps_per_env=12]
worlds_32k: [sim.ground_contact=feet, terrain.resolution=0.4, env.num_envs=32768, train.steps_per_env=6]
# what the update and the collector cost
compiled: [sim.ground_contact=feet, terrain.resolution=0.4, train.compile_update=true, train.cudagraph_policy=true]
