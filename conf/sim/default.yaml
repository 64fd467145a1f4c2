# Newton SolverMuJoCo stepping. The policy acts at 60 Hz (paper §3.2.4); each action is held for
# 4 physics steps of 1/240 s: stiff PD gains (up to 250 N m/rad on ~1 kg links) stay stable with
# the implicit-fast integrator at this step, and 4 substeps cost half of 1/480 s x 8.
policy_hz: 60
substeps: 4
solver: mujoco
iterations: 10
ls_iterations: 20
njmax: 256
nconmax: 128
contact_force_threshold: 1.0   # N: a body touches the ground above this contact force
graph_capture: true
# Which robot shapes collide with the ground: all (every shape; a fall is a contact force above
# contact_force_threshold on a body other than a foot), feet (the sole boxes and studs alone; every
# other shape passes through, and a fall is one of them reaching the ground under it, computed from
# geometry) or studs (the sole studs alone). feet with terrain.resolution=0.4 is the cheaper rough
# ground measured in docs/performance.md ("Rough ground at lower cost"); it becomes the default
# once a from-scratch run on it is shown to walk on a GPU.
ground_contact: all
