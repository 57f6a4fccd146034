# One textured box alone on the table: the trivially singulated case.
name: single_item
seed: 106
items:
  - {type: box_checker, count: 1}
pile: {centre: [0.6, -0.15], spread: 0.03, drop_height: 0.01}
robot: {torso_lift: 0.2, head_pan: -0.2, head_tilt: 1.1}
