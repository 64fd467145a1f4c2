# The ablation reward r' (eq. 15): 1 while not fallen, 0 once fallen. Replaces the whole reward.
kind: alive
