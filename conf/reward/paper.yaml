# r = w_I r_I + w_C r_C (eq. 11); r_I per Table 1 (eq. 12); r_C per eq. 13.
# Sweep w_imitation: w_command follows as 1 - w_imitation unless overridden on purpose.
kind: paper
w_imitation: 0.6               # 0.7 before 2026-12-15; 0.6 since the sole-stud fine-tune (docs/training-notes.md, 2026-12-15)
w_command: ${hrl.one_minus:${reward.w_imitation}}
imitation:
  terms:                        # weight, and the scale in exp(-scale * squared error)
    joint_pos: {weight: 0.5, scale: 2.0}
    joint_vel: {weight: 0.05, scale: 0.1}
    end_effector: {weight: 0.2, scale: 40.0}
    root_pos: {weight: 0.15, scale: 20.0}
    root_vel: {weight: 0.1, scale: 2.0}
command:
  scale: 8.0                    # r_C = exp(-scale |c - v_xy|^2); 2.0 before the from-scratch run of 2026-12-15 (at 2, 0.17 m/s off still earns 0.94)
