# Rough ground (paper §4.1.2): random heights within +-0.05 m on a 0.4 m grid, friction 1.0.
kind: rough
size: 60.0               # m: a 20 s episode at 1.2 m/s from a +-5 m spawn reaches 29 m from the centre
height_range: 0.05
bump_size: 0.4
resolution: 0.1          # m: heightfield samples; 0.4 (the bump grid itself, MuJoCo's triangles between) costs half
friction: 1.0
seed: 0
spawn_xy_range: 5.0
