# Analogue of the paper's pile (a): 12 mixed textured items (Sec. VI, Fig. 8a).
name: paper_a
seed: 101
items:
  - {type: box_checker, count: 2}
  - {type: box_stripes, count: 1}
  - {type: box_blocks, count: 1}
  - {type: cube_dots, count: 2}
  - {type: can_checker, count: 2}
  - {type: toy_l, count: 1}
  - {type: toy_cross, count: 1}
  - {type: toy_ring, count: 1}
  - {type: toiletry_tube, count: 1}
pile: {centre: [0.6, -0.15], spread: 0.05, drop_height: 0.01}
robot: {torso_lift: 0.2, head_pan: -0.2, head_tilt: 1.1}
