# Analogue of the paper's pile (b): 12 mixed textured items, more toy shapes (Fig. 8b).
name: paper_b
seed: 102
items:
  - {type: box_checker, count: 1}
  - {type: box_stripes, count: 2}
  - {type: cube_dots, count: 1}
  - {type: can_checker, count: 1}
  - {type: toy_l, count: 2}
  - {type: toy_cross, count: 2}
  - {type: toy_ring, count: 1}
  - {type: box_blocks, count: 2}
pile: {centre: [0.6, -0.15], spread: 0.05, drop_height: 0.01}
robot: {torso_lift: 0.2, head_pan: -0.2, head_tilt: 1.1}
