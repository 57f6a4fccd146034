# Analogue of the paper's pile (c): 10 larger textured items (Fig. 8c).
name: paper_c
seed: 103
items:
  - {type: box_blocks, count: 2}
  - {type: box_stripes, count: 2}
  - {type: can_checker, count: 2}
  - {type: cube_dots, count: 2}
  - {type: toy_ring, count: 2}
pile: {centre: [0.6, -0.15], spread: 0.05, drop_height: 0.01}
robot: {torso_lift: 0.2, head_pan: -0.2, head_tilt: 1.1}
