# Analogue of the paper's pile (d): 12 small toiletry-like items, 2-4 cm (Fig. 8d).
name: paper_d
seed: 104
items:
  - {type: toiletry_bottle, count: 4}
  - {type: toiletry_tube, count: 3}
  - {type: toiletry_floss, count: 3}
  - {type: toiletry_jar, count: 2}
pile: {centre: [0.6, -0.15], spread: 0.05, drop_height: 0.01}
robot: {torso_lift: 0.2, head_pan: -0.2, head_tilt: 1.1}
